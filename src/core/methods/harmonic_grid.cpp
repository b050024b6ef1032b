#include "core/methods/harmonic_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/control.hpp"
#include "core/errors.hpp"
#include "core/methods/quad_geometry.hpp"

namespace cd::harmonic_detail {

namespace {

// (r - p) x (q - p) with p, r taken in one fixed order whichever way the
// edge is passed, so the two triangles of an edge get exactly opposite values.
inline double edge_function(Eigen::Vector2d p, Eigen::Vector2d r, const Eigen::Vector2d& q) {
  const bool swap = r.x() < p.x() || (r.x() == p.x() && r.y() < p.y());
  if (swap) std::swap(p, r);
  const double e = (r.x() - p.x()) * (q.y() - p.y()) - (r.y() - p.y()) * (q.x() - p.x());
  return swap ? -e : e;
}

// A cage triangle projected along an axis: 2-D corners, the orientation
// sign, which of its edges own the points exactly on them, and the three
// coordinates along the axis.
struct Projected {
  Eigen::Vector2d p[3];
  double sign = 0;
  bool owns[3] = {};
  double z[3] = {};

  // Projects triangle t of (CV, CF) along axis a; false if degenerate there.
  bool set(const MatrixX3d& CV, const MatrixX3i& CF, int t, int a) {
    const int u = (a + 1) % 3, w = (a + 2) % 3;
    for (int i = 0; i < 3; ++i) {
      p[i] = {CV(CF(t, i), u), CV(CF(t, i), w)};
      z[i] = CV(CF(t, i), a);
    }
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (!(area != 0)) return false;
    sign = area > 0 ? 1.0 : -1.0;
    for (int i = 0; i < 3; ++i) {
      // Edge i runs p[i] -> p[i+1] in counter-clockwise order; exactly one of
      // two opposite directions owns the points on it.
      const Eigen::Vector2d d = sign * (p[(i + 1) % 3] - p[i]);
      owns[i] = d.y() > 0 || (d.y() == 0 && d.x() > 0);
    }
    return true;
  }

  // True if q lies in the triangle (ties by ownership); then lambda holds
  // its barycentric coordinates.
  bool hit(const Eigen::Vector2d& q, double lambda[3]) const {
    double e[3];
    for (int i = 0; i < 3; ++i) {
      e[i] = sign * edge_function(p[i], p[(i + 1) % 3], q);
      if (e[i] < 0 || (e[i] == 0 && !owns[i])) return false;
    }
    const double s = e[0] + e[1] + e[2];
    if (!(s > 0)) return false;
    lambda[2] = e[0] / s;  // edge 0 is opposite corner 2
    lambda[0] = e[1] / s;
    lambda[1] = e[2] / s;
    return true;
  }

