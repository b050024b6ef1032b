#include "core/deformer.hpp"

#include <omp.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/StdVector>
#include <chrono>

#include "core/errors.hpp"
#include "core/huge_pages.hpp"
#include "core/memory_budget.hpp"

namespace cd {

// Factories, one per method file under methods/.
std::unique_ptr<Deformer> make_mvc_deformer();
// REGISTRY-DECLARATIONS (one line per method; keep this marker)
std::unique_ptr<Deformer> make_qmvc_deformer();
std::unique_ptr<Deformer> make_qgc_deformer();
std::unique_ptr<Deformer> make_wachspress_deformer();
std::unique_ptr<Deformer> make_biharmonic_deformer();
std::unique_ptr<Deformer> make_biharmonic_exact_deformer();
std::unique_ptr<Deformer> make_ffd_deformer();
std::unique_ptr<Deformer> make_green_deformer();
std::unique_ptr<Deformer> make_harmonic_deformer();

const std::vector<const Deformer*>& all_deformers() {
  static const std::vector<std::unique_ptr<Deformer>> owned = [] {
    std::vector<std::unique_ptr<Deformer>> v;
    v.push_back(make_mvc_deformer());
    // REGISTRY-ENTRIES (one line per method; keep this marker)
    v.push_back(make_wachspress_deformer());
    v.push_back(make_biharmonic_deformer());
    v.push_back(make_biharmonic_exact_deformer());
    v.push_back(make_ffd_deformer());
    v.push_back(make_harmonic_deformer());
    v.push_back(make_green_deformer());
    v.push_back(make_qmvc_deformer());
    v.push_back(make_qgc_deformer());
    return v;
  }();
  static const std::vector<const Deformer*> view = [] {
    std::vector<const Deformer*> v;
    for (const auto& d : owned) v.push_back(d.get());
    return v;
  }();
  return view;
}

const Deformer* find_deformer(std::string_view name) {
  for (const Deformer* d : all_deformers())
    if (d->name() == name) return d;
  return nullptr;
}

namespace {

// f(v, column, weight) for every stored weight of row v of separable weights.
template <class F>
void for_separable_row(const SeparableWeights& s, int v, F&& f) {
  const int* b = s.base.data() + 3 * static_cast<std::ptrdiff_t>(v);
  if (b[0] < 0) return;
  const float* wx = s.w.data() + static_cast<std::ptrdiff_t>(v) * s.stride();
  const float* wy = wx + s.support[0];
  const float* wz = wy + s.support[1];
  for (int k = 0; k < s.support[2]; ++k)
    for (int j = 0; j < s.support[1]; ++j) {
      const int row = b[0] + s.points[0] * ((b[1] + j) + s.points[1] * (b[2] + k));
      const float wjk = wy[j] * wz[k];
      for (int i = 0; i < s.support[0]; ++i) f(v, row + i, wx[i] * wjk);
    }
}

}  // namespace

MatrixXdR Binding::weights() const {
  // The whole #V by #C matrix in double, and the float copy an export makes:
  // FFD's per-axis weights of a fine lattice expand far beyond what they take.
  require_memory(12.0 * num_vertices * num_controls,
                 "the weight matrix of " + std::to_string(num_vertices) + " vertices and " +
                     std::to_string(num_controls) + " control points",
                 "export the weights of a coarser lattice or cage");
  if (dense.size() > 0) return dense.cast<double>();
  MatrixXdR W = MatrixXdR::Zero(num_vertices, num_controls);
  for (int r = 0; r < sparse.outerSize(); ++r)
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(sparse, r); it; ++it)
      W(r, it.col()) = it.value();
  if (!separable.empty())
    for (int v = 0; v < num_vertices; ++v)
      for_separable_row(separable, v, [&](int r, int c, float w) { W(r, c) += w; });
  return W;
}

