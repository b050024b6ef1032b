// The levels section of the side panel (levels_panel.hpp).
#include "editor/levels_panel.hpp"

#include <imgui.h>

#include <filesystem>

#include "editor/colormap.hpp"
#include "editor/panels.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {
namespace {
namespace fs = std::filesystem;

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

// The fine cage and its local cages as rows, the edited local cage's falloff
// and Remove, and "Add local cage...".
void draw_locals(const Document& doc, UiState& ui, const LevelsFacts& f, const LevelsActions& act) {
  const int n = static_cast<int>(doc.locals.size());
  const bool local_editing = f.local_active >= 0 && f.local_active < n;
  if (n > 0) {
    ImGui::TextDisabled("cages at the fine level%s", f.locals_binding ? " (binding...)" : "");
    if (ImGui::Selectable(("fine: " + file_name(doc.cage.source)).c_str(), !local_editing && !f.parent_editing))
      act.edit_fine();
    note_item_centre(ui, level_row_name(0).c_str());
    for (int i = 0; i < n; ++i) {
      ImGui::PushID(i);
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(kLocalCageColor.r, kLocalCageColor.g, kLocalCageColor.b, 1.0f));
      if (ImGui::Selectable(("local: " + file_name(doc.locals[i].meta.path)).c_str(), f.local_active == i))
        act.edit_local(i);
      ImGui::PopStyleColor();
      note_item_centre(ui, level_row_name(i + 1).c_str());
      ImGui::PopID();
    }
    if (local_editing) {
      float falloff = static_cast<float>(doc.locals[f.local_active].meta.falloff);
      ImGui::SetNextItemWidth(120.0f * ui.ui_scale);
      ImGui::SliderFloat("falloff", &falloff, 0.0f, 1.0f, "%.2f");
      // rebound once the slider is let go, not at every step of it
      if (ImGui::IsItemDeactivatedAfterEdit()) act.set_falloff(f.local_active, falloff);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The blend width as a fraction of the cage's size: 0 moves the whole mesh as this cage "
                          "says, larger fades it out more gently towards the cage's surface.");
      ImGui::SameLine();
      if (labelled_button(ui, "Remove##local")) act.remove_local(f.local_active);
    }
  }
  if (labelled_button(ui, "Add local cage...")) act.add_local();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A closed cage around part of the mesh, beside this cage: it moves what is inside it.");
}

// "Edit rest shape" (Ctrl+R), the rest cage's findings, "Apply pose as rest".
void draw_rest(UiState& ui, const LevelsFacts& f, const LevelsActions& act) {
  bool on = f.rest_mode;
  if (ImGui::Checkbox("Edit rest shape", &on)) act.toggle_rest();
  note_item_centre(ui, "Edit rest shape");
  ImGui::SameLine();
  ImGui::TextDisabled("Ctrl+R");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Moves change the cage's rest shape (fit it to the mesh before posing);\n"
                      "the binding is recomputed as you edit.");
  if (f.rest_mode) {
    if (f.rest_checking) {
      ImGui::TextDisabled("checking the rest cage...");
    } else if (f.rest_findings.empty()) {
      ImGui::TextDisabled("The rest cage encloses the mesh and does not cross itself.");
    } else {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.75f, 0.3f, 1.0f));
      ImGui::TextWrapped("%s", f.rest_findings.c_str());
      ImGui::PopStyleColor();
    }
  }
  if (labelled_button(ui, "Apply pose as rest")) act.apply_pose_as_rest();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The cage's pose becomes its rest shape; the mesh is rebound to it.");
  ImGui::Spacing();
}

}  // namespace

std::string level_row_name(int r) { return "level row " + std::to_string(r); }

void draw_levels_section(const Document& doc, UiState& ui, const LevelsFacts& f, const LevelsActions& act) {
  if (doc.mode == Mode::Ffd || doc.mode == Mode::VectorField || !doc.cage.valid()) return;
  ImGui::TextDisabled("LEVELS");
  if (!doc.parent.valid()) {
    if (labelled_button(ui, "Add coarse cage...")) act.add_coarse();
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("A coarser cage that moves this cage's vertices; edit either level, in any order.");
  } else {
    const bool local_editing = f.local_active >= 0 && f.local_active < static_cast<int>(doc.locals.size());
    if (ImGui::RadioButton("Coarse", f.parent_editing)) act.edit_coarse();
    note_item_centre(ui, "Coarse");
    ImGui::SameLine();
    ImGui::TextDisabled("PgUp");
    ImGui::SameLine();
    if (ImGui::RadioButton("Fine", !f.parent_editing && !local_editing)) act.edit_fine();
    note_item_centre(ui, "Fine");
    ImGui::SameLine();
    ImGui::TextDisabled("PgDn");
    ImGui::TextDisabled("coarse: %s (%d points)%s", file_name(doc.parent.source).c_str(), doc.parent.size(),
                        f.parent_binding ? ", binding..." : "");
    if (labelled_button(ui, "Remove coarse cage")) act.remove_coarse();
  }
  draw_locals(doc, ui, f, act);
  ImGui::Spacing();
  if (!f.parent_editing) draw_rest(ui, f, act);
}

}  // namespace cd::editor
