#include "core/methods/qmvc.hpp"

#include <omp.h>

#include <Eigen/Geometry>

#include <atomic>
#include <cmath>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/weight_storage.hpp"
#include "core/memory_budget.hpp"
#include "core/methods/quad_geometry.hpp"

#include "core/methods/libmvec.hpp"  // the SIMD variants of log and atan2

namespace cd {

namespace {

using quad::V3;
constexpr double kPi = 3.14159265358979323846;
// Relative tolerance: a point within kEps times the cage's diagonal of a
// vertex is on it; angles and unit-vector determinants use the same.
constexpr double kEps = 1e-10;

// The cage with its polygons reordered, quads first: corner indices (a
// triangle's fourth corner repeats its third) and, for quads, the corner
// values of the patch normal and the areas of the four faces of the
// tetrahedron of its corners.
struct PolyCage {
  int np = 0, nq = 0;
  std::vector<int> idx[4];
  std::vector<double> cn[12];  // corner normals, corner-major xyz
  std::vector<double> area[4];  // |(B - A) × (C - A)| of faces 012, 013, 032, 312
  std::vector<double> is_quad;  // 1 for quads, 0 for triangles (an array, not q < nq,
                                // so GCC does not split the SIMD loop in two)
};

PolyCage make_poly_cage(const MatrixX3d& CV, const MatrixX4i& CP) {
  if (CV.rows() < 4 || CP.rows() < 4)
    throw InvalidInput("the cage needs at least 4 vertices and 4 faces to enclose a volume.");
  if (CP.leftCols(3).minCoeff() < 0 || CP.maxCoeff() >= CV.rows())
    throw InvalidInput("the cage has a face index out of range.");
  PolyCage c;
  c.np = static_cast<int>(CP.rows());
  std::vector<int> order;
  for (int p = 0; p < c.np; ++p)
    if (CP(p, 3) >= 0) order.push_back(p);
  c.nq = static_cast<int>(order.size());
  for (int p = 0; p < c.np; ++p)
    if (CP(p, 3) < 0) order.push_back(p);
  for (auto& v : c.idx) v.resize(c.np);
  for (auto& v : c.cn) v.assign(c.np, 0.0);
  for (auto& v : c.area) v.assign(c.np, 0.0);
  c.is_quad.assign(c.np, 0.0);
  std::fill(c.is_quad.begin(), c.is_quad.begin() + c.nq, 1.0);
  static const int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 3, 2}, {3, 1, 2}};
  for (int k = 0; k < c.np; ++k) {
    const int p = order[k];
    for (int i = 0; i < 4; ++i) c.idx[i][k] = CP(p, i < 3 || CP(p, 3) >= 0 ? i : 2);
    if (k >= c.nq) continue;
    Eigen::Vector3d q[4], n[4];
    for (int i = 0; i < 4; ++i) q[i] = CV.row(CP(p, i)).transpose();
    quad::corner_normals(q, n);
    for (int i = 0; i < 4; ++i)
      for (int a = 0; a < 3; ++a) c.cn[3 * i + a][k] = n[i][a];
    for (int f = 0; f < 4; ++f) {
      const auto& A = q[faces[f][0]];
      c.area[f][k] = (q[faces[f][1]] - A).cross(q[faces[f][2]] - A).norm();
    }
  }
  return c;
}

// Per-thread arrays: per cage vertex, and per polygon (structure of arrays).
struct Scratch {
  std::vector<double> ux, uy, uz, d;
  std::vector<double> g;  // per polygon: 16 gathered inputs, then the outputs below
  std::vector<double> t;  // per polygon: the quadrature's temporaries
  double* at(int slot) { return g.data() + size_t(slot) * np; }
  int np;
  Scratch(int nc, int np_)
      : ux(nc), uy(nc), uz(nc), d(nc), g(40 * size_t(np_)), t(14 * size_t(np_)), np(np_) {}
};
// Slots of Scratch::g.
enum Slot {
  kU = 0,      // 12: unit vectors to the corners, corner-major xyz
  kD = 12,     // 4: distances to the corners
  kW = 16,     // 4: A⁺ m
  kN = 20,     // 4: the kernel of A
  kS = 24,     // projection (s, t)
  kT = 25,
  kFlag = 26,  // 0: general, 1: contributes nothing, 2: x on the (planar) polygon,
               // 3: x on the non-planar quad at (kOnS, kOnT)
  kSolid = 27, // signed solid angle
  kI = 28,     // 4: the quadrature of the integral
  kOnS = 32,   // (s, t) of x on a non-planar quad
  kOnT = 33,
};

