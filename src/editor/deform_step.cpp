// The deformation of a control's pose through a binding (deform_step.hpp).
#include "editor/deform_step.hpp"

#include <omp.h>

#include <algorithm>

namespace cd::editor {

namespace {

Control posed_control(const ControlState& c) {
  Control posed;
  posed.points = c.posed;
  posed.faces = c.rest->faces;
  posed.lattice = c.rest->lattice;
  return posed;
}

void set_threads(const Binding& b) {
  const double work = double(b.num_vertices) * b.num_controls;
  omp_set_num_threads(work > 4e6 ? std::max(1, omp_get_num_procs()) : 1);
}

}  // namespace

void deform_pose(const Deformer& d, const Binding& b, const ControlState& c, const Eigen::RowVector3d& origin,
                 MatrixX3f& out) {
  set_threads(b);
  d.deform(b, posed_control(c), origin, out);
}

void deform_pose(const Deformer& d, const Binding& b, const ControlState& c, MatrixX3d& out) {
  set_threads(b);
  d.deform(b, posed_control(c), out);
}

}  // namespace cd::editor
