#pragma once
// The render-local origin O of the viewport. The editor's data (mesh, control
// points, strokes, sessions, exports) stay in world coordinates in double;
// what goes to the GPU is expressed relative to O and rounded to float once,
// after subtracting O in double, and the camera's matrices sent with it are
// view * translate(O), formed in double. A mesh in millimetres far from the
// world origin (|x| ~ 3e4, float spacing ~ 2e-3) is then drawn with the float
// spacing of its own size. O is the rest mesh's bounding-box centre, set when
// a mesh is loaded.
#include <Eigen/Core>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

#include "core/types.hpp"

namespace cd::editor {

struct RenderOrigin {
  Eigen::RowVector3d o = Eigen::RowVector3d::Zero();

  // float(P - O), #V by 3.
  MatrixX3f local(const MatrixX3d& P) const { return (P.rowwise() - o).cast<float>(); }
  // World positions of local ones: double(L) + O, #V by 3.
  MatrixX3d world(const MatrixX3f& L) const { return L.cast<double>().rowwise() + o; }
  // Appends float(p - O) to a flat xyz list.
  void push(std::vector<float>& xyz, double x, double y, double z) const {
    xyz.insert(xyz.end(), {static_cast<float>(x - o[0]), static_cast<float>(y - o[1]), static_cast<float>(z - o[2])});
  }
  // translate(O): a world view matrix times this maps local positions.
  glm::dmat4 shift() const { return glm::translate(glm::dmat4(1.0), glm::dvec3(o[0], o[1], o[2])); }
  glm::dvec3 glm_origin() const { return glm::dvec3(o[0], o[1], o[2]); }
};

}  // namespace cd::editor
