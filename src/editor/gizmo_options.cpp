// The gizmo's orientation (world or local axes) and pivot (median point,
// bounding-box centre or the 3D cursor), as Blender has them: their keys (L,
// period; the panel's toggles are in selection_panel.cpp), the 3D cursor (Shift+right click on the
// mesh) and the frame and centre the gizmo and the modal transforms use.
#include <imgui.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <glm/gtc/matrix_transform.hpp>

#include "editor/app.hpp"

namespace cd::editor {

glm::dmat3 App::gizmo_frame() const { return ui_.local_axes ? selection_frame() : glm::dmat3(1.0); }

glm::dmat3 App::selection_frame() const {
  if (!has_editable_control()) return glm::dmat3(1.0);
  const ControlState& c = active();
  if (c.rest->is_lattice() || c.rest->num_faces() == 0) return glm::dmat3(1.0);
  // the sum of the area-weighted normals of the faces around the selected
  // vertices (posed): the z axis; x: the world axis least along it, made orthogonal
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

glm::dvec3 App::pivot_point() const {
  if (ui_.pivot == 2 && ui_.cursor_set) return ui_.cursor;
  if (ui_.pivot != 1 || !has_editable_control()) return selection_centre();
  const ControlState& c = active();
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  bool any = false;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) {
      const glm::dvec3 p(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2));
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
      any = true;
    }
  return any ? 0.5 * (lo + hi) : selection_centre();
}

bool App::gizmo_shortcut(const KeyEvent& k) {
  if (k.mods != 0 || ImGui::GetIO().WantCaptureKeyboard || ui_.drag != UiState::Drag::None) return false;
  if (k.key == GLFW_KEY_L) {
    ui_.local_axes = !ui_.local_axes;
    notify(ui_.local_axes ? "Gizmo axes: local (the selection's normal is z)." : "Gizmo axes: world.");
  } else if (k.key == GLFW_KEY_PERIOD) {
    ui_.pivot = (ui_.pivot + 1) % 3;
    notify(std::string("Pivot: ") + kPivotNames[ui_.pivot] +
           (ui_.pivot == 2 && !ui_.cursor_set ? " (Shift+right click on the mesh places it)" : "") + ".");
  } else {
    return false;
  }
  return true;
}

bool App::place_cursor(glm::dvec2 mouse) {
  glm::dvec3 hit;
  if (!pick_mesh(mouse, hit)) return false;
  ui_.cursor = hit;
  ui_.cursor_set = true;
  return true;
}

void App::draw_cursor() {
  if (!ui_.cursor_set) return;
  glm::dvec3 s(0.0);
  if (!camera_.project(ui_.cursor, ui_.viewport, s)) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 p(float(s.x), float(s.y));
  const float r = 9.0f * ui_.ui_scale;
  dl->AddCircle(p, r, IM_COL32(230, 60, 60, 255), 24, 2.0f);
  dl->AddCircle(p, r, IM_COL32(255, 255, 255, 255), 24, 1.0f);
  dl->AddLine(ImVec2(p.x - 1.8f * r, p.y), ImVec2(p.x - 0.5f * r, p.y), IM_COL32(20, 20, 20, 255), 1.5f);
  dl->AddLine(ImVec2(p.x + 0.5f * r, p.y), ImVec2(p.x + 1.8f * r, p.y), IM_COL32(20, 20, 20, 255), 1.5f);
  dl->AddLine(ImVec2(p.x, p.y - 1.8f * r), ImVec2(p.x, p.y - 0.5f * r), IM_COL32(20, 20, 20, 255), 1.5f);
  dl->AddLine(ImVec2(p.x, p.y + 0.5f * r), ImVec2(p.x, p.y + 1.8f * r), IM_COL32(20, 20, 20, 255), 1.5f);
}

}  // namespace cd::editor
