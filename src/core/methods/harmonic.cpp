#include "core/methods/harmonic.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/huge_pages.hpp"
#include "core/weight_storage.hpp"
#include "core/memory_budget.hpp"
#include "core/methods/harmonic_grid.hpp"
#include "core/methods/harmonic_multigrid.hpp"

namespace cd {

namespace {

using harmonic_detail::Cut;
using harmonic_detail::K;
using Clock = std::chrono::steady_clock;

constexpr std::uint8_t kExterior = 0x40;  // cell flag beside the 6 cut-direction bits
constexpr std::uint8_t kTouched = 0x80;   // an outside cell some point interpolates from

// A weighted reference of the interpolation: ref >= 0 an unknown, ref <= -2
// the outside cell -2 - ref of the continuation, -1 nothing.
struct Ref {
  int ref = -1;
  float w = 0.f;
};

// A term of the continuation: value[e] += w * source (a cut's boundary value
// or the value of outside cell src).
struct Term {
  int e, src;
  float w;
};

}  // namespace

double harmonic_memory_budget() { return memory_budget(); }

std::string harmonic_outside_note(int outside, int total) {
  if (outside == 0) return "All " + std::to_string(total) + " mesh vertices lie inside the cage.";
  return std::to_string(outside) + " of " + std::to_string(total) +
         " mesh vertices lie outside the cage: " + std::string(kHarmonicOutsideBehaviour) + ".";
}

HarmonicPlan harmonic_plan(const MatrixX3d& CV, int nx, const HarmonicOptions& options) {
  const Box box = bounding_box(CV);
  const harmonic_detail::GridLayout grid =
      harmonic_detail::blender_layout(box.min, box.max, std::clamp(options.grid, 8, 256));
  const int nc = static_cast<int>(CV.rows());
  const double ncells = static_cast<double>(grid.cells());
  // Upper bound: every cell an unknown or a continued outside cell. Per
  // cell: flags, unknown index, flood-fill stack. Per unknown and level (8/7
  // over the levels): 6 neighbours, parent, child, cell index, diagonal and
  // Jacobi weight. Per thread solving a block: the K-wide float vectors of
  // the finest level, 4 on each coarser one and the continuation. Per mesh
  // vertex: a dense float row of #C during the bind, 8 references, and the
  // sparse result (double value + index).
  const int solve_threads = std::min(options.threads > 0 ? options.threads : omp_get_max_threads(),
                                     std::max(1, (nc + K - 1) / K));
  const double per_unknown =
      (9 * 4.0 + 8.0) * 8 / 7 + solve_threads * (harmonic_detail::kFineVectors + 1 + 4.0 / 7) * K * 4.0;
  HarmonicPlan plan;
  plan.dims = grid.dims;
  plan.bytes = ncells * (1 + 4 + 8 + per_unknown) + nx * (nc * (4.0 + 12.0) + 8 * 8.0);
  return plan;
}

HarmonicResult harmonic_coordinates(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                                    const HarmonicOptions& options, Progress& progress) {
  const auto t0 = Clock::now();
  if (options.grid < 8 || options.grid > 256)
    throw InvalidInput("--grid " + std::to_string(options.grid) +
                       " is out of range; give 8 to 256 cells on the cage's longest side "
                       "(default 64).");
  if (CV.rows() < 4 || CF.rows() < 4)
    throw InvalidInput("the cage needs at least 4 vertices and 4 triangles to enclose a volume.");
  if (CF.minCoeff() < 0 || CF.maxCoeff() >= CV.rows())
    throw InvalidInput("the cage has a face index out of range.");
  if (!(options.prune_threshold >= 0.0 && options.prune_threshold < 0.5))
    throw InvalidInput("the harmonic prune threshold must be in [0, 0.5).");

  const int nc = static_cast<int>(CV.rows());
  const int nx = static_cast<int>(X.rows());
  const Box box = bounding_box(CV);
  if (!(box.extent().maxCoeff() > 0)) throw InvalidInput("the cage has no extent.");
  const harmonic_detail::GridLayout grid = harmonic_detail::blender_layout(box.min, box.max, options.grid);
  const double h = grid.h;
  const std::array<int, 3> d = grid.dims;
  HarmonicResult res;
  res.dims = d;
  res.cell = h;
  const std::int64_t ncells = grid.cells();

  res.estimated_bytes = harmonic_plan(CV, nx, options).bytes;
  const double budget = options.memory_budget > 0 ? options.memory_budget : memory_budget();
  if (res.estimated_bytes > budget)
    throw SolverError("harmonic coordinates at --grid " + std::to_string(options.grid) + " (" +
                      std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
                      std::to_string(d[2]) + " cells) need about " + bytes_text(res.estimated_bytes) +
                      " but only " + bytes_text(budget) + " may be used; use a smaller --grid.");
  progress.set_stage("finding where the grid crosses the cage");
  progress.set(0.0);

  // ---- cuts: where segments between neighbouring cell centres cross the cage.
  const std::vector<Cut> cuts = harmonic_detail::grid_cuts(CV, CF, grid, progress);
  const std::vector<harmonic_detail::BoundaryValue> bvals =
      harmonic_detail::boundary_values(cuts, CV, CF, options.polygons);
  std::vector<std::uint8_t> flags(ncells, 0);  // bits 0..5: direction q is cut
  for (const Cut& c : cuts) flags[c.key / 6] |= static_cast<std::uint8_t>(1u << (c.key % 6));
  progress.set(0.01);
  auto neighbour = [&](std::int64_t c, int q) -> std::int64_t {  // -1 outside the grid
    int p[3] = {static_cast<int>(c % d[0]), static_cast<int>((c / d[0]) % d[1]),
                static_cast<int>(c / (static_cast<std::int64_t>(d[0]) * d[1]))};
    p[q / 2] += (q & 1) ? 1 : -1;
    if (p[q / 2] < 0 || p[q / 2] >= d[q / 2]) return -1;
    return grid.id(p[0], p[1], p[2]);
  };

  // ---- outside: a 6-connected flood fill from the corner across uncut segments.
  {
    std::vector<std::int64_t> stack{0};
    flags[0] |= kExterior;
    while (!stack.empty()) {
      const std::int64_t c = stack.back();
      stack.pop_back();
      for (int q = 0; q < 6; ++q) {
        if (flags[c] & (1u << q)) continue;
        const std::int64_t n = neighbour(c, q);
        if (n >= 0 && !(flags[n] & kExterior)) {
          flags[n] |= kExterior;
          stack.push_back(n);
        }
      }
    }
  }
  progress.check();

  // ---- the unknowns, their stencils and right-hand-side terms.
  std::vector<int> idx(ncells, -1);
  std::vector<std::int64_t> cells;
  for (std::int64_t c = 0; c < ncells; ++c)
    if (!(flags[c] & kExterior)) {
      idx[c] = static_cast<int>(cells.size());
      cells.push_back(c);
    }
  if (cells.empty())
    throw InvalidInput("the cage encloses no grid cell at --grid " + std::to_string(options.grid) +
                       "; use a finer --grid or check that the cage is closed.");
  res.unknowns = static_cast<int>(cells.size());
  harmonic_detail::Level L0;
  L0.dims = d;
  L0.n = res.unknowns;
  L0.nbr.assign(static_cast<size_t>(L0.n) * 6, L0.n);
  L0.diag.assign(L0.n, 6.f);
#pragma omp parallel for schedule(static)
  for (int u = 0; u < L0.n; ++u)
    for (int q = 0; q < 6; ++q) {
      if (flags[cells[u]] & (1u << q)) continue;
      const std::int64_t n = neighbour(cells[u], q);
      if (n >= 0 && idx[n] >= 0) L0.nbr[static_cast<size_t>(u) * 6 + q] = idx[n];
    }
  std::vector<Term> rhs;  // e: unknown, src: cut, w: h / len
  for (int k = 0; k < static_cast<int>(cuts.size()); ++k) {
    const int u = idx[cuts[k].key / 6];
    if (u < 0) continue;
    const float w = static_cast<float>(h / cuts[k].len);
    L0.diag[u] += w - 1.f;
    rhs.push_back({u, k, w});
  }
  for (size_t k = 0; k < rhs.size(); ++k)
    res.boundary_cells += (k == 0 || rhs[k].e != rhs[k - 1].e);

  // ---- per point: the 8 cell centres around it and their trilinear weights.
  PopulatedVector<std::int64_t> corner_cell(static_cast<size_t>(nx) * 8);
  PopulatedVector<Ref> corners(static_cast<size_t>(nx) * 8);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < nx; ++v) {
    const Eigen::Vector3d g = (X.row(v).transpose() - grid.origin) / h - Eigen::Vector3d::Constant(0.5);
    int base[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      base[a] = std::clamp(static_cast<int>(std::floor(g[a])), 0, d[a] - 2);
      f[a] = std::clamp(g[a] - base[a], 0.0, 1.0);
    }
    for (int q = 0; q < 8; ++q) {
      const int di = q & 1, dj = (q >> 1) & 1, dk = (q >> 2) & 1;
      const size_t s = static_cast<size_t>(v) * 8 + q;
      corner_cell[s] = grid.id(base[0] + di, base[1] + dj, base[2] + dk);
      corners[s].w = static_cast<float>((di ? f[0] : 1 - f[0]) * (dj ? f[1] : 1 - f[1]) *
                                        (dk ? f[2] : 1 - f[2]));
    }
  }
  std::int64_t touched = 0;
  for (size_t s = 0; s < corners.size(); ++s) {
    const std::int64_t c = corner_cell[s];
    if (corners[s].w > 0.f && (flags[c] & kExterior) && !(flags[c] & kTouched)) {
      flags[c] |= kTouched;
      ++touched;
    }
  }

