#include "core/methods/biharmonic.hpp"

#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <atomic>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/huge_pages.hpp"
#include "core/memory_budget.hpp"
#include "core/methods/binding_store.hpp"
#include "core/methods/biharmonic_kernel.hpp"

namespace cd {

namespace {

using V3 = Eigen::Vector3d;
using MatR = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The barycentric coordinates of the paper's constraint samples on a
// triangle: the centroids of the 64 triangles of three midpoint subdivisions.
std::vector<V3> sample_barycentrics() {
  struct Tri {
    V3 a, b, c;
  };
  std::vector<Tri> tris = {{V3(1, 0, 0), V3(0, 1, 0), V3(0, 0, 1)}};
  for (int level = 0; level < 3; ++level) {
    std::vector<Tri> next;
    for (const Tri& t : tris) {
      const V3 ab = (t.a + t.b) / 2, ac = (t.a + t.c) / 2, bc = (t.b + t.c) / 2;
      next.push_back({t.a, ab, ac});
      next.push_back({t.b, bc, ab});
      next.push_back({t.c, ac, bc});
      next.push_back({ab, bc, ac});
    }
    tris = std::move(next);
  }
  std::vector<V3> g;
  for (const Tri& t : tris) g.push_back((t.a + t.b + t.c) / 3.0);
  return g;
}

// out (rows by n, row-major, stride n) = lhs (rows by n, row-major, stride n)
// times X (n by n, column-major), rows <= max_rows: Eigen's serial GEMM
// kernel with packing buffers allocated once, where `out.noalias() = lhs * X`
// allocates them (about 1 MB) anew on every call, which a cold bind pays in
// page faults on every chunk of rows.
class RowsTimesSquare {
 public:
  RowsTimesSquare(int max_rows, int n) : n_(n), blocking_(max_rows, n, n, 1, true) {
    blocking_.allocateAll();
  }
  void run(int rows, const double* lhs, const Eigen::MatrixXd& X, double* out) {
    std::fill(out, out + static_cast<std::ptrdiff_t>(rows) * n_, 0.0);
    Eigen::internal::general_matrix_matrix_product<Eigen::Index, double, Eigen::RowMajor, false,
                                                   double, Eigen::ColMajor, false, Eigen::RowMajor,
                                                   1>::run(rows, n_, n_, lhs, n_, X.data(), n_, out,
                                                           1, n_, 1.0, blocking_, nullptr);
  }

 private:
  int n_;
  Eigen::internal::gemm_blocking_space<Eigen::RowMajor, double, double, Eigen::Dynamic,
                                       Eigen::Dynamic, Eigen::Dynamic, 1, false>
      blocking_;
};

// Per thread, for blocks A, B (rows by n, row-major, stride n, rows <=
// max_rows) of the constraint rows: M (n by n, column-major, lower triangle)
// += A^T A + B^T B and R (n by n, column-major) += A^T B, by the serial
// kernels Eigen's rankUpdate and product call, with packing buffers
// allocated once instead of on every call.
class NormalEquations {
 public:
  NormalEquations(int max_rows, int n)
      : n_(n), tri_(n, n, max_rows, 1, false), gemm_(n, n, max_rows, 1, true) {
    tri_.allocateAll();
    gemm_.allocateAll();
  }
  void add(int rows, const double* A, const double* B, Eigen::MatrixXd& M, Eigen::MatrixXd& R) {
    using Tri = Eigen::internal::general_matrix_matrix_triangular_product<
        Eigen::Index, double, Eigen::ColMajor, false, double, Eigen::RowMajor, false, Eigen::ColMajor,
        1, Eigen::Lower>;
    Tri::run(n_, rows, A, n_, A, n_, M.data(), 1, n_, 1.0, tri_);
    Tri::run(n_, rows, B, n_, B, n_, M.data(), 1, n_, 1.0, tri_);
    Eigen::internal::general_matrix_matrix_product<Eigen::Index, double, Eigen::ColMajor, false,
                                                   double, Eigen::RowMajor, false, Eigen::ColMajor,
                                                   1>::run(n_, n_, rows, A, n_, B, n_, R.data(), 1,
                                                           n_, 1.0, gemm_, nullptr);
  }

