#include "core/deformer.hpp"

#include <omp.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/StdVector>
#include <chrono>

#include "core/errors.hpp"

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

MatrixXdR Binding::weights() const {
  if (dense.size() > 0) return dense.cast<double>();
  MatrixXdR W = MatrixXdR::Zero(num_vertices, num_controls);
  for (int r = 0; r < sparse.outerSize(); ++r)
    for (Eigen::SparseMatrix<float, Eigen::RowMajor>::InnerIterator it(sparse, r); it; ++it)
      W(r, it.col()) = it.value();
  return W;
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

}  // namespace

void dense_times_points(const MatrixXfR& W, const MatrixX3f& C, MatrixX3f& out) {
  const int n = static_cast<int>(W.rows());
  const int c = static_cast<int>(W.cols());
  out.resize(n, 3);
  // Structure of arrays for the posed points, so the inner loop is three
  // contiguous fused multiply-adds per weight that the compiler vectorises.
  std::vector<float> cx(c), cy(c), cz(c);
  for (int j = 0; j < c; ++j) {
    cx[j] = C(j, 0);
    cy[j] = C(j, 1);
    cz[j] = C(j, 2);
  }
  const float* px = cx.data();
  const float* py = cy.data();
  const float* pz = cz.data();
  const float* w = W.data();
  float* o = out.data();
  // Captured by value and copied to restrict locals: through captured
  // references GCC reloads the pointers in the inner loop and vectorises it
  // with gathers, ten times slower than contiguous loads.
  for_rows(n, double(n) * c, [=](int begin, int end) {
    const float* __restrict lx = px;
    const float* __restrict ly = py;
    const float* __restrict lz = pz;
    float* __restrict lo = o;
    for (int v = begin; v < end; ++v) {
      const float* __restrict row = w + static_cast<std::ptrdiff_t>(v) * c;
      float sx = 0.f, sy = 0.f, sz = 0.f;
#pragma omp simd reduction(+ : sx, sy, sz)
      for (int j = 0; j < c; ++j) {
        sx += row[j] * lx[j];
        sy += row[j] * ly[j];
        sz += row[j] * lz[j];
      }
      lo[3 * v] = sx;
      lo[3 * v + 1] = sy;
      lo[3 * v + 2] = sz;
    }
  });
}

void sparse_times_points_add(const Eigen::SparseMatrix<float, Eigen::RowMajor>& W,
                             const MatrixX3f& C, MatrixX3f& out) {
  const int n = static_cast<int>(W.rows());
  const int* outer = W.outerIndexPtr();
  const int* inner = W.innerIndexPtr();
  const float* val = W.valuePtr();
  // Points padded to 4 floats: each nonzero is one aligned 16-byte load and
  // one 4-wide multiply-add instead of three scalar gathers.
  std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> c4(C.rows());
  for (int j = 0; j < C.rows(); ++j) c4[j] << C(j, 0), C(j, 1), C(j, 2), 0.f;
  float* o = out.data();
  const Eigen::Vector4f* pts = c4.data();
  for_rows(n, 4.0 * W.nonZeros(), [=](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      Eigen::Vector4f acc = Eigen::Vector4f::Zero();
      for (int k = outer[v]; k < outer[v + 1]; ++k) acc += val[k] * pts[inner[k]];
      o[3 * v] += acc[0];
      o[3 * v + 1] += acc[1];
      o[3 * v + 2] += acc[2];
    }
  });
}

Binding Deformer::bind(const Mesh& mesh, const Control& rest, const BindOptions& options,
                       Progress& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  Binding b = compute(mesh, rest, options, progress);
  b.method = std::string(name());
  b.num_vertices = mesh.num_vertices();
  b.num_controls = rest.num_points();
  b.rest = rest;
  b.rest_vertices = mesh.V;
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

void Deformer::displacement(const Binding& b, const Control& posed, MatrixX3f& D) const {
  if (posed.num_points() != b.num_controls || b.rest.num_points() != b.num_controls)
    throw InvalidInput("the posed control has " + std::to_string(posed.num_points()) +
                       " points but the binding expects " + std::to_string(b.num_controls) +
                       "; rebind or load a matching pose.");
  // The control's displacement in double, then float: exactly zero where a
  // point did not move, whatever its distance from the origin.
  const MatrixX3f dC = (posed.points - b.rest.points).cast<float>();
  if (b.dense.size() > 0) {
    dense_times_points(b.dense, dC, D);
  } else {
    D.setZero(b.num_vertices, 3);
    if (b.sparse.nonZeros() > 0) sparse_times_points_add(b.sparse, dC, D);
  }
  if (b.psi.size() > 0) {
    const MatrixX3f dN = normal_terms(b, posed).cast<float>();
    thread_local MatrixX3f tmp;
    dense_times_points(b.psi, dN, tmp);
    D += tmp;
  }
}

void Deformer::deform(const Binding& b, const Control& posed, MatrixX3d& P) const {
  thread_local MatrixX3f D;
  displacement(b, posed, D);
  P = b.rest_vertices + D.cast<double>();
}

void Deformer::deform(const Binding& b, const Control& posed, MatrixX3f& P) const {
  thread_local MatrixX3f D;
  displacement(b, posed, D);
  P.resize(b.num_vertices, 3);
  const double* r = b.rest_vertices.data();
  const float* d = D.data();
  float* p = P.data();
  const std::ptrdiff_t n = 3 * static_cast<std::ptrdiff_t>(b.num_vertices);
  for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = static_cast<float>(r[i] + d[i]);
}

}  // namespace cd
