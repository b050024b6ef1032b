#include "core/methods/qgc.hpp"

#include <omp.h>
#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/memory_budget.hpp"
#include "core/methods/binding_store.hpp"
#include "core/methods/green.hpp"
#include "core/methods/quad_geometry.hpp"

namespace cd {

namespace {

using V3 = Eigen::Vector3d;
constexpr double kInv4Pi = 0.25 / M_PI;

// A quad relative to the point eta: P(u, v) = p0 + u e1 + v e2 + u v e3 and
// N(u, v) = n0 + u nu + v nv (P_u x P_v is affine in (u, v) for a bilinear
// patch, e3 x e3 = 0).
struct QuadFrame {
  double p0[3], e1[3], e2[3], e3[3], n0[3], nu[3], nv[3];
  V3 point(double u, double v) const {
    return {p0[0] + u * e1[0] + v * e2[0] + u * v * e3[0], p0[1] + u * e1[1] + v * e2[1] + u * v * e3[1],
            p0[2] + u * e1[2] + v * e2[2] + u * v * e3[2]};
  }
};

QuadFrame make_frame(const V3 c[4]) {
  QuadFrame f;
  const V3 e1 = c[1] - c[0], e2 = c[3] - c[0], e3 = c[0] - c[1] + c[2] - c[3];
  const V3 n0 = e1.cross(e2), nu = e1.cross(e3), nv = e3.cross(e2);
  for (int i = 0; i < 3; ++i) {
    f.p0[i] = c[0][i], f.e1[i] = e1[i], f.e2[i] = e2[i], f.e3[i] = e3[i];
    f.n0[i] = n0[i], f.nu[i] = nu[i], f.nv[i] = nv[i];
  }
  return f;
}

// The tensor rule of n x n points on [0, 1]^2, flattened (x, y, w).
struct TensorRule {
  std::vector<double> x, y, w;
};
TensorRule make_tensor_rule(int n) {
  const quad::GaussRule& g = quad::gauss_legendre(n);
  TensorRule t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      t.x.push_back(g.x[i]);
      t.y.push_back(g.x[j]);
      t.w.push_back(g.w[i] * g.w[j]);
    }
  return t;
}

// Adds the Gauss rule's value of the cell [u0, u0 + h] x [v0, v0 + h] to
// out = (phi_0..3, psi_0..3) (times 4 pi): the integrands
// B_k (P - eta).N / |P - eta|^3 and B_k / |P - eta|, eta at the origin.
void gauss_cell(const QuadFrame& f, const TensorRule& r, double u0, double v0, double h,
                double out[8]) {
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0, b0 = 0, b1 = 0, b2 = 0, b3 = 0;
  const int m = static_cast<int>(r.w.size());
  const double* X = r.x.data();
  const double* Y = r.y.data();
  const double* W = r.w.data();
#pragma omp simd reduction(+ : a0, a1, a2, a3, b0, b1, b2, b3)
  for (int k = 0; k < m; ++k) {
    const double u = u0 + h * X[k], v = v0 + h * Y[k], uv = u * v;
    const double px = f.p0[0] + u * f.e1[0] + v * f.e2[0] + uv * f.e3[0];
    const double py = f.p0[1] + u * f.e1[1] + v * f.e2[1] + uv * f.e3[1];
    const double pz = f.p0[2] + u * f.e1[2] + v * f.e2[2] + uv * f.e3[2];
    const double nx = f.n0[0] + u * f.nu[0] + v * f.nv[0];
    const double ny = f.n0[1] + u * f.nu[1] + v * f.nv[1];
    const double nz = f.n0[2] + u * f.nu[2] + v * f.nv[2];
    const double ir = 1.0 / std::sqrt(px * px + py * py + pz * pz);
    const double a = W[k] * (px * nx + py * ny + pz * nz) * ir * ir * ir;
    const double b = W[k] * ir;
    const double B0 = (1 - u) * (1 - v), B1 = u * (1 - v), B2 = uv, B3 = (1 - u) * v;
    a0 += a * B0, a1 += a * B1, a2 += a * B2, a3 += a * B3;
    b0 += b * B0, b1 += b * B1, b2 += b * B2, b3 += b * B3;
  }
  const double s = h * h;
  out[0] += s * a0, out[1] += s * a1, out[2] += s * a2, out[3] += s * a3;
  out[4] += s * b0, out[5] += s * b1, out[6] += s * b2, out[7] += s * b3;
}

// Adds the cell's four flat triangles (corner, next corner, centre) by
// Lipman's closed forms to out (times 4 pi, as gauss_cell). A triangle with
// parameter corners (u_j, v_j) has the area vector A = c12 N(u*, v*) with
// c12 twice its parameter area and (u*, v*) = (c13, -c23) / c12 from the
// differences of (u, v, u v): psi_t n_t = psi_t c12 / |A| sum_k B_k(u*, v*) N_k.
void flat_cell(const QuadFrame& f, double u0, double v0, double h, double out[8]) {
  const double pu[5] = {u0, u0 + h, u0 + h, u0, u0 + 0.5 * h};
  const double pv[5] = {v0, v0, v0 + h, v0 + h, v0 + 0.5 * h};
  V3 P[5];
  for (int j = 0; j < 5; ++j) P[j] = f.point(pu[j], pv[j]);
  for (int t = 0; t < 4; ++t) {
    const int id[3] = {t, (t + 1) % 4, 4};
    const V3 v[3] = {P[id[0]], P[id[1]], P[id[2]]};
    const V3 A = (v[1] - v[0]).cross(v[2] - v[0]);
    const double la = A.norm();
    if (!(la > 0.0)) continue;
    double psi, add[3];
    green_triangle_terms(v, A / la, psi, add);
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector4d B = quad::bilinear_weights(pu[id[j]], pv[id[j]]);
      for (int k = 0; k < 4; ++k) out[k] += 4.0 * M_PI * add[j] * B[k];
    }
    const double du1 = pu[id[1]] - pu[id[0]], dv1 = pv[id[1]] - pv[id[0]];
    const double du2 = pu[id[2]] - pu[id[0]], dv2 = pv[id[2]] - pv[id[0]];
    const double dw1 = pu[id[1]] * pv[id[1]] - pu[id[0]] * pv[id[0]];
    const double dw2 = pu[id[2]] * pv[id[2]] - pu[id[0]] * pv[id[0]];
    const double c12 = du1 * dv2 - dv1 * du2, c13 = du1 * dw2 - dw1 * du2, c23 = dv1 * dw2 - dw1 * dv2;
    const Eigen::Vector4d B = quad::bilinear_weights(c13 / c12, -c23 / c12);
    for (int k = 0; k < 4; ++k) out[4 + k] += 4.0 * M_PI * psi * c12 / la * B[k];
  }
}

