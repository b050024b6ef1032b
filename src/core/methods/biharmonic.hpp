#pragma once
// Biharmonic coordinates for closed triangle cages in 3-D (Thiery, Michel,
// Chen, "Biharmonic Coordinates and their Derivatives for Triangular 3D
// Cages", SIGGRAPH 2024), the variant of the paper's deformation results and
// published code, the "(1,3)" constrained coordinates:
//
//   eta' = sum_v alpha_v(eta) c'_v + sum_t beta_t(eta) n'_t,
//   [alpha beta] = [h_phi h_psi] + [bh_phi bh_psi] X,
//
// with h_phi, h_psi the harmonic (Green) coordinates of the biharmonic
// representation formula, bh_phi, bh_psi its biharmonic ones (the weights of
// the Laplacian, linear per triangle, and of its normal derivative, constant
// per triangle), all in closed form (biharmonic_kernel.hpp), and X (#C+#T
// square) the cage-only matrix that turns positions and normals on the cage
// into that Laplacian and its normal derivative: the least-squares solution
// of the paper's constraints at 64 points per triangle (the centroids of
// three midpoint subdivisions) that the representation interpolate the cage
// (Dirichlet) and that its Laplacian be the linear field it is built from,
// with the paper's weight gamma_D = 1:
//   X = -(A^T A + B^T B)^-1 A^T B,  A = [bh_phi bh_psi],  B = [h_phi - M, h_psi]
// at the samples (M their barycentric coordinates), solved here by a Cholesky
// factorisation of the normal matrix instead of the paper's dense inverse.
//
// n'_t are the posed cage's unit face normals, as in the paper's results
// (rigid motions reproduced exactly). The "exact normals" variant instead
// moves each rest normal by the linear part of the cage's least-squares
// affine fit, so every affine map of the cage is reproduced.
#include <vector>

#include "core/deformer.hpp"

namespace cd {

struct BiharmonicCoordinates {
  MatrixXdR alpha;            // #X by #C
  MatrixXdR beta;             // #X by #T
  std::vector<char> outside;  // #X flags: winding number below 1/2
};

// The cage-only matrix X ((#C+#T) square, rows and columns ordered vertices
// then triangles) for the cage (CV #C by 3, CF #T by 3, closed, outward).
// Threads over the constraint samples; throws Cancelled through progress and
// SolverError when the normal matrix is not positive definite.
Eigen::MatrixXd biharmonic_cage_matrix(const MatrixX3d& CV, const MatrixX3i& CF, Progress& progress);

// Biharmonic coordinates of every row of X (#X by 3). Points outside the cage
// (winding number w < 1/2) and on it get, on top of the paper's values, (1 -
// w) times the weights of their closest cage point p (barycentric on its
// triangle) plus those of the offset x - p under the cage's least-squares
// affine fit: the map is continuous across the cage, its on-cage values are
// the interior limits, and it still reproduces rigid (and, with exact
// normals, affine) maps outside. Threads and SIMD over points and triangles.
BiharmonicCoordinates biharmonic_coordinates(const MatrixX3d& X, const MatrixX3d& CV,
                                             const MatrixX3i& CF, Progress& progress);

// The unit normals of the faces F of cage V (#T by 3).
MatrixX3d unit_face_normals(const MatrixX3d& V, const MatrixX3i& F);
// How the rest unit normals N move under the linear part A of the
// least-squares affine map taking rest to posed: N (A - I)^T, formed with
// A - I = (sum_v (p_v - r_v) r_v^T) G^-1 (r, p centred, G = sum_v r_v r_v^T),
// so it is exactly zero when posed equals rest, whatever the compiler's
// rounding (#T by 3).
MatrixX3d affine_face_normal_change(const MatrixX3d& rest, const MatrixX3d& posed, const MatrixX3i& F);

}  // namespace cd