  double height(const double lambda[3]) const {
    return lambda[0] * z[0] + lambda[1] * z[1] + lambda[2] * z[2];
  }
};

}  // namespace

GridLayout blender_layout(const Eigen::Vector3d& box_min, const Eigen::Vector3d& box_max, int n) {
  const Eigen::Vector3d centre = 0.5 * (box_min + box_max);
  const double side = (box_max - box_min).maxCoeff();
  const double pad = 2.1 * side / (n - 2);
  GridLayout g;
  g.h = (side + 2 * pad) / (n + 2);
  const Eigen::Vector3d cube_min = centre - Eigen::Vector3d::Constant(0.5 * side + pad);
  for (int a = 0; a < 3; ++a) {
    const int first = std::max(0, static_cast<int>(std::floor((box_min[a] - cube_min[a]) / g.h)) - 2);
    const int last = std::min(n + 1, static_cast<int>(std::floor((box_max[a] - cube_min[a]) / g.h)) + 2);
    g.origin[a] = cube_min[a] + first * g.h;
    g.dims[a] = last - first + 1;
  }
  return g;
}

std::vector<Cut> grid_cuts(const MatrixX3d& CV, const MatrixX3i& CF, const GridLayout& grid,
                           Progress& progress) {
  const double h = grid.h;
  const float min_len = static_cast<float>(1e-6 * h);
  const int nt = static_cast<int>(CF.rows());
  std::vector<std::vector<Cut>> per_thread(omp_get_max_threads());
#pragma omp parallel
  {
    std::vector<Cut>& out = per_thread[omp_get_thread_num()];
#pragma omp for schedule(dynamic, 16)
    for (int t = 0; t < nt; ++t) {
      if (progress.cancelled()) continue;
      for (int a = 0; a < 3; ++a) {
        Projected tri;
        if (!tri.set(CV, CF, t, a)) continue;
        const int u = (a + 1) % 3, w = (a + 2) % 3;
        const Eigen::Vector2d lo = tri.p[0].cwiseMin(tri.p[1]).cwiseMin(tri.p[2]);
        const Eigen::Vector2d hi = tri.p[0].cwiseMax(tri.p[1]).cwiseMax(tri.p[2]);
        const int j0 = std::max(0, static_cast<int>(std::ceil((lo.x() - grid.origin[u]) / h - 0.5)));
        const int j1 = std::min(grid.dims[u] - 1, static_cast<int>(std::floor((hi.x() - grid.origin[u]) / h - 0.5)));
        const int k0 = std::max(0, static_cast<int>(std::ceil((lo.y() - grid.origin[w]) / h - 0.5)));
        const int k1 = std::min(grid.dims[w] - 1, static_cast<int>(std::floor((hi.y() - grid.origin[w]) / h - 0.5)));
        for (int k = k0; k <= k1; ++k)
          for (int j = j0; j <= j1; ++j) {
            const Eigen::Vector2d q(grid.origin[u] + (j + 0.5) * h, grid.origin[w] + (k + 0.5) * h);
            double lambda[3];
            if (!tri.hit(q, lambda)) continue;
            const double g = (tri.height(lambda) - grid.origin[a]) / h - 0.5;
            const int i0 = static_cast<int>(std::floor(g));
            if (i0 < 0 || i0 + 1 >= grid.dims[a]) continue;
            const double below = (g - i0) * h;  // from the lower centre to the crossing
            int c[3];
            c[a] = i0, c[u] = j, c[w] = k;
            const std::int64_t lower = grid.id(c[0], c[1], c[2]);
            c[a] = i0 + 1;
            const std::int64_t upper = grid.id(c[0], c[1], c[2]);
            const std::array<float, 3> bary{static_cast<float>(lambda[0]), static_cast<float>(lambda[1]),
                                            static_cast<float>(lambda[2])};
            out.push_back({lower * 6 + 2 * a + 1, std::max(min_len, static_cast<float>(below)), t, bary});
            out.push_back({upper * 6 + 2 * a, std::max(min_len, static_cast<float>(h - below)), t, bary});
          }
      }
    }
  }
  progress.check();
  std::vector<Cut> cuts;
  size_t total = 0;
  for (const auto& v : per_thread) total += v.size();
  cuts.reserve(total);
  for (auto& v : per_thread) cuts.insert(cuts.end(), v.begin(), v.end());
  std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) {
    return x.key != y.key ? x.key < y.key : (x.len != y.len ? x.len < y.len : x.tri < y.tri);
  });
  cuts.erase(std::unique(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.key == y.key; }),
             cuts.end());
  return cuts;
}

