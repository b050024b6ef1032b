#include "core/methods/green.hpp"

#include <omp.h>
#include <Eigen/Geometry>

#include <atomic>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/memory_budget.hpp"
#include "core/methods/binding_store.hpp"

#include "core/methods/corner_sums.hpp"
#include "core/methods/libmvec.hpp"  // the SIMD variants of log and atan2

namespace cd {

namespace {

using V3 = Eigen::Vector3d;
constexpr double kInv4Pi = 0.25 / M_PI;
constexpr double kSliver = 1e-12;  // |e x d| / (|e| (|d| + |g|)) below: a degenerate triangle


// (1 + C) / (1 - C) = cot^2(theta / 2) for S = sin(theta) >= 0, C = cos(theta),
// without the cancellation of 1 - C near theta = 0 (or 1 + C near pi).
inline double cot2_half(double S, double C) {
  return C > 0.0 ? ((1.0 + C) / S) * ((1.0 + C) / S) : (S / (1.0 - C)) * (S / (1.0 - C));
}

// GCTriInt(p, v1, v2, eta = 0) of the paper's appendix: the integral of
// 1/|x| over the triangle (p, v1, v2) lying in a plane at squared distance c
// = |p|^2 from the origin (p is the origin's projection onto that plane),
// times -1/(4 pi). Angles: alpha at v1, beta at p; theta in {pi - alpha,
// pi - alpha - beta}, and pi - alpha - beta is the triangle's angle at v2, so
// every sine and cosine comes straight from dot and cross products (no
// cancellation in slivers, no acos).
double gc_tri_int(const V3& p, const V3& v1, const V3& v2) {
  const V3 e = v2 - v1, d = p - v1, g = p - v2;
  const double le = e.norm(), ld = d.norm(), lg = g.norm();
  if (le <= 0.0 || ld <= 0.0 || lg <= 0.0) return 0.0;
  const double cross_ed = e.cross(d).norm();
  const double lambda = cross_ed * cross_ed / (le * le);  // squared distance p to line v1 v2
  // A sliver (p on the line v1 v2, up to rounding) contributes nothing; its
  // angles are noise, so it is skipped (kSliver relative to its size).
  if (cross_ed <= kSliver * le * (ld + lg)) return 0.0;
  const double ca = e.dot(d) / (le * ld), sa = cross_ed / (le * ld);
  // Angle at v2 between v1 - v2 = -e and p - v2.
  const double cg = -e.dot(g) / (le * lg), sg = e.cross(g).norm() / (le * lg);
  const V3 a = v1 - p, b = v2 - p;
  const double beta = std::atan2(a.cross(b).norm(), a.dot(b));
  const double c = p.squaredNorm();
  const double sl = std::sqrt(lambda), sc = std::sqrt(c);
  const double S[2] = {sa, sg};
  const double C[2] = {-ca, cg};
  double I[2];
  for (int k = 0; k < 2; ++k) {
    const double s = S[k], co = C[k];
    const double s2 = s * s;
    // 2 sqrt(lambda) S^2 / (1-C)^2 = 2 sqrt(lambda) (1+C)/(1-C).
    const double first = 2.0 * sl * cot2_half(s, co);
    // 1 - 2cC / D with D = c(1+C) + lambda + R, written as (c(1-C) + lambda +
    // R) / D so that nothing cancels when C -> 1.
    const double R = std::sqrt(lambda * lambda + lambda * c * s2);
    const double omc = co > 0.0 ? s2 / (1.0 + co) : 1.0 - co;
    const double second = (c * omc + lambda + R) / (c * (1.0 + co) + lambda + R);
    const double at = c > 0.0 ? 2.0 * sc * std::atan(sc * co / std::sqrt(lambda + s2 * c)) : 0.0;
    I[k] = -0.5 * (at + sl * std::log(first * second));  // sign(S) = +1: S >= 0
  }
  const double r = -kInv4Pi * std::abs(I[0] - I[1] - sc * beta);
  return std::isfinite(r) ? r : 0.0;
}

// The same integral when the origin is in the triangle's plane at p = 0
// (c = 0): only the log terms remain, combined into one log.
double gc_tri_int_origin(const V3& v1, const V3& v2) {
  const V3 e = v2 - v1;
  const double le = e.norm(), ld = v1.norm(), lg = v2.norm();
  if (le <= 0.0 || ld <= 0.0 || lg <= 0.0) return 0.0;
  const double cross_ed = e.cross(v1).norm();
  const double lambda = cross_ed * cross_ed / (le * le);
  if (cross_ed <= kSliver * le * (ld + lg)) return 0.0;
  // alpha at v1 between e and -v1; the angle at v2 between -e and -v2.
  const double ca = -e.dot(v1) / (le * ld), sa = cross_ed / (le * ld);
  const double cg = e.dot(v2) / (le * lg), sg = e.cross(v2).norm() / (le * lg);
  // I1 - I2 = -sqrt(lambda)/2 log( ((1+C1)/(1-C1)) / ((1+C2)/(1-C2)) ).
  const double ratio = cot2_half(sa, -ca) / cot2_half(sg, cg);
  if (!(ratio > 0.0) || !std::isfinite(ratio)) return 0.0;
  return -kInv4Pi * std::abs(-0.5 * std::sqrt(lambda) * std::log(ratio));
}

// One triangle of the paper's pseudocode as is, v its corners relative to
// eta and n its unit outward normal: psi_j and the triangle's three additions
// to phi at its corners (scalar; the reference the SIMD version is tested
// against, and its fallback for triangles where an edge is degenerate as seen
// from eta).
void reference_triangle(const V3 v[3], const V3& n, double& psi, double add[3]) {
  const V3 p = v[0].dot(n) * n;
  double Isum = 0.0;
  double II[3];
  V3 N[3];
  for (int l = 0; l < 3; ++l) {
    const V3& a = v[l];
    const V3& b = v[(l + 1) % 3];
    const double s = ((a - p).cross(b - p)).dot(n) >= 0.0 ? 1.0 : -1.0;
    Isum += s * gc_tri_int(p, a, b);
    II[l] = gc_tri_int_origin(b, a);
    const V3 q = b.cross(a);
    const double qn = q.norm();
    N[l] = qn > 0.0 ? V3(q / qn) : V3::Zero();
  }
  const double I = -std::abs(Isum);
  psi = -I;
  V3 w = n * I;
  for (int l = 0; l < 3; ++l) w += N[l] * II[l];
  for (int l = 0; l < 3; ++l) {
    add[l] = 0.0;
    if (w.squaredNorm() <= 1e-40) continue;
    const V3& Nn = N[(l + 1) % 3];
    const double den2 = Nn.dot(v[l]);
    if (std::abs(den2) > 1e-300) add[l] = Nn.dot(w) / den2;
  }
}

// Coordinates of one point eta by the pseudocode, triangle by triangle: adds
// into phi (#C) and psi (#T), both zeroed by the caller. Returns the winding
// number around eta (solid angles, Van Oosterom & Strackee).
double green_point_reference(const V3& eta, const MatrixX3d& CV, const MatrixX3i& CF,
                             const std::vector<V3>& normals, double* phi, double* psi) {
  double solid = 0.0;
  for (int j = 0; j < CF.rows(); ++j) {
    const int id[3] = {CF(j, 0), CF(j, 1), CF(j, 2)};
    const V3 v[3] = {CV.row(id[0]).transpose() - eta, CV.row(id[1]).transpose() - eta,
                     CV.row(id[2]).transpose() - eta};
    const double l0 = v[0].norm(), l1 = v[1].norm(), l2 = v[2].norm();
    const double det = v[0].dot(v[1].cross(v[2]));
    const double den = l0 * l1 * l2 + v[0].dot(v[1]) * l2 + v[0].dot(v[2]) * l1 +
                       v[1].dot(v[2]) * l0;
    solid += 2.0 * std::atan2(det, den);
    double add[3];
    reference_triangle(v, normals[j], psi[j], add);
    for (int l = 0; l < 3; ++l) phi[id[l]] += add[l];
  }
  return solid * kInv4Pi;
}

// ---- The same computation vectorised over triangles (structure of arrays,
// branch-free, libmvec log/atan2), as the per-pair cost is what a bind pays.
// What makes it cheaper than the pseudocode without changing its value:
//  * GCTriInt(p, a, b) = -1/(4 pi) |I(theta1) - I(theta2) - sqrt(c) beta| and
//    the expression inside |.| is never negative, so the signed sum over the
//    three edges is sum_l s_l (I_l(theta1) - I_l(theta2)) - sqrt(c) sum_l s_l
//    beta_l, and the signed angles beta_l at p add up to 2 pi when p is in the
//    triangle and 0 when it is not: no atan2 for beta.
//  * atan x0 - atan x1 = atan2(x0 - x1, 1 + x0 x1), and the two logs of
//    I(theta1) - I(theta2) are one log of a ratio; both arguments are brought
//    to a common denominator, so an edge costs two divisions, not fifteen
//    (divisions and square roots, not log and atan2, dominated the time).
//  * cot^2(theta/2) as (h + C h)^2 / (S h)^2 or (S h)^2 / (h - C h)^2 with h
//    the two side lengths: no normalised sine or cosine needed.
//  * N_l II_l = (b x a) II_l / |b x a| and II_l carries |b x a|, so w needs
//    no normalised N_l; phi's terms (N.w) / (N.v) do not depend on |N|.
// Triangles where an edge is degenerate as seen from eta (p on its line, or
// a factor out of range) are flagged and recomputed by reference_triangle.
#define CD_INLINE inline __attribute__((always_inline))

// One edge (a, b) of a triangle whose plane has unit normal n and contains p,
// the origin's projection (c = |p|^2, sc = |p|); la = |a|, lb = |b|, lpa =
// |p - a|, lpb = |p - b| and their reciprocals are shared by the triangle's
// two edges at each corner. Outputs: sX = s_l (I(theta1) - I(theta2)) of
// GCTriInt(p, a, b) (s_l = +1 when p is left of a -> b seen along n, then
// side = 1), ok = 1 when that part is well defined, q = b x a and m with
// N_l II_l = m q for II_l = GCTriInt(0, b, a).
CD_INLINE void edge_terms(double ax, double ay, double az, double bx, double by, double bz,
                          double la, double lb, double lpa, double lpb, double ilpa,
                          double ilpb, double px, double py, double pz, double nx, double ny,
                          double nz, double c, double sc, double& sX, double& side, double& ok,
                          double& m, double& qx, double& qy, double& qz) {
  const double ex = bx - ax, ey = by - ay, ez = bz - az;
  const double le = std::sqrt(ex * ex + ey * ey + ez * ez);
  const double ile = 1.0 / (le > 0.0 ? le : 1.0);
  // Triangle (0, b, a): its angle at b between a - b and -b has h cos =
  // -(e.b), h sin = |q|, h = |e| |b|; at a: -(e.a), |q|, |e| |a|.
  qx = by * az - bz * ay, qy = bz * ax - bx * az, qz = bx * ay - by * ax;
  const double qn = std::sqrt(qx * qx + qy * qy + qz * qz);
  {
    // qn > kSliver le (la + lb) implies le, la, lb > 0 (q = b x a).
    const double valid = qn > kSliver * le * (la + lb) ? 1.0 : 0.0;
    const double cb = -(ex * bx + ey * by + ez * bz), hb = le * lb;
    const double ca = -(ex * ax + ey * ay + ez * az), ha = le * la;
    const double Bb = hb + std::abs(cb), Ba = ha + std::abs(ca);
    const double nb = cb > 0.0 ? Bb : qn, db = cb > 0.0 ? qn : Bb;
    const double na = ca > 0.0 ? Ba : qn, da = ca > 0.0 ? qn : Ba;
    const double u = nb * da, v = db * na;
    const double ratio = (u * u) / (valid > 0.0 ? v * v : 1.0);
    const double r = -0.5 * kInv4Pi * ile * std::abs(log(ratio));
    m = valid > 0.0 ? (ratio > 0.0 ? (std::abs(r) < 1e300 ? r : 0.0) : 0.0) : 0.0;
  }
  // The part of GCTriInt(p, a, b) without beta; alpha at a, the other angle at b.
  const double dx = px - ax, dy = py - ay, dz = pz - az;  // p - a
  const double gx = px - bx, gy = py - by, gz = pz - bz;  // p - b
  const double cx = ey * dz - ez * dy, cy = ez * dx - ex * dz, cz = ex * dy - ey * dx;
  const double ce = std::sqrt(cx * cx + cy * cy + cz * cz);  // |e x d| = |e x g|
  const double t = cx * nx + cy * ny + cz * nz;  // ((a-p) x (b-p)) . n = (e x d) . n
  const double valid = ce > kSliver * le * (lpa + lpb) ? 1.0 : 0.0;  // le, lpa, lpb > 0 too
  const double sl = ce * ile, lambda = sl * sl;
  const double hc0 = -(ex * dx + ey * dy + ez * dz), h0 = le * lpa;  // theta1 = pi - alpha
  const double hc1 = -(ex * gx + ey * gy + ez * gz), h1 = le * lpb;  // theta2
  const double C0 = hc0 * ile * ilpa, S0 = ce * ile * ilpa;
  const double C1 = hc1 * ile * ilpb, S1 = ce * ile * ilpb;
  const double r0 = std::sqrt(lambda + S0 * S0 * c), r1 = std::sqrt(lambda + S1 * S1 * c);
  // I(theta) = -1/2 (2 sc atan(sc C / r) + sl log(2 sl cot^2(theta/2) F)),
  // F = (c (1 - C) + lambda + R) / (c (1 + C) + lambda + R), R = sl r; for
  // C > 0 numerator and denominator are multiplied by 1 + C, since 1 - C =
  // S^2 / (1 + C) is the accurate form there.
  const double l0 = lambda + sl * r0, l1 = lambda + sl * r1;
  const double f0 = C0 > 0.0 ? c * S0 * S0 + l0 * (1.0 + C0) : c * (1.0 - C0) + l0;
  const double g0 = (c * (1.0 + C0) + l0) * (C0 > 0.0 ? 1.0 + C0 : 1.0);
  const double f1 = C1 > 0.0 ? c * S1 * S1 + l1 * (1.0 + C1) : c * (1.0 - C1) + l1;
  const double g1 = (c * (1.0 + C1) + l1) * (C1 > 0.0 ? 1.0 + C1 : 1.0);
  const double B0 = h0 + std::abs(hc0), B1 = h1 + std::abs(hc1);
  const double n0 = hc0 > 0.0 ? B0 : ce, d0 = hc0 > 0.0 ? ce : B0;
  const double n1 = hc1 > 0.0 ? B1 : ce, d1 = hc1 > 0.0 ? ce : B1;
  const double u = n0 * d1, v = d0 * n1;
  const double num = u * u * f0 * g1, den = v * v * g0 * f1;
  const double ratio = num / (valid > 0.0 ? den : 1.0);
  const double at = atan2(sc * (C0 * r1 - C1 * r0), r0 * r1 + c * C0 * C1);
  const double diff = -0.5 * (2.0 * sc * at + sl * log(ratio));
  ok = valid > 0.0 ? (ratio > 0.0 ? (std::abs(diff) < 1e300 ? 1.0 : 0.0) : 0.0) : 0.0;
  side = t >= 0.0 ? 1.0 : 0.0;
  sX = ok > 0.0 ? (t >= 0.0 ? diff : -diff) : 0.0;
}

CD_INLINE double phi_term(double wok, double Nx, double Ny, double Nz, double wx, double wy,
                          double wz, double vx, double vy, double vz) {
  const double den = Nx * vx + Ny * vy + Nz * vz;
  const double d = wok > 0.0 ? den : 0.0;
  return d != 0.0 ? (Nx * wx + Ny * wy + Nz * wz) / (d != 0.0 ? d : 1.0) : 0.0;
}

// Cage data in structure-of-arrays form for green_point_simd: the lanes
// (coordinates, corners, the corner index; TriangleLanes) and the unit
// normals (nx, ny, nz: np). The padding lanes hold a fixed triangle away from
// the point whose results are never read.
struct CageSoA : TriangleLanes {
  std::vector<double> nx, ny, nz;
};

// Unit normals of the cage's triangles (zero for a degenerate one).
std::vector<V3> face_normals(const MatrixX3d& CV, const MatrixX3i& CF) {
  std::vector<V3> n(CF.rows());
  for (int j = 0; j < CF.rows(); ++j) {
    const V3 a = CV.row(CF(j, 0)), b = CV.row(CF(j, 1)), c = CV.row(CF(j, 2));
    const V3 x = (b - a).cross(c - a);
    const double l = x.norm();
    n[j] = l > 0 ? V3(x / l) : V3::Zero();
  }
  return n;
}

CageSoA make_soa(const MatrixX3d& CV, const MatrixX3i& CF, const std::vector<V3>& normals) {
  CageSoA c;
  static_cast<TriangleLanes&>(c) = TriangleLanes(CV, CF);
  const double third = 1.0 / std::sqrt(3.0);  // the padding triangle's normal
  for (auto* v : {&c.nx, &c.ny, &c.nz}) v->assign(c.np, third);
  for (int j = 0; j < c.nt; ++j) c.nx[j] = normals[j][0], c.ny[j] = normals[j][1], c.nz[j] = normals[j][2];
  return c;
}

// Per-thread scratch of green_point_simd, for a cage of nc vertices and np
// padded triangles; the padding lanes of g hold the corners (1,0,0),
// (0,1,0), (0,0,1) relative to the point, set once.
struct GreenScratch {
  std::vector<double> vx, vy, vz, cs, redo;  // cs: 3 * np corner terms, c0 | c1 | c2
  std::vector<double> g;  // 9 * np: the triangles' corner vectors, gathered (SoA)
  void resize(int nc, int nt, int np) {
    for (auto* v : {&vx, &vy, &vz}) v->resize(nc);
    cs.resize(3 * static_cast<size_t>(np));
    redo.resize(np);
    g.assign(9 * static_cast<size_t>(np), 0.0);
    for (int k : {0, 4, 8})
      for (int j = nt; j < np; ++j) g[k * static_cast<size_t>(np) + j] = 1.0;
  }
};

// Coordinates of one point eta, as green_point_reference, vectorised over
// triangles; phi (#C) and psi (np: the padding lanes are scratch) are
// overwritten. Returns sum phi (1 inside the cage, 0 outside: Green's
// identity for the constant function).
double green_point_simd(const V3& eta, const CageSoA& cage, GreenScratch& w, double* phi,
                        double* psi) {
  const int nc = static_cast<int>(cage.cx.size());
  const int nt = cage.nt, np = cage.np;
  {
    const double ex = eta[0], ey = eta[1], ez = eta[2];
    const double *cx = cage.cx.data(), *cy = cage.cy.data(), *cz = cage.cz.data();
    double *ox = w.vx.data(), *oy = w.vy.data(), *oz = w.vz.data();
#pragma omp simd
    for (int i = 0; i < nc; ++i) ox[i] = cx[i] - ex, oy[i] = cy[i] - ey, oz[i] = cz[i] - ez;
  }
  const int* i0 = cage.f0.data();
  const int* i1 = cage.f1.data();
  const int* i2 = cage.f2.data();
  const double *vx = w.vx.data(), *vy = w.vy.data(), *vz = w.vz.data();
  const double *nxa = cage.nx.data(), *nya = cage.ny.data(), *nza = cage.nz.data();
  double *c0 = w.cs.data(), *c1 = c0 + np, *c2 = c1 + np, *redo = w.redo.data();
  // Gather the corners into contiguous arrays first: hardware gathers are
  // slow or disabled on some CPUs, and the main loop is then unit-stride.
  // (Flags are doubles selected by single comparisons: GCC 12 does not
  // vectorise a bool chosen by another condition, which && can produce.)
  double* gax = w.g.data();
  double *gay = gax + np, *gaz = gay + np, *gbx = gaz + np, *gby = gbx + np, *gbz = gby + np;
  double *gcx = gbz + np, *gcy = gcx + np, *gcz = gcy + np;
  for (int j = 0; j < nt; ++j) {
    gax[j] = vx[i0[j]], gay[j] = vy[i0[j]], gaz[j] = vz[i0[j]];
    gbx[j] = vx[i1[j]], gby[j] = vy[i1[j]], gbz[j] = vz[i1[j]];
    gcx[j] = vx[i2[j]], gcy[j] = vy[i2[j]], gcz[j] = vz[i2[j]];
  }
#pragma omp simd
  for (int j = 0; j < np; ++j) {
    const double ax = gax[j], ay = gay[j], az = gaz[j];
    const double bx = gbx[j], by = gby[j], bz = gbz[j];
    const double cx = gcx[j], cy = gcy[j], cz = gcz[j];
    const double nx = nxa[j], ny = nya[j], nz = nza[j];
    const double dn = ax * nx + ay * ny + az * nz;
    const double px = dn * nx, py = dn * ny, pz = dn * nz;
    const double c = dn * dn, sc = std::abs(dn);
    const double la = std::sqrt(ax * ax + ay * ay + az * az);
    const double lb = std::sqrt(bx * bx + by * by + bz * bz);
    const double lc = std::sqrt(cx * cx + cy * cy + cz * cz);
    const double lpa = std::sqrt((ax - px) * (ax - px) + (ay - py) * (ay - py) + (az - pz) * (az - pz));
    const double lpb = std::sqrt((bx - px) * (bx - px) + (by - py) * (by - py) + (bz - pz) * (bz - pz));
    const double lpc = std::sqrt((cx - px) * (cx - px) + (cy - py) * (cy - py) + (cz - pz) * (cz - pz));
    const double ilpa = 1.0 / (lpa > 0.0 ? lpa : 1.0), ilpb = 1.0 / (lpb > 0.0 ? lpb : 1.0);
    const double ilpc = 1.0 / (lpc > 0.0 ? lpc : 1.0);
    double X0, X1, X2, s0, s1, s2, k0, k1, k2, m0, m1, m2;
    double q0x, q0y, q0z, q1x, q1y, q1z, q2x, q2y, q2z;
    edge_terms(ax, ay, az, bx, by, bz, la, lb, lpa, lpb, ilpa, ilpb, px, py, pz, nx, ny, nz, c,
               sc, X0, s0, k0, m0, q0x, q0y, q0z);
    edge_terms(bx, by, bz, cx, cy, cz, lb, lc, lpb, lpc, ilpb, ilpc, px, py, pz, nx, ny, nz, c,
               sc, X1, s1, k1, m1, q1x, q1y, q1z);
    edge_terms(cx, cy, cz, ax, ay, az, lc, la, lpc, lpa, ilpc, ilpa, px, py, pz, nx, ny, nz, c,
               sc, X2, s2, k2, m2, q2x, q2y, q2z);
    const double winding = 2.0 * M_PI * (s0 * s1 * s2);  // sum_l s_l beta_l
    const double ps = kInv4Pi * std::abs(X0 + X1 + X2 - sc * winding);  // psi_j = -I
    const double good = k0 * k1 * k2 > 0.0 ? (ps < 1e300 ? 1.0 : 0.0) : 0.0;
    redo[j] = 1.0 - good;
    const double qs = good > 0.0 ? ps : 0.0;
    psi[j] = qs;
    const double wx = -nx * qs + m0 * q0x + m1 * q1x + m2 * q2x;
    const double wy = -ny * qs + m0 * q0y + m1 * q1y + m2 * q2y;
    const double wz = -nz * qs + m0 * q0z + m1 * q1z + m2 * q2z;
    const double wok = wx * wx + wy * wy + wz * wz > 1e-40 ? 1.0 : 0.0;
    // phi_{i_l} += (N_{l+1} . w) / (N_{l+1} . v_l)
    c0[j] = phi_term(wok, q1x, q1y, q1z, wx, wy, wz, ax, ay, az);
    c1[j] = phi_term(wok, q2x, q2y, q2z, wx, wy, wz, bx, by, bz);
    c2[j] = phi_term(wok, q0x, q0y, q0z, wx, wy, wz, cx, cy, cz);
  }
  for (int j = 0; j < nt; ++j) {
    if (redo[j] == 0.0) continue;
    const V3 v[3] = {V3(vx[i0[j]], vy[i0[j]], vz[i0[j]]), V3(vx[i1[j]], vy[i1[j]], vz[i1[j]]),
                     V3(vx[i2[j]], vy[i2[j]], vz[i2[j]])};
    double add[3];
    reference_triangle(v, V3(nxa[j], nya[j], nza[j]), psi[j], add);
    c0[j] = add[0], c1[j] = add[1], c2[j] = add[2];
  }
  return cage.corners.sum(c0, phi);
}


// The continuous extension of Green coordinates across the cage (Lipman,
// Levin, Cohen-Or 2008, section 3.3, "extending the coordinates outside the
// cage"): raw Green coordinates represent chi * eta (chi the winding number:
// 1 inside, 1/2 on a face, 0 outside), and crossing face t = (v1, v2, v3) adds
// its affine frame eta = sum_k alpha_k v_k + alpha_4 n(t) (sum alpha_k = 1).
// So phi_{v_k} += (1 - chi) alpha_k and psi_t += (1 - chi) alpha_4, with t the
// face closest to eta: outside this is the paper's extension, continuous with
// the inside values across t; on a face it gives the interior limit. Points
// with |1 - chi| <= 1e-12 (inside) are left as they are. normals: the unit
// outward normals of the rest faces.
void extend_outside(const V3& eta, double chi, const MatrixX3d& CV, const MatrixX3i& CF,
                    const std::vector<V3>& normals, double* phi, double* psi) {
  const double c = 1.0 - chi;
  if (std::abs(c) <= 1e-12) return;
  const int t = closest_triangle(CV, CF, eta);
  const V3 v1 = CV.row(CF(t, 0)), v2 = CV.row(CF(t, 1)), v3 = CV.row(CF(t, 2));
  const V3 e1 = v2 - v1, e2 = v3 - v1, r = eta - v1;
  // In-plane coordinates by the 2 by 2 normal equations of (e1, e2).
  const double a = e1.dot(e1), b = e1.dot(e2), d = e2.dot(e2);
  const double p = r.dot(e1), q = r.dot(e2);
  const double det = a * d - b * b;
  if (!(det > 0.0)) return;  // a degenerate face: check_cage refuses such cages
  const double beta1 = (d * p - b * q) / det, beta2 = (a * q - b * p) / det;
  const double alpha4 = r.dot(normals[t]);
  phi[CF(t, 0)] += c * (1.0 - beta1 - beta2);
  phi[CF(t, 1)] += c * beta1;
  phi[CF(t, 2)] += c * beta2;
  psi[t] += c * alpha4;
}

// Runs green_point over the rows of X in parallel, extends the coordinates of
// points on and outside the cage (extend_outside), and hands each row to
// store(v, phi, psi, chi) with chi = sum phi of the raw coordinates, the
// winding number (called from worker threads, once per row).
template <class Store>
void green_rows(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF, int threads,
                Progress& progress, bool reference, Store&& store) {
  const std::vector<V3> normals = face_normals(CV, CF);
  const CageSoA soa = make_soa(CV, CF, normals);
  const int nx = static_cast<int>(X.rows());
  const int nc = static_cast<int>(CV.rows()), nt = static_cast<int>(CF.rows());
  std::atomic<int> done{0};
  const int chunk = 64;
  const int nchunks = (nx + chunk - 1) / chunk;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    std::vector<double> phi(nc), psi(soa.np);  // psi: its first nt entries are the row
    GreenScratch scratch;
    scratch.resize(nc, nt, soa.np);
#pragma omp for schedule(dynamic, 1)
    for (int ch = 0; ch < nchunks; ++ch) {
      if (progress.cancelled()) continue;
      for (int v = ch * chunk; v < std::min(nx, (ch + 1) * chunk); ++v) {
        double chi;
        const V3 eta = X.row(v).transpose();
        if (reference) {
          std::fill(phi.begin(), phi.end(), 0.0);
          std::fill(psi.begin(), psi.end(), 0.0);
          chi = green_point_reference(eta, CV, CF, normals, phi.data(), psi.data());
        } else {
          chi = green_point_simd(eta, soa, scratch, phi.data(), psi.data());
        }
        extend_outside(eta, chi, CV, CF, normals, phi.data(), psi.data());
        store(v, phi.data(), psi.data(), chi);
      }
      progress.set(static_cast<double>(done.fetch_add(1, std::memory_order_relaxed) + 1) /
                   nchunks);
    }
  }
  progress.check();
}

void check_cage(const Control& rest) {
  if (rest.is_lattice() || rest.num_faces() == 0)
    throw InvalidInput("the green method needs a closed triangle cage, not an FFD lattice; use "
                       "--method ffd for lattices.");
}

class GreenDeformer final : public Deformer {
 public:
  std::string_view name() const override { return "green"; }
  std::string_view label() const override { return "Green"; }
  std::string_view outside_behaviour() const override {
    return "Green coordinates are extended continuously across the cage face each lies beyond "
           "(Lipman et al. 2008), so they follow it and similarities are still reproduced";
  }

