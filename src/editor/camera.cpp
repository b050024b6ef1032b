#include "editor/camera.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace cd::editor {

glm::dvec3 Camera::forward() const {
  const glm::dvec3 back(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw));
  return -back;
}
glm::dvec3 Camera::eye() const { return target - distance * forward(); }
glm::dvec3 Camera::right() const { return glm::normalize(glm::cross(forward(), glm::dvec3(0, 1, 0))); }
glm::dvec3 Camera::up() const { return glm::cross(right(), forward()); }

glm::dmat4 Camera::view() const { return glm::lookAt(eye(), target, up()); }

glm::dmat4 Camera::projection(double aspect) const {
  const double r = std::max(scene_radius, 1e-9);
  const double near_plane = std::max(distance - 4.0 * r, distance * 1e-3);
  const double far_plane = distance + 8.0 * r;
  if (ortho) {
    const double h = distance * std::tan(fov_y / 2), w = h * std::max(aspect, 1e-3);
    return glm::ortho(-w, w, -h, h, near_plane, far_plane);
  }
  return glm::perspective(fov_y, std::max(aspect, 1e-3), near_plane, far_plane);
}

void Camera::set_view(View v, bool opposite) {
  constexpr double kHalfPi = 1.5707963267948966;
  ortho = true;
  switch (v) {
    case View::Front: yaw = opposite ? 2 * kHalfPi : 0.0; pitch = 0.0; break;
    case View::Right: yaw = opposite ? -kHalfPi : kHalfPi; pitch = 0.0; break;
    // a hair off the pole, so right() (forward x +Y) stays defined
    case View::Top: yaw = 0.0; pitch = opposite ? -(kHalfPi - 1e-6) : kHalfPi - 1e-6; break;
  }
}

void Camera::orbit(double dx, double dy) {
  ortho = false;  // as Blender's auto-perspective: orbiting leaves an axis view
  yaw -= dx * 0.008;
  pitch = std::clamp(pitch + dy * 0.008, -1.55, 1.55);
}

void Camera::pan(double dx, double dy, const Viewport& vp) {
  const double s = 2.0 * distance * std::tan(fov_y / 2) / std::max(vp.h, 1.0f);
  target += (-dx * s) * right() + (dy * s) * up();
}

void Camera::dolly(double steps) { distance = std::clamp(distance * std::pow(0.88, steps), scene_radius * 1e-3, scene_radius * 1e3); }

void Camera::frame(const glm::dvec3& c, double radius) {
  target = c;
  radius = std::max(radius, 1e-6);
  distance = radius / std::sin(fov_y / 2) * 1.05;
}

void Camera::reset(const glm::dvec3& c, double radius) {
  ortho = false;
  yaw = 0.45;
  pitch = 0.30;
  scene_radius = std::max(radius, 1e-6);
  frame(c, radius);
}

bool Camera::project(const glm::dvec3& p, const Viewport& vp, glm::dvec3& out) const {
  const glm::dvec4 clip = view_projection(vp) * glm::dvec4(p, 1.0);
  if (clip.w <= 1e-12) return false;
  const glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  out = glm::dvec3(vp.x + (ndc.x * 0.5 + 0.5) * vp.w, vp.y + (0.5 - ndc.y * 0.5) * vp.h, ndc.z);
  return true;
}

Ray Camera::ray(double px, double py, const Viewport& vp) const {
  const glm::dmat4 inv = glm::inverse(view_projection(vp));
  const double nx = (px - vp.x) / vp.w * 2.0 - 1.0;
  const double ny = 1.0 - (py - vp.y) / vp.h * 2.0;
  glm::dvec4 a = inv * glm::dvec4(nx, ny, -1.0, 1.0);
  glm::dvec4 b = inv * glm::dvec4(nx, ny, 1.0, 1.0);
  const glm::dvec3 pa = glm::dvec3(a) / a.w, pb = glm::dvec3(b) / b.w;
  return {pa, glm::normalize(pb - pa)};
}

double Camera::pixel_size_at(const glm::dvec3& p, const Viewport& vp) const {
  const double depth = ortho ? distance : std::max(glm::dot(p - eye(), forward()), 1e-9);
  return 2.0 * depth * std::tan(fov_y / 2) / std::max(vp.h, 1.0f);
}

}  // namespace cd::editor
