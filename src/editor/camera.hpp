#pragma once
// Orbit camera (turntable, Y up) over a viewport rectangle of the window:
// orbit, pan, dolly, frame a box, project and unproject. Window coordinates
// are ImGui's logical pixels, y down.
#include <glm/glm.hpp>

namespace cd::editor {

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 dir;  // unit
};

struct Viewport {
  float x = 0, y = 0, w = 1, h = 1;  // in window (logical) pixels
  bool contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
};

class Camera {
 public:
  glm::dvec3 target{0.0};
  double distance = 3.0;
  double yaw = 0.45;    // radians around +Y
  double pitch = 0.30;  // radians above the horizon
  double fov_y = glm::radians(35.0);
  double scene_radius = 1.0;
  bool ortho = false;  // orthographic: the view's height is what the perspective shows at the target

  glm::dvec3 eye() const;
  glm::dvec3 forward() const;  // unit, from eye to target
  glm::dvec3 right() const;
  glm::dvec3 up() const;
  glm::dmat4 view() const;
  glm::dmat4 projection(double aspect) const;
  glm::dmat4 view_projection(const Viewport& vp) const { return projection(vp.w / vp.h) * view(); }

  void orbit(double dx_px, double dy_px);
  void pan(double dx_px, double dy_px, const Viewport& vp);
  void dolly(double steps);  // > 0 moves closer
  // Frames a sphere (centre, radius) so it fills the viewport.
  void frame(const glm::dvec3& centre, double radius);
  void reset(const glm::dvec3& centre, double radius);
  // Blender's numpad views, orthographic: 1 front (looking along -Z), 3 right
  // side (along -X), 7 top (down -Y); opposite: the back, left and bottom.
  enum class View { Front, Right, Top };
  void set_view(View v, bool opposite);

  // World point -> window pixel; z is NDC depth in [-1,1]. Returns false
  // behind the eye.
  bool project(const glm::dvec3& p, const Viewport& vp, glm::dvec3& out) const;
  Ray ray(double px, double py, const Viewport& vp) const;
  // World length of one pixel at point p.
  double pixel_size_at(const glm::dvec3& p, const Viewport& vp) const;
};

}  // namespace cd::editor