std::vector<float> Binding::weight_sums(const std::vector<int>& cols) const {
  std::vector<float> out(num_vertices, 0.0f);
  std::vector<char> chosen(num_controls, 0);
  std::vector<int> valid;  // cols within [0, #C), once each
  for (int c : cols)
    if (c >= 0 && c < num_controls && !chosen[c]) chosen[c] = 1, valid.push_back(c);
  if (dense.size() > 0) {
    for (int v = 0; v < num_vertices; ++v)
      for (int c : valid) out[v] += dense(v, c);
  }
  for (int r = 0; r < sparse.outerSize(); ++r)
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(sparse, r); it; ++it)
      if (chosen[it.col()]) out[r] += it.value();
  if (!separable.empty())
    for (int v = 0; v < num_vertices; ++v)
      for_separable_row(separable, v, [&](int r, int c, float w) {
        if (chosen[c]) out[r] += w;
      });
  return out;
}

namespace {

// Rows per task of the per-frame products: small enough that a task held by
// a descheduled worker costs the waiting caller little, large enough to
// amortise the scheduling (a 250-column float row is 1 KB).
constexpr int kRowsPerTask = 1024;

// Runs body(begin, end) over [0, n) rows: on the calling thread alone when
// the work is small, else as oneTBB tasks the caller helps run (work
// stealing: a frame never waits at a barrier for a thread the scheduler has
// not run, as an OpenMP static loop does).
template <class Body>
void for_rows(int n, double work, Body&& body) {
  if (work < 2e6 || n < 2 * kRowsPerTask) {
    body(0, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, n, kRowsPerTask),
                    [&](const tbb::blocked_range<int>& r) { body(r.begin(), r.end()); },
                    tbb::simple_partitioner());
}

// Where the per-frame kernel puts row v's displacement d: D itself (float),
// or the deformed position V_rest + d in double, or (V_rest - o) + d in
// float (formed in double, rounded once; o is the drawing origin, 0 for world
// positions). V_rest and the outputs are row-major #V by 3.
struct RowSink {
  const double* rest = nullptr;  // V_rest, or null to store d
  float* f = nullptr;            // float output, or null
  double* d = nullptr;           // double output (with rest), or null
  double o[3] = {0.0, 0.0, 0.0}; // origin subtracted from V_rest for the float output
  void operator()(std::ptrdiff_t v, float x, float y, float z) const {
    const std::ptrdiff_t i = 3 * v;
    if (!rest) {
      f[i] = x, f[i + 1] = y, f[i + 2] = z;
    } else if (d) {
      d[i] = rest[i] + x, d[i + 1] = rest[i + 1] + y, d[i + 2] = rest[i + 2] + z;
    } else {
      f[i] = static_cast<float>((rest[i] - o[0]) + x);
      f[i + 1] = static_cast<float>((rest[i + 1] - o[1]) + y);
      f[i + 2] = static_cast<float>((rest[i + 2] - o[2]) + z);
    }
  }
};

// A dense row-major matrix (#V by k) and k points as a structure of arrays,
// so a row's product is three contiguous fused multiply-adds per weight.
struct DenseTerm {
  const float* w = nullptr;  // null: no such term
  int cols = 0;
  std::vector<float> x, y, z;
  DenseTerm() = default;
  DenseTerm(Eigen::Ref<const MatrixXfR> W, const MatrixX3f& C) : cols(static_cast<int>(W.cols())) {
    if (W.size() == 0) return;
    w = W.data();
    x.resize(cols), y.resize(cols), z.resize(cols);
    for (int j = 0; j < cols; ++j) x[j] = C(j, 0), y[j] = C(j, 1), z[j] = C(j, 2);
  }
};

// Adds row v of a dense term times its points to (sx, sy, sz). The pointers
// are copied to restrict locals: through references GCC reloads them in the
// inner loop and vectorises it with gathers, ten times slower than
// contiguous loads.
inline void dense_row(const float* w, int c, const float* px, const float* py, const float* pz,
                      std::ptrdiff_t v, float& ox, float& oy, float& oz) {
  const float* __restrict row = w + v * c;
  const float* __restrict lx = px;
  const float* __restrict ly = py;
  const float* __restrict lz = pz;
  float sx = 0.f, sy = 0.f, sz = 0.f;
#pragma omp simd reduction(+ : sx, sy, sz)
  for (int j = 0; j < c; ++j) {
    sx += row[j] * lx[j];
    sy += row[j] * ly[j];
    sz += row[j] * lz[j];
  }
  ox += sx, oy += sy, oz += sz;
}

// Row v of separable weights times the points pts (#C, padded to 4 floats),
// nested as sum_k wz_k sum_j wy_j sum_i wx_i p_ijk. S: the support on every
// axis when known at compile time (4: the cubic B-spline), 0 otherwise.
template <int S>
Eigen::Vector4f separable_row(const SeparableWeights& s, std::ptrdiff_t v, const Eigen::Vector4f* pts) {
  const int* b = s.base.data() + 3 * v;
  if (b[0] < 0) return Eigen::Vector4f::Zero();
  const int sx = S ? S : s.support[0], sy = S ? S : s.support[1], sz = S ? S : s.support[2];
  const float* wx = s.w.data() + v * s.stride();
  const float* wy = wx + sx;
  const float* wz = wy + sy;
  Eigen::Vector4f acc = Eigen::Vector4f::Zero();
  for (int k = 0; k < sz; ++k) {
    Eigen::Vector4f ak = Eigen::Vector4f::Zero();
    for (int j = 0; j < sy; ++j) {
      const Eigen::Vector4f* p = pts + b[0] + s.points[0] * ((b[1] + j) + s.points[1] * (b[2] + k));
      Eigen::Vector4f aj = wx[0] * p[0];
      for (int i = 1; i < sx; ++i) aj += wx[i] * p[i];
      ak += wy[j] * aj;
    }
    acc += wz[k] * ak;
  }
  return acc;
}

// The per-frame kernel, one pass over the rows: sink(v, W_v dC + Psi_v dN)
// with W dense or sparse (row-major #V by #C, dC #C by 3) and Psi dense
// (#V by #T, dN #T by 3) or absent. Run as oneTBB tasks when large.
void apply_rows(int n, Eigen::Ref<const MatrixXfR> Wd, const Eigen::SparseMatrix<float, Eigen::RowMajor>& Ws,
                const SeparableWeights& sep, const MatrixX3f& dC, Eigen::Ref<const MatrixXfR> Psi,
                const MatrixX3f& dN, RowSink sink) {
  const DenseTerm wd(Wd, dC);
  const DenseTerm psi(Psi, dN);
  const bool sparse = Wd.size() == 0 && Ws.nonZeros() > 0;
  const bool separable = Wd.size() == 0 && !sparse && !sep.empty();
  std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> c4;
  if (sparse || separable) {
    // Points padded to 4 floats: each nonzero is one aligned 16-byte load
    // and one 4-wide multiply-add instead of three scalar gathers.
    c4.resize(dC.rows());
    for (int j = 0; j < dC.rows(); ++j) c4[j] << dC(j, 0), dC(j, 1), dC(j, 2), 0.f;
  }
  const int* outer = sparse ? Ws.outerIndexPtr() : nullptr;
  const int* inner = sparse ? Ws.innerIndexPtr() : nullptr;
  const float* val = sparse ? Ws.valuePtr() : nullptr;
  const Eigen::Vector4f* pts = c4.data();
  const float* w = wd.w;
  const int wc = wd.cols;
  const float *wx = wd.x.data(), *wy = wd.y.data(), *wz = wd.z.data();
  const float* pw = psi.w;
  const int pc = psi.cols;
  const float *qx = psi.x.data(), *qy = psi.y.data(), *qz = psi.z.data();
  const SeparableWeights* sw = separable ? &sep : nullptr;
  const bool cubic = sw && sw->support[0] == 4 && sw->support[1] == 4 && sw->support[2] == 4;
  const double per_row = sw ? 4.0 * sw->support[0] * sw->support[1] * sw->support[2] : 0.0;
  const double work =
      (w ? double(n) * wc : sw ? n * per_row : 4.0 * Ws.nonZeros()) + (pw ? double(n) * pc : 0.0);
  for_rows(n, work, [=](int begin, int end) {
    for (std::ptrdiff_t v = begin; v < end; ++v) {
      float x = 0.f, y = 0.f, z = 0.f;
      if (w) {
        dense_row(w, wc, wx, wy, wz, v, x, y, z);
      } else if (outer) {
        Eigen::Vector4f acc = Eigen::Vector4f::Zero();
        for (int k = outer[v]; k < outer[v + 1]; ++k) acc += val[k] * pts[inner[k]];
        x = acc[0], y = acc[1], z = acc[2];
      } else if (sw) {
        const Eigen::Vector4f acc = cubic ? separable_row<4>(*sw, v, pts) : separable_row<0>(*sw, v, pts);
        x = acc[0], y = acc[1], z = acc[2];
      }
      if (pw) dense_row(pw, pc, qx, qy, qz, v, x, y, z);
      sink(v, x, y, z);
    }
  });
}

}  // namespace

