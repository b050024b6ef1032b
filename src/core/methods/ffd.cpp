#include "core/methods/ffd.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "core/huge_pages.hpp"
#include "core/lattice.hpp"

namespace cd {

namespace {

constexpr int kMaxCells1d = kMaxLatticeCells + 1;  // 1-D weights per axis, at most

// Local lattice coordinates of x in [0,1]^3; returns false when outside.
bool local_coords(const LatticeSpec& spec, const Eigen::Vector3d& x, Eigen::Vector3d& t) {
  constexpr double kTol = 1e-9;
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    t[a] = (x[a] - spec.origin[a]) / spec.extent[a];
    if (!(t[a] >= -kTol && t[a] <= 1.0 + kTol)) inside = false;
    t[a] = std::clamp(t[a], 0.0, 1.0);
  }
  return inside;
}

// Tensor-product weights of one point; returns the count written.
int point_weights(const LatticeSpec& spec, FfdBasis basis, const Eigen::Vector3d& t, int* col,
                  double* val) {
  int idx[3][kMaxCells1d], n[3];
  double w[3][kMaxCells1d];
  for (int a = 0; a < 3; ++a) n[a] = ffd_basis_1d(basis, spec.dims[a], t[a], idx[a], w[a]);
  int c = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j) {
      const double wjk = w[1][j] * w[2][k];
      for (int i = 0; i < n[0]; ++i) {
        col[c] = spec.index(idx[0][i], idx[1][j], idx[2][k]);
        val[c++] = w[0][i] * wjk;
      }
    }
  return c;
}

class FfdDeformer final : public Deformer {
 public:
  std::string_view name() const override { return "ffd"; }
  std::string_view label() const override { return "Free-form (lattice)"; }
  bool needs_lattice() const override { return true; }
  std::string_view outside_behaviour() const override {
    return "FFD moves only what lies inside the lattice's box, so they stay where they are";
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions& options,
                  Progress& progress) const override {
    if (!rest.is_lattice())
      throw InvalidInput("the ffd method needs an FFD lattice as control, not a cage; write one "
                         "with `cagedeform lattice --mesh M --dims 4x4x4 -o L.obj`.");
    const FfdBasis basis = parse_ffd_basis(options.basis);
    const LatticeSpec& spec = *rest.lattice;
    const int nv = mesh.num_vertices();
    const int nc = spec.num_points();
    if (rest.num_points() != nc)
      throw InvalidInput("the lattice has " + std::to_string(rest.num_points()) +
                         " points but its dimensions need " + std::to_string(nc) + ".");
    Binding b;
    progress.set_stage("computing FFD weights");
    progress.set(0.0);
    // Stored per axis (SeparableWeights): the d+1 Bernstein weights of each
    // axis, or the <= 4 B-spline weights from the row's first index on.
    SeparableWeights& sw = b.separable;
    for (int a = 0; a < 3; ++a) {
      sw.points[a] = spec.dims[a] + 1;
      sw.support[a] = basis == FfdBasis::Bernstein ? sw.points[a] : std::min(4, sw.points[a]);
    }
    const int stride = sw.stride();
    sw.base.resize(3 * static_cast<size_t>(nv));
    sw.w.resize(static_cast<size_t>(nv) * stride);
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    const int chunk = 4096;
    const int nchunks = (nv + chunk - 1) / chunk;
    std::vector<char> inside(nv);  // the point lies in the lattice's box
    std::atomic<int> done{0};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int ch = 0; ch < nchunks; ++ch) {
      if (progress.cancelled()) continue;
      for (int v = ch * chunk; v < std::min(nv, (ch + 1) * chunk); ++v) {
        Eigen::Vector3d t;
        inside[v] = local_coords(spec, mesh.V.row(v).transpose(), t);
        int* base = sw.base.data() + 3 * static_cast<std::ptrdiff_t>(v);
        float* out = sw.w.data() + static_cast<std::ptrdiff_t>(v) * stride;
        std::fill(out, out + stride, 0.f);
        if (!inside[v]) {
          base[0] = base[1] = base[2] = -1;
          continue;
        }
        for (int a = 0; a < 3; ++a) {
          int idx[kMaxCells1d];
          double w[kMaxCells1d];
          const int n = ffd_basis_1d(basis, spec.dims[a], t[a], idx, w);
          base[a] = std::min(idx[0], sw.points[a] - sw.support[a]);
          for (int q = 0; q < n; ++q) out[idx[q] - base[a]] = static_cast<float>(w[q]);
          out += sw.support[a];
        }
      }
      progress.set(0.95 * done.fetch_add(1, std::memory_order_relaxed) / nchunks);
    }
    progress.check();
    b.outside = static_cast<int>(std::count(inside.begin(), inside.end(), 0));
    progress.set(1.0);
    return b;
  }
};

}  // namespace

