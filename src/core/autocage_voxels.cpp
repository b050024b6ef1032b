// The voxel stages of the automatic cage (autocage_voxels.hpp).
#include "core/autocage_voxels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cd::autocage_detail {

// Marks every cell whose box overlaps the axis-aligned box of a piece of the
// triangle, after splitting the triangle until its edges are shorter than a
// cell: a superset of the cells the triangle touches.
void mark_triangle(Grid& g, const Vec3& a, const Vec3& b, const Vec3& c, int depth) {
  const double longest = std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
  if (longest > g.h && depth < 12) {
    const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
    mark_triangle(g, a, ab, ca, depth + 1);
    mark_triangle(g, ab, b, bc, depth + 1);
    mark_triangle(g, ca, bc, c, depth + 1);
    mark_triangle(g, ab, bc, ca, depth + 1);
    return;
  }
  int lo[3], hi[3];
  for (int d = 0; d < 3; ++d) {
    const double mn = std::min({a[d], b[d], c[d]}), mx = std::max({a[d], b[d], c[d]});
    const double eps = 1e-9 * g.h;
    lo[d] = std::clamp(int(std::floor((mn - eps - g.origin[d]) / g.h)), 0, g.n[d] - 1);
    hi[d] = std::clamp(int(std::floor((mx + eps - g.origin[d]) / g.h)), 0, g.n[d] - 1);
  }
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) g.cells[g.index(i, j, k)] = 1;
}

// Fills every cell not 6-connected to the grid's border through empty cells
// (interiors and cavities). The border layer of the grid must be empty.
// Returns the number of cells it filled.
std::int64_t fill_interior(Grid& g) {
  std::vector<std::uint8_t> outside(g.cells.size(), 0);
  std::vector<std::int64_t> queue;
  queue.reserve(1 << 16);
  outside[0] = 1;
  queue.push_back(0);
  const std::int64_t sz = std::int64_t(g.n[0]) * g.n[1];
  while (!queue.empty()) {
    const std::int64_t c = queue.back();
    queue.pop_back();
    const int i = int(c % g.n[0]), j = int((c / g.n[0]) % g.n[1]), k = int(c / sz);
    const int ni[6] = {i - 1, i + 1, i, i, i, i}, nj[6] = {j, j, j - 1, j + 1, j, j},
              nk[6] = {k, k, k, k, k - 1, k + 1};
    for (int t = 0; t < 6; ++t) {
      if (ni[t] < 0 || nj[t] < 0 || nk[t] < 0 || ni[t] >= g.n[0] || nj[t] >= g.n[1] ||
          nk[t] >= g.n[2])
        continue;
      const std::int64_t q = g.index(ni[t], nj[t], nk[t]);
      if (g.cells[q] || outside[q]) continue;
      outside[q] = 1;
      queue.push_back(q);
    }
  }
  std::int64_t filled = 0;
  for (std::size_t c = 0; c < g.cells.size(); ++c) {
    const std::uint8_t v = outside[c] ? 0 : 1;
    filled += v != g.cells[c];
    g.cells[c] = v;
  }
  return filled;
}

namespace {

// One pass of the squared Euclidean distance transform of a sampled function
// (Felzenszwalb & Huttenlocher 2012), in place over f (n samples, stride s).
// "Infinite" samples hold kFar, a large finite value, so the parabola
// intersections stay finite.
constexpr double kFar = 1e30;
void edt_1d(double* f, int n, std::int64_t s, std::vector<double>& z, std::vector<int>& v,
            std::vector<double>& d) {
  d.resize(n);
  v.resize(n);
  z.resize(n + 1);
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    auto meet = [&](int p) {
      return ((f[q * s] + double(q) * q) - (f[p * s] + double(p) * p)) / (2.0 * (q - p));
    };
    double sp = meet(v[k]);
    while (k > 0 && sp <= z[k]) {
      --k;
      sp = meet(v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = sp;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int p = v[k];
    d[q] = double(q - p) * double(q - p) + f[p * s];
  }
  for (int q = 0; q < n; ++q) f[q * s] = std::min(d[q], kFar);
}

}  // namespace

// Dilates the filled cells by radius r (in cells, distance between centres).
void dilate(Grid& g, double r) {
  std::vector<double> dist(g.cells.size());
  for (std::size_t c = 0; c < g.cells.size(); ++c) dist[c] = g.cells[c] ? 0.0 : kFar;
  const std::int64_t stride[3] = {1, g.n[0], std::int64_t(g.n[0]) * g.n[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
#pragma omp parallel
    {
      std::vector<double> z, d;
      std::vector<int> v;
#pragma omp for schedule(static)
      for (int u = 0; u < g.n[a2]; ++u)
        for (int t = 0; t < g.n[a1]; ++t) {
          double* f = dist.data() + std::int64_t(t) * stride[a1] + std::int64_t(u) * stride[a2];
          edt_1d(f, g.n[axis], stride[axis], z, v, d);
        }
    }
  }
  const double r2 = r * r;
  for (std::size_t c = 0; c < g.cells.size(); ++c) g.cells[c] = dist[c] <= r2 ? 1 : 0;
}

namespace {

// True when the 2x2x2 configuration (bit i + 2j + 4k) would make the voxel
// boundary non-manifold at its centre vertex or along one of its edges: the
// filled or the empty cells are not face-connected within the block, or a
// 2x2 face of the block has a diagonal pattern.
std::array<bool, 256> critical_table() {
  std::array<bool, 256> bad{};
  for (int m = 0; m < 256; ++m) {
    auto connected = [&](bool value) {
      int first = -1, count = 0;
      for (int b = 0; b < 8; ++b)
        if (((m >> b) & 1) == int(value)) {
          ++count;
          if (first < 0) first = b;
        }
      if (count <= 1) return true;
      int seen = 1 << first, stack[8], top = 0;
      stack[top++] = first;
      while (top) {
        const int b = stack[--top];
        for (int axis = 0; axis < 3; ++axis) {
          const int nb = b ^ (1 << axis);
          if (((m >> nb) & 1) == int(value) && !(seen & (1 << nb))) {
            seen |= 1 << nb;
            stack[top++] = nb;
          }
        }
      }
      return __builtin_popcount(seen) == count;
    };
    bool b = !connected(true) || !connected(false);
    // 2x2 faces: fix one axis bit, vary the other two.
    for (int axis = 0; axis < 3 && !b; ++axis)
      for (int side = 0; side < 2 && !b; ++side) {
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        auto bit = [&](int bu, int bw) {
          return (m >> ((side << axis) | (bu << u) | (bw << w))) & 1;
        };
        const int p00 = bit(0, 0), p11 = bit(1, 1), p01 = bit(0, 1), p10 = bit(1, 0);
        if (p00 == p11 && p01 == p10 && p00 != p01) b = true;
      }
    bad[m] = b;
  }
  return bad;
}

}  // namespace

// Adds cells until the set is well-composed, so that its boundary is a closed
// 2-manifold. Monotone (only fills), hence terminates.
void make_well_composed(Grid& g, Progress& progress) {
  static const std::array<bool, 256> bad = critical_table();
  for (int pass = 0; pass < 64; ++pass) {
    progress.check();
    bool changed = false;
    for (int k = 0; k + 1 < g.n[2]; ++k)
      for (int j = 0; j + 1 < g.n[1]; ++j)
        for (int i = 0; i + 1 < g.n[0]; ++i) {
          int m = 0;
          for (int b = 0; b < 8; ++b)
            if (g.cells[g.index(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1))]) m |= 1 << b;
          if (m != 0 && m != 255 && bad[m]) {
            for (int b = 0; b < 8; ++b)
              g.cells[g.index(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1))] = 1;
            changed = true;
          }
        }
    if (!changed) return;
  }
}

