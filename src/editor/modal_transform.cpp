#include "editor/modal_transform.hpp"

#include "editor/gl.hpp"  // before GLFW
#include <GLFW/glfw3.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>

namespace cd::editor {
namespace {

glm::dvec3 unit(int axis) {
  glm::dvec3 e(0.0);
  e[axis] = 1.0;
  return e;
}

// The typed number, or nullopt-like NaN when nothing usable was typed.
double typed_value(const std::string& t) {
  if (t.empty() || t == "-" || t == "." || t == "-.") return std::nan("");
  return std::strtod(t.c_str(), nullptr);
}

}  // namespace

glm::dvec3 ModalTransform::axis_direction() const { return axis_local ? local_frame[axis] : unit(axis); }

bool ModalTransform::key(int k) {
  if (k == GLFW_KEY_X || k == GLFW_KEY_Y || k == GLFW_KEY_Z) {
    const int a = k - GLFW_KEY_X;
    if (axis != a) {
      axis = a;
      axis_local = gizmo_local;
    } else if (axis_local == gizmo_local) {
      axis_local = !gizmo_local;
    } else {
      axis = -1;
      axis_local = false;
    }
    return true;
  }
  if (k >= GLFW_KEY_0 && k <= GLFW_KEY_9) typed += char('0' + (k - GLFW_KEY_0));
  else if (k >= GLFW_KEY_KP_0 && k <= GLFW_KEY_KP_9) typed += char('0' + (k - GLFW_KEY_KP_0));
  else if ((k == GLFW_KEY_PERIOD || k == GLFW_KEY_KP_DECIMAL) && typed.find('.') == std::string::npos) typed += '.';
  else if (k == GLFW_KEY_MINUS || k == GLFW_KEY_KP_SUBTRACT) typed = typed.rfind('-', 0) == 0 ? typed.substr(1) : "-" + typed;
  else if (k == GLFW_KEY_BACKSPACE && !typed.empty()) typed.pop_back();
  else return false;
  return true;
}

GizmoTransform modal_transform(const ModalTransform& m, const Camera& cam, const Viewport& vp, glm::dvec2 mouse) {
  GizmoTransform T;
  const double v = typed_value(m.typed);
  glm::dvec3 cs(0.0);
  cam.project(m.centre, vp, cs);
  const glm::dvec2 c(cs.x, cs.y);
  // the screen direction of the locked axis at the pivot, per world unit
  auto screen_axis = [&]() {
    const double L = cam.pixel_size_at(m.centre, vp) * 100.0;
    glm::dvec3 t(0.0);
    cam.project(m.centre + L * m.axis_direction(), vp, t);
    return (glm::dvec2(t.x, t.y) - c) / L;
  };
  switch (m.kind) {
    case ModalTransform::Kind::Grab: {
      if (!std::isnan(v)) {
        T.translation = v * (m.axis < 0 ? unit(0) : m.axis_direction());
        break;
      }
      const glm::dvec2 d = mouse - m.start_mouse;
      if (m.axis < 0) {
        const double px = cam.pixel_size_at(m.centre, vp);
        T.translation = px * (d.x * cam.right() - d.y * cam.up());
      } else {
        const glm::dvec2 s = screen_axis();
        const double s2 = glm::dot(s, s);
        T.translation = s2 > 1e-18 ? glm::dot(d, s) / s2 * m.axis_direction() : glm::dvec3(0.0);
      }
      break;
    }
    case ModalTransform::Kind::Rotate: {
      glm::dvec3 n = m.axis < 0 ? -cam.forward() : m.axis_direction();
      double angle;
      if (!std::isnan(v)) {
        angle = glm::radians(v);
      } else {
        // counter-clockwise on screen (y down) about an axis toward the eye is positive
        const glm::dvec2 a = m.start_mouse - c, b = mouse - c;
        angle = -(std::atan2(b.y, b.x) - std::atan2(a.y, a.x));
        if (glm::dot(n, -cam.forward()) < 0) angle = -angle;
      }
      T.linear = glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, n));
      break;
    }
    case ModalTransform::Kind::Scale: {
      double f = v;
      if (std::isnan(f)) {
        const double r0 = glm::length(m.start_mouse - c);
        f = r0 > 1.0 ? glm::length(mouse - c) / r0 : 1.0;
      }
      if (m.axis < 0) {
        T.linear = glm::dmat3(f);
      } else {
        const glm::dvec3 e = m.axis_direction();
        T.linear = glm::dmat3(1.0) + (f - 1.0) * glm::outerProduct(e, e);
      }
      break;
    }
    case ModalTransform::Kind::None: break;
  }
  return T;
}

std::string ModalTransform::describe(const GizmoTransform& T) const {
  const char* names[] = {"", "Move", "Rotate", "Scale"};
  const char* axes[] = {"X", "Y", "Z"};
  std::string s = names[int(kind)];
  if (axis >= 0) s += std::string(axis_local ? " local " : " world ") + axes[axis];
  char buf[96];
  if (!typed.empty()) {
    std::snprintf(buf, sizeof buf, "  %s%s", typed.c_str(), kind == Kind::Rotate ? " deg" : "");
  } else if (kind == Kind::Grab) {
    std::snprintf(buf, sizeof buf, "  %.4g %.4g %.4g", T.translation.x, T.translation.y, T.translation.z);
  } else {
    std::snprintf(buf, sizeof buf, "  %s", kind == Kind::Rotate ? "(drag around the pivot)" : "(drag from the pivot)");
  }
  return s + buf + "   Enter/click: confirm, Esc/right click: cancel, X/Y/Z: axis (again: other orientation, free), type a value";
}

}  // namespace cd::editor
