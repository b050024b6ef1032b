#pragma once
// Green coordinates for tri-quad cages (Thiery, Boubekeur, "Green Coordinates
// for Triquad Cages in 3D", SIGGRAPH Asia 2022). Green's third identity over
// a closed cage of triangles and bilinear quads
//   P(u, v) = sum_k B_k(u, v) c_k,  B = ((1-u)(1-v), u(1-v), u v, (1-u) v),
// with the unnormalised normal N(u, v) = P_u x P_v = sum_k B_k(u, v) N_k (N_k
// the normal at corner k, (c_{k+1} - c_k) x (c_{k-1} - c_k)), gives for a
// point eta inside
//   eta = sum_i phi_i c_i + sum_triangles psi_t n_t + sum_quads sum_k psi_qk N_k,
//   phi_qk = 1/(4 pi) \int B_k (P - eta).N / |P - eta|^3 du dv,
//   psi_qk = 1/(4 pi) \int B_k / |P - eta| du dv,
// four normal coordinates per quad (the paper's bilinear Neumann condition),
// and a triangle's terms are Lipman et al.'s closed forms (green.hpp). The
// posed cage replaces n_t by Lipman's s_t n'_t and N_k by |N_k| s_k n'_k, with
// n'_k the posed unit corner normal and s_k Lipman's stretch of the corner
// triangle (c_k, c_{k+1}, c_{k-1}); a similarity (rotation R, scale s) makes
// both s R n, so similarities are reproduced.
//
// Quadrature (as the paper, over a subdivision of the quad's parameter
// square refined toward the point): the unit square is split as a quadtree; a cell is
// integrated with the tensor Gauss-Legendre rule of `gauss` x `gauss` points
// (exact for polynomials of degree 2 gauss - 1 in u and in v) once the point
// is at least `ratio` times the cell's radius from its centre (gauss - 2
// points a side from twice that distance, gauss - 4 from four times; the
// figures below include them). Cells still too
// close at depth `max_depth` (points within about ratio 2^-max_depth of the
// quad's size from its surface) are replaced by the four flat triangles
// joining their corners to their centre, whose integrals are Lipman's closed
// forms, exact and robust on and next to their planes; on a twisted quad a
// cell is split further (to depth 24 at most) until its bulge out of those
// triangles is below 1e-3 of the point's height over it, so a point next to
// the patch stays on its side. The cells' edges are iso-lines of the patch,
// which are straight, so the flat cells close up with the curved ones: the
// integrated surface is always closed, and sum phi c + sum psi N = eta holds
// to the Gauss rule's error alone, whatever the distance to a quad's plane
// (no fallback changes a point's value there). At the defaults (8 x 8
// points, ratio 1.5, depth 10) the identity's residual is 3e-10 of the cage's
// size and the weights are within 1e-7 of converged ones (3e-8 change
// against 12 x 12 points, ratio 3, depth 16, points 1e-9 from twisted quads
// included: tests/core/test_qgc.cpp). Corners renumbered cyclically give the
// same weights (the quadtree, the rule and the flat cells are symmetric).
//
// Outside the cage (raw sum of phi < 1/2), as triangle Green coordinates:
// the continuous extension across the closest face (for a quad, the point's
// frame at its foot on the patch: P(u*, v*), P_u, P_v and N), so they follow
// it and similarities are still reproduced; points on a face get the interior
// limit. Double throughout; threads over points, progress and cancel.
#include <vector>

#include "core/deformer.hpp"

namespace cd {

struct QgcOptions {
  int gauss = 8;        // Gauss-Legendre points per side of a cell (1..64)
  double ratio = 1.5;   // a cell is integrated when |centre - eta| >= ratio * radius
  int max_depth = 10;   // quadtree depth after which near cells may be flat
};

struct QuadGreenCoordinates {
  MatrixXdR phi;              // #X by #C
  MatrixXdR psi;              // #X by qgc_normal_count(CP): one column per triangle,
                              // four per quad (corners 0..3), in polygon order
  std::vector<char> outside;  // #X flags: outside the cage (raw sum phi < 1/2)
};

// The number of normal coordinates of the polygons CP (#P by 4, -1 in the last
// column of a triangle): triangles + 4 quads.
int qgc_normal_count(const MatrixX4i& CP);

// Quad Green coordinates of every row of X (#X by 3) for the cage of points
// CV (#C by 3) and polygons CP (#P by 4, closed and outward). Throws
// Cancelled through progress; threads: 0 for all cores.
QuadGreenCoordinates quad_green_coordinates(const MatrixX3d& X, const MatrixX3d& CV,
                                            const MatrixX4i& CP, Progress& progress,
                                            const QgcOptions& options = {}, int threads = 0);

// The posed cage's normal vectors, qgc_normal_count(CP) by 3: Lipman's s n'
// for a triangle, |N_k| s_k n'_k for corner k of a quad (N_k from rest). At
// rest: the unit triangle normals and the corner normals N_k.
MatrixX3d qgc_scaled_normals(const MatrixX3d& rest, const MatrixX3d& posed, const MatrixX4i& CP);

// Positions of the points for the posed cage by displacement (#X by 3):
// X + phi (posed - rest) + psi (N' - N_rest), in double.
MatrixX3d qgc_deform(const QuadGreenCoordinates& gc, const MatrixX3d& X, const MatrixX3d& rest,
                     const MatrixX3d& posed, const MatrixX4i& CP);

}  // namespace cd
