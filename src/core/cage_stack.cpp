#include "core/cage_stack.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/errors.hpp"
#include "core/geometry.hpp"

namespace cd {

MatrixX3d StackCage::own_edit() const {
  if (posed.rows() == 0) return MatrixX3d::Zero(rest.num_points(), 3);
  return posed - rest.points;
}

int CageStack::num_cages() const {
  int n = 0;
  for (const auto& level : levels) n += static_cast<int>(level.size());
  return n;
}

std::vector<std::pair<int, int>> stack_cage_indices(const CageStack& stack) {
  std::vector<std::pair<int, int>> out;
  for (int k = 0; k < stack.num_levels(); ++k)
    for (int c = 0; c < static_cast<int>(stack.levels[k].size()); ++c) out.emplace_back(k, c);
  return out;
}

namespace {

// s(t) = 6t^5 - 15t^4 + 10t^3 on [0, 1], 0 below, 1 above.
double smoother_step(double t) {
  if (t <= 0) return 0;
  if (t >= 1) return 1;
  return t * t * t * (t * (6 * t - 15) + 10);
}

// Blend weight of p for a local cage (falloff > 0), on its rest shape.
double local_weight(const StackCage& cage, const Eigen::Vector3d& p, double width) {
  const Control& c = cage.rest;
  double d = 0;
  if (c.is_lattice()) {
    // A lattice's domain is its box: the distance to the box's boundary from inside.
    const Eigen::Vector3d lo = c.lattice->origin, hi = c.lattice->origin + c.lattice->extent;
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) return 0;
    d = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
  } else {
    if (winding_number(c.points, c.faces, p) < 0.5) return 0;
    d = std::numeric_limits<double>::infinity();
    for (int f = 0; f < c.num_faces(); ++f) {
      const Eigen::Vector3d a = c.points.row(c.faces(f, 0)).transpose();
      const Eigen::Vector3d b = c.points.row(c.faces(f, 1)).transpose();
      const Eigen::Vector3d e = c.points.row(c.faces(f, 2)).transpose();
      const Eigen::Vector3d w = closest_point_barycentric(p, a, b, e);
      d = std::min(d, (p - (w[0] * a + w[1] * b + w[2] * e)).norm());
    }
  }
  return smoother_step(d / width);
}

Control with_points(const Control& rest, const MatrixX3d& points) {
  Control c = rest;
  c.points = points;
  return c;
}

// Binds Q (#Q by 3) to levels 0..last of the stack.
PointsBinding bind_points(const CageStack& stack, int last, const MatrixX3d& Q,
                          std::vector<std::string>& notes, Progress& progress) {
  PointsBinding pb;
  pb.num_points = static_cast<int>(Q.rows());
  pb.levels.resize(last + 1);
  std::vector<int> consulted(pb.num_points);
  for (int i = 0; i < pb.num_points; ++i) consulted[i] = i;
  for (int k = last; k >= 0; --k) {
    const std::vector<StackCage>& level = stack.levels[k];
    PointsBinding::Level& L = pb.levels[k];
    L.consulted = consulted;
    L.scale.assign(pb.num_points, 0.0);
    L.carry.assign(pb.num_points, 0.0);
    const MatrixX3d Qk = Q(consulted, Eigen::all);
    const MatrixXdR beta = blend_weights(level, Qk);
    std::vector<int> next;
    for (int r = 0; r < static_cast<int>(consulted.size()); ++r) {
      const double S = beta.row(r).sum();
      L.scale[consulted[r]] = 1.0 / std::max(1.0, S);
      L.carry[consulted[r]] = std::max(0.0, 1.0 - S);
      if (S < 1.0) next.push_back(consulted[r]);
    }
    L.cages.resize(level.size());
    for (std::size_t c = 0; c < level.size(); ++c) {
      PointsBinding::CageRows& cr = L.cages[c];
      for (int r = 0; r < static_cast<int>(consulted.size()); ++r)
        if (beta(r, Eigen::Index(c)) > 0) {
          cr.rows.push_back(consulted[r]);
          cr.beta.push_back(beta(r, Eigen::Index(c)));
        }
      if (cr.rows.empty()) continue;
      Mesh sub;
      sub.V = Q(cr.rows, Eigen::all);
      progress.set_stage("binding " + level[c].name);
      cr.binding = level[c].method->bind(sub, level[c].rest, level[c].options, progress);
      if (!cr.binding.outside_note.empty()) notes.push_back(level[c].name + ": " + cr.binding.outside_note);
      if (!cr.binding.quad_note.empty()) notes.push_back(level[c].name + ": " + cr.binding.quad_note);
      for (const std::string& w : cr.binding.warnings) notes.push_back(level[c].name + ": " + w);
    }
    consulted = std::move(next);
    if (consulted.empty()) {
      for (int j = k - 1; j >= 0; --j) {
        pb.levels[j].scale.assign(pb.num_points, 0.0);
        pb.levels[j].carry.assign(pb.num_points, 0.0);
        pb.levels[j].cages.resize(stack.levels[j].size());
      }
      break;
    }
  }
  return pb;
}

}  // namespace

MatrixXdR blend_weights(const std::vector<StackCage>& level, const MatrixX3d& Q) {
  const int n = static_cast<int>(Q.rows());
  const int m = static_cast<int>(level.size());
  MatrixXdR beta(n, m);
  for (int c = 0; c < m; ++c) {
    const StackCage& cage = level[c];
    if (cage.falloff <= 0) {
      beta.col(c).setOnes();
      continue;
    }
    const double width = cage.falloff * bounding_box(cage.rest.points).diagonal();
#pragma omp parallel for schedule(dynamic, 64)
    for (int i = 0; i < n; ++i) beta(i, c) = local_weight(cage, Q.row(i).transpose(), width);
  }
  return beta;
}

