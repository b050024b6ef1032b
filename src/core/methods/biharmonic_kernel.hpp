#pragma once
// The per-triangle closed forms of Thiery, Michel, Chen, "Biharmonic
// Coordinates and their Derivatives for Triangular 3D Cages" (SIGGRAPH 2024),
// for one point eta and every triangle t of a cage: the harmonic (Green)
// coordinates of the representation formula, h_phi (per vertex, from t's
// linear double layer) and h_psi (per face, its single layer), and the
// biharmonic ones, bh_phi (per vertex) and bh_psi (per face), weighting the
// Laplacian and the normal derivative of the Laplacian on the cage. Internal
// to methods/biharmonic.cpp; exposed for its tests.
#include <vector>

#include "core/types.hpp"

namespace cd::bh {

// What the formulas need of each triangle, computed once per cage (structure
// of arrays over the #T triangles). Edge j runs from corner j to corner j+1.
struct CageTerms {
  int num_vertices = 0, num_triangles = 0;
  std::vector<int> i0, i1, i2;
  std::vector<double> nx, ny, nz;  // unit normal (outward for an outward cage)
  std::vector<double> area2;       // twice the area
  std::vector<double> ux[3], uy[3], uz[3], len[3];  // edge j: unit direction, length
  std::vector<double> rx[3], ry[3], rz[3];          // edge j: n x u_j
  std::vector<double> gx[3], gy[3], gz[3];          // corner k: gradient of its barycentric coordinate
};
CageTerms make_cage_terms(const MatrixX3d& CV, const MatrixX3i& CF);

// Per-thread scratch of point_terms.
struct Scratch {
  std::vector<double> vx, vy, vz;  // #C: cage vertices minus eta
  std::vector<double> g;           // 9 #T: corners gathered
  std::vector<double> hc[3], bc[3];  // #T: each corner's additions to h_phi and bh_phi
  void resize(int nc, int nt);
};

// The unconstrained coordinates of eta: h_phi and bh_phi (#C each), h_psi
// and bh_psi (#T each), overwritten. own: the triangle eta lies on (a
// constraint sample on the cage) or -1; on it the paper's on-triangle limits
// are used (solid angle 1/2, no bh_phi). Returns the winding number of the
// cage around eta (the solid angles summed over 4 pi). SIMD over triangles.
double point_terms(const double* eta, const MatrixX3d& CV, const CageTerms& T, Scratch& s, int own,
                   double* h_phi, double* h_psi, double* bh_phi, double* bh_psi);

}  // namespace cd::bh
