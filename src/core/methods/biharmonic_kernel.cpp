#include "core/methods/biharmonic_kernel.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include "core/methods/libmvec.hpp"  // the SIMD variants of log and atan2

namespace cd::bh {

namespace {

#define CD_INLINE inline __attribute__((always_inline))
constexpr double kInv4Pi = 0.25 / M_PI;
constexpr double kInv8Pi = 0.125 / M_PI;

}  // namespace

CageTerms make_cage_terms(const MatrixX3d& CV, const MatrixX3i& CF) {
  CageTerms T;
  const int nt = static_cast<int>(CF.rows());
  T.num_vertices = static_cast<int>(CV.rows());
  T.num_triangles = nt;
  for (auto* v : {&T.i0, &T.i1, &T.i2}) v->resize(nt);
  for (auto* v : {&T.nx, &T.ny, &T.nz, &T.area2}) v->resize(nt);
  for (int k = 0; k < 3; ++k)
    for (auto* v : {&T.ux[k], &T.uy[k], &T.uz[k], &T.len[k], &T.rx[k], &T.ry[k], &T.rz[k], &T.gx[k],
                    &T.gy[k], &T.gz[k]})
      v->resize(nt);
  for (int t = 0; t < nt; ++t) {
    const int id[3] = {CF(t, 0), CF(t, 1), CF(t, 2)};
    T.i0[t] = id[0], T.i1[t] = id[1], T.i2[t] = id[2];
    const Eigen::Vector3d v[3] = {CV.row(id[0]), CV.row(id[1]), CV.row(id[2])};
    const Eigen::Vector3d c = (v[1] - v[0]).cross(v[2] - v[0]);
    const Eigen::Vector3d n = c.normalized();
    T.nx[t] = n.x(), T.ny[t] = n.y(), T.nz[t] = n.z();
    T.area2[t] = c.norm();
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = v[(j + 1) % 3] - v[j];
      const Eigen::Vector3d u = e.normalized(), r = n.cross(u);
      T.ux[j][t] = u.x(), T.uy[j][t] = u.y(), T.uz[j][t] = u.z(), T.len[j][t] = e.norm();
      T.rx[j][t] = r.x(), T.ry[j][t] = r.y(), T.rz[j][t] = r.z();
      // Corner j's barycentric gradient: n x (v_{j+2} - v_{j+1}), scaled to
      // 1 at v_j.
      Eigen::Vector3d g = n.cross(v[(j + 2) % 3] - v[(j + 1) % 3]);
      g /= g.dot(v[j] - v[(j + 1) % 3]);
      T.gx[j][t] = g.x(), T.gy[j][t] = g.y(), T.gz[j][t] = g.z();
    }
  }
  return T;
}

void Scratch::resize(int nc, int nt) {
  for (auto* v : {&vx, &vy, &vz}) v->resize(nc);
  g.resize(9 * static_cast<size_t>(nt));
  for (int k = 0; k < 3; ++k) {
    hc[k].resize(nt);
    bc[k].resize(nt);
  }
}