  // N' - N_rest: the posed scaled normals minus the rest unit normals.
  MatrixX3d normal_terms(const Binding& b, const Control& posed) const override {
    return green_scaled_normals(b.rest.points, posed.points, b.rest.faces) -
           green_scaled_normals(b.rest.points, b.rest.points, b.rest.faces);
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions& options,
                  Progress& progress) const override {
    check_cage(rest);
    const int nv = mesh.num_vertices(), nc = rest.num_points(), nt = rest.num_faces();
    const double bytes = 4.0 * nv * (static_cast<double>(nc) + nt);
    require_memory(bytes,
                   "Green coordinates for " + std::to_string(nv) + " vertices and a cage of " +
                       std::to_string(nc) + " vertices and " + std::to_string(nt) + " faces",
                   "use a coarser cage or a decimated mesh");
    Binding b;
    FloatRowStore rows(b, nv, nc, nt);
    progress.set_stage("computing Green coordinates");
    green_rows(mesh.V, rest.points, rest.faces, options.threads, progress, false,
               [&](int v, const double* phi, const double* psi, double chi) {
                 rows.store(v, phi, psi, chi < 0.5);
               });
    b.outside = rows.outside_count();
    return b;
  }
};

}  // namespace

namespace {
GreenCoordinates green_coordinates_impl(const MatrixX3d& X, const MatrixX3d& CV,
                                        const MatrixX3i& CF, Progress& progress, bool reference) {
  GreenCoordinates gc;
  gc.phi.setZero(X.rows(), CV.rows());
  gc.psi.setZero(X.rows(), CF.rows());
  gc.outside.assign(X.rows(), 0);
  green_rows(X, CV, CF, 0, progress, reference, [&](int v, const double* phi, const double* psi, double chi) {
    gc.outside[v] = chi < 0.5;
    gc.phi.row(v) = Eigen::Map<const Eigen::RowVectorXd>(phi, CV.rows());
    gc.psi.row(v) = Eigen::Map<const Eigen::RowVectorXd>(psi, CF.rows());
  });
  return gc;
}
}  // namespace

