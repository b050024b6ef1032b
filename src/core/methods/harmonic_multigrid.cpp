#include "core/methods/harmonic_multigrid.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace cd::harmonic_detail {

namespace {

constexpr float kOmega = 0.8f;    // damped Jacobi weight (optimal ~6/7 for 7-point 3-D)
constexpr int kMaxCoarse = 1500;  // unknowns at which coarsening stops

// The kernels below stream K-wide rows (one 64-byte line per cell); the
// solve is memory-bound, so each fuses what it can into one pass.
#define CD_ROW(ptr, i) ((ptr) + static_cast<size_t>(i) * K)

// Sum of the 6 neighbour rows of x into s.
inline void neighbour_sum(const int* e, const float* x, float* s) {
  const float *a = CD_ROW(x, e[0]), *b = CD_ROW(x, e[1]), *c = CD_ROW(x, e[2]),
              *d = CD_ROW(x, e[3]), *f = CD_ROW(x, e[4]), *g = CD_ROW(x, e[5]);
#pragma omp simd
  for (int r = 0; r < K; ++r) s[r] = a[r] + b[r] + c[r] + d[r] + f[r] + g[r];
}

// Sum of the 6 neighbour rows of x, each times its Jacobi weight c, into s.
inline void weighted_neighbour_sum(const int* e, const float* c, const float* x, float* s) {
  const float *a = CD_ROW(x, e[0]), *b = CD_ROW(x, e[1]), *cc = CD_ROW(x, e[2]),
              *d = CD_ROW(x, e[3]), *f = CD_ROW(x, e[4]), *g = CD_ROW(x, e[5]);
  const float wa = c[e[0]], wb = c[e[1]], wc = c[e[2]], wd = c[e[3]], wf = c[e[4]], wg = c[e[5]];
#pragma omp simd
  for (int r = 0; r < K; ++r)
    s[r] = wa * a[r] + wb * b[r] + wc * cc[r] + wd * d[r] + wf * f[r] + wg * g[r];
}

// q = A p; returns the per-column dots p.q (double).
std::array<double, K> apply_dot(const Level& L, const float* p, float* q) {
  double acc[K] = {};
#pragma omp parallel for schedule(static) reduction(+ : acc[:K])
  for (int u = 0; u < L.n; ++u) {
    float s[K];
    neighbour_sum(L.nbr.data() + static_cast<size_t>(u) * 6, p, s);
    const float* x = CD_ROW(p, u);
    float* o = CD_ROW(q, u);
    const float d = L.diag[u];
#pragma omp simd
    for (int r = 0; r < K; ++r) {
      o[r] = d * x[r] - s[r];
      acc[r] += static_cast<double>(x[r]) * o[r];
    }
  }
  std::array<double, K> out;
  for (int r = 0; r < K; ++r) out[r] = acc[r];
  return out;
}

// Two damped Jacobi sweeps from x = 0 in one pass (c = omega / D):
// x1 = c b, x2 = x1 + c (b - A x1) = c ((2 - omega) b + N c b).
void smooth_from_zero(const Level& L, const float* b, float* x) {
  const float* c = L.step.data();
#pragma omp parallel for schedule(static)
  for (int u = 0; u < L.n; ++u) {
    float s[K];
    weighted_neighbour_sum(L.nbr.data() + static_cast<size_t>(u) * 6, c, b, s);
    const float* bu = CD_ROW(b, u);
    float* o = CD_ROW(x, u);
    const float cu = c[u];
#pragma omp simd
    for (int r = 0; r < K; ++r) o[r] = cu * ((2.f - kOmega) * bu[r] + s[r]);
  }
}

// Residual t = b - A x, restricted at once to the coarse right-hand side:
// half the sum over each coarse cell's children (the unscaled equation at
// spacing 2h is 4 h^2 times the children's average).
void residual_restrict(const Level& L, const Level& C, const float* b, const float* x, float* t,
                       float* bc) {
#pragma omp parallel for schedule(static)
  for (int u = 0; u < L.n; ++u) {
    float s[K];
    neighbour_sum(L.nbr.data() + static_cast<size_t>(u) * 6, x, s);
    const float* xu = CD_ROW(x, u);
    const float* bu = CD_ROW(b, u);
    float* o = CD_ROW(t, u);
    const float d = L.diag[u];
#pragma omp simd
    for (int r = 0; r < K; ++r) o[r] = bu[r] - (d * xu[r] - s[r]);
  }
#pragma omp parallel for schedule(static)
  for (int c = 0; c < C.n; ++c) {
    float* o = CD_ROW(bc, c);
    float acc[K] = {};
    for (int q = L.child_ptr[c]; q < L.child_ptr[c + 1]; ++q) {
      const float* src = CD_ROW(t, L.child[q]);
#pragma omp simd
      for (int r = 0; r < K; ++r) acc[r] += src[r];
    }
#pragma omp simd
    for (int r = 0; r < K; ++r) o[r] = 0.5f * acc[r];
  }
}

// x += P e: the piecewise-constant prolongation of the coarse correction.
void prolong_add(const Level& L, const float* e, float* x) {
  const int* par = L.parent.data();
#pragma omp parallel for schedule(static)
  for (int u = 0; u < L.n; ++u) {
    const float* eu = CD_ROW(e, par[u]);
    float* o = CD_ROW(x, u);
#pragma omp simd
    for (int r = 0; r < K; ++r) o[r] += eu[r];
  }
}

// out = x + c (b - A x).
void jacobi(const Level& L, const float* b, const float* x, float* out) {
#pragma omp parallel for schedule(static)
  for (int u = 0; u < L.n; ++u) {
    float s[K];
    neighbour_sum(L.nbr.data() + static_cast<size_t>(u) * 6, x, s);
    const float* xu = CD_ROW(x, u);
    const float* bu = CD_ROW(b, u);
    float* o = CD_ROW(out, u);
    const float d = L.diag[u], c = L.step[u];
#pragma omp simd
    for (int r = 0; r < K; ++r) o[r] = xu[r] + c * (bu[r] - (d * xu[r] - s[r]));
  }
}

// out = M^-1 b on level l: a V(2,2)-cycle started from zero, with damped
// Jacobi smoothing (the same sweeps before and after), R = 0.5 P^T and an
// exact coarsest solve, so M is symmetric positive definite and
// preconditions CG. t1, t2: scratch rows of this level; out differs from both.
void vcycle(const Hierarchy& H, Work& w, int l, const float* b, float* out, float* t1, float* t2) {
  const Level& L = H.levels[l];
  if (l + 1 == static_cast<int>(H.levels.size())) {
    for (int u = 0; u < L.n; ++u)
      for (int r = 0; r < K; ++r) w.coarse_rhs(u, r) = b[static_cast<size_t>(u) * K + r];
    w.coarse_sol = H.coarse.solve(w.coarse_rhs);  // into w's storage, no temporary
    for (int u = 0; u < L.n; ++u)
      for (int r = 0; r < K; ++r)
        out[static_cast<size_t>(u) * K + r] = static_cast<float>(w.coarse_sol(u, r));
    return;
  }
  const Level& C = H.levels[l + 1];
  float* cb = w.b[l + 1].data();
  float* cx = w.x[l + 1].data();
  smooth_from_zero(L, b, t1);
  residual_restrict(L, C, b, t1, t2, cb);
  vcycle(H, w, l + 1, cb, cx, w.t[l + 1].data(), w.t2[l + 1].data());
  prolong_add(L, cx, t1);
  jacobi(L, b, t1, t2);
  jacobi(L, b, t2, out);
}

// Per-column dot products sum_u a[u][r] * b[u][r], in double.
std::array<double, K> dots(int n, const float* a, const float* b) {
  double acc[K] = {};
#pragma omp parallel for schedule(static) reduction(+ : acc[:K])
  for (int u = 0; u < n; ++u) {
    const float* x = CD_ROW(a, u);
    const float* y = CD_ROW(b, u);
#pragma omp simd
    for (int r = 0; r < K; ++r) acc[r] += static_cast<double>(x[r]) * y[r];
  }
  std::array<double, K> out;
  for (int r = 0; r < K; ++r) out[r] = acc[r];
  return out;
}

// Per-column sums sum_u c[u] a[u][r]^2, in double (c: the Jacobi weights,
// proportional to 1 / D).
std::array<double, K> scaled_squares(int n, const float* c, const float* a) {
  double acc[K] = {};
#pragma omp parallel for schedule(static) reduction(+ : acc[:K])
  for (int u = 0; u < n; ++u) {
    const float* x = CD_ROW(a, u);
    const double cu = c[u];
#pragma omp simd
    for (int r = 0; r < K; ++r) acc[r] += cu * x[r] * x[r];
  }
  std::array<double, K> out;
  for (int r = 0; r < K; ++r) out[r] = acc[r];
  return out;
}

void set_neighbours(Level& L, const std::vector<int>& idx, const std::vector<std::int64_t>& cells) {
  const auto& d = L.dims;
  L.nbr.assign(static_cast<size_t>(L.n) * 6, L.n);
#pragma omp parallel for schedule(static)
  for (int u = 0; u < L.n; ++u) {
    const std::int64_t c = cells[u];
    const int ijk[3] = {static_cast<int>(c % d[0]), static_cast<int>((c / d[0]) % d[1]),
                        static_cast<int>(c / (static_cast<std::int64_t>(d[0]) * d[1]))};
    for (int q = 0; q < 6; ++q) {
      int p[3] = {ijk[0], ijk[1], ijk[2]};
      p[q / 2] += (q & 1) ? 1 : -1;
      if (p[0] < 0 || p[1] < 0 || p[2] < 0 || p[0] >= d[0] || p[1] >= d[1] || p[2] >= d[2]) continue;
      const int v = idx[p[0] + static_cast<std::int64_t>(d[0]) * (p[1] + static_cast<std::int64_t>(d[1]) * p[2])];
      if (v >= 0) L.nbr[static_cast<size_t>(u) * 6 + q] = v;
    }
  }
}

void set_steps(Level& L) {
  L.diag.resize(L.n + 1);
  L.diag[L.n] = 1.f;
  L.step.resize(L.n + 1);
  for (int u = 0; u < L.n; ++u) L.step[u] = kOmega / L.diag[u];
  L.step[L.n] = 0.f;
}

}  // namespace

