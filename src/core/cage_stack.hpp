#pragma once
// Several cages over one mesh, after García, Paradinas, Coll, Patow, "*Cages:
// A multilevel, multi-cage-based system for mesh deformation" (ACM TOG 2013):
//
// * Levels (multilevel). levels[0] is the coarsest; each level's cages have
//   their rest points bound to the levels above them, and the last level
//   deforms the mesh. Everything composes by displacement (the deformer
//   seam's form): the displacement of cage c at level k is
//     dC_c = D_{<k}(C_c,rest) + (C_c,posed - C_c,rest)
//   where D_{<k} is the displacement the coarser levels give the cage's rest
//   points and C_posed - C_rest is the cage's own edit, made on its rest
//   shape. A point's displacement at level k is W_c dC_c (+ Green's normal
//   terms) blended over the level's cages. Edits on any level, in any order,
//   add: moving a coarse cage moves the fine cages' vertices by the coarse
//   coordinates, and a fine edit stays on top. Any method at each level.
//
// * Local cages (multi-cage). A level may hold several cages. A cage with
//   falloff 0 is global: its blend weight is 1 at every point (inside, and
//   outside by its method's outside behaviour). A cage with falloff f > 0 is
//   local: its weight at a point p is
//     beta(p) = s(d(p) / (f * diag)) inside the cage (winding number >= 1/2
//               at rest), 0 outside,
//   with d the distance from p to the cage's rest surface, diag the diagonal
//   of the cage's rest bounding box and s(t) = 6t^5 - 15t^4 + 10t^3 on [0, 1]
//   (1 beyond): C2, 0 on the cage's boundary, 1 deeper than f * diag. (The
//   paper's own blend could not be read here; this distance blend has the
//   properties the paper asks of it: smooth, 0 at each cage's boundary, 1
//   deep inside, so nothing tears where cages meet.) With S = sum of beta
//   over the level's cages, a point's displacement at the level is
//     D_k(p) = sum_c beta_c(p) D_c(p) / max(1, S) + max(0, 1 - S) D_{k-1}(p)
//   with D_{-1} = 0: a point inside no local cage follows the coarser level,
//   or stays where there is none. Where cages overlap deeply (S >= 1) the
//   blend is a convex combination, so an affine map given to every cage is
//   reproduced exactly (each method reproduces it on its own).
//
// The blend weights are computed once at bind from rest positions; deform is
// a few weight-matrix products per frame. Only the rows with a nonzero weight
// are bound to each cage, so a small hand cage costs what its vertices cost.
//
// Usage:
//   cd::CageStack stack;                          // coarse -> fine
//   stack.levels.push_back({coarse});             // StackCage{name, method, options, rest, posed}
//   stack.levels.push_back({arm, hand});          // hand.falloff = 0.1: a local cage
//   cd::StackBinding b = cd::bind_stack(stack, mesh, options_progress);   // worker
//   stack.levels[0][0].posed = ...;               // any edit, no rebind
//   cd::MatrixX3d P; cd::stack_deform(b, stack, P);
#include <string>
#include <vector>

#include "core/deformer.hpp"

namespace cd {

// One cage (or FFD lattice) in a stack.
struct StackCage {
  std::string name;                  // the file name, for messages
  const Deformer* method = nullptr;  // from cd::all_deformers()
  BindOptions options;
  Control rest;    // the cage's rest shape (#C points)
  MatrixX3d posed; // #C by 3: the rest with this cage's own edit; empty: the rest
  double falloff = 0.0;  // 0: global; > 0: local, the blend width as a fraction of its box diagonal

  // posed - rest (#C by 3), zero when posed is empty.
  MatrixX3d own_edit() const;
};

struct CageStack {
  std::vector<std::vector<StackCage>> levels;  // coarsest first; the last deforms the mesh
  int num_levels() const { return static_cast<int>(levels.size()); }
  int num_cages() const;
};

// The blend weights (#Q by #cages) of points Q (#Q by 3, rest positions) for
// one level's cages, as in the header: 1 for a global cage, the quintic of
// the distance to the surface inside a local cage, 0 outside it.
MatrixXdR blend_weights(const std::vector<StackCage>& level, const MatrixX3d& Q);

// Points bound to levels 0..k of a stack: for each level, the rows that
// level is consulted for and each cage's binding of its nonzero-weight rows.
struct PointsBinding {
  struct CageRows {
    std::vector<int> rows;     // indices into the points
    std::vector<double> beta;  // the blend weight of each row
    Binding binding;           // of those rows only
  };
  struct Level {
    std::vector<int> consulted;  // rows whose displacement this level computes
    std::vector<CageRows> cages;  // one per cage of the level
    std::vector<double> scale;    // per point (#Q): 1 / max(1, S), 0 where not consulted
    std::vector<double> carry;    // per point (#Q): max(0, 1 - S), the coarser level's share
  };
  int num_points = 0;
  std::vector<Level> levels;  // 0..k
};

struct StackBinding {
  // cage_points[k]: the rest points of level k's cages (concatenated in cage
  // order) bound to levels 0..k-1; cage_points[0] binds to nothing.
  std::vector<PointsBinding> cage_points;
  PointsBinding mesh;       // the mesh's vertices bound to every level
  MatrixX3d rest_vertices;  // #V by 3
  std::vector<std::string> notes;  // outside and quad notes of the binds, one sentence each
  double bind_seconds = 0.0;
};

// Binds every level (coarse to fine) and the mesh. Throws InvalidInput for an
// empty stack or level, a cage without a method, a method that does not fit
// the control (FFD needs a lattice, the others a cage), a negative falloff, or
// a pose whose point count differs from its rest; SolverError and Cancelled
// from the methods. A local lattice's domain is its box.
StackBinding bind_stack(const CageStack& stack, const Mesh& mesh, Progress& progress);

// The displacement of every cage (levels x cages, each #C by 3): the coarser
// levels' displacement of its rest points plus its own edit.
std::vector<std::vector<MatrixX3d>> cage_displacements(const StackBinding& b, const CageStack& stack);
// The points of every cage as drawn: rest + its displacement.
std::vector<std::vector<MatrixX3d>> displayed_points(const StackBinding& b, const CageStack& stack);

// The displacement of points bound by pb (#Q by 3), given each cage's
// displacement (cage_displacements).
void points_displacement(const PointsBinding& pb, const CageStack& stack,
                         const std::vector<std::vector<MatrixX3d>>& cage_disp, MatrixX3d& D);

// The mesh's displacement D (#V by 3) and deformed positions P = V_rest + D.
void stack_displacement(const StackBinding& b, const CageStack& stack, MatrixX3d& D);
void stack_deform(const StackBinding& b, const CageStack& stack, MatrixX3d& P);

// The stack's cage k in level order flattened to (level, cage) pairs.
std::vector<std::pair<int, int>> stack_cage_indices(const CageStack& stack);

}  // namespace cd
