#pragma once
// A plain reference of the biharmonic coordinates of Thiery, Michel, Chen
// (SIGGRAPH 2024), written for the tests from the paper's closed forms as
// they appear in its published code: one point and one triangle at a time,
// the formulas in their direct form (l - zeta, log((R + |d|)/(R - |d|)),
// each quantity recomputed where the paper recomputes it), the paper's
// thresholds, its 64 samples per triangle and its (1,3) constraint matrices
// with the dense inverse of the normal equations (gamma_D = 1). Slow and
// independent of src/core/methods/biharmonic*.
#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <vector>

#include "core/types.hpp"

namespace cd::test::bhref {

using V = Eigen::Vector3d;

inline double solid_angle(const V& a, const V& b, const V& c) {  // the paper's get_signed_solid_angle
  const double det = a.dot(b.cross(c));
  if (std::abs(det) < 1e-10) return 0.0;
  const double al = a.norm(), bl = b.norm(), cl = c.norm();
  const double div = al * bl * cl + a.dot(b) * cl + a.dot(c) * bl + b.dot(c) * al;
  double at = std::atan2(std::abs(det), div);
  if (at < 0) at += M_PI;
  return det > 0 ? 2.0 * at : -2.0 * at;
}

// Harmonic part for triangle t (general, or eta on t).
inline void h_coords(const V& eta, const V* t, bool inside, double& psi, double* phi) {
  V N = (t[1] - t[0]).cross(t[2] - t[0]);
  const double A = N.norm() / 2.0;
  N.normalize();
  V e[3], en[3], d[3], J[3];
  double el[3], R[3], dl[3], C[3];
  for (int v = 0; v < 3; ++v) e[v] = t[v] - eta, el[v] = e[v].norm(), en[v] = e[v] / el[v];
  const double so = inside ? 0.5 : solid_angle(en[0], en[1], en[2]) / (4.0 * M_PI);
  const double vol = e[0].cross(e[1]).dot(e[2]) / 6.0;
  for (int v = 0; v < 3; ++v) {
    R[v] = el[(v + 1) % 3] + el[(v + 2) % 3];
    d[v] = t[(v + 1) % 3] - t[(v + 2) % 3];
    dl[v] = d[v].norm();
    C[v] = std::log((R[v] + dl[v]) / (R[v] - dl[v])) / (4.0 * M_PI * dl[v]);
    J[v] = e[(v + 2) % 3].cross(e[(v + 1) % 3]);
  }
  V P = -so * N;
  for (int v = 0; v < 3; ++v) P += N.cross(C[v] * d[v]);
  psi = inside ? 0.0 : -3.0 * so * vol / A;
  for (int v = 0; v < 3; ++v) psi -= C[v] * J[v].dot(N);
  for (int v = 0; v < 3; ++v) phi[v] = P.dot(J[v]) / (2.0 * A);
}

inline double bh_edge(const V& eta, const V& v0, const V& v1, const V& n, double d) {
  const V u = (v1 - v0).normalized();
  const double z0 = (eta - v0).dot(u), z1 = (eta - v1).dot(u);
  const double a = n.cross(u).dot(eta - v0);
  const double D2 = ((Eigen::Matrix3d::Identity() - u * u.transpose()) * (eta - v0)).squaredNorm();
  const double l0 = (v0 - eta).norm(), l1 = (v1 - eta).norm();
  if (2 * d * d + D2 < 1e-11) return 0.0;
  return 0.5 * a * ((2 * d * d + D2) * std::log((l1 - z1) / (l0 - z0)) + l0 * z0 - l1 * z1) / 3.0;
}

inline double bh_psi(const V& eta, const V* t, bool inside) {
  const V n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
  const double d = (eta - t[0]).dot(n);
  double s = bh_edge(eta, t[0], t[1], n, d) + bh_edge(eta, t[1], t[2], n, d) + bh_edge(eta, t[2], t[0], n, d);
  if (!inside) s += d * d * d * solid_angle(t[2] - eta, t[0] - eta, t[1] - eta) / 3.0;
  return s / (8.0 * M_PI);
}

inline V bh_grad_edge(const V& eta, const V& v0, const V& v1, double d, const V& n) {
  const V u = (v1 - v0).normalized(), r = n.cross(u);
  const double z0 = (eta - v0).dot(u), z1 = (eta - v1).dot(u);
  const double l0 = (v0 - eta).norm(), l1 = (v1 - eta).norm(), e = (v1 - v0).norm();
  const V u0 = (eta - v0).normalized(), u1 = (eta - v1).normalized();
  const double a = r.dot(eta - v0);
  const double D2 = ((Eigen::Matrix3d::Identity() - u * u.transpose()) * (eta - v0)).squaredNorm();
  const double L = std::log((l1 - z1) / (l0 - z0));
  return -(2.0 * e * (l0 + l1)) * (d * d * d * d) * r / (3 * (l0 + l1 + e) * (l0 + l1 - e) * l0 * l1) +
         (3 * D2 * L - l1 * z1 + l0 * z0) * r / 6.0 +
         (a / 6.0) * (2 * d * d + D2) * ((u1 - u) / (l1 - z1) - (u0 - u) / (l0 - z0)) +
         (a / 6.0) * (z0 * u0 - z1 * u1 + (l0 - l1) * u);
}

inline void bh_phi(const V& eta, const V* t, double* phi) {
  const V n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
  const double d = (eta - t[0]).dot(n);
  V r[3];
  double g[3];
  for (int k = 0; k < 3; ++k) {
    r[k] = n.cross(t[(k + 2) % 3] - t[(k + 1) % 3]);
    r[k] /= r[k].dot(t[k] - t[(k + 1) % 3]);
    g[k] = (eta - t[(k + 1) % 3]).dot(r[k]);
  }
  if (std::abs(d) < 1e-8)
    for (int k = 0; k < 3; ++k)
      if (g[k] < 0 || g[k] > 1) {
        phi[0] = phi[1] = phi[2] = 0.0;
        return;
      }
  double hpsi, hphi[3];
  h_coords(eta, t, false, hpsi, hphi);
  const V grad = (bh_grad_edge(eta, t[0], t[1], d, n) + bh_grad_edge(eta, t[1], t[2], d, n) +
                  bh_grad_edge(eta, t[2], t[0], d, n)) / (8.0 * M_PI);
  for (int k = 0; k < 3; ++k) phi[k] = -d * grad.dot(r[k]) + 0.5 * d * g[k] * hpsi;
}

// The unconstrained coordinates of eta; own: the triangle eta lies on, or -1.
inline void coords(const V& eta, const MatrixX3d& CV, const MatrixX3i& CF, int own,
                   Eigen::VectorXd& hphi, Eigen::VectorXd& hpsi, Eigen::VectorXd& bphi,
                   Eigen::VectorXd& bpsi) {
  hphi.setZero(CV.rows());
  bphi.setZero(CV.rows());
  hpsi.setZero(CF.rows());
  bpsi.setZero(CF.rows());
  for (int t = 0; t < CF.rows(); ++t) {
    const V tri[3] = {CV.row(CF(t, 0)), CV.row(CF(t, 1)), CV.row(CF(t, 2))};
    double p, f[3], b[3] = {0, 0, 0};
    h_coords(eta, tri, t == own, p, f);
    hpsi[t] = p;
    bpsi[t] = bh_psi(eta, tri, t == own);
    if (t != own) bh_phi(eta, tri, b);
    for (int k = 0; k < 3; ++k) hphi[CF(t, k)] += f[k], bphi[CF(t, k)] += b[k];
  }
}

// The (1,3) blending matrices, as [C11 C21; C12 C22] stacked so that
// [alpha beta] = [hphi hpsi] + [bphi bpsi] * X.
inline Eigen::MatrixXd cage_matrix(const MatrixX3d& CV, const MatrixX3i& CF) {
  std::vector<V> bary;
  {
    std::vector<std::array<V, 3>> tris = {{V(1, 0, 0), V(0, 1, 0), V(0, 0, 1)}};
    for (int it = 0; it < 3; ++it) {
      std::vector<std::array<V, 3>> old = tris;
      tris.clear();
      for (auto& b : old) {
        const V v01 = (b[0] + b[1]) / 2, v02 = (b[0] + b[2]) / 2, v21 = (b[2] + b[1]) / 2;
        tris.push_back({b[0], v01, v02});
        tris.push_back({b[1], v21, v01});
        tris.push_back({b[2], v02, v21});
        tris.push_back({v01, v21, v02});
      }
    }
    for (auto& b : tris) bary.push_back((b[0] + b[1] + b[2]) / 3.0);
  }
  const int nc = static_cast<int>(CV.rows()), nt = static_cast<int>(CF.rows());
  const int ns = nt * static_cast<int>(bary.size());
  Eigen::MatrixXd Phi(ns, nc), Psi(ns, nt), BPhi(ns, nc), BPsi(ns, nt), Mass = Eigen::MatrixXd::Zero(ns, nc);
  int s = 0;
  for (int t = 0; t < nt; ++t)
    for (const V& g : bary) {
      const V eta = g[0] * CV.row(CF(t, 0)).transpose() + g[1] * CV.row(CF(t, 1)).transpose() +
                    g[2] * CV.row(CF(t, 2)).transpose();
      Eigen::VectorXd a, b, c, d;
      coords(eta, CV, CF, t, a, b, c, d);
      Phi.row(s) = a.transpose(), Psi.row(s) = b.transpose(), BPhi.row(s) = c.transpose(),
      BPsi.row(s) = d.transpose();
      for (int k = 0; k < 3; ++k) Mass(s, CF(t, k)) = g[k];
      ++s;
    }
  Eigen::MatrixXd A(ns, nc + nt), B(ns, nc + nt);
  A << BPhi, BPsi;
  B << Phi - Mass, Psi;
  const Eigen::MatrixXd C = (A.transpose() * A + B.transpose() * B).inverse() * A.transpose();
  const Eigen::MatrixXd CL = C.topRows(nc), CD = C.bottomRows(nt);
  Eigen::MatrixXd X(nc + nt, nc + nt);
  X.topLeftCorner(nc, nc) = CL * (Mass - Phi);     // C11
  X.bottomLeftCorner(nt, nc) = CD * (Mass - Phi);  // C12
  X.topRightCorner(nc, nt) = CL * (-Psi);          // C21
  X.bottomRightCorner(nt, nt) = CD * (-Psi);       // C22
  return X;
}

}  // namespace cd::test::bhref
