// The gizmo's orientation (world or local axes) and pivot (median point,
// bounding-box centre or the 3D cursor), as Blender has them: their keys (L,
// period; the panel's toggles are in selection_panel.cpp), the 3D cursor (Shift+right click on the
// mesh); the frame and centre they give are in pivot.hpp.
#include <imgui.h>

#include "editor/app.hpp"

namespace cd::editor {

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