// The boundary of the filled cells as triangles (two per quad), outward.
void extract_boundary(const Grid& g, MatrixX3d& V, MatrixX3i& F) {
  const int cn[3] = {g.n[0] + 1, g.n[1] + 1, g.n[2] + 1};
  std::vector<int> id(std::size_t(cn[0]) * cn[1] * cn[2], -1);
  std::vector<Vec3> verts;
  std::vector<Eigen::Vector3i> tris;
  auto corner = [&](int i, int j, int k) {
    const std::size_t c = i + std::size_t(cn[0]) * (j + std::size_t(cn[1]) * k);
    if (id[c] < 0) {
      id[c] = int(verts.size());
      verts.push_back(g.origin + g.h * Vec3(i, j, k));
    }
    return id[c];
  };
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        if (!g.cells[g.index(i, j, k)]) continue;
        const int p[3] = {i, j, k};
        for (int a = 0; a < 3; ++a)
          for (int dir = -1; dir <= 1; dir += 2) {
            int q[3] = {i, j, k};
            q[a] += dir;
            if (g.filled(q[0], q[1], q[2])) continue;
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            int base[3] = {p[0], p[1], p[2]};
            if (dir > 0) base[a] += 1;
            int quad[4][3];
            for (int t = 0; t < 4; ++t) std::copy(base, base + 3, quad[t]);
            quad[1][b] += 1;
            quad[2][b] += 1;
            quad[2][c] += 1;
            quad[3][c] += 1;
            int v[4];
            for (int t = 0; t < 4; ++t) v[t] = corner(quad[t][0], quad[t][1], quad[t][2]);
            if (dir > 0) {
              tris.emplace_back(v[0], v[1], v[2]);
              tris.emplace_back(v[0], v[2], v[3]);
            } else {
              tris.emplace_back(v[0], v[2], v[1]);
              tris.emplace_back(v[0], v[3], v[2]);
            }
          }
      }
  V.resize(Eigen::Index(verts.size()), 3);
  for (std::size_t i = 0; i < verts.size(); ++i) V.row(Eigen::Index(i)) = verts[i];
  F.resize(Eigen::Index(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i) F.row(Eigen::Index(i)) = tris[i];
}

// Taubin's lambda|mu smoothing with the uniform Laplacian: removes the voxel
// staircase while keeping the volume (Taubin 1995).
void taubin_smooth(MatrixX3d& V, const MatrixX3i& F, int iterations) {
  std::vector<std::vector<int>> nb(V.rows());
  for (int f = 0; f < F.rows(); ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = F(f, e), b = F(f, (e + 1) % 3);
      nb[a].push_back(b);
      nb[b].push_back(a);
    }
  for (auto& n : nb) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  MatrixX3d L(V.rows(), 3);
  for (int it = 0; it < 2 * iterations; ++it) {
    const double factor = (it % 2 == 0) ? 0.5 : -0.53;
    for (int v = 0; v < V.rows(); ++v) {
      Vec3 avg = Vec3::Zero();
      for (int u : nb[v]) avg += V.row(u).transpose();
      L.row(v) = (avg / double(nb[v].size())).transpose() - V.row(v);
    }
    V += factor * L;
  }
}

}  // namespace cd::autocage_detail
