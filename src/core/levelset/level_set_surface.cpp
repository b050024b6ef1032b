// The zero level set as a well-shaped triangle mesh: OpenVDB's volumeToMesh
// (dual contouring: one vertex per surface cell, a quad per crossed edge),
// then a cleanup that removes what dual contouring leaves near grid
// vertices and tangential crossings: near-coincident vertices are welded,
// edges are flipped where that raises the smaller angle of their two
// triangles (Lawson's flips, as in Delaunay refinement), and vertices are
// relaxed tangentially towards the centroid of their neighbours and projected
// back on the zero set by Newton steps x ← x − φ(x)∇φ/|∇φ|² on the
// trilinear grid. Vertices stay on the surface within the interpolation
// error, so the enclosed volume is the grid's.
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/errors.hpp"
#include "core/levelset/level_set.hpp"
#include "core/levelset/level_set_impl.hpp"

namespace cd {

namespace {

using Sampler = openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler>;

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// Smallest angle (radians) of triangle (a, b, c), by atan2 of |cross| and dot.
double min_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  auto ang = [](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    const Eigen::Vector3d u = q - p, v = r - p;
    return std::atan2(u.cross(v).norm(), u.dot(v));
  };
  return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

// Welds vertices joined by an edge shorter than eps (union-find, the merged
// vertex at the group's mean), drops the faces that became degenerate and
// the vertices no face uses.
void weld_short_edges(MatrixX3d& V, MatrixX3i& F, double eps) {
  std::vector<int> parent(static_cast<std::size_t>(V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  const double eps2 = eps * eps;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if ((V.row(a) - V.row(b)).squaredNorm() < eps2) parent[find(a)] = find(b);
    }
  std::vector<Eigen::Vector3d> sum(parent.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(parent.size(), 0);
  for (int i = 0; i < int(parent.size()); ++i) {
    sum[find(i)] += V.row(i).transpose();
    ++count[find(i)];
  }
  std::vector<std::array<int, 3>> faces;
  faces.reserve(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = find(F(f, 0)), b = find(F(f, 1)), c = find(F(f, 2));
    if (a != b && b != c && c != a) faces.push_back({a, b, c});
  }
  std::vector<int> index(parent.size(), -1);
  int n = 0;
  for (auto& t : faces)
    for (int& v : t) {
      if (index[v] < 0) index[v] = n++;
      v = index[v];
    }
  MatrixX3d W(n, 3);
  for (int i = 0; i < int(parent.size()); ++i)
    if (index[i] >= 0) W.row(index[i]) = (sum[i] / count[i]).transpose();
  V.swap(W);
  F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
}

// One pass of angle-improving flips; each face takes part in one flip at most.
int flip_pass(const MatrixX3d& V, MatrixX3i& F) {
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> edge_faces;  // (face, local)
  std::unordered_set<std::uint64_t> edges;
  edge_faces.reserve(static_cast<std::size_t>(F.rows()) * 2);
  for (int f = 0; f < int(F.rows()); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = edge_key(F(f, k), F(f, (k + 1) % 3));
      edge_faces[key].push_back({f, k});
      edges.insert(key);
    }
  std::vector<char> touched(static_cast<std::size_t>(F.rows()), 0);
  int flips = 0;
  for (const auto& [key, list] : edge_faces) {
    if (list.size() != 2) continue;
    const auto [f1, k1] = list[0];
    const auto [f2, k2] = list[1];
    if (touched[f1] || touched[f2]) continue;
    // f1 = (a, b, c) with the edge a→b; f2 runs b→a with third vertex d.
    const int a = F(f1, k1), b = F(f1, (k1 + 1) % 3), c = F(f1, (k1 + 2) % 3);
    if (F(f2, k2) != b || F(f2, (k2 + 1) % 3) != a) continue;  // inconsistent orientation
    const int d = F(f2, (k2 + 2) % 3);
    if (c == d || edges.count(edge_key(c, d))) continue;
    const Eigen::Vector3d pa = V.row(a), pb = V.row(b), pc = V.row(c), pd = V.row(d);
    const double before = std::min(min_angle(pa, pb, pc), min_angle(pb, pa, pd));
    const double after = std::min(min_angle(pa, pd, pc), min_angle(pd, pb, pc));
    if (!(after > before + 1e-3)) continue;
    // Keep the orientation: the new faces must face the way the old ones did.
    const Eigen::Vector3d n_old = (pb - pa).cross(pc - pa) + (pa - pb).cross(pd - pb);
    if ((pd - pa).cross(pc - pa).dot(n_old) <= 0.0 || (pb - pd).cross(pc - pd).dot(n_old) <= 0.0)
      continue;
    F.row(f1) << a, d, c;
    F.row(f2) << d, b, c;
    edges.insert(edge_key(c, d));
    edges.erase(key);
    touched[f1] = touched[f2] = 1;
    ++flips;
  }
  return flips;
}

// Value and gradient of the trilinear grid at p (local frame); the gradient
// by central differences at ±h/2.
void sample_grad(const Sampler& s, const Eigen::Vector3d& p, double h, double& phi, Eigen::Vector3d& g) {
  phi = s.wsSample(openvdb::Vec3d(p.x(), p.y(), p.z()));
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d q = p, r = p;
    q[k] += 0.5 * h;
    r[k] -= 0.5 * h;
    g[k] = (s.wsSample(openvdb::Vec3d(q.x(), q.y(), q.z())) -
            s.wsSample(openvdb::Vec3d(r.x(), r.y(), r.z()))) / h;
  }
}

// Tangential relaxation towards the umbrella centroid, then Newton
// projection on φ = 0. V in the grid's local frame.
void relax(MatrixX3d& V, const MatrixX3i& F, const openvdb::FloatGrid& grid, double h) {
  const Eigen::Index n = V.rows();
  MatrixX3d C = MatrixX3d::Zero(n, 3);
  Eigen::VectorXd deg = Eigen::VectorXd::Zero(n);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int i = F(f, k);
      C.row(i) += V.row(F(f, (k + 1) % 3)) + V.row(F(f, (k + 2) % 3));
      deg[i] += 2.0;
    }
#pragma omp parallel
  {
    const openvdb::FloatGrid::ConstAccessor acc = grid.getConstAccessor();
    const Sampler s(acc, grid.transform());
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      if (deg[i] == 0.0) continue;
      Eigen::Vector3d p = V.row(i).transpose();
      double phi;
      Eigen::Vector3d g;
      sample_grad(s, p, h, phi, g);
      const double gn = g.squaredNorm();
      Eigen::Vector3d move = C.row(i).transpose() / deg[i] - p;
      if (gn > 1e-12) move -= move.dot(g) / gn * g;
      p += 0.5 * move;
      for (int it = 0; it < 3; ++it) {
        sample_grad(s, p, h, phi, g);
        const double gg = g.squaredNorm();
        if (!(gg > 1e-12)) break;
        const Eigen::Vector3d step = phi / gg * g;
        if (step.norm() > h) break;  // not near the surface: leave it
        p -= step;
      }
      V.row(i) = p.transpose();
    }
  }
}

}  // namespace