void build_hierarchy(Level level0, const std::vector<std::int64_t>& cells, Progress& progress,
                     Hierarchy& H) {
  set_steps(level0);
  H.levels.push_back(std::move(level0));
  std::vector<std::int64_t> cur_cells = cells;
  while (H.levels.back().n > kMaxCoarse) {
    Level& F = H.levels.back();
    Level C;
    for (int a = 0; a < 3; ++a) C.dims[a] = (F.dims[a] + 1) / 2;
    const std::int64_t cn = static_cast<std::int64_t>(C.dims[0]) * C.dims[1] * C.dims[2];
    std::vector<int> cidx(cn, -1);
    std::vector<std::int64_t> ccells;
    F.parent.resize(F.n);
    for (int u = 0; u < F.n; ++u) {
      const std::int64_t c = cur_cells[u];
      const int i = static_cast<int>(c % F.dims[0]);
      const int j = static_cast<int>((c / F.dims[0]) % F.dims[1]);
      const int k = static_cast<int>(c / (static_cast<std::int64_t>(F.dims[0]) * F.dims[1]));
      const std::int64_t p = i / 2 + static_cast<std::int64_t>(C.dims[0]) * (j / 2 + static_cast<std::int64_t>(C.dims[1]) * (k / 2));
      if (cidx[p] < 0) {
        cidx[p] = static_cast<int>(ccells.size());
        ccells.push_back(p);
      }
      F.parent[u] = cidx[p];
    }
    C.n = static_cast<int>(ccells.size());
    if (C.n >= F.n) break;  // cannot coarsen further
    F.child_ptr.assign(C.n + 1, 0);
    for (int u = 0; u < F.n; ++u) ++F.child_ptr[F.parent[u] + 1];
    for (int c = 0; c < C.n; ++c) F.child_ptr[c + 1] += F.child_ptr[c];
    F.child.resize(F.n);
    {
      std::vector<int> fill(F.child_ptr.begin(), F.child_ptr.end() - 1);
      for (int u = 0; u < F.n; ++u) F.child[fill[F.parent[u]]++] = u;
    }
    set_neighbours(C, cidx, ccells);
    // The 7-point Laplacian rediscretised, plus the Galerkin coarsening
    // R E P = diag(0.5 sum over children) of the fine diagonal's excess E
    // over 6 (the stiffness of the boundary conditions at the crossings).
    C.diag.assign(C.n, 6.f);
    for (int u = 0; u < F.n; ++u) C.diag[F.parent[u]] += 0.5f * (F.diag[u] - 6.f);
    set_steps(C);
    F.parent.push_back(C.n);  // the ghost row's parent is the coarse ghost row
    cur_cells = std::move(ccells);
    H.levels.push_back(std::move(C));
    progress.check();
  }
  H.levels.back().parent.clear();
  const Level& C = H.levels.back();
  std::vector<Eigen::Triplet<double>> trip;
  for (int u = 0; u < C.n; ++u) {
    trip.emplace_back(u, u, C.diag[u]);
    for (int q = 0; q < 6; ++q) {
      const int v = C.nbr[static_cast<size_t>(u) * 6 + q];
      if (v < C.n) trip.emplace_back(u, v, -1.0);
    }
  }
  Eigen::SparseMatrix<double> S(C.n, C.n);
  S.setFromTriplets(trip.begin(), trip.end());
  H.coarse.compute(S);
  if (H.coarse.info() != Eigen::Success)
    throw SolverError("the coarsest multigrid level could not be factorised.");
}

