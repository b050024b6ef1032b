#pragma once
// Harmonic coordinates (Joshi, Meyer, DeRose, "Harmonic Coordinates for
// Character Articulation", SIGGRAPH 2007) on a regular grid, discretised as
// Blender's Mesh Deform modifier does (Blender 3.x, meshlaplacian.c), so the
// two agree to the solver's tolerance:
//  1. cubic cells laid out as Blender's at precision log2(grid)
//     (harmonic_grid.hpp): the cage's box made a cube, padded by 2.1 cells,
//     grid + 2 cells per axis;
//  2. boundary conditions at the exact crossings of the segments joining
//     neighbouring cell centres with cage triangles: the cage's linear values
//     there (barycentric coordinates of the crossing; on a quad of
//     options.polygons, bilinear ones, independent of the split diagonal);
//  3. a 6-connected flood fill from the grid's corner over uncut segments
//     marks the outside cells; the rest are the unknowns;
//  4. per unknown, a Shortley-Weller-type stencil with the true distances:
//     sum over the 6 directions of (u_c - u_n) / dist_n = 0, where a cut
//     direction puts the boundary value at distance len and the others the
//     neighbour at distance h; scaled by h this is a symmetric positive
//     definite system with 6 plus the sum of h / len on the diagonal;
//  5. solved for all #C right-hand sides, 16 at a time in lock step, by
//     multigrid-preconditioned conjugate gradients (harmonic_multigrid.hpp)
//     until each column's true relative residual is below the tolerance;
//  6. outside cells take values continued from the cage outward: a cell with
//     cut segments the (1/len)-weighted mean of their boundary values (as
//     Blender), every further cell the mean of its neighbours one layer
//     closer to the cage (Blender stops after one such layer);
//  7. a point takes the trilinear interpolation of the 8 cell centres around
//     it (indices clamped to the grid, as Blender), inside or outside the
//     cage, so the weights are continuous across the cage and beyond it;
//  8. weights below the prune threshold are dropped and rows renormalised;
//     what that costs is measured and returned.
// Memory is estimated before allocating; a grid that would not fit in 60% of
// the physical RAM is refused with SolverError.
//
// Why multigrid-preconditioned CG and not one CHOLMOD factorisation: measured
// on this 2-core machine (bench_methods CholmodLaplace242 vs HarmonicBind/64),
// a supernodal CHOLMOD LLT of the same Laplacian with 82,520 unknowns takes
// 4.8 s to factor (16 M nonzeros in L) and 6.7 s for the 242 solves, 670 MB;
// MG-PCG solves the grid in about a second, its cost grows linearly with the
// cell count where the factorisation's fill grows like n^(4/3) and its time
// like n^2 (out of reach at 128^3). The solve is memory-bound: K = 16 columns
// per cell make each stencil access one 64-byte line.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/deformer.hpp"