StackBinding bind_stack(const CageStack& stack, const Mesh& mesh, Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  if (stack.levels.empty() || stack.num_cages() == 0)
    throw InvalidInput("the cage stack has no cage; add a cage before binding.");
  for (const auto& level : stack.levels) {
    if (level.empty()) throw InvalidInput("a level of the cage stack has no cage; remove the empty level.");
    for (const StackCage& c : level) {
      if (!c.method) throw InvalidInput(c.name + " has no deformation method; choose one.");
      if (c.method->needs_lattice() != c.rest.is_lattice())
        throw InvalidInput(c.name + (c.rest.is_lattice() ? " is an FFD lattice but its method is "
                                                         : " is a cage but its method is ") +
                           std::string(c.method->label()) + "; use FFD for lattices and a cage method for cages.");
      if (c.falloff < 0 || !std::isfinite(c.falloff))
        throw InvalidInput(c.name + " has a negative or non-finite falloff; use 0 (global) or a fraction such as 0.1.");
      if (c.posed.rows() != 0 && c.posed.rows() != c.rest.num_points())
        throw InvalidInput(c.name + " is posed with " + std::to_string(c.posed.rows()) + " points but its rest has " +
                           std::to_string(c.rest.num_points()) + "; the pose belongs to another cage.");
    }
  }
  StackBinding b;
  b.cage_points.resize(stack.levels.size());
  for (int k = 1; k < stack.num_levels(); ++k) {
    int rows = 0;
    for (const StackCage& c : stack.levels[k]) rows += c.rest.num_points();
    MatrixX3d Q(rows, 3);
    int at = 0;
    for (const StackCage& c : stack.levels[k]) {
      Q.middleRows(at, c.rest.num_points()) = c.rest.points;
      at += c.rest.num_points();
    }
    std::vector<std::string> ignored;  // cage points outside a coarser cage are expected
    b.cage_points[k] = bind_points(stack, k - 1, Q, ignored, progress);
  }
  b.mesh = bind_points(stack, stack.num_levels() - 1, mesh.V, b.notes, progress);
  b.rest_vertices = mesh.V;
  b.bind_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

void points_displacement(const PointsBinding& pb, const CageStack& stack,
                         const std::vector<std::vector<MatrixX3d>>& cage_disp, MatrixX3d& D) {
  D.setZero(pb.num_points, 3);
  MatrixX3d coarser = MatrixX3d::Zero(pb.num_points, 3);
  MatrixX3f Dc;
  for (int k = 0; k < static_cast<int>(pb.levels.size()); ++k) {
    const PointsBinding::Level& L = pb.levels[k];
    // One cage with full weight at every point (a global level): its
    // displacement as it is, no blend (the per-frame path of a hierarchy).
    if (L.cages.size() == 1 && static_cast<int>(L.cages[0].rows.size()) == pb.num_points &&
        std::all_of(L.cages[0].beta.begin(), L.cages[0].beta.end(), [](double b) { return b == 1.0; })) {
      const StackCage& cage = stack.levels[k][0];
      const Control posed = with_points(cage.rest, cage.rest.points + cage_disp[k][0]);
      cage.method->displacement(L.cages[0].binding, posed, Dc);
      coarser = Dc.cast<double>();
      continue;
    }
    MatrixX3d Dk = MatrixX3d::Zero(pb.num_points, 3);
    for (std::size_t c = 0; c < L.cages.size(); ++c) {
      const PointsBinding::CageRows& cr = L.cages[c];
      if (cr.rows.empty()) continue;
      const StackCage& cage = stack.levels[k][c];
      const Control posed = with_points(cage.rest, cage.rest.points + cage_disp[k][c]);
      cage.method->displacement(cr.binding, posed, Dc);
      for (std::size_t r = 0; r < cr.rows.size(); ++r)
        Dk.row(cr.rows[r]) += cr.beta[r] * Dc.row(Eigen::Index(r)).cast<double>();
    }
    for (int i : L.consulted) Dk.row(i) = L.scale[i] * Dk.row(i) + L.carry[i] * coarser.row(i);
    coarser = std::move(Dk);
  }
  D = std::move(coarser);
}

std::vector<std::vector<MatrixX3d>> cage_displacements(const StackBinding& b, const CageStack& stack) {
  std::vector<std::vector<MatrixX3d>> disp(stack.levels.size());
  for (int k = 0; k < stack.num_levels(); ++k) {
    MatrixX3d from_parent;
    if (k > 0) {
      std::vector<std::vector<MatrixX3d>> upper(disp.begin(), disp.begin() + k);
      points_displacement(b.cage_points[k], stack, upper, from_parent);
    }
    int at = 0;
    for (const StackCage& c : stack.levels[k]) {
      MatrixX3d d = c.own_edit();
      if (k > 0) d += from_parent.middleRows(at, c.rest.num_points());
      at += c.rest.num_points();
      disp[k].push_back(std::move(d));
    }
  }
  return disp;
}

std::vector<std::vector<MatrixX3d>> displayed_points(const StackBinding& b, const CageStack& stack) {
  auto disp = cage_displacements(b, stack);
  for (int k = 0; k < stack.num_levels(); ++k)
    for (std::size_t c = 0; c < stack.levels[k].size(); ++c) disp[k][c] += stack.levels[k][c].rest.points;
  return disp;
}

void stack_displacement(const StackBinding& b, const CageStack& stack, MatrixX3d& D) {
  points_displacement(b.mesh, stack, cage_displacements(b, stack), D);
}

void stack_deform(const StackBinding& b, const CageStack& stack, MatrixX3d& P) {
  MatrixX3d D;
  stack_displacement(b, stack, D);
  P = b.rest_vertices + D;
}

}  // namespace cd