namespace {

// One triangle t for eta at the origin, its corners at a, b, c (relative to
// eta). kOn: eta lies on t (a constraint sample), where the paper takes the
// interior limits: solid angle 1/2, no volume term, no d^3 term, bh_phi = 0.
// Outputs t's h_psi and bh_psi, its corners' additions to h_phi (hk) and
// bh_phi (bk), and its signed solid angle over 4 pi (so).
//
// Notation (the paper's, as in its published code): e_k = v_k - eta, l_k =
// |e_k|, d = (eta - v_0) . n the signed distance (positive above t), so the
// signed solid angle / 4 pi; edge j = (v_j, v_{j+1}) with unit u_j, length
// len_j, r_j = n x u_j, zeta_a = (eta - v_a) . u_j, D_j the distance from eta
// to the edge's line and L_j = log((l_b - zeta_b) / (l_a - zeta_a)), which
// equals log((l_a + l_b + len_j) / (l_a + l_b - len_j)), the integral of 1/r
// along the edge. Harmonic part: C_k = L / (4 pi |d_k|) for the edge
// opposite corner k (d_k = v_{k+1} - v_{k+2}), J_k = e_{k+2} x e_{k+1},
//   h_psi   = -so det / (2A) - sum_k C_k (J_k . n),
//   P       = -so n + n x sum_k C_k d_k,   h_phi_k = (P . J_k) / (2A).
// Biharmonic part, with a_j = r_j . (eta - v_a):
//   bh_psi  = (sum_j a_j ((2d^2 + D_j^2) L_j + l_a zeta_a - l_b zeta_b) / 6 + d^3 Omega / 3) / (8 pi),
//   bh_phi_k = -d (grad_T bh_psi . r_k) + d gamma_k h_psi / 2,
// gamma_k the barycentric coordinates of eta's projection, r_k their
// gradients, grad_T the paper's in-plane gradient of bh_psi. The paper's
// thresholds are kept: the solid angle is 0 when |det| of the unit vectors
// is below 1e-10 (Omega when |det| itself is), an edge term is 0 when
// 2 d^2 + D^2 < 1e-11, and bh_phi is 0 when |d| < 1e-8 and the projection is
// outside t. l - zeta is evaluated as D^2 / (l + zeta) where zeta > 0
// (the same value, without the cancellation along the edge's line).
template <bool kOn>
CD_INLINE void triangle(const CageTerms& T, int t, double ax, double ay, double az, double bx,
                        double by, double bz, double cx, double cy, double cz, double& h_psi,
                        double& h0, double& h1, double& h2, double& b_psi, double& b0, double& b1,
                        double& b2, double& so) {
  const double nx = T.nx[t], ny = T.ny[t], nz = T.nz[t], area2 = T.area2[t];
  const double ex[3] = {ax, bx, cx}, ey[3] = {ay, by, cy}, ez[3] = {az, bz, cz};
  double l[3];
#pragma GCC unroll 3
  for (int k = 0; k < 3; ++k) l[k] = std::sqrt(ex[k] * ex[k] + ey[k] * ey[k] + ez[k] * ez[k]);
  // e1 x e2 and det = e0 . (e1 x e2).
  const double px = by * cz - bz * cy, py = bz * cx - bx * cz, pz = bx * cy - by * cx;
  const double det = ax * px + ay * py + az * pz;
  const double d = -(ax * nx + ay * ny + az * nz);
  double sov, Omega;
  if (kOn) {
    sov = 0.5;
    Omega = 0.0;
  } else {
    const double ab = ax * bx + ay * by + az * bz, ac = ax * cx + ay * cy + az * cz,
                 bc = bx * cx + by * cy + bz * cz;
    const double div = l[0] * l[1] * l[2] + ab * l[2] + ac * l[1] + bc * l[0];
    const double adet = std::abs(det);
    const double om = 2.0 * atan2(adet, div);
    const double oms = det > 0.0 ? om : -om;
    sov = adet < 1e-10 * (l[0] * l[1] * l[2]) ? 0.0 : oms * kInv4Pi;
    Omega = adet < 1e-10 ? 0.0 : oms;
  }
  so = sov;
  const double d2 = d * d;
  // Edges.
  double L[3], sub = 0.0, gxs = 0.0, gys = 0.0, gzs = 0.0, Sx = 0.0, Sy = 0.0, Sz = 0.0;
#pragma GCC unroll 3
  for (int j = 0; j < 3; ++j) {
    const int a = j, b = (j + 1) % 3;
    const double ux = T.ux[j][t], uy = T.uy[j][t], uz = T.uz[j][t], len = T.len[j][t];
    const double rx = T.rx[j][t], ry = T.ry[j][t], rz = T.rz[j][t];
    const double la = l[a], lb = l[b];
    const double za = -(ex[a] * ux + ey[a] * uy + ez[a] * uz);
    const double zb = za - len;
    const double Dx = -ex[a] - za * ux, Dy = -ey[a] - za * uy, Dz = -ez[a] - za * uz;
    const double D2 = Dx * Dx + Dy * Dy + Dz * Dz;
    // Divisions are done on both sides of a choice and selected after (a
    // division under a condition keeps GCC from vectorising).
    const double ta = D2 / (la + std::abs(za)), tb = D2 / (lb + std::abs(zb));
    const double pa = za > 0.0 ? ta : la - za;  // l_a - zeta_a
    const double pb = zb > 0.0 ? tb : lb - zb;  // l_b - zeta_b
    const double qb = zb < 0.0 ? tb : lb + zb;  // l_b + zeta_b
    const double r1 = (la + za) / (lb + std::abs(zb)), r2 = pb / (pa > 0.0 ? pa : 1.0);
    const double ratio = zb > 0.0 ? r1 : r2;
    // (Flags are doubles from single comparisons: GCC 12 does not vectorise
    // the control flow of || or &&.)
    const double finite = (pa > 0.0 ? 1.0 : 0.0) + (zb > 0.0 ? 1.0 : 0.0);
    const double Lj = finite > 0.0 ? log(finite > 0.0 ? ratio : 1.0) : 0.0;
    L[j] = Lj;
    Sx += Lj * ux, Sy += Lj * uy, Sz += Lj * uz;
    const double ae = -(ex[a] * rx + ey[a] * ry + ez[a] * rz);
    const double q = 2.0 * d2 + D2;
    const double sj = ae * (q * Lj + la * za - lb * zb) * (1.0 / 6.0);
    sub += q < 1e-11 ? 0.0 : sj;
    // The in-plane gradient of this edge's part of bh_psi (times 8 pi).
    const double Rs = la + lb, Rm = pa + qb;  // l_a + l_b - len
    const double live = D2 > 0.0 ? 1.0 : 0.0;
    const double t1 = -(2.0 * len * Rs) * (d2 * d2) /
                          (3.0 * (Rs + len) * (Rm > 0.0 ? Rm : 1.0) * la * lb) * live +
                      (3.0 * D2 * Lj - lb * zb + la * za) / 6.0;
    const double ia = 1.0 / la, ib = 1.0 / lb;
    const double k3 = ae / 6.0 * q;
    const double kd = live * k3 * (ib / (pb > 0.0 ? pb : 1.0) - ia / (pa > 0.0 ? pa : 1.0));
    const double ku = k3 * (ia - ib) + ae / 6.0 * (la - lb);
    // (a/6)(zeta_a u_a - zeta_b u_b) with u = (eta - v) / l = -e / l.
    const double ka = -ae / 6.0 * za * ia, kb = ae / 6.0 * zb * ib;
    gxs += t1 * rx + kd * Dx + ku * ux + ka * ex[a] + kb * ex[b];
    gys += t1 * ry + kd * Dy + ku * uy + ka * ey[a] + kb * ey[b];
    gzs += t1 * rz + kd * Dz + ku * uz + ka * ez[a] + kb * ez[b];
  }
  // Harmonic part. sum_k C_k d_k = -(1/4pi) sum_j L_j u_j (edge j = -d_{j+2}).
  Sx *= -kInv4Pi, Sy *= -kInv4Pi, Sz *= -kInv4Pi;
  // J_k = e_{k+2} x e_{k+1}.
  const double J0x = cy * bz - cz * by, J0y = cz * bx - cx * bz, J0z = cx * by - cy * bx;
  const double J1x = ay * cz - az * cy, J1y = az * cx - ax * cz, J1z = ax * cy - ay * cx;
  const double J2x = by * az - bz * ay, J2y = bz * ax - bx * az, J2z = bx * ay - by * ax;
  const double iA = 1.0 / area2;
  const double C0 = L[1] * kInv4Pi / T.len[1][t], C1 = L[2] * kInv4Pi / T.len[2][t],
               C2 = L[0] * kInv4Pi / T.len[0][t];
  const double hp = (kOn ? 0.0 : -sov * det * iA) -
                    (C0 * (J0x * nx + J0y * ny + J0z * nz) + C1 * (J1x * nx + J1y * ny + J1z * nz) +
                     C2 * (J2x * nx + J2y * ny + J2z * nz));
  h_psi = hp;
  const double Px = -sov * nx + (ny * Sz - nz * Sy), Py = -sov * ny + (nz * Sx - nx * Sz),
               Pz = -sov * nz + (nx * Sy - ny * Sx);
  h0 = (Px * J0x + Py * J0y + Pz * J0z) * iA;
  h1 = (Px * J1x + Py * J1y + Pz * J1z) * iA;
  h2 = (Px * J2x + Py * J2y + Pz * J2z) * iA;
  // Biharmonic part.
  b_psi = kInv8Pi * (sub + (kOn ? 0.0 : d2 * d * Omega / 3.0));
  if (kOn) {
    b0 = b1 = b2 = 0.0;
    return;
  }
  gxs *= kInv8Pi, gys *= kInv8Pi, gzs *= kInv8Pi;
  const double gam0 = -(bx * T.gx[0][t] + by * T.gy[0][t] + bz * T.gz[0][t]);
  const double gam1 = -(cx * T.gx[1][t] + cy * T.gy[1][t] + cz * T.gz[1][t]);
  const double gam2 = -(ax * T.gx[2][t] + ay * T.gy[2][t] + az * T.gz[2][t]);
  const double outside = (gam0 < 0.0 ? 1.0 : 0.0) + (gam0 > 1.0 ? 1.0 : 0.0) + (gam1 < 0.0 ? 1.0 : 0.0) +
                         (gam1 > 1.0 ? 1.0 : 0.0) + (gam2 < 0.0 ? 1.0 : 0.0) + (gam2 > 1.0 ? 1.0 : 0.0);
  const double keep = std::abs(d) < 1e-8 ? (outside > 0.0 ? 0.0 : 1.0) : 1.0;
  b0 = keep * (-d * (gxs * T.gx[0][t] + gys * T.gy[0][t] + gzs * T.gz[0][t]) + 0.5 * d * gam0 * hp);
  b1 = keep * (-d * (gxs * T.gx[1][t] + gys * T.gy[1][t] + gzs * T.gz[1][t]) + 0.5 * d * gam1 * hp);
  b2 = keep * (-d * (gxs * T.gx[2][t] + gys * T.gy[2][t] + gzs * T.gz[2][t]) + 0.5 * d * gam2 * hp);
}

}  // namespace