// Ju's unnormalised MVC weights of x for the triangle (A, B, C), divided by
// x's signed distance to its plane (the weights of the paper's projection
// into the tetrahedron of a quad's corners). X_i are the cross products of
// the unit vectors of the other two corners in cyclic order, s_i their norms,
// t_i the angles; adds Σ ω_i u_i d_i to num and Σ ω_i to den.
inline void tet_face(V3 uA, V3 uB, V3 uC, double dA, double dB, double dC, V3 XA, V3 XB, V3 XC,
                     double sA, double sB, double sC, double tA, double tB, double tC, double area,
                     V3& num, double& den) {
  const double iA = sA > 0 ? tA / sA : 0.0, iB = sB > 0 ? tB / sB : 0.0, iC = sC > 0 ? tC / sC : 0.0;
  const V3 g = iA * XA + iB * XB + iC * XC;  // Σ_j θ_j X̂_j
  const double tau = quad::dot(uA, XA);       // det[uA, uB, uC]
  const double prod = dA * dB * dC;
  const double t2 = std::abs(tau) > 1e-14 ? tau * tau : 0.0;
  const double f = t2 > 0 ? area / (2.0 * prod * (t2 > 0 ? t2 : 1.0)) : 0.0;
  const double SA = quad::dot(XA, g), SB = quad::dot(XB, g), SC = quad::dot(XC, g);
  num = num + (f * SA) * uA + (f * SB) * uB + (f * SC) * uC;
  den += f * (SA / dA + SB / dB + SC / dC);
}

// The mean vector 1/2 Σ θ_k (u_k × u_{k+1}) / |u_k × u_{k+1}| of the spherical
// quad of unit vectors u (the projection of a bilinear quad, bounded by
// great arcs), with the cross products c, their norms s and angles t.
inline V3 mean_vector(const V3 c[4], const double s[4], const double t[4]) {
  V3 m{0, 0, 0};
  for (int k = 0; k < 4; ++k) m = m + (s[k] > 0 ? 0.5 * t[k] / s[k] : 0.0) * c[k];
  return m;
}

// The quad's parameter of the point where the line o + r m̂ meets its
// bilinear surface (the root nearest 1/2 of the quadratic in t, then the
// closest point of the s-line), clamped to the unit square. b: corners - o.
// t is the parameter whose quadratic term is larger (the paper's choice).
inline void cut_line(V3 b0, V3 b1, V3 b2, V3 b3, V3 dir, double& s_out, double& t_out) {
  using quad::cross;
  using quad::dot;
  const double aT = dot(cross(b3 - b0, b2 - b1), dir);
  const double aS = dot(cross(b1 - b0, b2 - b3), dir);
  // Solving for s is solving for t on the quad (0, 3, 2, 1).
  const double swap = std::abs(aT) > std::abs(aS) ? 0.0 : 1.0;
  const V3 q1 = quad::select(swap, b3, b1), q3 = quad::select(swap, b1, b3);
  const double a = swap != 0 ? aS : aT;
  const double b = dot(cross(b0, b2 - q1) + cross(q3 - b0, q1), dir);
  const double c = dot(cross(b0, q1), dir);
  // Roots of a t² + b t + c in the cancellation-free form (a parallelogram
  // has a = 0 up to rounding, where the textbook form loses every digit).
  const double disc = b * b - 4 * a * c;
  const double root = std::sqrt(disc > 0 ? disc : 0.0);
  const double h = -0.5 * (b + (b >= 0 ? root : -root));
  const double r1 = a != 0 ? h / (a != 0 ? a : 1.0) : 1e300;
  const double r2 = h != 0 ? c / (h != 0 ? h : 1.0) : 1e300;
  double t = std::abs(r1 - 0.5) < std::abs(r2 - 0.5) ? r1 : r2;
  t = disc >= 0 || a == 0 ? t : -b / (2 * (a != 0 ? a : 1.0));
  t = std::abs(t) < 1e299 ? t : 0.5;
  const V3 A = (1 - t) * b0 + t * q3, B = (1 - t) * q1 + t * b2;
  const V3 e = B - A;
  const double ed = dot(e, dir);
  const double alpha = dot(e, e) - ed * ed;
  const double beta = dot(A, e) - dot(A, dir) * ed;
  const double s = alpha > 0 ? -beta / (alpha > 0 ? alpha : 1.0) : 0.5;
  // Both clamped after the cut (the paper clamps t before finding s): the
  // same point whichever parameter is solved first, so whichever corner the
  // quad is numbered from; the same as the paper's where the line meets the
  // quad inside.
  s_out = quad::clamp01(swap != 0 ? t : s);
  t_out = quad::clamp01(swap != 0 ? s : t);
}

