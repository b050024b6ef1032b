#include "editor/gizmo.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace cd::editor {
namespace {

const ImU32 kAxisColors[3] = {IM_COL32(232, 72, 72, 255), IM_COL32(120, 204, 64, 255),
                              IM_COL32(72, 136, 240, 255)};
const ImU32 kHover = IM_COL32(255, 214, 64, 255);

int axis_of(GizmoPart p) {
  switch (p) {
    case GizmoPart::AxisX: case GizmoPart::PlaneYZ: case GizmoPart::RingX: return 0;
    case GizmoPart::AxisY: case GizmoPart::PlaneXZ: case GizmoPart::RingY: return 1;
    case GizmoPart::AxisZ: case GizmoPart::PlaneXY: case GizmoPart::RingZ: return 2;
    default: return -1;
  }
}

double seg_dist(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double l2 = glm::dot(ab, ab);
  const double t = l2 > 0 ? std::clamp(glm::dot(p - a, ab) / l2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + t * ab));
}

bool in_convex_quad(glm::dvec2 p, const glm::dvec2 q[4]) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 a = q[i], b = q[(i + 1) % 4];
    const double c = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    else if (s != sign) return false;
  }
  return true;
}

glm::dvec2 to2(const glm::dvec3& v) { return {v.x, v.y}; }
ImVec2 im(glm::dvec2 v) { return ImVec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

glm::dvec2 screen(const Camera& cam, const Viewport& vp, const glm::dvec3& p) {
  glm::dvec3 s(0.0);
  cam.project(p, vp, s);
  return to2(s);
}

// Parameter t of the point of line c + t a closest to the ray.
double closest_on_line(const glm::dvec3& c, const glm::dvec3& a, const Ray& r) {
  const glm::dvec3 w0 = c - r.origin;
  const double b = glm::dot(a, r.dir);
  const double denom = 1.0 - b * b;
  if (std::abs(denom) < 1e-9) return 0.0;
  return (b * glm::dot(r.dir, w0) - glm::dot(a, w0)) / denom;
}

bool ray_plane(const Ray& r, const glm::dvec3& c, const glm::dvec3& n, glm::dvec3& out) {
  const double d = glm::dot(r.dir, n);
  if (std::abs(d) < 1e-9) return false;
  const double t = glm::dot(c - r.origin, n) / d;
  out = r.origin + t * r.dir;
  return true;
}

glm::dvec3 plane_normal(GizmoPart part, const Camera& cam, const glm::dmat3& frame) {
  const int a = axis_of(part);
  if (part == GizmoPart::Centre) return cam.forward();
  return frame[a];
}

// The ring of axis a as a closed screen polyline.
void ring_points(const Camera& cam, const Viewport& vp, const glm::dvec3& c, const glm::dmat3& frame, int a,
                 double radius, glm::dvec2* out, double* facing, int n) {
  const glm::dvec3 u = frame[(a + 1) % 3], v = frame[(a + 2) % 3];
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    const glm::dvec3 dir = std::cos(t) * u + std::sin(t) * v;
    const glm::dvec3 p = c + radius * dir;
    out[i] = screen(cam, vp, p);
    facing[i] = -glm::dot(dir, cam.forward());  // > 0: towards the viewer
  }
}

constexpr int kRingSegments = 72;

}  // namespace

double Gizmo::world_length(const Camera& cam, const Viewport& vp, const glm::dvec3& centre) const {
  return size_px * cam.pixel_size_at(centre, vp);
}

glm::dvec2 Gizmo::axis_tip(const Camera& cam, const Viewport& vp, const glm::dvec3& centre, int a) const {
  return screen(cam, vp, centre + world_length(cam, vp, centre) * axis(a));
}

bool Gizmo::plane_quad(const Camera& cam, const Viewport& vp, const glm::dvec3& c, int a, glm::dvec2 q[4]) const {
  const double L = world_length(cam, vp, c);
  // nearly edge-on, the handle would be a sliver along an arrow
  if (std::abs(glm::dot(axis(a), cam.forward())) < 0.25) return false;
  const glm::dvec3 u = axis((a + 1) % 3) * L, v = axis((a + 2) % 3) * L;
  q[0] = screen(cam, vp, c + 0.25 * u + 0.25 * v);
  q[1] = screen(cam, vp, c + 0.5 * u + 0.25 * v);
  q[2] = screen(cam, vp, c + 0.5 * u + 0.5 * v);
  q[3] = screen(cam, vp, c + 0.25 * u + 0.5 * v);
  // nor over an arrow's shaft (the normal axis's arrow can cross it in some views)
  const glm::dvec2 cs = screen(cam, vp, c);
  for (int b = 0; b < 3; ++b) {
    const glm::dvec2 tip = screen(cam, vp, c + L * axis(b));
    if (glm::length(tip - cs) < 0.15 * size_px) continue;  // not drawn
    const glm::dvec2 base = screen(cam, vp, c + 0.2 * L * axis(b));
    for (int k = 0; k <= 32; ++k)
      if (in_convex_quad(base + (tip - base) * (k / 32.0), q)) return false;
  }
  return true;
}