double point_terms(const double* eta, const MatrixX3d& CV, const CageTerms& T, Scratch& s, int own,
                   double* h_phi, double* h_psi, double* bh_phi, double* bh_psi) {
  const int nc = T.num_vertices, nt = T.num_triangles;
  for (int i = 0; i < nc; ++i) {
    s.vx[i] = CV(i, 0) - eta[0];
    s.vy[i] = CV(i, 1) - eta[1];
    s.vz[i] = CV(i, 2) - eta[2];
  }
  // Gather the corners first so the main loop is unit-stride.
  double* gax = s.g.data();
  double *gay = gax + nt, *gaz = gay + nt, *gbx = gaz + nt, *gby = gbx + nt, *gbz = gby + nt;
  double *gcx = gbz + nt, *gcy = gcx + nt, *gcz = gcy + nt;
  const int *i0 = T.i0.data(), *i1 = T.i1.data(), *i2 = T.i2.data();
  for (int t = 0; t < nt; ++t) {
    gax[t] = s.vx[i0[t]], gay[t] = s.vy[i0[t]], gaz[t] = s.vz[i0[t]];
    gbx[t] = s.vx[i1[t]], gby[t] = s.vy[i1[t]], gbz[t] = s.vz[i1[t]];
    gcx[t] = s.vx[i2[t]], gcy[t] = s.vy[i2[t]], gcz[t] = s.vz[i2[t]];
  }
  double *h0 = s.hc[0].data(), *h1 = s.hc[1].data(), *h2 = s.hc[2].data();
  double *b0 = s.bc[0].data(), *b1 = s.bc[1].data(), *b2 = s.bc[2].data();
  double winding = 0.0;
#pragma omp simd reduction(+ : winding)
  for (int t = 0; t < nt; ++t) {
    double so;
    triangle<false>(T, t, gax[t], gay[t], gaz[t], gbx[t], gby[t], gbz[t], gcx[t], gcy[t], gcz[t],
                    h_psi[t], h0[t], h1[t], h2[t], bh_psi[t], b0[t], b1[t], b2[t], so);
    winding += so;
  }
  if (own >= 0) {
    double so;
    const int t = own;
    triangle<true>(T, t, gax[t], gay[t], gaz[t], gbx[t], gby[t], gbz[t], gcx[t], gcy[t], gcz[t],
                   h_psi[t], h0[t], h1[t], h2[t], bh_psi[t], b0[t], b1[t], b2[t], so);
  }
  for (int i = 0; i < nc; ++i) h_phi[i] = bh_phi[i] = 0.0;
  for (int t = 0; t < nt; ++t) {
    h_phi[i0[t]] += h0[t], h_phi[i1[t]] += h1[t], h_phi[i2[t]] += h2[t];
    bh_phi[i0[t]] += b0[t], bh_phi[i1[t]] += b1[t], bh_phi[i2[t]] += b2[t];
  }
  return winding;
}

}  // namespace cd::bh