// Everything of polygon q at x but the quadrature: A⁺m, the kernel, the
// projection, the flags and the solid angle, into the slots of sc.
[[gnu::always_inline]] inline void setup_polygon(double* __restrict G, int np, int q, double quad,
                                                 const double* __restrict area0,
                                                 const double* __restrict area1,
                                                 const double* __restrict area2,
                                                 const double* __restrict area3) {
  auto at = [G, np](int slot) { return G + size_t(slot) * np; };
  V3 u[4];
  double d[4];
  for (int k = 0; k < 4; ++k) {
    u[k] = {at(kU + 3 * k)[q], at(kU + 3 * k + 1)[q], at(kU + 3 * k + 2)[q]};
    d[k] = at(kD + k)[q];
  }
  using quad::cross;
  using quad::dot;
  // Boundary edges k -> k+1 and the two diagonals.
  V3 c[4];
  double s[4], t[4], kd[4];
  for (int k = 0; k < 4; ++k) {
    c[k] = cross(u[k], u[(k + 1) % 4]);
    s[k] = quad::norm(c[k]);
    kd[k] = dot(u[k], u[(k + 1) % 4]);
    t[k] = atan2(s[k], kd[k]);
  }
  const V3 c02 = cross(u[0], u[2]), c13 = cross(u[1], u[3]);
  const double s02 = quad::norm(c02), s13 = quad::norm(c13);
  const double k02 = dot(u[0], u[2]);
  const double t02 = atan2(s02, k02), t13 = atan2(s13, dot(u[1], u[3]));
  const V3 m = mean_vector(c, s, t);
  // Kernel of [u_0 .. u_3] (ν) and of A = [d_k u_k] (n_k = ν_k / d_k, up to
  // the common factor Π d).
  const double nu[4] = {dot(u[1], c[2]), -dot(u[0], c[2]), dot(u[3], c[0]), -dot(u[2], c[0])};
  double n[4], nn = 0.0;
  for (int k = 0; k < 4; ++k) {
    n[k] = nu[k] / d[k];
    nn += n[k] * n[k];
  }
  const double prod = d[0] * d[1] * d[2] * d[3];
  // μ_ij = m · (a_i × a_j).
  const double m01 = d[0] * d[1] * dot(m, c[0]), m12 = d[1] * d[2] * dot(m, c[1]);
  const double m23 = d[2] * d[3] * dot(m, c[2]), m03 = -d[0] * d[3] * dot(m, c[3]);
  const double m02 = d[0] * d[2] * dot(m, c02), m13 = d[1] * d[3] * dot(m, c13);
  // Minimum-norm solution of A w = m: Σ_k n_k² times the Cramer solution
  // with w_k = 0, over |n|² (n scaled by 1/Π here, hence the Π).
  const double inn = 1.0 / ((nn > 0 ? nn : 1.0) * prod);
  const double w0 = (-n[1] * m23 + n[2] * m13 - n[3] * m12) * inn;
  const double w1 = (n[0] * m23 - n[2] * m03 + n[3] * m02) * inn;
  const double w2 = (-n[0] * m13 + n[1] * m03 - n[3] * m01) * inn;
  const double w3 = (n[0] * m12 - n[1] * m02 + n[2] * m01) * inn;
  // x coplanar with a planar face (every unit-vector determinant at rounding
  // level): inside it (angles summing to 2π) it is on it, else the face's
  // projection has no area.
  const double numax = std::max(std::max(std::abs(nu[0]), std::abs(nu[1])),
                                std::max(std::abs(nu[2]), std::abs(nu[3])));
  const double smax = std::max(std::max(std::max(s[0] * s[1], s[1] * s[2]), std::max(s[2] * s[3], s[3] * s[0])),
                               std::max(s[0] * s[2], s[1] * s[3]));
  const double coplanar = numax <= kEps * smax ? 1.0 : 0.0;
  const double inside_angles = kPi - 0.5 * (t[0] + t[1] + t[2] + t[3]) < kEps ? 1.0 : 0.0;
  // x on a non-planar quad: n ∝ B(s, t) there, s = B1 + B2, t = B2 + B3.
  const double alpha = n[0] + n[1] + n[2] + n[3];
  const double ia = alpha != 0 ? 1.0 / alpha : 0.0;
  const double us = (n[1] + n[2]) * ia, ut = (n[2] + n[3]) * ia;
  const double r0 = alpha * (1 - us) * (1 - ut) - n[0], r1 = alpha * us * (1 - ut) - n[1];
  const double r2 = alpha * us * ut - n[2], r3 = alpha * (1 - us) * ut - n[3];
  // (Double-valued flags and nested selects rather than bools and &&, which
  // would give the loop byte lanes and control flow.)
  double on_patch = r0 * r0 + r1 * r1 + r2 * r2 + r3 * r3 <= 1e-18 * nn ? quad : 0.0;
  on_patch = alpha != 0 ? on_patch : 0.0;
  on_patch = us >= -kEps ? on_patch : 0.0;
  on_patch = us <= 1 + kEps ? on_patch : 0.0;
  on_patch = ut >= -kEps ? on_patch : 0.0;
  on_patch = ut <= 1 + kEps ? on_patch : 0.0;
  at(kFlag)[q] = coplanar != 0 ? (inside_angles != 0 ? 2.0 : 1.0) : (on_patch != 0 ? 3.0 : 0.0);
  at(kOnS)[q] = us;
  at(kOnT)[q] = ut;
  at(kW)[q] = w0;
  at(kW + 1)[q] = w1;
  at(kW + 2)[q] = w2;
  at(kW + 3)[q] = w3;
  for (int k = 0; k < 4; ++k) at(kN + k)[q] = n[k];
  // Solid angle of the spherical quad (van Oosterom and Strackee on 012 and 023).
  at(kSolid)[q] = 2.0 * atan2(dot(u[2], c[0]), 1.0 + kd[0] + kd[1] + k02) +
                     2.0 * atan2(dot(u[0], c[2]), 1.0 + k02 + kd[2] + kd[3]);
  // The paper's smooth projection of x on the quad. Inside the tetrahedron of
  // the corners (every n_k of one sign) from x itself, else from the point
  // of the tetrahedron given by its faces' MVC weights over their distances.
  const double nmin = std::min(std::min(n[0], n[1]), std::min(n[2], n[3]));
  const double nmax = std::max(std::max(n[0], n[1]), std::max(n[2], n[3]));
  const double in_hull = nmin >= 0 ? 1.0 : (nmax <= 0 ? 1.0 : 0.0);
  V3 num{0, 0, 0};
  double den = 0.0;
  const V3 c30 = c[3];  // u3 × u0
  const V3 m02v = -1.0 * c02, m13v = -1.0 * c13;
  tet_face(u[0], u[1], u[2], d[0], d[1], d[2], c[1], m02v, c[0], s[1], s02, s[0], t[1], t02, t[0],
           area0[q], num, den);
  tet_face(u[0], u[1], u[3], d[0], d[1], d[3], c13, c30, c[0], s13, s[3], s[0], t13, t[3], t[0],
           area1[q], num, den);
  tet_face(u[0], u[3], u[2], d[0], d[3], d[2], -1.0 * c[2], m02v, -1.0 * c30, s[2], s02, s[3], t[2],
           t02, t[3], area2[q], num, den);
  tet_face(u[3], u[1], u[2], d[3], d[1], d[2], c[1], c[2], m13v, s[1], s[2], s13, t[1], t[2], t13,
           area3[q], num, den);
  const double use_x = in_hull != 0 ? 1.0 : (std::abs(den) > 0 ? 0.0 : 1.0);
  const V3 o = (use_x != 0 ? 0.0 : 1.0 / (use_x != 0 ? 1.0 : den)) * num;  // relative to x
  // The mean vector seen from o (the same four great arcs as from x).
  V3 b[4], ub[4], cb[4];
  double sb[4], tb[4];
  for (int k = 0; k < 4; ++k) {
    b[k] = d[k] * u[k] - o;
    const double l = quad::norm(b[k]);
    ub[k] = (l > 0 ? 1.0 / l : 0.0) * b[k];
  }
  for (int k = 0; k < 4; ++k) {
    cb[k] = cross(ub[k], ub[(k + 1) % 4]);
    sb[k] = quad::norm(cb[k]);
    tb[k] = atan2(sb[k], dot(ub[k], ub[(k + 1) % 4]));
  }
  const V3 mo = quad::select(use_x, m, mean_vector(cb, sb, tb));
  const double lm = quad::norm(mo);
  const V3 dir = (lm > 0 ? 1.0 / lm : 0.0) * mo;
  double ps, pt;
  cut_line(b[0], b[1], b[2], b[3], dir, ps, pt);
  at(kS)[q] = quad != 0 ? ps : 0.5;
  at(kT)[q] = quad != 0 ? pt : 0.5;
}