void green_triangle_terms(const Eigen::Vector3d v[3], const Eigen::Vector3d& n, double& psi,
                          double add[3]) {
  reference_triangle(v, n, psi, add);
}

GreenCoordinates green_coordinates(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                                   Progress& progress) {
  return green_coordinates_impl(X, CV, CF, progress, false);
}

GreenCoordinates green_coordinates_reference(const MatrixX3d& X, const MatrixX3d& CV,
                                             const MatrixX3i& CF) {
  Progress progress;
  return green_coordinates_impl(X, CV, CF, progress, true);
}

MatrixX3d green_scaled_normals(const MatrixX3d& rest, const MatrixX3d& posed,
                               const MatrixX3i& F) {
  MatrixX3d N(F.rows(), 3);
  for (int j = 0; j < F.rows(); ++j) {
    const V3 u = rest.row(F(j, 1)) - rest.row(F(j, 0));
    const V3 v = rest.row(F(j, 2)) - rest.row(F(j, 0));
    const V3 up = posed.row(F(j, 1)) - posed.row(F(j, 0));
    const V3 vp = posed.row(F(j, 2)) - posed.row(F(j, 0));
    const V3 cross = up.cross(vp);
    const double area2 = u.cross(v).norm();  // twice the rest area
    const double len = cross.norm();
    if (area2 <= 0.0 || len <= 0.0) {
      N.row(j).setZero();
      continue;
    }
    const double num = up.squaredNorm() * v.squaredNorm() - 2.0 * up.dot(vp) * u.dot(v) +
                       vp.squaredNorm() * u.squaredNorm();
    const double s = std::sqrt(std::max(num, 0.0)) / (std::sqrt(8.0) * 0.5 * area2);
    N.row(j) = (s / len) * cross.transpose();
  }
  return N;
}