// How far the cell [u0, u0 + h]^2 (centre (uc, vc)) bulges out of the plane
// of its flat triangles: its own twist h^2 e3 across its normal, over 4.
double flat_gap(const QuadFrame& f, double uc, double vc, double h) {
  const V3 n(f.n0[0] + uc * f.nu[0] + vc * f.nv[0], f.n0[1] + uc * f.nu[1] + vc * f.nv[1],
             f.n0[2] + uc * f.nu[2] + vc * f.nv[2]);
  const double ln = n.norm();
  const V3 e3(f.e3[0], f.e3[1], f.e3[2]);
  return ln > 0.0 ? 0.25 * h * h * std::abs(e3.dot(n)) / ln : 0.25 * h * h * e3.norm();
}

// A lower bound-like distance from eta (the origin) to the cell whose centre
// is m and squared radius rad2: the height over its tangent plane at the
// centre plus how far beyond the cell's radius eta's foot on that plane is.
template <class Cell>
double plane_distance(const QuadFrame& f, const V3& m, const Cell& c, double rad2) {
  const double uc = c.u0 + 0.5 * c.h, vc = c.v0 + 0.5 * c.h;
  V3 n(f.n0[0] + uc * f.nu[0] + vc * f.nv[0], f.n0[1] + uc * f.nu[1] + vc * f.nv[1],
       f.n0[2] + uc * f.nu[2] + vc * f.nv[2]);
  const double ln = n.norm();
  if (!(ln > 0.0)) return m.norm();
  n /= ln;
  const double height = std::abs(m.dot(n));
  const double lateral = (m - m.dot(n) * n).norm();
  return height + std::max(0.0, lateral - std::sqrt(rad2));
}

