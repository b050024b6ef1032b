#pragma once
// The deformer seam (DESIGN.md): one interface, one file pair per method under
// methods/, and a registry instead of a switch. bind() is slow, runs on a
// worker thread and is cancellable; deform() runs every frame.
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/control.hpp"
#include "core/huge_matrix.hpp"
#include "core/huge_pages.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace cd {

// Parameters of a bind. Each method reads the fields it knows.
struct BindOptions {
  int grid = 64;                   // harmonic: cells on the longest side of the cage's box
  std::string basis = "bernstein";  // ffd: "bernstein" or "bspline"
  double prune_threshold = 1e-5;    // harmonic: weights below are dropped, rows renormalised
  int threads = 0;                  // 0: all cores
};

// Tensor-product weights, as the FFD bases give them, stored per axis: for
// vertex v with first indices b = base[3v .. 3v+2] (b[0] < 0: a zero row),
//   W(v, i + P0 (j + P1 k)) = wx[i - b0] wy[j - b1] wz[k - b2]
// for i in [b0, b0 + support[0]) and likewise j, k, with P = points (lattice
// points per axis, i fastest) and the 1-D weights of row v at
// w[v·stride .. ]: support[0] of x, then y, then z. 4·(stride + 3) bytes a
// row instead of 8 per nonzero (a cubic B-spline row has 64).
struct SeparableWeights {
  std::array<int, 3> points{0, 0, 0};
  std::array<int, 3> support{0, 0, 0};
  PopulatedVector<int> base;  // #V by 3
  PopulatedVector<float> w;   // #V by stride
  int stride() const { return support[0] + support[1] + support[2]; }
  bool empty() const { return w.empty(); }
};

// The result of a bind. Deformed positions are the rest positions plus a
// displacement (deform by displacement):
//   P = V_rest + W (C' - C_rest) + Psi (N' - N_rest)
// with W (#V by #C) dense or sparse, C' and C_rest the posed and rest control
// points (#C by 3), and, for methods with normal terms (Green), Psi (#V by #T)
// and N' - N_rest the change of the cage's per-face normal vectors (#T by 3,
// the method's normal_terms()). V_rest stays in double; the displacement is
// formed in double and applied in float, so the rest pose is exact for every
// method and grid and precision does not depend on where the mesh sits.
struct Binding {
  std::string method;
  int num_vertices = 0;
  int num_controls = 0;
  HugeMatrixXfR dense;                            // #V by #C, or empty
  Eigen::SparseMatrix<float, Eigen::RowMajor> sparse;  // #V by #C, or empty
  SeparableWeights separable;                     // W as tensor products (FFD), or empty
  HugeMatrixXfR psi;                              // #V by #T (Green), or empty
  Control rest;                                   // the rest control bound to
  HugeMatrixX3d rest_vertices;                    // V_rest, #V by 3 (set by Deformer::bind)
  int outside = 0;                                // vertices outside the control's domain
  std::string outside_note;                       // one sentence on them (empty when none)
  std::string quad_note;  // how a method without a quad form treated the cage's quads (or empty)
  std::vector<std::string> warnings;  // sentences the user must see (e.g. a solve that missed its tolerance)
  double bind_seconds = 0.0;                      // the whole bind (set by Deformer::bind)
  double store_seconds = 0.0;                     // of which storing after the coordinates
                                                  // (conversion, pruning), set by the method
  // Method-specific figures for `--stats` (e.g. the harmonic solve's residual).
  std::vector<std::pair<std::string, double>> stats;

  bool is_sparse() const { return dense.size() == 0 && sparse.nonZeros() > 0; }
  // The weight matrix as dense double (#V by #C), for export and tests.
  // Throws SolverError (require_memory) when it would not fit the budget.
  MatrixXdR weights() const;
  // For each vertex, the sum of its weights over the control points cols
  // (the weight view: how much a selection moves each vertex); #V entries.
  std::vector<float> weight_sums(const std::vector<int>& cols) const;
};

class Deformer {
 public:
  virtual ~Deformer() = default;
  virtual std::string_view name() const = 0;         // "mvc", "harmonic", "green", "ffd"
  virtual std::string_view label() const = 0;        // "Mean value", for the UI
  virtual bool needs_lattice() const { return false; }  // true: Control must be a lattice
  // What the method does with mesh vertices outside its control, as the end
  // of a sentence that starts "N vertices lie outside the cage: ..." (e.g.
  // "mean value coordinates extend smoothly outside, so they follow the cage").
  virtual std::string_view outside_behaviour() const = 0;
  // Whether the method works on the cage's quads as drawn (Control::polygons);
  // the others compute on Control::faces, each quad split into two triangles.
  virtual bool handles_quads() const { return false; }

  // Computes the binding of mesh.V to rest (compute(), then V_rest, the
  // outside note and the time). Throws InvalidInput, SolverError, or
  // Cancelled (through progress.check()). Thread-safe: const and stateless.
  Binding bind(const Mesh& mesh, const Control& rest, const BindOptions& options,
               Progress& progress) const;
  // The displacement D = W (C' - C_rest) [+ Psi (N' - N_rest)] of every
  // vertex for the posed control (same #C as the rest), into D (#V by 3,
  // resized). The per-frame kernel: float weights, double differences.
  void displacement(const Binding& binding, const Control& posed, MatrixX3f& D) const;
  // Deformed positions P = V_rest + D in double (#V by 3): export and tests.
  void deform(const Binding& binding, const Control& posed, MatrixX3d& P) const;
  // Deformed positions in float (#V by 3), for drawing: V_rest + D rounded
  // once; the rest pose gives float(V_rest) exactly.
  void deform(const Binding& binding, const Control& posed, MatrixX3f& P) const;
  // Deformed positions relative to an origin O, in float (#V by 3), for
  // drawing far from the world origin: (V_rest - O) + D formed in double and
  // rounded once, so the rest pose gives float(V_rest - O) exactly and the
  // float spacing is that of the mesh's size, not of its distance from 0.
  void deform(const Binding& binding, const Control& posed, const Eigen::RowVector3d& origin,
              MatrixX3f& P) const;

  // For methods with a Psi term: N' - N_rest (#T by 3) for the posed control.
  // Empty for the others.
  virtual MatrixX3d normal_terms(const Binding&, const Control&) const { return {}; }

 protected:
  // The weights (W, Psi, outside count) of mesh.V for rest; bind() adds the rest.
  virtual Binding compute(const Mesh& mesh, const Control& rest, const BindOptions& options,
                          Progress& progress) const = 0;
};

// The registry: every method, in the order the UI lists them.
const std::vector<const Deformer*>& all_deformers();
// The method of that name, or nullptr.
const Deformer* find_deformer(std::string_view name);

// out = W * C for a dense row-major W (#V by #C) and C (#C by 3), vectorised
// over C and, when large, run as oneTBB tasks the caller helps with (never a
// barrier that waits for a descheduled thread); the per-frame kernel
// (memory-bound on W).
void dense_times_points(Eigen::Ref<const MatrixXfR> W, const MatrixX3f& C, MatrixX3f& out);

}  // namespace cd