// The trapezoid grid of the quadrature on [0, 1]: 2n + 1 nodes, n equal
// intervals on each side of c; node i and its weight are affine in c:
// node = na[i] c + nb[i], weight = wa[i] c + wb[i].
struct Grid {
  std::vector<double> na, nb, wa, wb;
  explicit Grid(int n) : na(2 * n + 1), nb(2 * n + 1), wa(2 * n + 1), wb(2 * n + 1) {
    const int m = 2 * n + 1;
    for (int i = 0; i <= n; ++i) {
      na[i] = double(i) / n;
      nb[i] = 0.0;
    }
    for (int i = 1; i <= n; ++i) {
      na[n + i] = 1.0 - double(i) / n;
      nb[n + i] = double(i) / n;
    }
    for (int i = 0; i < m; ++i) {  // (node[i+1] - node[i-1]) / 2, ends clamped
      const int lo = i > 0 ? i - 1 : 0, hi = i + 1 < m ? i + 1 : m - 1;
      wa[i] = 0.5 * (na[hi] - na[lo]);
      wb[i] = 0.5 * (nb[hi] - nb[lo]);
    }
  }
};

// The quadrature I_k = Σ B_k(σ) (P - x)·N / |P - x|^4 dσ of every quad
// (polygons [0, nq)), SIMD over quads. Tensor form: for each s node, the
// edges P(s, 0) - x = A, P(s, 1) - x = A + D and the normals N(s, 0) = M,
// N(s, 1) = M + E, so each sample is P = A + t D, N = M + t E; the t sums
// J0 = Σ_t f (1-t) w_t, J1 = Σ_t f t w_t then give I by the s weights.
void quadrature(Scratch& sc, const PolyCage& cage, const Grid& grid) {
  const int ng = static_cast<int>(grid.na.size());
  const int nq = cage.nq;
  double* const G = sc.g.data();
  const size_t np = sc.np;
  const double *__restrict ux0 = G + kU * np, *__restrict uy0 = ux0 + np, *__restrict uz0 = uy0 + np;
  const double *__restrict ux1 = uz0 + np, *__restrict uy1 = ux1 + np, *__restrict uz1 = uy1 + np;
  const double *__restrict ux2 = uz1 + np, *__restrict uy2 = ux2 + np, *__restrict uz2 = uy2 + np;
  const double *__restrict ux3 = uz2 + np, *__restrict uy3 = ux3 + np, *__restrict uz3 = uy3 + np;
  const double *__restrict D0 = G + kD * np, *__restrict D1 = D0 + np, *__restrict D2 = D1 + np,
               *__restrict D3 = D2 + np;
  const double *__restrict S = G + kS * np, *__restrict T = G + kT * np;
  const double *__restrict cx0 = cage.cn[0].data(), *__restrict cy0 = cage.cn[1].data(),
               *__restrict cz0 = cage.cn[2].data(), *__restrict cx1 = cage.cn[3].data(),
               *__restrict cy1 = cage.cn[4].data(), *__restrict cz1 = cage.cn[5].data(),
               *__restrict cx2 = cage.cn[6].data(), *__restrict cy2 = cage.cn[7].data(),
               *__restrict cz2 = cage.cn[8].data(), *__restrict cx3 = cage.cn[9].data(),
               *__restrict cy3 = cage.cn[10].data(), *__restrict cz3 = cage.cn[11].data();
  double *__restrict I0 = G + kI * np, *__restrict I1 = I0 + np, *__restrict I2 = I1 + np,
         *__restrict I3 = I2 + np;
  // Per quad, for the current s node: A, D, M, E (12) and J0, J1.
  double *__restrict Ax = sc.t.data(), *__restrict Ay = Ax + np, *__restrict Az = Ay + np;
  double *__restrict Dx = Az + np, *__restrict Dy = Dx + np, *__restrict Dz = Dy + np;
  double *__restrict Mx = Dz + np, *__restrict My = Mx + np, *__restrict Mz = My + np;
  double *__restrict Ex = Mz + np, *__restrict Ey = Ex + np, *__restrict Ez = Ey + np;
  double *__restrict J0 = Ez + np, *__restrict J1 = J0 + np;
  for (int q = 0; q < nq; ++q) I0[q] = I1[q] = I2[q] = I3[q] = 0.0;
  for (int i = 0; i < ng; ++i) {
    const double sa = grid.na[i], sb = grid.nb[i], swa = grid.wa[i], swb = grid.wb[i];
#pragma omp simd
    for (int q = 0; q < nq; ++q) {
      const double s = sa * S[q] + sb, r = 1 - s;
      const double e0 = r * D0[q], e1 = s * D1[q], e2 = s * D2[q], e3 = r * D3[q];
      Ax[q] = e0 * ux0[q] + e1 * ux1[q];
      Ay[q] = e0 * uy0[q] + e1 * uy1[q];
      Az[q] = e0 * uz0[q] + e1 * uz1[q];
      Dx[q] = e3 * ux3[q] + e2 * ux2[q] - Ax[q];
      Dy[q] = e3 * uy3[q] + e2 * uy2[q] - Ay[q];
      Dz[q] = e3 * uz3[q] + e2 * uz2[q] - Az[q];
      Mx[q] = r * cx0[q] + s * cx1[q];
      My[q] = r * cy0[q] + s * cy1[q];
      Mz[q] = r * cz0[q] + s * cz1[q];
      Ex[q] = r * cx3[q] + s * cx2[q] - Mx[q];
      Ey[q] = r * cy3[q] + s * cy2[q] - My[q];
      Ez[q] = r * cz3[q] + s * cz2[q] - Mz[q];
      J0[q] = J1[q] = 0.0;
    }
    for (int j = 0; j < ng; ++j) {
      const double ta = grid.na[j], tb = grid.nb[j], twa = grid.wa[j], twb = grid.wb[j];
#pragma omp simd
      for (int q = 0; q < nq; ++q) {
        const double t = ta * T[q] + tb;
        const double w = twa * T[q] + twb;
        const double px = Ax[q] + t * Dx[q], py = Ay[q] + t * Dy[q], pz = Az[q] + t * Dz[q];
        const double nx = Mx[q] + t * Ex[q], ny = My[q] + t * Ey[q], nz = Mz[q] + t * Ez[q];
        const double r2 = px * px + py * py + pz * pz;
        const double f = w * (px * nx + py * ny + pz * nz) / (r2 * r2);
        J0[q] += f * (1 - t);
        J1[q] += f * t;
      }
    }
#pragma omp simd
    for (int q = 0; q < nq; ++q) {
      const double s = sa * S[q] + sb, w = swa * S[q] + swb;
      I0[q] += (1 - s) * w * J0[q];
      I1[q] += s * w * J0[q];
      I2[q] += s * w * J1[q];
      I3[q] += (1 - s) * w * J1[q];
    }
  }
}