MatrixX3d green_deform(const GreenCoordinates& gc, const MatrixX3d& X, const MatrixX3d& rest,
                       const MatrixX3d& posed, const MatrixX3i& F) {
  // Row by row (not one GEMM): keeps double precision per point and avoids
  // Eigen's AVX-512 GEMM kernel, which GCC 12 warns about falsely.
  const MatrixX3d dN = green_scaled_normals(rest, posed, F) - green_scaled_normals(rest, rest, F);
  return green_displace(gc.phi, gc.psi, X, posed - rest, dN);
}

MatrixX3d green_displace(const MatrixXdR& phi, const MatrixXdR& psi, const MatrixX3d& X,
                         const MatrixX3d& dC, const MatrixX3d& dN) {
  MatrixX3d P(X.rows(), 3);
  for (int v = 0; v < X.rows(); ++v) {
    Eigen::RowVector3d s = X.row(v);
    for (int i = 0; i < dC.rows(); ++i) s += phi(v, i) * dC.row(i);
    for (int j = 0; j < dN.rows(); ++j) s += psi(v, j) * dN.row(j);
    P.row(v) = s;
  }
  return P;
}

std::unique_ptr<Deformer> make_green_deformer();
std::unique_ptr<Deformer> make_green_deformer() { return std::make_unique<GreenDeformer>(); }

}  // namespace cd