Work::Work(const Hierarchy& H) {
  const size_t L = H.levels.size();
  b.resize(L), x.resize(L), t.resize(L), t2.resize(L);
  for (size_t l = 1; l < L; ++l) {
    const size_t m = static_cast<size_t>(H.levels[l].n + 1) * K;
    b[l].assign(m, 0.f), x[l].assign(m, 0.f), t[l].assign(m, 0.f), t2[l].assign(m, 0.f);
  }
  coarse_rhs.resize(H.levels.back().n, K);
  coarse_sol.resize(H.levels.back().n, K);
  const size_t m0 = static_cast<size_t>(H.levels[0].n + 1) * K;
  for (auto* v : {&xv, &bv, &rv, &zv, &pv, &qv, &t1, &t2v}) v->assign(m0, 0.f);
}

BlockResult block_pcg(const Hierarchy& H, Work& w, double tolerance, int max_iterations,
                      const std::function<bool()>& step) {
  const Level& L0 = H.levels[0];
  const int n0 = L0.n;
  float* xv = w.xv.data();
  float* rv = w.rv.data();
  float* zv = w.zv.data();
  float* pv = w.pv.data();
  float* qv = w.qv.data();
  BlockResult out;
  std::fill(w.xv.begin(), w.xv.end(), 0.f);
  std::copy(w.bv.begin(), w.bv.end(), w.rv.begin());
  const float* cw = L0.step.data();
  const std::array<double, K> bb = scaled_squares(n0, cw, rv);
  std::array<double, K> rel{};
  std::array<bool, K> active{};
  for (int r = 0; r < K; ++r) active[r] = bb[r] > 0;
  // CG from x with r = b - A x; restarted (p = M r) when the true residual
  // of a column is still above the tolerance after its recursive one fell below.
  for (int restart = 0; restart < 4; ++restart) {
    vcycle(H, w, 0, rv, zv, w.t1.data(), w.t2v.data());
    std::copy(w.zv.begin(), w.zv.end(), w.pv.begin());
    std::array<double, K> rz = dots(n0, rv, zv);
    for (; out.iterations < max_iterations; ++out.iterations) {
      if (!step()) {
        out.cancelled = true;
        return out;
      }
      const std::array<double, K> pq = apply_dot(L0, pv, qv);
      float alpha[K];
      for (int r = 0; r < K; ++r)
        alpha[r] = active[r] && pq[r] > 0 ? static_cast<float>(rz[r] / pq[r]) : 0.f;
      double rr_acc[K] = {};
#pragma omp parallel for schedule(static) reduction(+ : rr_acc[:K])
      for (int u = 0; u < n0; ++u) {
        float* x = CD_ROW(xv, u);
        float* rr2 = CD_ROW(rv, u);
        const float* p = CD_ROW(pv, u);
        const float* q = CD_ROW(qv, u);
        const double cu = cw[u];
#pragma omp simd
        for (int r = 0; r < K; ++r) {
          x[r] += alpha[r] * p[r];
          rr2[r] -= alpha[r] * q[r];
          rr_acc[r] += cu * rr2[r] * rr2[r];
        }
      }
      bool any = false;
      for (int r = 0; r < K; ++r) {
        if (!active[r]) continue;
        if (std::sqrt(rr_acc[r] / bb[r]) <= tolerance)
          active[r] = false;
        else
          any = true;
      }
      if (!any) {
        ++out.iterations;
        break;
      }
      vcycle(H, w, 0, rv, zv, w.t1.data(), w.t2v.data());
      const std::array<double, K> rz_new = dots(n0, rv, zv);
      float beta[K], keep[K];
      for (int r = 0; r < K; ++r) {
        beta[r] = active[r] && rz[r] > 0 ? static_cast<float>(rz_new[r] / rz[r]) : 0.f;
        keep[r] = active[r] ? 1.f : 0.f;  // frozen columns keep their p (alpha is 0)
        rz[r] = rz_new[r];
      }
#pragma omp parallel for schedule(static)
      for (int u = 0; u < n0; ++u) {
        float* p = CD_ROW(pv, u);
        const float* z = CD_ROW(zv, u);
#pragma omp simd
        for (int r = 0; r < K; ++r) p[r] = keep[r] * (z[r] + beta[r] * p[r]) + (1.f - keep[r]) * p[r];
      }
    }
    // The true residual r = b - A x.
    apply_dot(L0, xv, qv);
    const float* b = w.bv.data();
    double acc[K] = {};
#pragma omp parallel for schedule(static) reduction(+ : acc[:K])
    for (int u = 0; u < n0; ++u) {
      float* rr2 = CD_ROW(rv, u);
      const float* q = CD_ROW(qv, u);
      const float* bu = CD_ROW(b, u);
      const double cu = cw[u];
#pragma omp simd
      for (int r = 0; r < K; ++r) {
        rr2[r] = bu[r] - q[r];
        acc[r] += cu * rr2[r] * rr2[r];
      }
    }
    bool again = false;
    for (int r = 0; r < K; ++r) {
      rel[r] = bb[r] > 0 ? std::sqrt(acc[r] / bb[r]) : 0.0;
      active[r] = rel[r] > tolerance;
      again = again || active[r];
    }
    if (!again || out.iterations >= max_iterations) break;
  }
  out.worst_residual = *std::max_element(rel.begin(), rel.end());
  return out;
}

}  // namespace cd::harmonic_detail