GizmoPart Gizmo::hit(const Camera& cam, const Viewport& vp, const glm::dvec3& c, glm::dvec2 m) const {
  const double L = world_length(cam, vp, c);
  const glm::dvec2 cs = screen(cam, vp, c);
  const double tol = 8.0;
  const glm::dmat3 fr(axis(0), axis(1), axis(2));
  if (mode == GizmoMode::Rotate) {
    GizmoPart best = GizmoPart::None;
    double best_d = tol;
    glm::dvec2 pts[kRingSegments];
    double facing[kRingSegments];
    for (int a = 0; a < 3; ++a) {
      ring_points(cam, vp, c, fr, a, 0.85 * L, pts, facing, kRingSegments);
      for (int i = 0; i < kRingSegments; ++i) {
        const int j = (i + 1) % kRingSegments;
        // front half preferred: back segments need to be closer
        const double d = seg_dist(m, pts[i], pts[j]) + (facing[i] < -0.05 ? 3.0 : 0.0);
        if (d < best_d) {
          best_d = d;
          best = static_cast<GizmoPart>(static_cast<int>(GizmoPart::RingX) + a);
        }
      }
    }
    if (best != GizmoPart::None) return best;
    const double r = glm::length(m - cs);
    if (std::abs(r - 1.05 * size_px) < tol) return GizmoPart::RingView;
    return GizmoPart::None;
  }
  if (glm::length(m - cs) < 9.0) return GizmoPart::Centre;
  for (int a = 0; a < 3; ++a) {
    const glm::dvec2 tip = screen(cam, vp, c + L * axis(a));
    if (glm::length(tip - cs) < 0.15 * size_px) continue;  // axis points at the viewer
    const glm::dvec2 base = screen(cam, vp, c + 0.2 * L * axis(a));
    if (seg_dist(m, base, tip) < tol) return static_cast<GizmoPart>(static_cast<int>(GizmoPart::AxisX) + a);
  }
  if (mode == GizmoMode::Translate) {
    for (int a = 0; a < 3; ++a) {
      glm::dvec2 q[4];
      if (plane_quad(cam, vp, c, a, q) && in_convex_quad(m, q))
        return static_cast<GizmoPart>(static_cast<int>(GizmoPart::PlaneYZ) + a);
    }
  }
  return GizmoPart::None;
}

void Gizmo::draw(ImDrawList* dl, const Camera& cam, const Viewport& vp, const glm::dvec3& c,
                 GizmoPart hovered) const {
  const double L = world_length(cam, vp, c);
  const glm::dvec2 cs = screen(cam, vp, c);
  const GizmoPart hl = active_ != GizmoPart::None ? active_ : hovered;
  auto color = [&](GizmoPart p, int a) { return p == hl ? kHover : kAxisColors[a]; };
  const glm::dmat3 fr(axis(0), axis(1), axis(2));
  if (mode == GizmoMode::Rotate) {
    glm::dvec2 pts[kRingSegments];
    double facing[kRingSegments];
    dl->AddCircleFilled(im(cs), static_cast<float>(0.85 * size_px), IM_COL32(255, 255, 255, 18), 64);
    for (int a = 0; a < 3; ++a) {
      const auto part = static_cast<GizmoPart>(static_cast<int>(GizmoPart::RingX) + a);
      ring_points(cam, vp, c, fr, a, 0.85 * L, pts, facing, kRingSegments);
      const ImU32 col = color(part, a);
      for (int i = 0; i < kRingSegments; ++i) {
        const int j = (i + 1) % kRingSegments;
        const bool front = facing[i] > -0.05 || facing[j] > -0.05;
        const ImU32 cc = front ? col : ((col & 0x00FFFFFF) | (70u << 24));
        dl->AddLine(im(pts[i]), im(pts[j]), cc, front ? 3.0f : 1.5f);
      }
    }
    dl->AddCircle(im(cs), static_cast<float>(1.05 * size_px),
                  hl == GizmoPart::RingView ? kHover : IM_COL32(230, 230, 230, 200), 72, 2.0f);
    if (active_ != GizmoPart::None) dl->AddLine(im(cs), im(start_mouse_), IM_COL32(255, 255, 255, 120), 1.0f);
    return;
  }
  if (mode == GizmoMode::Translate) {
    for (int a = 0; a < 3; ++a) {
      const auto part = static_cast<GizmoPart>(static_cast<int>(GizmoPart::PlaneYZ) + a);
      glm::dvec2 sq[4];
      if (!plane_quad(cam, vp, c, a, sq)) continue;
      const ImVec2 q[4] = {im(sq[0]), im(sq[1]), im(sq[2]), im(sq[3])};
      const ImU32 col = color(part, a);
      dl->AddConvexPolyFilled(q, 4, (col & 0x00FFFFFF) | (part == hl ? 170u << 24 : 90u << 24));
      dl->AddPolyline(q, 4, col, ImDrawFlags_Closed, 1.5f);
    }
  }
  for (int a = 0; a < 3; ++a) {
    const auto part = static_cast<GizmoPart>(static_cast<int>(GizmoPart::AxisX) + a);
    const glm::dvec2 tip = screen(cam, vp, c + L * axis(a));
    if (glm::length(tip - cs) < 0.15 * size_px) continue;
    const glm::dvec2 base = screen(cam, vp, c + 0.2 * L * axis(a));
    const ImU32 col = color(part, a);
    const glm::dvec2 dir = glm::normalize(tip - cs);
    const glm::dvec2 perp(-dir.y, dir.x);
    if (mode == GizmoMode::Translate) {
      const glm::dvec2 neck = tip - 16.0 * dir;
      dl->AddLine(im(base), im(neck), col, 3.0f);
      dl->AddTriangleFilled(im(tip), im(neck + 6.0 * perp), im(neck - 6.0 * perp), col);
    } else {
      dl->AddLine(im(base), im(tip), col, 3.0f);
      dl->AddRectFilled(im(tip - glm::dvec2(6, 6)), im(tip + glm::dvec2(6, 6)), col);
    }
  }
  const bool centre_hl = hl == GizmoPart::Centre;
  dl->AddCircleFilled(im(cs), 8.0f, centre_hl ? IM_COL32(255, 214, 64, 110) : IM_COL32(255, 255, 255, 40), 24);
  dl->AddCircle(im(cs), 8.0f, centre_hl ? kHover : IM_COL32(240, 240, 240, 230), 24, 2.0f);
}

