#include "core/methods/mvc.hpp"

#include <omp.h>

#include <Eigen/Geometry>

#include <atomic>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/weight_storage.hpp"
#include "core/memory_budget.hpp"

#include "core/methods/corner_sums.hpp"
#include "core/methods/libmvec.hpp"  // the SIMD variants of log and atan2

namespace cd {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_inputs(const MatrixX3d& CV, const MatrixX3i& CF) {
  if (CV.rows() < 4 || CF.rows() < 4)
    throw InvalidInput("the cage needs at least 4 vertices and 4 triangles to enclose a volume.");
  if (CF.minCoeff() < 0 || CF.maxCoeff() >= CV.rows())
    throw InvalidInput("the cage has a face index out of range.");
}

// The plain pseudocode for one point x: weights into w (size #C), summing to 1.
void mvc_point_reference(const Eigen::Vector3d& x, const MatrixX3d& CV, const MatrixX3i& CF,
                         double eps_d, double* w) {
  const int nc = static_cast<int>(CV.rows());
  std::vector<double> d(nc);
  std::vector<Eigen::Vector3d> u(nc);
  for (int j = 0; j < nc; ++j) w[j] = 0.0;
  for (int j = 0; j < nc; ++j) {
    d[j] = (CV.row(j).transpose() - x).norm();
    if (d[j] < eps_d) {
      w[j] = 1.0;
      return;
    }
    u[j] = (CV.row(j).transpose() - x) / d[j];
  }
  double total = 0.0;
  for (int t = 0; t < CF.rows(); ++t) {
    const int vi[3] = {CF(t, 0), CF(t, 1), CF(t, 2)};
    double theta[3], l[3];
    for (int i = 0; i < 3; ++i) {
      l[i] = (u[vi[(i + 1) % 3]] - u[vi[(i + 2) % 3]]).norm();
      theta[i] = 2.0 * std::asin(std::min(1.0, l[i] / 2.0));
    }
    const double h = (theta[0] + theta[1] + theta[2]) / 2.0;
    if (kPi - h < kMvcEpsilon) {
      // x lies on t: 2D barycentric coordinates.
      for (int j = 0; j < nc; ++j) w[j] = 0.0;
      double sum = 0.0, b[3];
      for (int i = 0; i < 3; ++i) {
        b[i] = std::sin(theta[i]) * d[vi[(i + 2) % 3]] * d[vi[(i + 1) % 3]];
        sum += b[i];
      }
      for (int i = 0; i < 3; ++i) w[vi[i]] += b[i] / sum;
      return;
    }
    const double det = u[vi[0]].dot(u[vi[1]].cross(u[vi[2]]));
    const double sign = det < 0 ? -1.0 : 1.0;
    double c[3], s[3];
    bool coplanar = false;
    for (int i = 0; i < 3; ++i) {
      c[i] = 2.0 * std::sin(h) * std::sin(h - theta[i]) /
                 (std::sin(theta[(i + 1) % 3]) * std::sin(theta[(i + 2) % 3])) -
             1.0;
      s[i] = sign * std::sqrt(std::max(0.0, 1.0 - c[i] * c[i]));
      if (std::abs(s[i]) <= kMvcEpsilon) coplanar = true;
    }
    if (coplanar) continue;  // x outside t on the same plane: t contributes nothing
    for (int i = 0; i < 3; ++i) {
      const int ip = (i + 1) % 3, im = (i + 2) % 3;
      const double wi = (theta[i] - c[ip] * theta[im] - c[im] * theta[ip]) /
                        (d[vi[i]] * std::sin(theta[ip]) * s[im]);
      w[vi[i]] += wi;
      total += wi;
    }
  }
  for (int j = 0; j < nc; ++j) w[j] /= total;
}

// Branch-free helper that vectorises (std::fmax does not, for its NaN
// semantics).
inline double max3(double a, double b, double c) {
  const double m = a > b ? a : b;
  return m > c ? m : c;
}

// atan2(y, x) to within 3e-8 rad, branch-free so a SIMD loop keeps it in
// registers: the octant reduction to a = min/max in [0, 1], then Abramowitz
// and Stegun 4.4.49's polynomial for atan a (|error| <= 2e-8). For sums
// whose error may grow with the number of terms as long as it stays far
// below π: the winding number.
inline double atan2_coarse(double y, double x) {
  const double ay = y < 0 ? -y : y, ax = x < 0 ? -x : x;
  const double mx = ay > ax ? ay : ax, mn = ay > ax ? ax : ay;
  const double a = mn / (mx > 0 ? mx : 1.0);
  const double s = a * a;
  double r = -0.0040540580;
  r = r * s + 0.0218612288;
  r = r * s - 0.0559098861;
  r = r * s + 0.0964200441;
  r = r * s - 0.1390853351;
  r = r * s + 0.1994653599;
  r = r * s - 0.3332985605;
  r = (r * s + 0.9999993329) * a;
  r = ay > ax ? 0.5 * kPi - r : r;
  r = x < 0 ? kPi - r : r;
  return y < 0 ? -r : r;
}

// Per-thread scratch for the vectorised evaluation.
struct Scratch {
  std::vector<double> ux, uy, uz, d, id;      // per cage vertex (id = 1 / d)
  std::vector<double> wc;                     // per triangle corner, numbered as in TriangleLanes
  std::vector<int> onface;                    // per triangle
  std::vector<double> g;                      // per triangle: the 12 gathered inputs, SoA
  // np: the padded triangle count; the padding lanes are set once to three
  // equal unit vectors, which the triangle loop skips as coplanar.
  Scratch(int nc, int nt, int np)
      : ux(nc), uy(nc), uz(nc), d(nc), id(nc), wc(3 * size_t(np)), onface(np), g(12 * size_t(np)) {
    for (int k = 0; k < 12; ++k) {  // a, b, c = (1, 0, 0); 1/d = 1
      const double value = (k == 0 || k == 3 || k == 6 || k >= 9) ? 1.0 : 0.0;
      for (int t = nt; t < np; ++t) g[size_t(k) * np + t] = value;
    }
  }
};

// The same pseudocode, rewritten for SIMD over triangles with exact forms
// that stay accurate for every point off the cage (inside, outside, on the
// lines of cage edges, 1e-12 from faces and edges):
//   sin θ_i = |u_{i+1} × u_{i-1}|, cos θ_i = u_{i+1}·u_{i-1},
//   θ_i = atan2(sin θ_i, cos θ_i)           (no asin of a chord: exact near 0 and π),
//   c_i = (cos θ_i - cos θ_{i+1} cos θ_{i-1}) / (sin θ_{i+1} sin θ_{i-1})
//       (spherical law of cosines, equal to Ju's 2 sin h sin(h-θ_i)/(...) - 1),
//   s_i = det[u0,u1,u2] / (sin θ_{i+1} sin θ_{i-1})
//       (equal to sign(det) sqrt(1 - c_i²), and exact near the plane),
// so w_i = (θ_i - c_{i+1} θ_{i-1} - c_{i-1} θ_{i+1}) sin θ_i / (d_i det).
// Skipped triangles (coplanar with x, or x on them) are selected away, never
// multiplied by a zero mask, so a 0/0 of a degenerate triangle cannot leak.
// Also accumulates the triangle's signed solid angle
// Ω = 2 atan2(det, 1 + cos θ_0 + cos θ_1 + cos θ_2) (van Oosterom and
// Strackee 1983): |Σ Ω| / 4π is the winding number, 1 inside and 0 outside.
// Returns whether x is outside the cage (on the cage counts as inside).
bool mvc_point_fast(const Eigen::Vector3d& x, const TriangleLanes& cage, double eps_d, Scratch& s,
                    double* w) {
  const int nc = static_cast<int>(cage.cx.size()), nt = static_cast<int>(cage.f0.size()), np = cage.np;
  const int *f0 = cage.f0.data(), *f1 = cage.f1.data(), *f2 = cage.f2.data();
  const double *cx = cage.cx.data(), *cy = cage.cy.data(), *cz = cage.cz.data();
  double* ux = s.ux.data();
  double* uy = s.uy.data();
  double* uz = s.uz.data();
  double* d = s.d.data();
  double* id = s.id.data();
  const double x0 = x[0], x1 = x[1], x2 = x[2];
  int near_vertex = 0;
#pragma omp simd reduction(| : near_vertex)
  for (int j = 0; j < nc; ++j) {
    const double dx = cx[j] - x0, dy = cy[j] - x1, dz = cz[j] - x2;
    const double dj = std::sqrt(dx * dx + dy * dy + dz * dz);
    near_vertex |= dj < eps_d;
    d[j] = dj;
    const double inv = 1.0 / (dj > 0 ? dj : 1.0);
    id[j] = inv;
    ux[j] = dx * inv;
    uy[j] = dy * inv;
    uz[j] = dz * inv;
  }
  if (near_vertex) {
    int j = 0;
    while (!(d[j] < eps_d)) ++j;
    for (int k = 0; k < nc; ++k) w[k] = 0.0;
    w[j] = 1.0;
    return false;
  }
  double* w0 = s.wc.data();
  double* w1 = w0 + np;
  double* w2 = w1 + np;
  int* onface = s.onface.data();
  // Gather the triangles' unit vectors and distances into contiguous arrays
  // first (hardware gathers are slow or disabled on some CPUs), so the main
  // loop is pure unit-stride SIMD.
  double* gax = s.g.data();
  double *gay = gax + np, *gaz = gay + np, *gbx = gaz + np, *gby = gbx + np, *gbz = gby + np;
  double *gcx = gbz + np, *gcy = gcx + np, *gcz = gcy + np, *gda = gcz + np, *gdb = gda + np,
         *gdc = gdb + np;
  for (int t = 0; t < nt; ++t) {
    const int a = f0[t], b = f1[t], c = f2[t];
    gax[t] = ux[a], gay[t] = uy[a], gaz[t] = uz[a], gda[t] = id[a];
    gbx[t] = ux[b], gby[t] = uy[b], gbz[t] = uz[b], gdb[t] = id[b];
    gcx[t] = ux[c], gcy[t] = uy[c], gcz[t] = uz[c], gdc[t] = id[c];
  }
  int any_onface = 0;
  double solid = 0.0;
#pragma omp simd reduction(| : any_onface) reduction(+ : solid)
  for (int t = 0; t < np; ++t) {
    const double ax = gax[t], ay = gay[t], az = gaz[t];
    const double bx = gbx[t], by = gby[t], bz = gbz[t];
    const double cx = gcx[t], cy = gcy[t], cz = gcz[t];
    // Cross products of the pairs: edge i is (u_{i+1}, u_{i-1}).
    const double x0 = by * cz - bz * cy, y0 = bz * cx - bx * cz, z0 = bx * cy - by * cx;
    const double x1 = cy * az - cz * ay, y1 = cz * ax - cx * az, z1 = cx * ay - cy * ax;
    const double x2 = ay * bz - az * by, y2 = az * bx - ax * bz, z2 = ax * by - ay * bx;
    const double s0 = std::sqrt(x0 * x0 + y0 * y0 + z0 * z0);
    const double s1 = std::sqrt(x1 * x1 + y1 * y1 + z1 * z1);
    const double s2 = std::sqrt(x2 * x2 + y2 * y2 + z2 * z2);
    const double k0 = bx * cx + by * cy + bz * cz;
    const double k1 = cx * ax + cy * ay + cz * az;
    const double k2 = ax * bx + ay * by + az * bz;
    const double t0 = atan2(s0, k0), t1 = atan2(s1, k1), t2 = atan2(s2, k2);
    const double h = 0.5 * (t0 + t1 + t2);
    const double det = ax * x0 + ay * y0 + az * z0;
    solid += 2.0 * atan2_coarse(det, 1.0 + k0 + k1 + k2);
    // |s_i| <= eps for some i, i.e. |det| <= eps * max_i(sin θ_{i+1} sin θ_{i-1}):
    // x outside t on its plane (or on the line of one of its edges).
    const double adet = (det < 0 ? -det : det);
    const double s12 = s1 * s2, s20 = s2 * s0, s01 = s0 * s1;
    const double pmax = max3(s12, s20, s01);
    const int coplanar = adet <= kMvcEpsilon * pmax;
    const int on = kPi - h < kMvcEpsilon;
    any_onface |= on;
    onface[t] = on;
    const int skip = on | coplanar;
    // One division for the five reciprocals: with q = 1 / (s0 s1 s2 det),
    // 1 / (s_{i+1} s_{i-1}) = s_i det q and s_i / det = s_i² s_{i+1} s_{i-1} q.
    const double q = 1.0 / (skip ? 1.0 : s0 * s12 * det);
    const double qd = q * det;
    const double c0 = (k0 - k1 * k2) * (s0 * qd);
    const double c1 = (k1 - k2 * k0) * (s1 * qd);
    const double c2 = (k2 - k0 * k1) * (s2 * qd);
    const double g = s0 * s12 * q;  // 1 / det
    const double e0 = (t0 - c1 * t2 - c2 * t1) * s0 * g * gda[t];
    const double e1 = (t1 - c2 * t0 - c0 * t2) * s1 * g * gdb[t];
    const double e2 = (t2 - c0 * t1 - c1 * t0) * s2 * g * gdc[t];
    w0[t] = skip ? 0.0 : e0;
    w1[t] = skip ? 0.0 : e1;
    w2[t] = skip ? 0.0 : e2;
  }
  if (any_onface) {
    // x on a face (or within kMvcEpsilon of one, in angle): its planar
    // barycentric coordinates, twice the areas of the sub-triangles; on an
    // edge the third vanishes and this is the 1-D rule along the edge.
    for (int k = 0; k < nc; ++k) w[k] = 0.0;
    for (int t = 0; t < nt; ++t) {
      if (!onface[t]) continue;
      const int vi[3] = {f0[t], f1[t], f2[t]};
      double b[3], sum = 0.0;
      for (int i = 0; i < 3; ++i) {
        const int p = vi[(i + 1) % 3], q = vi[(i + 2) % 3];
        const Eigen::Vector3d up(ux[p], uy[p], uz[p]), uq(ux[q], uy[q], uz[q]);
        b[i] = up.cross(uq).norm() * d[p] * d[q];
        sum += b[i];
      }
      for (int i = 0; i < 3; ++i) w[vi[i]] += b[i] / sum;
      return false;
    }
  }
  const double total = cage.corners.sum(w0, w);
  const double inv_total = 1.0 / total;
#pragma omp simd
  for (int j = 0; j < nc; ++j) w[j] *= inv_total;
  return std::abs(solid) < 2.0 * kPi;
}

}  // namespace