// Flat cells of a twisted quad are used below max_depth only when their gap
// is at most kGapRatio times the point's distance, so that a point next to
// the patch stays on its side of the flat cells; kHardDepth bounds the
// subdivision for points on the patch itself.
constexpr double kGapRatio = 1e-3;
constexpr int kHardDepth = 24;
// The rules by distance: gauss points a side from ratio times the cell's
// radius, gauss - 2 from kFar times that, gauss - 4 from kFar^2 times.
constexpr double kFar = 2.0;
struct Rules {
  TensorRule tier[3];
  explicit Rules(int gauss) {
    for (int k = 0; k < 3; ++k) tier[k] = make_tensor_rule(std::max(1, gauss - 2 * k));
  }
};

// phi_q0..3 and psi_q0..3 of the quad whose corners relative to eta are c,
// by the quadtree of the header comment; out has 8 entries, overwritten.
void quad_terms(const V3 c[4], const Rules& rules, const QgcOptions& o, double out[8]) {
  const QuadFrame f = make_frame(c);
  std::fill(out, out + 8, 0.0);
  struct Cell {
    double u0, v0, h;
    int depth;
  };
  Cell stack[4 * 64 + 4];
  int top = 0;
  stack[top++] = {0.0, 0.0, 1.0, 0};
  const double r2 = o.ratio * o.ratio, far2 = kFar * kFar * r2, farther2 = kFar * kFar * far2;
  while (top > 0) {
    const Cell cell = stack[--top];
    const double hh = 0.5 * cell.h;
    const V3 m = f.point(cell.u0 + hh, cell.v0 + hh);
    double rad2 = 0.0;
    for (int k = 0; k < 4; ++k) {
      const V3 p = f.point(cell.u0 + (k == 1 || k == 2 ? cell.h : 0.0), cell.v0 + (k >= 2 ? cell.h : 0.0));
      rad2 = std::max(rad2, (p - m).squaredNorm());
    }
    const double d2 = m.squaredNorm();
    if (d2 >= r2 * rad2) {
      const int k = d2 >= farther2 * rad2 ? 2 : d2 >= far2 * rad2 ? 1 : 0;
      gauss_cell(f, rules.tier[k], cell.u0, cell.v0, cell.h, out);
    } else if (cell.depth >= o.max_depth &&
               (cell.depth >= kHardDepth ||
                flat_gap(f, cell.u0 + hh, cell.v0 + hh, cell.h) <= kGapRatio * plane_distance(f, m, cell, rad2))) {
      flat_cell(f, cell.u0, cell.v0, cell.h, out);
    } else {
      for (int k = 0; k < 4; ++k)
        stack[top++] = {cell.u0 + (k & 1) * hh, cell.v0 + (k >> 1) * hh, hh, cell.depth + 1};
    }
  }
  for (int k = 0; k < 8; ++k) out[k] *= kInv4Pi;
}

// The cage as polygons, with each polygon's first normal column and the fan
// triangles' polygons (to find the face closest to a point).
struct TriQuadCage {
  MatrixX4i P;
  std::vector<int> column;  // #P: first psi column
  MatrixX3i fan;            // fan triangles of P, in order
  std::vector<int> fan_polygon;
  std::vector<V3> tri_normal;  // #P: unit normal of a triangle (zero for quads)
  int columns = 0;
};