  // ---- the continuation outside, layer by layer until every touched cell
  // has a value: layer 1 the outside cells with cuts, (1/len)-weighted mean
  // of their boundary values; layer L the mean of its layer L-1 neighbours.
  std::vector<Term> ext_cut, ext_parent;
  int n_ext = 0;
  {
    std::vector<std::int64_t> layer;
    for (std::int64_t c = 0; c < ncells; ++c)
      if ((flags[c] & kExterior) && (flags[c] & 0x3f)) layer.push_back(c);
    for (std::int64_t c : layer) idx[c] = -2 - n_ext++;
    for (size_t k = 0; k < cuts.size(); ++k) {
      const int e = -2 - idx[cuts[k].key / 6];
      if (e >= 0) ext_cut.push_back({e, static_cast<int>(k), 1.f / cuts[k].len});
    }
    {
      std::vector<double> total(n_ext, 0.0);
      for (const Term& t : ext_cut) total[t.e] += t.w;
      for (Term& t : ext_cut) t.w = static_cast<float>(t.w / total[t.e]);
    }
    int first = 0;
    res.exterior_layers = layer.empty() ? 0 : 1;
    auto count_touched = [&](const std::vector<std::int64_t>& cs) {
      for (std::int64_t c : cs) touched -= (flags[c] & kTouched) ? 1 : 0;
    };
    count_touched(layer);
    while (touched > 0 && !layer.empty()) {
      std::vector<std::int64_t> next;
      for (std::int64_t c : layer)
        for (int q = 0; q < 6; ++q) {
          const std::int64_t n = neighbour(c, q);
          if (n >= 0 && idx[n] == -1) {
            idx[n] = -2 - (n_ext + static_cast<int>(next.size()));
            next.push_back(n);
          }
        }
      const int start = n_ext;
      for (std::int64_t c : next) {
        const int e = -2 - idx[c];
        int k0 = static_cast<int>(ext_parent.size());
        for (int q = 0; q < 6; ++q) {
          const std::int64_t n = neighbour(c, q);
          const int p = n >= 0 ? -2 - idx[n] : -1;
          if (p >= first && p < start) ext_parent.push_back({e, p, 1.f});
        }
        const float w = 1.f / static_cast<float>(ext_parent.size() - k0);
        for (size_t k = k0; k < ext_parent.size(); ++k) ext_parent[k].w = w;
      }
      first = start;
      n_ext += static_cast<int>(next.size());
      count_touched(next);
      layer = std::move(next);
      ++res.exterior_layers;
    }
  }
  for (size_t s = 0; s < corners.size(); ++s) {
    const int i = idx[corner_cell[s]];
    corners[s].ref = corners[s].w > 0.f ? (i == -1 ? -1 : i) : -1;
  }
  PopulatedVector<std::int64_t>().swap(corner_cell);
  std::vector<int>().swap(idx);
  std::vector<std::uint8_t>().swap(flags);
  progress.check();