MatrixXdR mean_value_coordinates_reference(const MatrixX3d& X, const MatrixX3d& CV,
                                           const MatrixX3i& CF) {
  check_inputs(CV, CF);
  const double eps_d = kMvcEpsilon * bounding_box(CV).diagonal();
  MatrixXdR W(X.rows(), CV.rows());
  for (int i = 0; i < X.rows(); ++i) mvc_point_reference(X.row(i).transpose(), CV, CF, eps_d, W.row(i).data());
  return W;
}

namespace {

// MVC of every row of X, row i written by the thread that computes it as
// write(i, w) (w: #C doubles, summing to 1); outside flags into outside.
template <class Write>
void mvc_rows(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF, Progress& progress,
              std::vector<char>* outside, Write&& write) {
  check_inputs(CV, CF);
  const double eps_d = kMvcEpsilon * bounding_box(CV).diagonal();
  const int n = static_cast<int>(X.rows());
  const int nc = static_cast<int>(CV.rows());
  const int nt = static_cast<int>(CF.rows());
  const TriangleLanes cage(CV, CF);
  if (outside) outside->assign(n, 0);
  std::atomic<int> done{0};
  constexpr int kChunk = 64;
#pragma omp parallel
  {
    Scratch scratch(nc, nt, cage.np);
    std::vector<double> row(nc);
#pragma omp for schedule(dynamic, 1)
    for (int c0 = 0; c0 < n; c0 += kChunk) {
      if (progress.cancelled()) continue;
      const int c1 = std::min(n, c0 + kChunk);
      for (int i = c0; i < c1; ++i) {
        const bool out = mvc_point_fast(X.row(i).transpose(), cage, eps_d, scratch, row.data());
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

MatrixXdR mean_value_coordinates(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                                 Progress& progress, std::vector<char>* outside) {
  MatrixXdR W(X.rows(), CV.rows());
  const int nc = static_cast<int>(CV.rows());
  mvc_rows(X, CV, CF, progress, outside, [&](int i, const double* w) {
    std::copy(w, w + nc, W.row(i).data());
  });
  return W;
}

namespace {

class MvcDeformer final : public Deformer {
 public:
  std::string_view name() const override { return "mvc"; }
  std::string_view label() const override { return "Mean value (MVC)"; }
  std::string_view outside_behaviour() const override {
    return "mean value coordinates extend smoothly outside the cage and reproduce affine maps "
           "there, so they follow it";
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions&,
                  Progress& progress) const override {
    if (rest.is_lattice() || rest.num_faces() == 0)
      throw InvalidInput("mean value coordinates need a closed triangle cage, not a lattice.");
    progress.set_stage("mean value coordinates");
    require_dense_weights(mesh.num_vertices(), rest.num_points(), "mean value coordinates",
                          "use a coarser cage or a decimated mesh");
    const int nc = rest.num_points();
    Binding b;
    // Written once, in float, by the thread that computes each row.
    b.dense = take_weight_matrix(mesh.num_vertices(), nc);
    std::vector<char> outside;
    mvc_rows(mesh.V, rest.points, rest.faces, progress, &outside, [&](int i, const double* w) {
      float* r = b.dense.data() + static_cast<std::ptrdiff_t>(i) * nc;
      for (int j = 0; j < nc; ++j) r[j] = static_cast<float>(w[j]);
    });
    for (char o : outside) b.outside += o;
    return b;
  }
};

}  // namespace

std::unique_ptr<Deformer> make_mvc_deformer() { return std::make_unique<MvcDeformer>(); }

}  // namespace cd