TriQuadCage make_cage(const MatrixX3d& CV, const MatrixX4i& CP) {
  TriQuadCage t;
  t.P = CP;
  t.fan = triangulate_polygons(CP);
  for (int p = 0; p < CP.rows(); ++p) {
    t.column.push_back(t.columns);
    const bool quad = CP(p, 3) >= 0;
    t.columns += quad ? 4 : 1;
    for (int k = 0; k < (quad ? 2 : 1); ++k) t.fan_polygon.push_back(p);
    V3 n = V3::Zero();
    if (!quad) {
      const V3 a = CV.row(CP(p, 0)), b = CV.row(CP(p, 1)), c = CV.row(CP(p, 2));
      n = (b - a).cross(c - a);
      if (n.norm() > 0) n.normalize();
    }
    t.tri_normal.push_back(n);
  }
  return t;
}

// The coordinates of one point: phi (#C) and psi (columns) overwritten.
// Returns sum phi (the winding number, up to the quadrature's error).
double qgc_point(const V3& eta, const MatrixX3d& CV, const TriQuadCage& cage, const Rules& rules,
                 const QgcOptions& o, double* phi, double* psi) {
  std::fill(phi, phi + CV.rows(), 0.0);
  for (int p = 0; p < cage.P.rows(); ++p) {
    const int col = cage.column[p];
    if (cage.P(p, 3) < 0) {
      const V3 v[3] = {CV.row(cage.P(p, 0)).transpose() - eta, CV.row(cage.P(p, 1)).transpose() - eta,
                       CV.row(cage.P(p, 2)).transpose() - eta};
      double add[3];
      green_triangle_terms(v, cage.tri_normal[p], psi[col], add);
      for (int j = 0; j < 3; ++j) phi[cage.P(p, j)] += add[j];
    } else {
      V3 c[4];
      for (int k = 0; k < 4; ++k) c[k] = CV.row(cage.P(p, k)).transpose() - eta;
      double out[8];
      quad_terms(c, rules, o, out);
      for (int k = 0; k < 4; ++k) {
        phi[cage.P(p, k)] += out[k];
        psi[col + k] = out[4 + k];
      }
    }
  }
  double sum = 0.0;
  for (int i = 0; i < CV.rows(); ++i) sum += phi[i];
  return sum;
}

// The continuous extension across the face closest to eta (green.cpp's, with
// a quad's frame at the foot (u*, v*) of eta on the patch): the raw
// coordinates represent chi eta, and eta = P* + a P_u + b P_v + g N with
// P* + a P_u + b P_v = sum_k (B_k + a dB_k/du + b dB_k/dv) c_k and
// g N = g sum_k B_k N_k, all at (u*, v*); (1 - chi) times that is added.
void extend_outside(const V3& eta, double chi, const MatrixX3d& CV, const TriQuadCage& cage,
                    double* phi, double* psi) {
  const double c = 1.0 - chi;
  if (std::abs(c) <= 1e-12) return;
  const int p = cage.fan_polygon[closest_triangle(CV, cage.fan, eta)];
  const int col = cage.column[p];
  if (cage.P(p, 3) < 0) {
    const V3 v1 = CV.row(cage.P(p, 0)), v2 = CV.row(cage.P(p, 1)), v3 = CV.row(cage.P(p, 2));
    const V3 e1 = v2 - v1, e2 = v3 - v1, r = eta - v1;
    const double a = e1.dot(e1), b = e1.dot(e2), d = e2.dot(e2), s = r.dot(e1), q = r.dot(e2);
    const double det = a * d - b * b;
    if (!(det > 0.0)) return;
    const double beta1 = (d * s - b * q) / det, beta2 = (a * q - b * s) / det;
    phi[cage.P(p, 0)] += c * (1.0 - beta1 - beta2);
    phi[cage.P(p, 1)] += c * beta1;
    phi[cage.P(p, 2)] += c * beta2;
    psi[col] += c * r.dot(cage.tri_normal[p]);
    return;
  }
  V3 q[4];
  for (int k = 0; k < 4; ++k) q[k] = CV.row(cage.P(p, k));
  const Eigen::Vector2d st = quad::invert_bilinear(q, eta);
  const double u = st[0], v = st[1];
  const V3 foot = quad::bilinear_point(q, u, v);
  const V3 pu = (1 - v) * (q[1] - q[0]) + v * (q[2] - q[3]);
  const V3 pv = (1 - u) * (q[3] - q[0]) + u * (q[2] - q[1]);
  Eigen::Matrix3d M;
  M.col(0) = pu, M.col(1) = pv, M.col(2) = pu.cross(pv);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  if (!lu.isInvertible()) return;
  const V3 abg = lu.solve(eta - foot);
  const Eigen::Vector4d B = quad::bilinear_weights(u, v);
  const Eigen::Vector4d Bu(-(1 - v), 1 - v, v, -v), Bv(-(1 - u), -u, u, 1 - u);
  for (int k = 0; k < 4; ++k) {
    phi[cage.P(p, k)] += c * (B[k] + abg[0] * Bu[k] + abg[1] * Bv[k]);
    psi[col + k] += c * abg[2] * B[k];
  }
}

