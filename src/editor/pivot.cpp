#include "editor/pivot.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>

namespace cd::editor {

glm::dvec3 selection_centre(const ControlState& c) {
  glm::dvec3 s(0.0);
  int n = 0;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) {
      s += glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2));
      ++n;
    }
  return n ? s / double(n) : s;
}

glm::dmat3 selection_axes(const ControlState& c) {
  if (!c.valid() || c.rest->is_lattice() || c.rest->num_faces() == 0) return glm::dmat3(1.0);
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  const MatrixX3i& F = c.rest->faces;
  for (int f = 0; f < F.rows(); ++f) {
    if (!c.selected[F(f, 0)] && !c.selected[F(f, 1)] && !c.selected[F(f, 2)]) continue;
    const Eigen::Vector3d a = c.posed.row(F(f, 0)).transpose(), b = c.posed.row(F(f, 1)).transpose(),
                          d = c.posed.row(F(f, 2)).transpose();
    const Eigen::Vector3d fn = (b - a).cross(d - a);
    for (int k = 0; k < 3; ++k)
      if (c.selected[F(f, k)]) n += fn;
  }
  if (n.norm() < 1e-12 * std::max(1.0, c.posed.cwiseAbs().maxCoeff())) return glm::dmat3(1.0);
  n.normalize();
  int least = 0;
  n.cwiseAbs().minCoeff(&least);
  Eigen::Vector3d x = Eigen::Vector3d::Unit(least);
  x = (x - x.dot(n) * n).normalized();
  const Eigen::Vector3d y = n.cross(x);
  return glm::dmat3(glm::dvec3(x.x(), x.y(), x.z()), glm::dvec3(y.x(), y.y(), y.z()), glm::dvec3(n.x(), n.y(), n.z()));
}

glm::dvec3 pivot_point(const ControlState& c, int pivot, const std::optional<glm::dvec3>& cursor) {
  if (pivot == 2 && cursor) return *cursor;
  if (pivot != 1) return selection_centre(c);
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) {
      const glm::dvec3 p(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2));
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
      any = true;
    }
  return any ? 0.5 * (lo + hi) : selection_centre(c);
}

}  // namespace cd::editor