 private:
  using Blocking = Eigen::internal::gemm_blocking_space<Eigen::ColMajor, double, double,
                                                        Eigen::Dynamic, Eigen::Dynamic,
                                                        Eigen::Dynamic, 1, false>;
  int n_;
  Blocking tri_, gemm_;
};

void check_cage(const Control& rest, std::string_view method) {
  if (rest.is_lattice() || rest.num_faces() == 0)
    throw InvalidInput(std::string("the ") + std::string(method) +
                       " method needs a closed triangle cage, not an FFD lattice; use --method ffd "
                       "for lattices.");
}

// #C by 3: x - p -> vertex weights, from the least-squares affine fit of the
// cage (each column sums to 0, and sum_v w_v c_v = x - p).
Eigen::Matrix<double, Eigen::Dynamic, 3> offset_map(const MatrixX3d& CV) {
  const V3 mean = CV.colwise().mean().transpose();
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  for (int v = 0; v < CV.rows(); ++v) {
    const V3 d = CV.row(v).transpose() - mean;
    G += d * d.transpose();
  }
  const Eigen::Matrix3d Gi = G.inverse();
  Eigen::Matrix<double, Eigen::Dynamic, 3> M(CV.rows(), 3);
  for (int v = 0; v < CV.rows(); ++v) M.row(v) = (CV.row(v).transpose() - mean).transpose() * Gi;
  return M;
}

}  // namespace

Eigen::MatrixXd biharmonic_cage_matrix(const MatrixX3d& CV, const MatrixX3i& CF, Progress& progress) {
  const bh::CageTerms T = bh::make_cage_terms(CV, CF);
  const int nc = T.num_vertices, nt = T.num_triangles, n = nc + nt;
  const std::vector<V3> bary = sample_barycentrics();
  const int ns = static_cast<int>(bary.size());
  constexpr int kTris = 4;  // triangles per block of constraint rows
  const int nblocks = (nt + kTris - 1) / kTris;
  std::vector<Eigen::MatrixXd> Ms, Rs;
  std::atomic<int> done{0};
#pragma omp parallel
  {
#pragma omp single
    {
      Ms.assign(omp_get_num_threads(), Eigen::MatrixXd());
      Rs.assign(omp_get_num_threads(), Eigen::MatrixXd());
    }
    Eigen::MatrixXd& M = Ms[omp_get_thread_num()];
    Eigen::MatrixXd& R = Rs[omp_get_thread_num()];
    M.resize(n, n);
    R.resize(n, n);
    bh::Scratch s;
    s.resize(nc, nt);
    MatR A(kTris * ns, n), B(kTris * ns, n);
    for (Eigen::MatrixXd* m : {&M, &R}) {
      populate_pages(m->data(), sizeof(double) * m->size());
      m->setZero();
    }
    for (MatR* m : {&A, &B}) populate_pages(m->data(), sizeof(double) * m->size());
    NormalEquations normal(kTris * ns, n);
#pragma omp for schedule(dynamic, 1)
    for (int blk = 0; blk < nblocks; ++blk) {
      if (progress.cancelled()) continue;
      const int t0 = blk * kTris, t1 = std::min(nt, t0 + kTris);
      const int rows = (t1 - t0) * ns;
      for (int t = t0; t < t1; ++t) {
        const V3 a = CV.row(CF(t, 0)), b = CV.row(CF(t, 1)), c = CV.row(CF(t, 2));
        for (int k = 0; k < ns; ++k) {
          const int r = (t - t0) * ns + k;
          const V3 eta = bary[k][0] * a + bary[k][1] * b + bary[k][2] * c;
          double* Ar = A.row(r).data();
          double* Br = B.row(r).data();
          bh::point_terms(eta.data(), CV, T, s, t, Br, Br + nc, Ar, Ar + nc);
          for (int j = 0; j < 3; ++j) Br[CF(t, j)] -= bary[k][j];
        }
      }
      normal.add(rows, A.data(), B.data(), M, R);
      const int d = done.fetch_add(1) + 1;
      if (omp_get_thread_num() == 0) progress.set(0.5 * d / nblocks);
    }
  }
  progress.check();
  Eigen::MatrixXd M = Ms[0], R = Rs[0];
  for (size_t i = 1; i < Ms.size(); ++i) {
    M += Ms[i];
    R += Rs[i];
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(M.selfadjointView<Eigen::Lower>());
  if (llt.info() != Eigen::Success)
    throw SolverError("the biharmonic cage constraints are singular (the normal matrix is not "
                      "positive definite); check the cage with `cagedeform check`.");
  Eigen::MatrixXd X = -llt.solve(R);
  return X;
}

namespace {

// The coordinates of the rows of Xp, in chunks per thread: unconstrained
// terms, then [alpha beta] = [h_phi h_psi] + [bh_phi bh_psi] X, then the
// outside continuation; store(i, row, winding) gets row i's #C + #T values.
template <class Store>
void biharmonic_rows(const MatrixX3d& Xp, const MatrixX3d& CV, const MatrixX3i& CF,
                     const Eigen::MatrixXd& X, int threads, Progress& progress, double fraction0,
                     Store&& store) {
  const bh::CageTerms T = bh::make_cage_terms(CV, CF);
  const int nc = T.num_vertices, nt = T.num_triangles, n = nc + nt;
  const Eigen::Matrix<double, Eigen::Dynamic, 3> fit = offset_map(CV);
  const int nx = static_cast<int>(Xp.rows());
  constexpr int kChunk = 64;
  const int nchunks = (nx + kChunk - 1) / kChunk;
  std::atomic<int> done{0};
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    bh::Scratch s;
    s.resize(nc, nt);
    MatR H(kChunk, n), BH(kChunk, n), OUT(kChunk, n);
    for (MatR* m : {&H, &BH, &OUT}) populate_pages(m->data(), sizeof(double) * m->size());
    std::vector<double> wind(kChunk);
    RowsTimesSquare product(kChunk, n);
#pragma omp for schedule(dynamic, 1)
    for (int ch = 0; ch < nchunks; ++ch) {
      if (progress.cancelled()) continue;
      const int v0 = ch * kChunk, rows = std::min(nx, v0 + kChunk) - v0;
      for (int r = 0; r < rows; ++r) {
        const V3 eta = Xp.row(v0 + r).transpose();
        double* h = H.row(r).data();
        double* b = BH.row(r).data();
        wind[r] = bh::point_terms(eta.data(), CV, T, s, -1, h, h + nc, b, b + nc);
      }
      product.run(rows, BH.data(), X, OUT.data());  // OUT = BH X
      OUT.topRows(rows) += H.topRows(rows);
      for (int r = 0; r < rows; ++r) {
        double* o = OUT.row(r).data();
        const double c = 1.0 - wind[r];
        if (std::abs(c) > 1e-12) {
          // Outside or on the cage: add (1 - w) times the closest point's
          // weights and the offset's through the affine fit.
          const V3 eta = Xp.row(v0 + r).transpose();
          const int t = closest_triangle(CV, CF, eta);
          const V3 a = CV.row(CF(t, 0)), bb = CV.row(CF(t, 1)), cc = CV.row(CF(t, 2));
          const V3 w = closest_point_barycentric(eta, a, bb, cc);
          const V3 off = eta - (w[0] * a + w[1] * bb + w[2] * cc);
          for (int k = 0; k < 3; ++k) o[CF(t, k)] += c * w[k];
          for (int v = 0; v < nc; ++v) o[v] += c * fit.row(v).dot(off);
        }
        store(v0 + r, o, wind[r]);
      }
      const int d = done.fetch_add(1) + 1;
      if (omp_get_thread_num() == 0)
        progress.set(fraction0 + (1.0 - fraction0) * static_cast<double>(d) / nchunks);
    }
  }
  progress.check();
}

class BiharmonicDeformer final : public Deformer {
 public:
  explicit BiharmonicDeformer(bool exact) : exact_(exact) {}
  std::string_view name() const override { return exact_ ? "biharmonic_exact" : "biharmonic"; }
  std::string_view label() const override {
    return exact_ ? "Biharmonic, exact normals" : "Biharmonic (Thiery et al.)";
  }
  std::string_view outside_behaviour() const override {
    return "biharmonic coordinates are continued across the cage by the closest cage point and "
           "the cage's best-fit affine map, so they follow it continuously and rigid motions are "
           "still reproduced";
  }

  // N' - N_rest: the posed unit normals (or, exact, the rest normals moved by
  // the cage's affine fit) minus the rest unit normals.
  MatrixX3d normal_terms(const Binding& b, const Control& posed) const override {
    const MatrixX3d rest = unit_face_normals(b.rest.points, b.rest.faces);
    if (exact_) return affine_face_normal_change(b.rest.points, posed.points, b.rest.faces);
    return unit_face_normals(posed.points, b.rest.faces) - rest;
  }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions& options,
                  Progress& progress) const override {
    check_cage(rest, name());
    const int nv = mesh.num_vertices(), nc = rest.num_points(), nt = rest.num_faces();
    const double bytes = 4.0 * nv * (static_cast<double>(nc) + nt) + 8.0 * 4 * (nc + nt) * (nc + nt);
    require_memory(bytes,
                   "biharmonic coordinates for " + std::to_string(nv) + " vertices and a cage of " +
                       std::to_string(nc) + " vertices and " + std::to_string(nt) + " faces",
                   "use a coarser cage or a decimated mesh");
    const auto t0 = std::chrono::steady_clock::now();
    progress.set_stage("biharmonic: cage constraints");
    const Eigen::MatrixXd X = biharmonic_cage_matrix(rest.points, rest.faces, progress);
    const double cage_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Binding b;
    FloatRowStore rows(b, nv, nc, nt);
    progress.set_stage("biharmonic coordinates");
    biharmonic_rows(mesh.V, rest.points, rest.faces, X, options.threads, progress, 0.5,
                    [&](int v, const double* o, double wind) {
                      rows.store(v, o, o + nc, wind < 0.5);
                    });
    b.outside = rows.outside_count();
    b.stats.emplace_back("cage_s", cage_s);
    b.stats.emplace_back("cage_samples", 64.0 * nt);
    return b;
  }

 private:
  bool exact_;
};

}  // namespace