  harmonic_detail::Hierarchy H;
  harmonic_detail::build_hierarchy(std::move(L0), cells, progress, H);
  std::vector<std::int64_t>().swap(cells);
  res.levels = static_cast<int>(H.levels.size());
  res.setup_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  progress.set(0.03);

  // ---- solve, K right-hand sides at a time.
  // Every column of every row is written by its block's interpolation.
  HugeMatrixXfR dense(nx, nc);
  const int nblocks = (nc + K - 1) / K;
  std::vector<harmonic_detail::BlockResult> blocks(nblocks);
  std::atomic<int> iterations_done{0};
  const double expected = nblocks * 12.0;
  progress.set_stage("solving Laplace's equation");
  // One block of K columns: preconditioned CG, the continuation outside,
  // then interpolation into dense. Runs either alone with the kernels' own
  // threads, or one block per thread (then the kernels run serially): the
  // latter needs no barrier per kernel, which matters on a busy machine.
  auto solve_block = [&](int blk, harmonic_detail::Work& w, PopulatedVector<float>& ev) {
    const int col0 = blk * K;
    const int ncols = std::min(K, nc - col0);
    // Boundary value of column r at cut k: the weight of cage vertex
    // col0 + r in the cut's triangle (barycentric) or quad (bilinear).
    auto bvalue = [&](int k, int r) -> float {
      const int vtx = col0 + r;
      if (r >= ncols) return 0.f;
      const harmonic_detail::BoundaryValue& b = bvals[k];
      float s = 0.f;
      for (int q = 0; q < 4; ++q)
        if (b.v[q] == vtx) s += b.w[q];
      return s;
    };
    std::fill(w.bv.begin(), w.bv.end(), 0.f);
    for (const Term& t : rhs)
      for (int r = 0; r < ncols; ++r) w.bv[static_cast<size_t>(t.e) * K + r] += t.w * bvalue(t.src, r);
    blocks[blk] = harmonic_detail::block_pcg(H, w, options.tolerance, options.max_iterations, [&] {
      if (progress.cancelled()) return false;
      progress.set(0.03 + 0.96 * std::min(1.0, iterations_done.fetch_add(1, std::memory_order_relaxed) /
                                                  expected));
      return true;
    });
    if (blocks[blk].cancelled) return;
    std::fill(ev.begin(), ev.end(), 0.f);
    for (const Term& t : ext_cut)
      for (int r = 0; r < ncols; ++r) ev[static_cast<size_t>(t.e) * K + r] += t.w * bvalue(t.src, r);
    for (const Term& t : ext_parent)
      for (int r = 0; r < K; ++r)
        ev[static_cast<size_t>(t.e) * K + r] += t.w * ev[static_cast<size_t>(t.src) * K + r];
    const float* xv = w.xv.data();
#pragma omp parallel for schedule(static)
    for (int v = 0; v < nx; ++v) {
      float acc[K] = {};
      for (int q = 0; q < 8; ++q) {
        const Ref& cr = corners[static_cast<size_t>(v) * 8 + q];
        if (cr.ref == -1) continue;
        const float* s = cr.ref >= 0 ? xv + static_cast<size_t>(cr.ref) * K
                                     : ev.data() + static_cast<size_t>(-2 - cr.ref) * K;
#pragma omp simd
        for (int r = 0; r < K; ++r) acc[r] += cr.w * s[r];
      }
      for (int r = 0; r < ncols; ++r) dense(v, col0 + r) = acc[r];
    }
  };
  const int max_threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const int outer = std::min(max_threads, nblocks);
  if (outer <= 1) {
    harmonic_detail::Work w(H);
    PopulatedVector<float> ev(static_cast<size_t>(n_ext) * K);
    for (int blk = 0; blk < nblocks && !progress.cancelled(); ++blk) solve_block(blk, w, ev);
  } else {
#pragma omp parallel num_threads(outer)
    {
      harmonic_detail::Work w(H);
      PopulatedVector<float> ev(static_cast<size_t>(n_ext) * K);
#pragma omp for schedule(dynamic, 1)
      for (int blk = 0; blk < nblocks; ++blk)
        if (!progress.cancelled()) solve_block(blk, w, ev);
    }
  }
  progress.check();
  for (const auto& b : blocks) {
    res.max_cg_iterations = std::max(res.max_cg_iterations, b.iterations);
    res.max_relative_residual = std::max(res.max_relative_residual, b.worst_residual);
  }
  const std::string missed = "the harmonic solve stopped at a relative residual of " +
                             std::to_string(res.max_relative_residual) + " after " +
                             std::to_string(res.max_cg_iterations) + " iterations (tolerance " +
                             std::to_string(options.tolerance) + ")";
  if (res.max_relative_residual > 100 * options.tolerance)
    throw SolverError(missed + "; check that the cage is closed and encloses the mesh.");
  if (res.max_relative_residual > options.tolerance) {
    res.converged = false;
    res.warning = missed + "; the weights may be off by about that much.";
  }
  const auto tp = Clock::now();
  res.cg_seconds = std::chrono::duration<double>(tp - t0).count() - res.setup_seconds;
  progress.check();

