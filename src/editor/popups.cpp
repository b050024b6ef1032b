// The modal popups (popups.hpp).
#include "editor/popups.hpp"

#include <imgui.h>

#include <filesystem>

#include "editor/panels.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {
namespace {

bool key_pressed(ImGuiKey key) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key), false); }

void centre_next_window() {
  const ImGuiViewport* mv = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(mv->Size.x * 0.5f, mv->Size.y * 0.5f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
}

void draw_error(UiState& ui) {
  if (ui.error_pending && !ImGui::IsPopupOpen("Error")) ImGui::OpenPopup("Error");
  centre_next_window();
  ImGui::SetNextWindowSizeConstraints(ImVec2(320 * ui.ui_scale, 0), ImVec2(640 * ui.ui_scale, 600 * ui.ui_scale));
  if (!ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::PushTextWrapPos(600 * ui.ui_scale);
  ImGui::TextUnformatted(ui.error_message.c_str());
  ImGui::PopTextWrapPos();
  ImGui::Spacing();
  ImGui::TextDisabled("Your work is kept.");
  if (labelled_button(ui, "OK", 120) || key_pressed(ImGuiKey_Enter) || key_pressed(ImGuiKey_KeyPadEnter) ||
      key_pressed(ImGuiKey_Escape)) {
    ui.error_pending = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

// The choices run after EndPopup: an action may open another popup.
void draw_no_cage(UiState& ui, bool browser_visible, const PopupActions& act) {
  if (ui.prompt_no_cage && !ui.error_pending && !browser_visible) {
    ImGui::OpenPopup("No cage");
    ui.prompt_no_cage = false;
  }
  centre_next_window();
  if (!ImGui::BeginPopupModal("No cage", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  const std::function<void()>* chosen = nullptr;
  ImGui::TextUnformatted("This mesh has no cage. Deform it with:");
  if (labelled_button(ui, "FFD lattice around the mesh", 300)) chosen = &act.use_lattice;
  if (labelled_button(ui, "Enclosing box cage (MVC)", 300)) chosen = &act.box_cage;
  if (labelled_button(ui, "Make cage (automatic, then MVC)", 300)) chosen = &act.make_cage;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A closed cage around the mesh, computed on a worker (with a progress bar and Cancel), "
                      "then bound with mean value coordinates.");
  if (labelled_button(ui, "Open a cage file...", 300)) chosen = &act.browse_cage;
  const bool close = labelled_button(ui, "Close", 300) || key_pressed(ImGuiKey_Escape);
  if (chosen || close) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  if (chosen && *chosen) (*chosen)();
}

void draw_dropped(UiState& ui, const PopupActions& act) {
  if (!ui.dropped_path.empty() && !ImGui::IsPopupOpen("Open dropped file")) ImGui::OpenPopup("Open dropped file");
  centre_next_window();
  if (!ImGui::BeginPopupModal("Open dropped file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  const std::function<void(const std::string&)>* chosen = nullptr;
  ImGui::Text("Open %s as", std::filesystem::path(ui.dropped_path).filename().string().c_str());
  if (labelled_button(ui, "Mesh", 120)) chosen = &act.open_mesh;
  ImGui::SameLine();
  if (labelled_button(ui, "Cage / lattice", 120)) chosen = &act.open_cage;
  ImGui::SameLine();
  if (labelled_button(ui, "Pose", 80)) chosen = &act.open_pose;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The cage or lattice in use, moved: the same vertices, posed.");
  ImGui::SameLine();
  const bool cancel = labelled_button(ui, "Cancel", 80) || key_pressed(ImGuiKey_Escape);
  const std::string path = ui.dropped_path;
  if (chosen || cancel) {
    ui.dropped_path.clear();
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
  if (chosen && *chosen) (*chosen)(path);
}

}  // namespace

void draw_popups(UiState& ui, bool browser_visible, const PopupActions& act) {
  draw_error(ui);
  draw_no_cage(ui, browser_visible, act);
  draw_dropped(ui, act);
  draw_shortcuts(ui);
}

}  // namespace cd::editor
