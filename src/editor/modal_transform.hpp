#pragma once
// Blender's modal transforms of the selected control points: G moves in the
// view plane, R rotates about the view axis, S scales uniformly; X, Y or Z
// locks to that axis of the gizmo's orientation (local or world), pressed
// again to that axis of the other orientation, a third time: free; a typed
// number sets the amount (units along the axis, degrees, or a factor); Enter
// or a left click confirms, Esc or a right click puts the points back.
#include <string>

#include <glm/glm.hpp>

#include "core/mesh.hpp"
#include "editor/camera.hpp"
#include "editor/gizmo.hpp"

namespace cd::editor {

struct ModalTransform {
  enum class Kind { None, Grab, Rotate, Scale };
  Kind kind = Kind::None;
  int axis = -1;           // -1: free; 0, 1, 2: locked to X, Y, Z of the orientation below
  bool axis_local = false;  // the lock is along local_frame's column `axis` (else the world's)
  bool gizmo_local = false;  // the gizmo's orientation when it began: the first press of X/Y/Z takes it
  glm::dmat3 local_frame{1.0};  // the selection's local axes (columns, orthonormal) when it began
  std::string typed;       // the number typed so far ("" : the mouse decides)
  glm::dvec2 start_mouse{0.0};
  glm::dvec3 centre{0.0};  // the pivot: the selection's centre when it began

  bool active() const { return kind != Kind::None; }
  // The unit world vector of the axis lock; needs axis >= 0.
  glm::dvec3 axis_direction() const;
  // Applies a key (GLFW key code) to the axis lock or the typed number;
  // true when the key was one of those. X/Y/Z: a new axis locks in the
  // gizmo's orientation; the same axis again switches to the other
  // orientation, then frees it.
  bool key(int glfw_key);
  // "Move local X 0.25" and the like, for the viewport's header.
  std::string describe(const GizmoTransform& T) const;
};

// The transform for the mouse at `mouse` (window pixels) or for the typed
// number: about m.centre, in world space.
GizmoTransform modal_transform(const ModalTransform& m, const Camera& cam, const Viewport& vp, glm::dvec2 mouse);

}  // namespace cd::editor
