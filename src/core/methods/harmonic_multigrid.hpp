#pragma once
// The linear solver of harmonic coordinates (harmonic.hpp): A X = B for K
// right-hand sides in lock step, A = D - N on the unknown cells of a grid
// (D diagonal, N the 0/1 adjacency of face neighbours that are unknowns), by
// conjugate gradients preconditioned with a geometric multigrid V-cycle
// (cell-centred, piecewise-constant transfers, damped Jacobi smoothing with
// D; on coarser levels the 7-point Laplacian plus the Galerkin coarsening of
// D's excess over 6; sparse Cholesky on the coarsest). A is symmetric positive definite when D >= 6 everywhere and
// D > 6 somewhere in every connected part. Internal to the harmonic method.
#include <Eigen/SparseCholesky>
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "core/huge_pages.hpp"
#include "core/progress.hpp"

namespace cd::harmonic_detail {

constexpr int K = 16;  // right-hand sides solved in lock step (one AVX-512 vector of floats)

// One level: n unknowns (compact), each with 6 neighbours (index n: a zero
// ghost row, for neighbours that are not unknowns), its diagonal, the parent
// unknown on the next coarser level and, per coarse unknown, its children (CSR).
struct Level {
  std::array<int, 3> dims{};
  int n = 0;
  std::vector<int> nbr;         // n * 6
  std::vector<float> diag;      // n + 1 (ghost: 1)
  std::vector<float> step;      // n + 1: the Jacobi weight omega / diag (ghost: 0)
  std::vector<int> parent;      // n + 1, into the next level (ghost -> ghost; empty on the coarsest)
  std::vector<int> child_ptr;   // next level's n + 1 (empty on the coarsest)
  std::vector<int> child;       // this level's unknowns grouped by parent
};

struct Hierarchy {
  std::vector<Level> levels;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> coarse;
};

// Builds H (empty on entry) over level 0 (dims, n, nbr and diag set; cells:
// the sorted cell id of each unknown), coarsened by 2 per axis until about
// 1500 unknowns are left. Throws SolverError if the coarsest level cannot be
// factorised.
void build_hierarchy(Level level0, const std::vector<std::int64_t>& cells, Progress& progress,
                     Hierarchy& H);

// One thread's work vectors: (n + 1) * K floats each (the last row a zero
// ghost), per level below the finest, and the CG vectors of the finest.
struct Work {
  std::vector<PopulatedVector<float>> b, x, t, t2;  // per level (unused on level 0)
  Eigen::MatrixXd coarse_rhs, coarse_sol;           // n_coarse by K
  PopulatedVector<float> xv, bv, rv, zv, pv, qv, t1, t2v;
  explicit Work(const Hierarchy& H);
};
// Work vectors of the finest level per thread (for the memory estimate).
constexpr int kFineVectors = 8;

struct BlockResult {
  int iterations = 0;
  double worst_residual = 0;  // the largest true ||b - A x|| / ||b|| over the columns
  bool cancelled = false;
};

// Solves A x = b on level 0 for the K columns of w.bv (row u: unknown u's K
// right-hand sides) into w.xv, until each column's TRUE relative residual
// ||b - A x|| / ||b|| is at most tolerance or max_iterations are spent, both
// norms scaled by D^-1/2 (the rows of cells next to the cage, whose diagonal
// grows like h / len, would otherwise dominate ||b|| and hide the error
// everywhere else; the recursively updated residual drifts from the true
// one in float; CG is restarted from the true residual when they disagree).
// step() is called once per iteration; it returns false to cancel.
BlockResult block_pcg(const Hierarchy& H, Work& w, double tolerance, int max_iterations,
                      const std::function<bool()>& step);

}  // namespace cd::harmonic_detail