FfdBasis parse_ffd_basis(const std::string& name) {
  if (name == "bernstein") return FfdBasis::Bernstein;
  if (name == "bspline") return FfdBasis::BSpline;
  throw InvalidInput("--basis '" + name + "' is not an FFD basis; use bernstein or bspline.");
}

int ffd_basis_1d(FfdBasis basis, int d, double t, int* idx, double* w) {
  if (basis == FfdBasis::Bernstein) {
    // Bernstein polynomials b_i^d(t) = C(d,i) t^i (1-t)^(d-i) by the
    // de Casteljau-like recurrence b^{k}_i = (1-t) b^{k-1}_i + t b^{k-1}_{i-1}.
    for (int i = 0; i <= d; ++i) w[i] = 0.0;
    w[0] = 1.0;
    for (int k = 1; k <= d; ++k)
      for (int i = k; i >= 0; --i) w[i] = (1.0 - t) * w[i] + (i > 0 ? t * w[i - 1] : 0.0);
    for (int i = 0; i <= d; ++i) idx[i] = i;
    return d + 1;
  }
  // Uniform cubic B-spline over knots at the lattice points: the point lies in
  // cell c at fraction u and depends on points c-1 .. c+2.
  const double x = t * d;
  const int c = std::clamp(static_cast<int>(std::floor(x)), 0, d - 1);
  const double u = x - c, u2 = u * u, u3 = u2 * u;
  const double b[4] = {(1 - u) * (1 - u) * (1 - u) / 6.0, (3 * u3 - 6 * u2 + 4) / 6.0,
                       (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0, u3 / 6.0};
  // Fold the phantom points -1 and d+1 (linear extrapolation) onto the lattice.
  const int lo = std::max(0, c - 1), hi = std::min(d, c + 2);
  const int n = hi - lo + 1;
  for (int q = 0; q < n; ++q) {
    idx[q] = lo + q;
    w[q] = 0.0;
  }
  auto add = [&](int i, double v) { w[i - lo] += v; };
  for (int k = 0; k < 4; ++k) {
    const int i = c - 1 + k;
    if (i < 0) {
      add(0, 2 * b[k]);
      add(1, -b[k]);
    } else if (i > d) {
      add(d, 2 * b[k]);
      add(d - 1, -b[k]);
    } else {
      add(i, b[k]);
    }
  }
  return n;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> ffd_weights(const MatrixX3d& X,
                                                         const LatticeSpec& spec, FfdBasis basis,
                                                         std::vector<char>* outside) {
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<int> col(static_cast<size_t>(spec.num_points()));
  std::vector<double> val(static_cast<size_t>(spec.num_points()));
  if (outside) outside->assign(X.rows(), 0);
  for (int v = 0; v < X.rows(); ++v) {
    Eigen::Vector3d t;
    if (!local_coords(spec, X.row(v).transpose(), t)) {
      if (outside) (*outside)[v] = 1;
      continue;
    }
    const int n = point_weights(spec, basis, t, col.data(), val.data());
    for (int q = 0; q < n; ++q) trip.emplace_back(v, col[q], val[q]);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> W(X.rows(), spec.num_points());
  W.setFromTriplets(trip.begin(), trip.end());
  return W;
}

std::unique_ptr<Deformer> make_ffd_deformer();
std::unique_ptr<Deformer> make_ffd_deformer() { return std::make_unique<FfdDeformer>(); }

}  // namespace cd
