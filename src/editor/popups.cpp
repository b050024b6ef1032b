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

// "2026-12-12T07:30:05Z" -> "2026-12-12 07:30 UTC"
std::string readable_time(const std::string& iso) {
  if (iso.size() < 16) return iso.empty() ? "an earlier run" : iso;
  return iso.substr(0, 10) + " " + iso.substr(11, 5) + " UTC";
}

}  // namespace

void draw_popups(UiState& ui, bool browser_visible, const PopupActions& act) {
  draw_error(ui);
  draw_no_cage(ui, browser_visible, act);
  draw_dropped(ui, act);
  draw_shortcuts(ui);
}

ReplaceChoice draw_replace_prompt(UiState& ui, bool browser_visible, const ReplaceQuestion& q) {
  const char* title = "Unsaved changes";
  if (!ImGui::IsPopupOpen(title) && !ui.error_pending && !browser_visible) ImGui::OpenPopup(title);
  centre_next_window();
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return ReplaceChoice::None;
  if (q.mesh) {
    ImGui::Text("The changes to %s are not saved.", q.document.c_str());
    ImGui::Text("Open %s anyway?", q.next.c_str());
  } else {
    ImGui::Text("The %s in use is posed.", q.lattice ? "lattice" : "cage");
    ImGui::Text("Open %s in its place? Its pose and its edits go.", q.next.c_str());
  }
  ImGui::Spacing();
  ReplaceChoice choice = ReplaceChoice::None;
  if (q.can_save) {
    if (labelled_button(ui, "Save and open", 130)) choice = ReplaceChoice::SaveAndOpen;
    ImGui::SameLine();
  }
  if (labelled_button(ui, "Discard and open", 130)) choice = ReplaceChoice::DiscardAndOpen;
  ImGui::SameLine();
  if (labelled_button(ui, "Cancel##replace", 90) || key_pressed(ImGuiKey_Escape)) choice = ReplaceChoice::Cancel;
  if (!q.can_save) ImGui::TextDisabled("Cancel, then Ctrl+S, to save them first.");
  if (choice != ReplaceChoice::None) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return choice;
}

RecoveryChoice draw_recovery_prompt(UiState& ui, bool browser_visible, const RecoveryInfo& r) {
  if (ui.error_pending || browser_visible) return RecoveryChoice::None;
  const char* title = "Restore unsaved work?";
  if (!ImGui::IsPopupOpen(title)) ImGui::OpenPopup(title);
  centre_next_window();
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return RecoveryChoice::None;
  ImGui::Text("Restore unsaved work from %s?", readable_time(r.saved_at).c_str());
  if (r.source.empty()) ImGui::TextDisabled("An untitled document, autosaved before the editor closed.");
  else ImGui::TextDisabled("Changes to %s, autosaved before the editor closed.", r.source.c_str());
  ImGui::Spacing();
  RecoveryChoice choice = RecoveryChoice::None;
  if (labelled_button(ui, "Restore", 120) || key_pressed(ImGuiKey_Enter) || key_pressed(ImGuiKey_KeyPadEnter))
    choice = RecoveryChoice::Restore;
  ImGui::SameLine();
  if (labelled_button(ui, "Discard", 120)) choice = RecoveryChoice::Discard;
  ImGui::SameLine();
  if (labelled_button(ui, "Later", 80) || key_pressed(ImGuiKey_Escape)) choice = RecoveryChoice::Later;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Keep the copy; it is offered again at the next start.");
  if (choice != RecoveryChoice::None) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
  return choice;
}

}  // namespace cd::editor
