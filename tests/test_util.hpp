#pragma once
// Shared helpers of the tests and benchmarks: the real meshes from Debian's
// libcgal-demo (unpacked by the fetch_test_meshes fixture), enclosing cages,
// random affine maps, temporary folders.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <vector>
#include <string>

#include "core/cage.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"

namespace cd::test {

inline std::string data_path(const std::string& file) {
  return std::string(CAGEDEFORM_TEST_DATA) + "/" + file;
}

// "armadillo", "elephant", "cow", "camel", "bunny00": loaded once per process.
inline const Mesh& test_mesh(const std::string& name) {
  static std::map<std::string, Mesh> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, read_mesh(data_path(name + ".off"))).first;
  return it->second;
}

// A closed outward ellipsoid-shaped cage enclosing V: 16 x 9 gives 130
// vertices and 256 triangles; 24 x 11 gives 242 vertices and 480 triangles.
inline Control enclosing_cage(const MatrixX3d& V, int slices = 16, int stacks = 9) {
  return make_ellipsoid_cage(V, slices, stacks, 0.05);
}

// A random affine map x -> A x + t with A well conditioned.
struct Affine {
  Eigen::Matrix3d A;
  Eigen::Vector3d t;
  MatrixX3d apply(const MatrixX3d& P) const {
    MatrixX3d Q = (P * A.transpose()).rowwise() + t.transpose();
    return Q;
  }
};
inline Affine random_affine(unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  Affine a;
  a.A = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a.A(i, j) += u(rng);
  a.t = Eigen::Vector3d(u(rng), u(rng), u(rng)) * scale;
  return a;
}

// n points drawn uniformly in the box [lo, hi] (#n by 3), reproducibly from seed.
inline MatrixX3d random_points(int n, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                               unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MatrixX3d X(n, 3);
  for (int r = 0; r < n; ++r)
    for (int a = 0; a < 3; ++a) X(r, a) = lo[a] + u(rng) * (hi[a] - lo[a]);
  return X;
}

// Volume enclosed by a closed outward triangle mesh, by the divergence
// theorem summed here (sum over faces of a.(b x c) / 6, relative to the mesh's
// first vertex so far-away meshes keep their digits): the tests' own measure,
// independent of the library's volume functions.
inline double enclosed_volume(const MatrixX3d& V, const MatrixX3i& F) {
  if (V.rows() == 0) return 0.0;
  const Eigen::Vector3d o = V.row(0).transpose();
  double six = 0.0;
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - o, b = V.row(F(f, 1)).transpose() - o,
                          c = V.row(F(f, 2)).transpose() - o;
    six += a.dot(b.cross(c));
  }
  return six / 6.0;
}

// A fresh empty folder under the system's temporary folder.
inline std::string temp_dir(const std::string& tag) {
  static int counter = 0;
  std::random_device rd;
  auto dir = std::filesystem::temp_directory_path() /
             ("cagedeform-test-" + tag + "-" + std::to_string(rd()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Möller-Trumbore: does the closed segment p + s (q - p), s in [0, 1], hit the
// triangle (a, b, c)? A segment in the triangle's plane counts as no hit (for
// two triangles, the pair's other edges catch it). Independent of the core's
// geometry, for checking what the core builds.
inline bool segment_hits_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d d = q - p, e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (std::abs(det) <= 1e-14 * scale) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = p - a;
  const double u = inv * s.dot(h);
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * d.dot(qv);
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = inv * e2.dot(qv);
  return t >= 0.0 && t <= 1.0;
}

// Two non-coplanar triangles (three corners each) intersect iff an edge of
// one hits the other.
inline bool triangles_intersect(const Eigen::Vector3d* A, const Eigen::Vector3d* B) {
  for (int e = 0; e < 3; ++e) {
    if (segment_hits_triangle(A[e], A[(e + 1) % 3], B[0], B[1], B[2])) return true;
    if (segment_hits_triangle(B[e], B[(e + 1) % 3], A[0], A[1], A[2])) return true;
  }
  return false;
}

// Icosphere of radius 1: the icosahedron, each triangle split into four
// `levels` times, new vertices projected on the sphere. Outward faces.
inline void make_icosphere(int levels, cd::MatrixX3d& V, cd::MatrixX3i& F) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> P = {{-1, t, 0}, {1, t, 0},  {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t},  {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : P) p.normalize();
  std::vector<std::array<int, 3>> T = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back((P[a] + P[b]).normalized());
      const int id = static_cast<int>(P.size()) - 1;
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : T) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    T.swap(next);
  }
  V.resize(static_cast<int>(P.size()), 3);
  for (int i = 0; i < V.rows(); ++i) V.row(i) = P[i].transpose();
  F.resize(static_cast<int>(T.size()), 3);
  for (int i = 0; i < F.rows(); ++i) F.row(i) << T[i][0], T[i][1], T[i][2];
}

}  // namespace cd::test