  // ---- prune and renormalise, straight into CSR (rows in parallel), and
  // measure what that changed.
  const float thr = static_cast<float>(options.prune_threshold);
  const Eigen::RowVector3d centroid = CV.colwise().mean();
  const double diagonal = box.diagonal();
  std::vector<int> count(nx + 1, 0);
  PopulatedVector<double> kept_sum(nx, 0.0);
  long long dropped = 0;
  double max_sum_change = 0, max_change = 0, max_position = 0;
#pragma omp parallel for schedule(static) reduction(+ : dropped) \
    reduction(max : max_sum_change, max_change, max_position)
  for (int v = 0; v < nx; ++v) {
    int c = 0;
    double raw_sum = 0, kept = 0, dropped_abs = 0;
    for (int i = 0; i < nc; ++i) {
      const float x = dense(v, i);
      raw_sum += x;
      if (x >= thr && x > 0.f) {
        ++c;
        kept += x;
      } else {
        dropped_abs += std::abs(x);
      }
    }
    dropped += nc - c;
    count[v + 1] = c;
    kept_sum[v] = kept;
    const double scale = kept > 0 ? 1.0 / kept : 0.0;
    Eigen::RowVector3d moved = Eigen::RowVector3d::Zero();
    for (int i = 0; i < nc; ++i) {
      const float x = dense(v, i);
      const double change = (x >= thr && x > 0.f) ? x * (scale - 1.0) : -static_cast<double>(x);
      moved += change * (CV.row(i) - centroid);
    }
    max_sum_change = std::max(max_sum_change, std::abs((kept > 0 ? 1.0 : 0.0) - raw_sum));
    max_change = std::max(max_change, std::abs(1.0 - kept) * (kept > 0 ? 1.0 : 0.0) + dropped_abs);
    max_position = std::max(max_position, moved.norm() / diagonal);
  }
  res.pruned_weights = dropped;
  res.prune_max_row_sum_change = max_sum_change;
  res.prune_max_row_change = max_change;
  res.prune_max_position_error = max_position;
  for (int v = 0; v < nx; ++v) count[v + 1] += count[v];
  auto kept_weight = [&](int v, int i) { return dense(v, i) >= thr && dense(v, i) > 0.f; };
  const double density = static_cast<double>(count[nx]) / (static_cast<double>(nx) * nc);
  if (options.float_result && density > options.dense_above) {
    res.dense = take_weight_matrix(nx, nc);
#pragma omp parallel for schedule(static)
    for (int v = 0; v < nx; ++v) {
      float* row = res.dense.data() + static_cast<std::ptrdiff_t>(v) * nc;
      for (int i = 0; i < nc; ++i)
        row[i] = kept_weight(v, i) ? static_cast<float>(dense(v, i) / kept_sum[v]) : 0.f;
    }
  } else {
    // Rows in parallel straight into the CSR arrays (double, or float).
    auto fill = [&](auto& W) {
      using Scalar = typename std::decay_t<decltype(W)>::Scalar;
      W.resize(nx, nc);
      W.resizeNonZeros(count[nx]);
      populate_pages(W.innerIndexPtr(), sizeof(int) * count[nx]);
      populate_pages(W.valuePtr(), sizeof(Scalar) * count[nx]);
      std::copy(count.begin(), count.end(), W.outerIndexPtr());
      int* inner = W.innerIndexPtr();
      Scalar* value = W.valuePtr();
#pragma omp parallel for schedule(static)
      for (int v = 0; v < nx; ++v) {
        int k = count[v];
        for (int i = 0; i < nc; ++i)
          if (kept_weight(v, i)) {
            inner[k] = i;
            value[k++] = static_cast<Scalar>(dense(v, i) / kept_sum[v]);
          }
      }
    };
    if (options.float_result)
      fill(res.sparse);
    else
      fill(res.W);
  }
  res.outside = harmonic_detail::outside_cage(X, CV, CF, grid);
  res.num_outside = static_cast<int>(std::count(res.outside.begin(), res.outside.end(), 1));
  if (options.keep_raw) res.raw = std::move(dense);
  res.solve_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  res.interpolate_seconds = std::chrono::duration<double>(Clock::now() - tp).count();
  progress.set(1.0);
  return res;
}