// Runs qgc_point and extend_outside over the rows of X in parallel and hands
// each row to store(v, phi, psi, chi) (from worker threads, once per row).
template <class Store>
void qgc_rows(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX4i& CP, const QgcOptions& o,
              int threads, Progress& progress, Store&& store) {
  if (o.gauss < 1 || o.gauss > 64 || o.max_depth < 0 || o.max_depth > 60 || !(o.ratio >= 1.0))
    throw InvalidInput("quad Green coordinates need 1..64 Gauss points, a depth of 0..60 and a ratio >= 1.");
  const TriQuadCage cage = make_cage(CV, CP);
  const Rules rules(o.gauss);
  const int nx = static_cast<int>(X.rows()), nc = static_cast<int>(CV.rows());
  std::atomic<int> done{0};
  const int chunk = 32;
  const int nchunks = (nx + chunk - 1) / chunk;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    std::vector<double> phi(nc), psi(cage.columns);
#pragma omp for schedule(dynamic, 1)
    for (int ch = 0; ch < nchunks; ++ch) {
      if (progress.cancelled()) continue;
      for (int v = ch * chunk; v < std::min(nx, (ch + 1) * chunk); ++v) {
        const V3 eta = X.row(v).transpose();
        const double chi = qgc_point(eta, CV, cage, rules, o, phi.data(), psi.data());
        extend_outside(eta, chi, CV, cage, phi.data(), psi.data());
        store(v, phi.data(), psi.data(), chi);
      }
      progress.set(static_cast<double>(done.fetch_add(1, std::memory_order_relaxed) + 1) / nchunks);
    }
  }
  progress.check();
}

class QgcDeformer final : public Deformer {
 public:
  std::string_view name() const override { return "qgc"; }
  std::string_view label() const override { return "Quad Green (QGC)"; }
  bool handles_quads() const override { return true; }
  std::string_view outside_behaviour() const override {
    return "quad Green coordinates are extended continuously across the cage face each lies beyond "
           "(as Lipman et al. 2008 for triangles), so they follow it and similarities are still "
           "reproduced";
  }
  MatrixX3d normal_terms(const Binding& b, const Control& posed) const override {
    const MatrixX4i P = cage_polygons(b.rest);
    return qgc_scaled_normals(b.rest.points, posed.points, P) -
           qgc_scaled_normals(b.rest.points, b.rest.points, P);
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions& options,
                  Progress& progress) const override {
    if (rest.is_lattice() || rest.num_faces() == 0)
      throw InvalidInput("the qgc method needs a closed cage of triangles and quads, not an FFD "
                         "lattice; use --method ffd for lattices.");
    // Without quads the coordinates are triangle Green coordinates (same
    // columns, same scaled normals): Green's vectorised closed forms give
    // them to rounding, several times faster than the quadrature path.
    if (rest.num_quads() == 0) return find_deformer("green")->bind(mesh, rest, options, progress);
    const MatrixX4i P = cage_polygons(rest);
    const int nv = mesh.num_vertices(), nc = rest.num_points(), nn = qgc_normal_count(P);
    require_memory(4.0 * nv * (static_cast<double>(nc) + nn),
                   "quad Green coordinates for " + std::to_string(nv) + " vertices and a cage of " +
                       std::to_string(nc) + " vertices and " + std::to_string(P.rows()) + " faces",
                   "use a coarser cage or a decimated mesh");
    Binding b;
    FloatRowStore rows(b, nv, nc, nn);
    progress.set_stage("computing quad Green coordinates");
    qgc_rows(mesh.V, rest.points, P, QgcOptions{}, options.threads, progress,
             [&](int v, const double* phi, const double* psi, double chi) {
               rows.store(v, phi, psi, chi < 0.5);
             });
    b.outside = rows.outside_count();
    return b;
  }
};

}  // namespace

