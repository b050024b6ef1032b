#pragma once
// The cage as the kernels that evaluate it triangle by triangle in SIMD lanes
// read it (MVC, Green): coordinates and corners as arrays, the lane count,
// and per-vertex sums of per-corner terms, in which each vertex gathers the
// terms of the corners that touch it instead of every triangle scattering
// into its three vertices (a chain of dependent read-modify-writes).
#include <vector>

#include "core/types.hpp"

namespace cd {

// The number of SIMD lanes the triangle loops are padded to: #T is rounded
// up to a multiple of it, so no triangle falls to a scalar remainder loop.
constexpr int kTriangleLanes = 8;

inline int padded_triangles(int nt) { return (nt + kTriangleLanes - 1) / kTriangleLanes * kTriangleLanes; }

// For each of the #C vertices of a cage with faces CF (#T by 3), the corners
// that touch it, corner[start[j] .. start[j+1]), numbered l·np + t for corner
// l of triangle t (terms stored as three arrays of np, one per corner).
struct CornerIndex {
  std::vector<int> start, corner;
  CornerIndex() = default;
  CornerIndex(const MatrixX3i& CF, int nc, int np) : start(nc + 1, 0), corner(3 * std::size_t(CF.rows())) {
    const int nt = static_cast<int>(CF.rows());
    for (int t = 0; t < nt; ++t)
      for (int l = 0; l < 3; ++l) ++start[CF(t, l) + 1];
    for (int j = 0; j < nc; ++j) start[j + 1] += start[j];
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int l = 0; l < 3; ++l)
      for (int t = 0; t < nt; ++t) corner[fill[CF(t, l)]++] = l * np + t;
  }
  // out[j] = the sum of terms over vertex j's corners, for the nc vertices;
  // returns the sum of all of them.
  double sum(const double* terms, double* out) const {
    const int nc = static_cast<int>(start.size()) - 1;
    double total = 0.0;
    for (int j = 0; j < nc; ++j) {
      double acc = 0.0;
      for (int k = start[j]; k < start[j + 1]; ++k) acc += terms[corner[k]];
      out[j] = acc;
      total += acc;
    }
    return total;
  }
};

// A cage's vertex coordinates as three arrays (cx, cy, cz: #C), its
// triangles' corners as three arrays (f0, f1, f2: #T), np = #T padded to
// whole SIMD vectors (padded_triangles), and the corner index for terms
// stored as three arrays of np.
struct TriangleLanes {
  std::vector<double> cx, cy, cz;
  std::vector<int> f0, f1, f2;
  CornerIndex corners;
  int nt = 0, np = 0;
  TriangleLanes() = default;
  TriangleLanes(const MatrixX3d& CV, const MatrixX3i& CF)
      : cx(CV.rows()), cy(CV.rows()), cz(CV.rows()), f0(CF.rows()), f1(CF.rows()), f2(CF.rows()),
        nt(static_cast<int>(CF.rows())), np(padded_triangles(nt)) {
    for (Eigen::Index j = 0; j < CV.rows(); ++j) cx[j] = CV(j, 0), cy[j] = CV(j, 1), cz[j] = CV(j, 2);
    for (int t = 0; t < nt; ++t) f0[t] = CF(t, 0), f1[t] = CF(t, 1), f2[t] = CF(t, 2);
    corners = CornerIndex(CF, static_cast<int>(CV.rows()), np);
  }
};

}  // namespace cd