// The weights of x on polygon q (flag >= 2): bilinear at its (s, t) for a
// quad, barycentric for a triangle; added into w (#C).
void on_polygon_weights(const Eigen::Vector3d& x, const MatrixX3d& CV, const PolyCage& cage,
                        Scratch& sc, int q, double* w) {
  int id[4];
  for (int k = 0; k < 4; ++k) id[k] = cage.idx[k][q];
  if (q < cage.nq) {
    Eigen::Vector2d st(sc.at(kOnS)[q], sc.at(kOnT)[q]);
    if (sc.at(kFlag)[q] == 2.0) {  // a planar quad has no kernel to read (s, t) from
      Eigen::Vector3d p[4];
      for (int k = 0; k < 4; ++k) p[k] = CV.row(id[k]).transpose();
      st = quad::invert_bilinear(p, x);
    }
    const Eigen::Vector4d b = quad::bilinear_weights(quad::clamp01(st[0]), quad::clamp01(st[1]));
    for (int k = 0; k < 4; ++k) w[id[k]] += b[k];
    return;
  }
  double b[3], sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const int p = id[(i + 1) % 3], r = id[(i + 2) % 3];
    const Eigen::Vector3d up(sc.ux[p], sc.uy[p], sc.uz[p]), ur(sc.ux[r], sc.uy[r], sc.uz[r]);
    b[i] = up.cross(ur).norm() * sc.d[p] * sc.d[r];
    sum += b[i];
  }
  for (int i = 0; i < 3; ++i) w[id[i]] += b[i] / sum;
}

