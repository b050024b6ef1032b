#pragma once
// Free-form deformation (Sederberg & Parry, "Free-Form Deformation of Solid
// Geometric Models", SIGGRAPH 1986) with two bases over an axis-aligned
// lattice (LatticeSpec, points i fastest):
//  - Bernstein: q = sum_ijk b_i^l(s) b_j^m(t) b_k^n(u) g_ijk, the notes'
//    formula; every point of the lattice influences every vertex.
//  - Uniform cubic B-spline (Blender's default lattice): each vertex depends on
//    the 4x4x4 control points around its cell (<= 64 weights). The
//    missing points beyond the lattice's faces are extrapolated linearly
//    (g_-1 = 2 g_0 - g_1), which keeps the rest lattice an identity and affine
//    maps exact; their weights are folded onto g_0, g_1 (so some are negative).
// Vertices outside the lattice box are not moved: zero row, offset = rest.
// A binding stores W per axis (Binding::separable: 3 (d+1) or 12 floats a
// vertex), and the per-frame kernel forms the tensor products.
#include <string>

#include "core/deformer.hpp"

namespace cd {

enum class FfdBasis { Bernstein, BSpline };

// "bernstein" or "bspline"; throws InvalidInput naming --basis otherwise.
FfdBasis parse_ffd_basis(const std::string& name);

// The 1-D weights along one axis of d cells (1 <= d <= 32) at local
// coordinate t in [0, 1]: writes (index, weight) pairs into idx/w (room for
// d+1 entries) and returns their count (d+1 for Bernstein, <= 4 for B-spline).
// The weights sum to 1 and reproduce t: sum w * idx / d = t.
int ffd_basis_1d(FfdBasis basis, int d, double t, int* idx, double* w);

// FFD weights of the rows of X (#X by 3) in the lattice spec: #X by
// spec.num_points(), rows summing to 1; zero rows for points outside the
// lattice box, flagged in outside (resized to #X) when given.
Eigen::SparseMatrix<double, Eigen::RowMajor> ffd_weights(const MatrixX3d& X,
                                                         const LatticeSpec& spec, FfdBasis basis,
                                                         std::vector<char>* outside = nullptr);

}  // namespace cd