namespace {

class HarmonicDeformer final : public Deformer {
  static constexpr double kDenseAbove = 0.25;  // fraction of nonzero weights

 public:
  std::string_view name() const override { return "harmonic"; }
  std::string_view label() const override { return "Harmonic"; }
  std::string_view outside_behaviour() const override { return kHarmonicOutsideBehaviour; }
  bool handles_quads() const override { return true; }

 protected:
  Binding compute(const Mesh& mesh, const Control& rest, const BindOptions& options,
                  Progress& progress) const override {
    if (rest.is_lattice() || rest.num_faces() == 0)
      throw InvalidInput("the harmonic method needs a closed triangle cage, not an FFD lattice; "
                         "use --method ffd for lattices.");
    HarmonicOptions ho;
    ho.grid = options.grid;
    ho.prune_threshold = options.prune_threshold;
    ho.threads = options.threads;
    ho.polygons = rest.polygons;
    // Sparse pays off for tight cages, where pruning keeps a few dozen
    // weights per vertex; when it keeps more than a quarter (a convex cage
    // keeps nearly all), the dense product streams half the bytes of the
    // sparse one and vectorises, so store dense.
    ho.float_result = true;
    ho.dense_above = kDenseAbove;
    HarmonicResult hr = harmonic_coordinates(mesh.V, rest.points, rest.faces, ho, progress);
    const auto t_store = Clock::now();
    Binding b;
    b.num_vertices = mesh.num_vertices();
    b.num_controls = rest.num_points();
    b.dense = std::move(hr.dense);
    b.sparse = std::move(hr.sparse);
    b.outside = hr.num_outside;
    if (!hr.warning.empty()) b.warnings.push_back(hr.warning);
    b.stats = {{"harmonic_residual", hr.max_relative_residual},
               {"harmonic_converged", hr.converged ? 1.0 : 0.0},
               {"harmonic_cg_iterations", hr.max_cg_iterations},
               {"harmonic_unknowns", hr.unknowns},
               {"prune_dropped", static_cast<double>(hr.pruned_weights)},
               {"prune_max_row_sum_change", hr.prune_max_row_sum_change},
               {"prune_max_row_change", hr.prune_max_row_change},
               {"prune_max_position_error", hr.prune_max_position_error}};
    b.store_seconds = hr.interpolate_seconds +
                      std::chrono::duration<double>(Clock::now() - t_store).count();
    return b;
  }
};

}  // namespace

std::unique_ptr<Deformer> make_harmonic_deformer();
std::unique_ptr<Deformer> make_harmonic_deformer() { return std::make_unique<HarmonicDeformer>(); }

}  // namespace cd