void LevelSet::extract(MatrixX3d& Vout, MatrixX3i& Fout, double adaptivity, int cleanup) const {
  Vout.resize(0, 3);
  Fout.resize(0, 3);
  if (empty()) return;
  if (!std::isfinite(adaptivity) || adaptivity < 0.0 || adaptivity > 1.0)
    throw InvalidInput("The surface extraction's adaptivity must be between 0 and 1.");
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*impl_->grid, points, tris, quads, 0.0, adaptivity);

  MatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) V(static_cast<Eigen::Index>(i), k) = double(points[i][k]);
  MatrixX3i F(static_cast<Eigen::Index>(tris.size() + 2 * quads.size()), 3);
  // volumeToMesh orders polygons clockwise seen from outside for a level
  // set (negative inside); the rows below reverse them to counter-clockwise.
  Eigen::Index row = 0;
  for (const openvdb::Vec3I& t : tris) F.row(row++) << int(t[0]), int(t[2]), int(t[1]);
  for (const openvdb::Vec4I& q : quads) {
    const Eigen::Vector3d p0 = V.row(q[0]), p1 = V.row(q[1]), p2 = V.row(q[2]), p3 = V.row(q[3]);
    if ((p2 - p0).squaredNorm() <= (p3 - p1).squaredNorm()) {
      F.row(row++) << int(q[0]), int(q[2]), int(q[1]);
      F.row(row++) << int(q[0]), int(q[3]), int(q[2]);
    } else {
      F.row(row++) << int(q[1]), int(q[0]), int(q[3]);
      F.row(row++) << int(q[1]), int(q[3]), int(q[2]);
    }
  }
  if (cleanup > 0) {
    const double h = voxel_size();
    weld_short_edges(V, F, 0.2 * h);
    for (int it = 0; it < cleanup; ++it) {
      flip_pass(V, F);
      relax(V, F, *impl_->grid, h);
    }
    flip_pass(V, F);
  }
  Vout = V.rowwise() + impl_->origin.transpose();
  Fout.swap(F);
}

}  // namespace cd
