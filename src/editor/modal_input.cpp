// The editor's side of the modal transforms (modal_transform.hpp): G/R/S
// start one on the selection, keys and the mouse steer it, and it ends as
// one edit on the history or with the points put back.
#include <imgui.h>

#include "editor/app.hpp"
#include "editor/selection_panel.hpp"

namespace cd::editor {

bool App::modal_begin(int glfw_key) {
  if (!has_editable_control() || active().num_selected() == 0 || ui_.drag != UiState::Drag::None) return false;
  ModalTransform m;
  m.kind = glfw_key == GLFW_KEY_G   ? ModalTransform::Kind::Grab
           : glfw_key == GLFW_KEY_R ? ModalTransform::Kind::Rotate
                                    : ModalTransform::Kind::Scale;
  const ImVec2 p = ImGui::GetIO().MousePos;
  m.start_mouse = glm::dvec2(p.x, p.y);
  m.centre = pivot();
  m.gizmo_local = ui_.local_axes;
  m.local_frame = selection_axes(active());
  modal_ = std::move(m);
  begin_pose_edit();
  return true;
}

bool App::modal_key(const KeyEvent& k) {
  if (!modal_.active()) return false;
  if (k.key == GLFW_KEY_ENTER || k.key == GLFW_KEY_KP_ENTER) modal_end(true);
  else if (k.key == GLFW_KEY_ESCAPE) modal_end(false);
  else modal_.key(k.key);
  modal_dirty_ = true;
  return true;  // every key belongs to the transform while it runs
}

void App::modal_update() {
  if (!modal_.active()) return;
  ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsMouseClicked(0)) {
    modal_end(true);
    return;
  }
  if (ImGui::IsMouseClicked(1)) {
    modal_end(false);
    return;
  }
  const glm::dvec2 m(io.MousePos.x, io.MousePos.y);
  if (modal_dirty_ || io.MouseDelta.x != 0 || io.MouseDelta.y != 0) {
    modal_dirty_ = false;
    const GizmoTransform T = modal_transform(modal_, camera_, ui_.viewport, m);
    apply_transform(pose_edit_.before(), T, modal_.centre);
    show_in_fields(ui_, T);
  }
  const std::string text = modal_.describe(modal_transform(modal_, camera_, ui_.viewport, m));
  const Viewport& vp = ui_.viewport;
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const ImVec2 at(vp.x + 10 * ui_.ui_scale, vp.y + 8 * ui_.ui_scale);
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  dl->AddRectFilled(ImVec2(at.x - 4, at.y - 2), ImVec2(at.x + size.x + 4, at.y + size.y + 2), IM_COL32(20, 20, 24, 200), 3);
  dl->AddText(at, IM_COL32(255, 220, 120, 255), text.c_str());
}

void App::modal_end(bool confirm) {
  if (!modal_.active()) return;
  const char* names[] = {"", "Move", "Rotate", "Scale"};
  if (confirm) {
    // the keys typed in this frame count (Enter may arrive with the last digit)
    const ImVec2 p = ImGui::GetIO().MousePos;
    const GizmoTransform T = modal_transform(modal_, camera_, ui_.viewport, glm::dvec2(p.x, p.y));
    apply_transform(pose_edit_.before(), T, modal_.centre);
    show_in_fields(ui_, T);
    commit_pose_edit(names[int(modal_.kind)]);
  } else {
    cancel_pose_edit();
  }
  modal_ = ModalTransform{};
}

}  // namespace cd::editor