int qgc_normal_count(const MatrixX4i& CP) {
  int n = 0;
  for (int p = 0; p < CP.rows(); ++p) n += CP(p, 3) >= 0 ? 4 : 1;
  return n;
}

QuadGreenCoordinates quad_green_coordinates(const MatrixX3d& X, const MatrixX3d& CV,
                                            const MatrixX4i& CP, Progress& progress,
                                            const QgcOptions& options, int threads) {
  QuadGreenCoordinates gc;
  const int nn = qgc_normal_count(CP);
  gc.phi.setZero(X.rows(), CV.rows());
  gc.psi.setZero(X.rows(), nn);
  gc.outside.assign(X.rows(), 0);
  qgc_rows(X, CV, CP, options, threads, progress,
           [&](int v, const double* phi, const double* psi, double chi) {
             gc.outside[v] = chi < 0.5;
             gc.phi.row(v) = Eigen::Map<const Eigen::RowVectorXd>(phi, CV.rows());
             gc.psi.row(v) = Eigen::Map<const Eigen::RowVectorXd>(psi, nn);
           });
  return gc;
}

MatrixX3d qgc_scaled_normals(const MatrixX3d& rest, const MatrixX3d& posed, const MatrixX4i& CP) {
  // Every normal is Lipman's s n' of a triangle: the face itself, or a
  // quad's corner triangle (c_k, c_{k+1}, c_{k-1}) scaled by its rest |N_k|.
  std::vector<Eigen::RowVector3i> tris;
  std::vector<double> scale;
  for (int p = 0; p < CP.rows(); ++p) {
    if (CP(p, 3) < 0) {
      tris.emplace_back(CP(p, 0), CP(p, 1), CP(p, 2));
      scale.push_back(1.0);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      const int a = CP(p, k), n = CP(p, (k + 1) % 4), pr = CP(p, (k + 3) % 4);
      tris.emplace_back(a, n, pr);
      scale.push_back((rest.row(n) - rest.row(a)).cross(rest.row(pr) - rest.row(a)).norm());
    }
  }
  MatrixX3i F(static_cast<int>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) F.row(static_cast<int>(i)) = tris[i];
  MatrixX3d N = green_scaled_normals(rest, posed, F);
  for (int i = 0; i < N.rows(); ++i) N.row(i) *= scale[i];
  return N;
}

MatrixX3d qgc_deform(const QuadGreenCoordinates& gc, const MatrixX3d& X, const MatrixX3d& rest,
                     const MatrixX3d& posed, const MatrixX4i& CP) {
  const MatrixX3d dN = qgc_scaled_normals(rest, posed, CP) - qgc_scaled_normals(rest, rest, CP);
  return green_displace(gc.phi, gc.psi, X, posed - rest, dN);
}

std::unique_ptr<Deformer> make_qgc_deformer();
std::unique_ptr<Deformer> make_qgc_deformer() { return std::make_unique<QgcDeformer>(); }

}  // namespace cd