void Gizmo::begin_drag(GizmoPart part, const Camera& cam, const Viewport& vp, const glm::dvec3& c,
                       glm::dvec2 mouse) {
  drag_frame_ = frame;
  active_ = part;
  centre_ = c;
  start_mouse_ = mouse;
  length_ = world_length(cam, vp, c);
  const Ray r = cam.ray(mouse.x, mouse.y, vp);
  const int a = axis_of(part);
  if (part >= GizmoPart::AxisX && part <= GizmoPart::AxisZ) {
    start_t_ = closest_on_line(c, axis(a), r);
  } else if ((part >= GizmoPart::PlaneYZ && part <= GizmoPart::PlaneXY) || part == GizmoPart::Centre) {
    if (!ray_plane(r, c, plane_normal(part, cam, drag_frame_), start_point_)) start_point_ = c;
  }
}

GizmoTransform Gizmo::drag(const Camera& cam, const Viewport& vp, glm::dvec2 mouse, bool snap) const {
  GizmoTransform T;
  if (active_ == GizmoPart::None) return T;
  const Ray r = cam.ray(mouse.x, mouse.y, vp);
  const int a = axis_of(active_);
  const double step = std::pow(10.0, std::floor(std::log10(length_))) * 0.1;
  auto snap_vec = [&](glm::dvec3 d) {
    if (snap) d = glm::round(d / step) * step;
    return d;
  };
  const glm::dvec2 cs = screen(cam, vp, centre_);
  if (mode == GizmoMode::Translate) {
    if (a >= 0 && active_ <= GizmoPart::AxisZ) {
      const double t = closest_on_line(centre_, axis(a), r);
      T.translation = snap_vec((t - start_t_) * axis(a));
    } else {
      glm::dvec3 p;
      if (ray_plane(r, centre_, plane_normal(active_, cam, drag_frame_), p)) T.translation = snap_vec(p - start_point_);
    }
  } else if (mode == GizmoMode::Rotate) {
    const glm::dvec2 s0 = start_mouse_ - cs, s1 = mouse - cs;
    double dphi = std::atan2(s1.y, s1.x) - std::atan2(s0.y, s0.x);
    const glm::dvec3 ax = active_ == GizmoPart::RingView ? -cam.forward() : axis(a);
    const bool toward_viewer = glm::dot(ax, -cam.forward()) > 0;
    double theta = toward_viewer ? -dphi : dphi;
    theta = std::remainder(theta, 2.0 * M_PI);
    if (snap) theta = std::round(theta / glm::radians(15.0)) * glm::radians(15.0);
    T.linear = glm::dmat3(glm::rotate(glm::dmat4(1.0), theta, ax));
  } else {
    double s = 1.0;
    if (active_ == GizmoPart::Centre) {
      const double d0 = std::max(glm::length(start_mouse_ - cs), 4.0);
      s = glm::length(mouse - cs) / d0;
    } else {
      const glm::dvec2 tip = screen(cam, vp, centre_ + length_ * axis(a));
      const glm::dvec2 dir = tip - cs;
      const double len = std::max(glm::length(dir), 1.0);
      s = 1.0 + glm::dot(mouse - start_mouse_, dir / len) / len;
    }
    if (snap) s = std::round(s * 10.0) / 10.0;
    if (active_ == GizmoPart::Centre) {
      T.linear = glm::dmat3(s);
    } else {
      // along the frame's axis a: F diag F^T
      glm::dmat3 D(1.0);
      D[a][a] = s;
      T.linear = drag_frame_ * D * glm::transpose(drag_frame_);
    }
  }
  return T;
}

}  // namespace cd::editor
