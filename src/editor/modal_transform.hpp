#pragma once
// Blender's modal transforms of the selected control points: G moves in the
// view plane, R rotates about the view axis, S scales uniformly; X, Y or Z
// locks to that world axis (again: free); a typed number sets the amount
// (world units along the axis, degrees, or a factor); Enter or a left click
// confirms, Esc or a right click puts the points back.
#include <string>

#include <glm/glm.hpp>

#include "core/mesh.hpp"
#include "editor/camera.hpp"
#include "editor/gizmo.hpp"

namespace cd::editor {

struct ModalTransform {
  enum class Kind { None, Grab, Rotate, Scale };
  Kind kind = Kind::None;
  int axis = -1;           // -1: free; 0, 1, 2: locked to world X, Y, Z
  std::string typed;       // the number typed so far ("" : the mouse decides)
  glm::dvec2 start_mouse{0.0};
  glm::dvec3 centre{0.0};  // the pivot: the selection's centre when it began
  MatrixX3d before;        // #C by 3: the posed points when it began

  bool active() const { return kind != Kind::None; }
  // Applies a key (GLFW key code) to the axis lock or the typed number;
  // true when the key was one of those.
  bool key(int glfw_key);
  // "Move X 0.25" and the like, for the viewport's header.
  std::string describe(const GizmoTransform& T) const;
};

// The transform for the mouse at `mouse` (window pixels) or for the typed
// number: about m.centre, in world space.
GizmoTransform modal_transform(const ModalTransform& m, const Camera& cam, const Viewport& vp, glm::dvec2 mouse);

}  // namespace cd::editor