void dense_times_points(Eigen::Ref<const MatrixXfR> W, const MatrixX3f& C, MatrixX3f& out) {
  out.resize(W.rows(), 3);
  RowSink sink;
  sink.f = out.data();
  apply_rows(static_cast<int>(W.rows()), W, {}, {}, C, MatrixXfR(), {}, sink);
}

Binding Deformer::bind(const Mesh& mesh, const Control& rest, const BindOptions& options,
                       Progress& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  Binding b = compute(mesh, rest, options, progress);
  b.method = std::string(name());
  b.num_vertices = mesh.num_vertices();
  b.num_controls = rest.num_points();
  b.rest = rest;
  b.rest_vertices = mesh.V;  // into huge pages mapped up front (HugeMatrix)
  b.outside_note.clear();
  if (b.outside > 0)
    b.outside_note = std::to_string(b.outside) + (b.outside == 1 ? " vertex lies" : " vertices lie") +
                     " outside the " + (rest.is_lattice() ? "lattice" : "cage") + ": " +
                     std::string(outside_behaviour()) + ".";
  b.quad_note.clear();
  if (rest.num_quads() > 0 && !handles_quads())
    b.quad_note = std::string(label()) + " works on triangles: each of the cage's " +
                  std::to_string(rest.num_quads()) +
                  " quads (a, b, c, d) was split along its diagonal a-c, and the other diagonal "
                  "would give another result; a quad method keeps them whole.";
  b.bind_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

namespace {

// sink(v, d_v) for every vertex's displacement d = W (C' - C_rest) [+ Psi
// (N' - N_rest)] under the posed control. The control's displacement is
// formed in double, then float: exactly zero where a point did not move,
// whatever its distance from the origin.
void apply_binding(const Deformer& method, const Binding& b, const Control& posed, RowSink sink) {
  if (posed.num_points() != b.num_controls || b.rest.num_points() != b.num_controls)
    throw InvalidInput("the posed control has " + std::to_string(posed.num_points()) +
                       " points but the binding expects " + std::to_string(b.num_controls) +
                       "; rebind or load a matching pose.");
  const MatrixX3f dC = (posed.points - b.rest.points).cast<float>();
  MatrixX3f dN;
  if (b.psi.size() > 0) dN = method.normal_terms(b, posed).cast<float>();
  apply_rows(b.num_vertices, b.dense, b.sparse, b.separable, dC, b.psi, dN, sink);
}

}  // namespace

void Deformer::displacement(const Binding& b, const Control& posed, MatrixX3f& D) const {
  D.resize(b.num_vertices, 3);
  RowSink sink;
  sink.f = D.data();
  apply_binding(*this, b, posed, sink);
}

void Deformer::deform(const Binding& b, const Control& posed, MatrixX3d& P) const {
  P.resize(b.num_vertices, 3);
  RowSink sink;
  sink.rest = b.rest_vertices.data();
  sink.d = P.data();
  apply_binding(*this, b, posed, sink);
}

void Deformer::deform(const Binding& b, const Control& posed, MatrixX3f& P) const {
  P.resize(b.num_vertices, 3);
  RowSink sink;
  sink.rest = b.rest_vertices.data();
  sink.f = P.data();
  apply_binding(*this, b, posed, sink);
}

void Deformer::deform(const Binding& b, const Control& posed, const Eigen::RowVector3d& origin,
                      MatrixX3f& P) const {
  P.resize(b.num_vertices, 3);
  RowSink sink;
  sink.rest = b.rest_vertices.data();
  sink.f = P.data();
  for (int k = 0; k < 3; ++k) sink.o[k] = origin[k];
  apply_binding(*this, b, posed, sink);
}

}  // namespace cd
