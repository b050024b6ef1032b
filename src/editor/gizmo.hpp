#pragma once
// The transform gizmo: drawn with ImGui draw lists at the selection's centre,
// hit-tested in screen space, and turned into an affine map while dragged.
//   translate: three axis arrows, three plane handles, a free screen-plane centre
//   rotate:    three axis rings and a view ring
//   scale:     three axis handles and a uniform centre
// The map is p' = centre + linear * (p - centre) + translation (world space).
// The axes are the columns of `frame` (orthonormal): the world's axes, or a
// selection's own (local) frame; a drag keeps the frame it started with.
#include <glm/glm.hpp>

#include "editor/camera.hpp"

struct ImDrawList;

namespace cd::editor {

enum class GizmoMode { Translate, Rotate, Scale };

enum class GizmoPart {
  None,
  AxisX, AxisY, AxisZ,        // translate/scale along an axis
  PlaneYZ, PlaneXZ, PlaneXY,  // translate in a plane (named by the plane)
  Centre,                     // translate in the screen plane / uniform scale
  RingX, RingY, RingZ, RingView,
};

struct GizmoTransform {
  glm::dmat3 linear{1.0};
  glm::dvec3 translation{0.0};
  glm::dvec3 apply(const glm::dvec3& p, const glm::dvec3& centre) const {
    return centre + linear * (p - centre) + translation;
  }
};

class Gizmo {
 public:
  GizmoMode mode = GizmoMode::Translate;
  float size_px = 95.0f;  // arrow length on screen (scaled by the UI scale)
  glm::dmat3 frame{1.0};  // columns: the gizmo's x, y, z axes in world space (orthonormal)

  // The handle under the mouse (window pixels), or None.
  GizmoPart hit(const Camera& cam, const Viewport& vp, const glm::dvec3& centre, glm::dvec2 mouse) const;
  void draw(ImDrawList* list, const Camera& cam, const Viewport& vp, const glm::dvec3& centre,
            GizmoPart hovered) const;

  void begin_drag(GizmoPart part, const Camera& cam, const Viewport& vp, const glm::dvec3& centre,
                  glm::dvec2 mouse);
  // The map from the drag's start to now. snap: Ctrl held (15 degrees, 0.1
  // scale steps, translation on a grid of a tenth of the gizmo's length).
  GizmoTransform drag(const Camera& cam, const Viewport& vp, glm::dvec2 mouse, bool snap) const;
  bool dragging() const { return active_ != GizmoPart::None; }
  GizmoPart active() const { return active_; }
  void end_drag() { active_ = GizmoPart::None; }

  // Screen position of the tip of an axis arrow (0 x, 1 y, 2 z), for tests.
  glm::dvec2 axis_tip(const Camera& cam, const Viewport& vp, const glm::dvec3& centre, int axis) const;
  double world_length(const Camera& cam, const Viewport& vp, const glm::dvec3& centre) const;
  // The translate handle of the plane normal to axis a (0: YZ, 1: XZ, 2: XY)
  // as a screen quad; false when it is hidden: seen nearly edge-on, or
  // lying over one of the arrows.
  bool plane_quad(const Camera& cam, const Viewport& vp, const glm::dvec3& centre, int a, glm::dvec2 q[4]) const;

 private:
  GizmoPart active_ = GizmoPart::None;
  glm::dvec3 centre_{0.0};
  glm::dvec2 start_mouse_{0.0};
  glm::dvec3 start_point_{0.0};  // on the axis / plane where the drag started
  double start_t_ = 0.0;
  double length_ = 1.0;  // world length of the arrows when the drag started
  glm::dmat3 drag_frame_{1.0};  // the frame when the drag started
  glm::dvec3 axis(int a) const { return active_ != GizmoPart::None ? drag_frame_[a] : frame[a]; }
};

}  // namespace cd::editor