// QMVC of x into w (#C, summing to 1); returns whether x is outside.
bool qmvc_point(const Eigen::Vector3d& x, const MatrixX3d& CV, const PolyCage& cage,
                const Grid& grid, double eps_d, Scratch& sc, double* w) {
  const int nc = static_cast<int>(CV.rows());
  const int np = cage.np;
  for (int j = 0; j < nc; ++j) w[j] = 0.0;
  int at_vertex = -1;
  for (int j = 0; j < nc; ++j) {
    const double dx = CV(j, 0) - x[0], dy = CV(j, 1) - x[1], dz = CV(j, 2) - x[2];
    const double dj = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (dj < eps_d && at_vertex < 0) at_vertex = j;
    sc.d[j] = dj;
    const double inv = 1.0 / dj;
    sc.ux[j] = dx * inv;
    sc.uy[j] = dy * inv;
    sc.uz[j] = dz * inv;
  }
  if (at_vertex >= 0) {
    w[at_vertex] = 1.0;
    return false;
  }
  // Gather per polygon (unit-stride SIMD below).
  for (int k = 0; k < 4; ++k) {
    const int* id = cage.idx[k].data();
    double *gx = sc.at(kU + 3 * k), *gy = sc.at(kU + 3 * k + 1), *gz = sc.at(kU + 3 * k + 2);
    double* gd = sc.at(kD + k);
    for (int q = 0; q < np; ++q) {
      const int v = id[q];
      gx[q] = sc.ux[v], gy[q] = sc.uy[v], gz[q] = sc.uz[v], gd[q] = sc.d[v];
    }
  }
  const double *a0 = cage.area[0].data(), *a1 = cage.area[1].data(), *a2 = cage.area[2].data(),
               *a3 = cage.area[3].data();
  const double* isq = cage.is_quad.data();
  const int nq = cage.nq;
  double* const G = sc.g.data();
#pragma omp simd
  for (int q = 0; q < np; ++q) setup_polygon(G, np, q, isq[q], a0, a1, a2, a3);
  const double* flag = sc.at(kFlag);
  for (int q = 0; q < np; ++q)
    if (flag[q] >= 2.0) {
      on_polygon_weights(x, CV, cage, sc, q, w);
      return false;
    }
  quadrature(sc, cage, grid);
  double total = 0.0, solid = 0.0;
  const double *W0 = sc.at(kW), *W1 = sc.at(kW + 1), *W2 = sc.at(kW + 2), *W3 = sc.at(kW + 3);
  const double *N0 = sc.at(kN), *N1 = sc.at(kN + 1), *N2 = sc.at(kN + 2), *N3 = sc.at(kN + 3);
  const double *I0 = sc.at(kI), *I1 = sc.at(kI + 1), *I2 = sc.at(kI + 2), *I3 = sc.at(kI + 3);
  const double* omega = sc.at(kSolid);
  for (int q = 0; q < np; ++q) {
    solid += omega[q];
    if (flag[q] != 0.0) continue;
    double lambda = 0.0;
    if (q < nq) {
      // λ = (I·n) |w|² / (|n|² I·w): w + λ n lies along I in the plane of w, n.
      const double in = I0[q] * N0[q] + I1[q] * N1[q] + I2[q] * N2[q] + I3[q] * N3[q];
      const double iw = I0[q] * W0[q] + I1[q] * W1[q] + I2[q] * W2[q] + I3[q] * W3[q];
      const double ww = W0[q] * W0[q] + W1[q] * W1[q] + W2[q] * W2[q] + W3[q] * W3[q];
      const double nn = N0[q] * N0[q] + N1[q] * N1[q] + N2[q] * N2[q] + N3[q] * N3[q];
      const double den = nn * iw;
      if (std::abs(den) > 0 && std::isfinite(in)) lambda = in * ww / den;
    }
    const double v0 = W0[q] + lambda * N0[q], v1 = W1[q] + lambda * N1[q];
    const double v2 = W2[q] + lambda * N2[q], v3 = W3[q] + lambda * N3[q];
    w[cage.idx[0][q]] += v0;
    w[cage.idx[1][q]] += v1;
    w[cage.idx[2][q]] += v2;
    w[cage.idx[3][q]] += v3;
    total += v0 + v1 + v2 + v3;
  }
  const double inv_total = 1.0 / total;
  for (int j = 0; j < nc; ++j) w[j] *= inv_total;
  return std::abs(solid) < 2.0 * kPi;
}