namespace cd {

struct HarmonicOptions {
  int grid = 64;                  // cells across the cage's longest side (Blender: 2^precision), 8..256
  double prune_threshold = 1e-5;  // weights below are dropped and rows renormalised (Blender: 1e-5)
  double tolerance = 1e-5;        // CG stops at true ||b - A x|| <= tolerance * ||b|| per column
                                  // (norms scaled by D^-1/2, harmonic_multigrid.hpp)
  int max_iterations = 200;       // CG iterations per block of right-hand sides
  int threads = 0;                // 0: all cores
  double memory_budget = 0.0;     // bytes the bind may use; 0: harmonic_memory_budget()
  MatrixX4i polygons;             // the cage's faces as drawn (Control::polygons, CF their fan
                                  // triangles): quads get bilinear boundary values; empty: CF
  bool keep_raw = false;          // also return the solver's weights before pruning (HarmonicResult::raw)
  bool float_result = false;      // the pruned weights into HarmonicResult::dense (when more than
                                  // dense_above of them are kept) or ::sparse, in float, written
                                  // by the threads straight from the solve; W stays empty
  double dense_above = 0.25;      // with float_result: the fraction of kept weights above which
                                  // the result is dense
};

struct HarmonicResult {
  Eigen::SparseMatrix<double, Eigen::RowMajor> W;  // #X by #C, pruned, rows sum to 1
                                                   // (empty with float_result)
  HugeMatrixXfR dense;                             // with float_result: W in float, or empty
  Eigen::SparseMatrix<float, Eigen::RowMajor> sparse;  // with float_result: W in float, or empty
  MatrixXfR raw;                 // #X by #C: the interpolated solver weights before pruning
                                 // (only with keep_raw; rows sum to 1 up to the solve)
  std::vector<char> outside;     // #X flags: the point lies outside the cage
  int num_outside = 0;
  std::array<int, 3> dims{};     // grid cells per axis
  double cell = 0.0;             // cell width
  int unknowns = 0;              // cells solved (inside the cage)
  int boundary_cells = 0;        // unknowns with at least one cut segment
  int exterior_layers = 0;       // layers of outside cells the weights were continued over
  int levels = 0;                // multigrid levels
  int max_cg_iterations = 0;     // over the blocks
  double max_relative_residual = 0.0;  // the largest TRUE ||b - A x|| / ||b|| over the columns
  bool converged = true;         // max_relative_residual <= tolerance
  std::string warning;           // non-empty when the solve missed its tolerance (by < 100x)
  // What pruning cost, over the rows (raw: before, W: after):
  long long pruned_weights = 0;            // weights dropped
  double prune_max_row_sum_change = 0.0;   // max |sum_i W - sum_i raw| (raw rows' distance from 1)
  double prune_max_row_change = 0.0;       // max sum_i |W - raw|: displacement error per unit of
                                           // the largest cage-vertex move
  double prune_max_position_error = 0.0;   // max |(W - raw)(C - centroid)| / box diagonal: the
                                           // error for the cage scaled by 2 about its centroid
  double estimated_bytes = 0.0;  // the memory estimate checked against the budget
  double solve_seconds = 0.0;    // the whole call
  double setup_seconds = 0.0;    // cuts, flood fill, hierarchy, coarse factorisation
  double cg_seconds = 0.0;       // the block CG solves and the interpolation at the points
  double interpolate_seconds = 0.0;  // pruning into the sparse result
};

// Harmonic coordinates of the rows of X (#X by 3) for the cage (CV #C by 3,
// CF #T by 3, closed, outward). Points outside the cage get the weights
// continued outward (step 6 above). Throws InvalidInput (grid outside
// 8..256, bad cage, no cell inside), SolverError (would not fit in memory,
// or the true residual stayed above 100x the tolerance; between 1x and 100x
// the result carries a warning), or Cancelled through progress.
HarmonicResult harmonic_coordinates(const MatrixX3d& X, const MatrixX3d& CV, const MatrixX3i& CF,
                                    const HarmonicOptions& options, Progress& progress);

// The grid a harmonic bind of nx points in the cage CV (#C by 3, non-empty
// extent) will solve on and the memory it will need at most: the estimate
// harmonic_coordinates checks against the budget before allocating.
struct HarmonicPlan {
  std::array<int, 3> dims{};
  double bytes = 0.0;
};
HarmonicPlan harmonic_plan(const MatrixX3d& CV, int nx, const HarmonicOptions& options);

// What harmonic does with mesh vertices outside the cage, as the end of a
// sentence "N vertices lie outside the cage: ..." (Deformer::outside_behaviour).
inline constexpr std::string_view kHarmonicOutsideBehaviour =
    "harmonic continues its weights outward from the cage (the grid solution carried out cell "
    "by cell), so they follow the nearest part of the cage without a jump";

// One sentence for the user on the points outside the cage and what harmonic
// does with them, e.g. "12 of 26002 mesh vertices lie outside the cage: ...".
std::string harmonic_outside_note(int outside, int total);

// Bytes a bind may allocate: 60% of the physical RAM (sysconf).
double harmonic_memory_budget();

}  // namespace cd