std::vector<char> outside_cage(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                               const GridLayout& grid) {
  // Triangles binned by the (y, z) cells their projection along x overlaps.
  const int ny = grid.dims[1], nz = grid.dims[2];
  const double h = grid.h;
  auto bin = [&](double v, int axis, int n) {
    return std::clamp(static_cast<int>(std::floor((v - grid.origin[axis]) / h)), 0, n - 1);
  };
  std::vector<Projected> tris;
  std::vector<std::array<int, 4>> range;  // y0, y1, z0, z1
  for (int t = 0; t < CF.rows(); ++t) {
    Projected p;
    if (!p.set(CV, CF, t, 0)) continue;
    const Eigen::Vector2d lo = p.p[0].cwiseMin(p.p[1]).cwiseMin(p.p[2]);
    const Eigen::Vector2d hi = p.p[0].cwiseMax(p.p[1]).cwiseMax(p.p[2]);
    tris.push_back(p);
    range.push_back({bin(lo.x(), 1, ny), bin(hi.x(), 1, ny), bin(lo.y(), 2, nz), bin(hi.y(), 2, nz)});
  }
  std::vector<int> start(static_cast<size_t>(ny) * nz + 1, 0);
  for (const auto& r : range)
    for (int k = r[2]; k <= r[3]; ++k)
      for (int j = r[0]; j <= r[1]; ++j) ++start[static_cast<size_t>(k) * ny + j + 1];
  for (size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  std::vector<int> list(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < range.size(); ++t)
      for (int k = range[t][2]; k <= range[t][3]; ++k)
        for (int j = range[t][0]; j <= range[t][1]; ++j)
          list[fill[static_cast<size_t>(k) * ny + j]++] = static_cast<int>(t);
  }
  const Eigen::Vector3d lo = CV.colwise().minCoeff(), hi = CV.colwise().maxCoeff();
  const int nx = static_cast<int>(X.rows());
  std::vector<char> outside(nx, 1);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nx; ++v) {
    const Eigen::Vector3d x = X.row(v);
    if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) continue;
    const size_t b = static_cast<size_t>(bin(x.z(), 2, nz)) * ny + bin(x.y(), 1, ny);
    const Eigen::Vector2d q(x.y(), x.z());
    int crossings = 0;
    for (int s = start[b]; s < start[b + 1]; ++s) {
      double lambda[3];
      const Projected& p = tris[list[s]];
      if (p.hit(q, lambda) && p.height(lambda) > x.x()) ++crossings;
    }
    outside[v] = (crossings % 2 == 0);
  }
  return outside;
}

std::vector<BoundaryValue> boundary_values(const std::vector<Cut>& cuts, const MatrixX3d& CV,
                                           const MatrixX3i& CF, const MatrixX4i& polygons) {
  // face_polygon[t]: the quad whose fan triangle t is, or -1.
  std::vector<int> face_polygon(CF.rows(), -1);
  if (polygons.rows() > 0) {
    const MatrixX3i fan = triangulate_polygons(polygons);
    if (fan.rows() != CF.rows() || fan != CF)
      throw InvalidInput("the harmonic cage's triangles are not the fan triangles of its polygons.");
    int t = 0;
    for (int p = 0; p < polygons.rows(); ++p) {
      const bool quad = polygons(p, 3) >= 0;
      for (int k = 0; k < (quad ? 2 : 1); ++k) face_polygon[t++] = quad ? p : -1;
    }
  }
  std::vector<BoundaryValue> out(cuts.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < static_cast<std::int64_t>(cuts.size()); ++k) {
    const Cut& c = cuts[k];
    BoundaryValue& b = out[k];
    const int p = face_polygon[c.tri];
    if (p < 0) {
      b.v = {CF(c.tri, 0), CF(c.tri, 1), CF(c.tri, 2), -1};
      b.w = {c.bary[0], c.bary[1], c.bary[2], 0.f};
      continue;
    }
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int q = 0; q < 3; ++q) x += static_cast<double>(c.bary[q]) * CV.row(CF(c.tri, q)).transpose();
    Eigen::Vector3d corner[4];
    for (int q = 0; q < 4; ++q) corner[q] = CV.row(polygons(p, q)).transpose();
    const Eigen::Vector2d st = quad::invert_bilinear(corner, x);
    const Eigen::Vector4d w = quad::bilinear_weights(st.x(), st.y());
    for (int q = 0; q < 4; ++q) {
      b.v[q] = polygons(p, q);
      b.w[q] = static_cast<float>(w[q]);
    }
  }
  return out;
}

}  // namespace cd::harmonic_detail
