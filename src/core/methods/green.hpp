#pragma once
// Green coordinates (Lipman, Levin, Cohen-Or, "Green Coordinates", SIGGRAPH
// 2008): a point eta inside a closed, outward-oriented triangle cage is
//   eta' = sum_i phi_i(eta) v'_i + sum_j psi_j(eta) s_j n(t'_j)
// with phi per cage vertex, psi per cage face, n(t'_j) the posed face's unit
// outward normal and s_j its stretch factor (section 4, 3-D case), which
// makes the map reproduce similarities exactly and quasi-conformal otherwise.
// The coordinates are the closed-form integrals of the paper's appendix
// (GCTriInt), evaluated with dot/cross products instead of acos/sin/cos.
#include <vector>

#include "core/deformer.hpp"

namespace cd {

struct GreenCoordinates {
  MatrixXdR phi;              // #X by #C
  MatrixXdR psi;              // #X by #T
  std::vector<char> outside;  // #X flags: outside the cage (winding number < 1/2)
};

// Green coordinates of every row of X (#X by 3) for the cage (CV #C by 3, CF
// #T by 3, closed, outward). Points outside the cage (raw sum of phi < 1/2:
// by Green's identity for the constant function it is 1 inside and 0
// outside) are flagged and get the paper's continuous extension across the
// face closest to them (section 3.3); points on a face get the interior
// limit. Inside and out, sum phi_i v_i + sum psi_j n_j = eta. Double
// precision, SIMD over triangles (libmvec log/atan2), threads over points;
// throws Cancelled through progress.
GreenCoordinates green_coordinates(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                                   Progress& progress);

// The same coordinates by the paper's scalar pseudocode (one point at a time,
// triangle by triangle; inside test by winding number): the reference the fast
// version (SIMD over triangles, inside test sum phi >= 1/2) is tested against.
GreenCoordinates green_coordinates_reference(const MatrixX3d& X, const MatrixX3d& CV,
                                             const MatrixX3i& CF);

// One triangle of the paper's pseudocode (its appendix, scalar, in double):
// v its corners relative to the point eta, n its unit outward normal. Sets
// psi (the triangle's psi_j) and add (its three additions to phi at v[0..2]).
// Quad Green coordinates use it for the triangles of a tri-quad cage and for
// the flat pieces of their quads' parameter subdivision.
void green_triangle_terms(const Eigen::Vector3d v[3], const Eigen::Vector3d& n, double& psi,
                          double add[3]);

// The posed cage's scaled normals s_j n(t'_j) (#T by 3): n the unit normal of
// posed triangle j, s_j = sqrt(|u'|^2 |v|^2 - 2 (u'.v')(u.v) + |v'|^2 |u|^2) /
// (sqrt(8) area(t_j)) with u, v the rest edges v2-v1, v3-v1 and u', v' the
// posed ones (s_j = 1 at rest, = k under a uniform scale by k).
MatrixX3d green_scaled_normals(const MatrixX3d& rest, const MatrixX3d& posed,
                               const MatrixX3i& F);

// Positions of the points for the posed cage by displacement:
// X + phi (posed - rest) + psi (N' - N_rest) (#X by 3), N' the posed scaled
// normals and N_rest the rest unit normals.
MatrixX3d green_deform(const GreenCoordinates& gc, const MatrixX3d& X, const MatrixX3d& rest,
                       const MatrixX3d& posed, const MatrixX3i& F);

// X + phi dC + psi dN row by row in double (#X by 3): phi #X by #C, dC #C by
// 3 (posed - rest points), psi #X by #N, dN #N by 3 (posed - rest normal
// vectors). The deformation of Green-type coordinates, for tests and export.
MatrixX3d green_displace(const MatrixXdR& phi, const MatrixXdR& psi, const MatrixX3d& X,
                         const MatrixX3d& dC, const MatrixX3d& dN);

}  // namespace cd