BiharmonicCoordinates biharmonic_coordinates(const MatrixX3d& Xp, const MatrixX3d& CV,
                                             const MatrixX3i& CF, Progress& progress) {
  const Eigen::MatrixXd X = biharmonic_cage_matrix(CV, CF, progress);
  const int nc = static_cast<int>(CV.rows()), nt = static_cast<int>(CF.rows());
  BiharmonicCoordinates c;
  c.alpha.resize(Xp.rows(), nc);
  c.beta.resize(Xp.rows(), nt);
  c.outside.assign(Xp.rows(), 0);
  biharmonic_rows(Xp, CV, CF, X, 0, progress, 0.5, [&](int v, const double* o, double wind) {
    c.outside[v] = wind < 0.5;
    std::copy(o, o + nc, c.alpha.row(v).data());
    std::copy(o + nc, o + nc + nt, c.beta.row(v).data());
  });
  return c;
}

MatrixX3d unit_face_normals(const MatrixX3d& V, const MatrixX3i& F) {
  MatrixX3d N(F.rows(), 3);
  for (int t = 0; t < F.rows(); ++t) {
    const V3 a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    const V3 x = (b - a).cross(c - a);
    const double l = x.norm();
    N.row(t) = (l > 0.0 ? V3(x / l) : V3::Zero()).transpose();
  }
  return N;
}

MatrixX3d affine_face_normal_change(const MatrixX3d& rest, const MatrixX3d& posed, const MatrixX3i& F) {
  const Eigen::RowVector3d mr = rest.colwise().mean(), mp = posed.colwise().mean();
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero(), D = Eigen::Matrix3d::Zero();
  for (int v = 0; v < rest.rows(); ++v) {
    const V3 r = (rest.row(v) - mr).transpose(), p = (posed.row(v) - mp).transpose();
    G += r * r.transpose();
    D += (p - r) * r.transpose();
  }
  // A - I = (K - G) G^-1 with K = sum p r^T: D is exactly zero at rest.
  return unit_face_normals(rest, F) * (D * G.inverse()).transpose();
}

std::unique_ptr<Deformer> make_biharmonic_deformer() {
  return std::make_unique<BiharmonicDeformer>(false);
}
std::unique_ptr<Deformer> make_biharmonic_exact_deformer() {
  return std::make_unique<BiharmonicDeformer>(true);
}

}  // namespace cd