// QMVC of every row of X, row i written by the thread that computes it as
// write(i, w) (w: #C doubles summing to 1); outside flags into outside.
template <class Write>
void qmvc_rows(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX4i& CP, int intervals,
               Progress& progress, std::vector<char>* outside, Write&& write) {
  const PolyCage cage = make_poly_cage(CV, CP);
  if (intervals < 1) throw InvalidInput("the quadrature needs at least one interval a side.");
  const Grid grid(intervals);
  const double eps_d = kEps * bounding_box(CV).diagonal();
  const int n = static_cast<int>(X.rows());
  const int nc = static_cast<int>(CV.rows());
  if (outside) outside->assign(n, 0);
  std::atomic<int> done{0};
  constexpr int kChunk = 32;
#pragma omp parallel
  {
    Scratch scratch(nc, cage.np);
    std::vector<double> row(nc);
#pragma omp for schedule(dynamic, 1)
    for (int c0 = 0; c0 < n; c0 += kChunk) {
      if (progress.cancelled()) continue;
      const int c1 = std::min(n, c0 + kChunk);
      for (int i = c0; i < c1; ++i) {
        const bool out = qmvc_point(X.row(i).transpose(), CV, cage, grid, eps_d, scratch, row.data());
        if (outside) (*outside)[i] = out;
        write(i, row.data());
      }
      const int d = done.fetch_add(c1 - c0) + (c1 - c0);
      if (omp_get_thread_num() == 0) progress.set(static_cast<double>(d) / n);
    }
  }
  progress.check();
  progress.set(1.0);
}

}  // namespace

