#pragma once
// Per-vertex sums of per-corner terms, for the kernels that evaluate a cage
// triangle by triangle in SIMD lanes (MVC, Green): each vertex gathers the
// terms of the corners that touch it, instead of every triangle scattering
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

}  // namespace cd