MatrixXdR quad_mean_value_coordinates(const MatrixX3d& X, const MatrixX3d& CV,
                                      const MatrixX4i& CP, Progress& progress,
                                      std::vector<char>* outside, int intervals) {
  MatrixXdR W(X.rows(), CV.rows());
  const int nc = static_cast<int>(CV.rows());
  qmvc_rows(X, CV, CP, intervals, progress, outside,
            [&](int i, const double* w) { std::copy(w, w + nc, W.row(i).data()); });
  return W;
}

namespace {

class QmvcDeformer final : public Deformer {
 public:
  std::string_view name() const override { return "qmvc"; }
  std::string_view label() const override { return "Quad mean value (QMVC)"; }
  bool handles_quads() const override { return true; }
  std::string_view outside_behaviour() const override {
    return "quad mean value coordinates extend smoothly outside the cage and reproduce affine "
           "maps there, so they follow it";
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions&,
                  Progress& progress) const override {
    if (rest.is_lattice() || rest.num_faces() == 0)
      throw InvalidInput("quad mean value coordinates need a closed cage, not a lattice.");
    progress.set_stage("quad mean value coordinates");
    const int nc = rest.num_points();
    require_dense_weights(mesh.num_vertices(), nc, "quad mean value coordinates",
                          "use a coarser cage or a decimated mesh");
    Binding b;
    b.dense = take_weight_matrix(mesh.num_vertices(), nc);
    std::vector<char> outside;
    qmvc_rows(mesh.V, rest.points, cage_polygons(rest), kQmvcIntervals, progress, &outside,
              [&](int i, const double* w) {
                float* r = b.dense.data() + static_cast<std::ptrdiff_t>(i) * nc;
                for (int j = 0; j < nc; ++j) r[j] = static_cast<float>(w[j]);
              });
    for (char o : outside) b.outside += o;
    return b;
  }
};

}  // namespace

std::unique_ptr<Deformer> make_qmvc_deformer() { return std::make_unique<QmvcDeformer>(); }

}  // namespace cd
