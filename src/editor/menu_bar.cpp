// The main menu bar (menu_bar.hpp).
#include "editor/menu_bar.hpp"

#include <imgui.h>

#include <filesystem>

#include "editor/ui_state.hpp"

namespace cd::editor {
namespace {

void file_menu(const Document& doc, const MenuFacts& f, const MenuActions& act) {
  const bool mesh = doc.mesh != nullptr;
  if (ImGui::MenuItem("Open session...", "Ctrl+O")) act.browse(FilePurpose::OpenSession);
  if (ImGui::MenuItem("Save session", "Ctrl+S", false, mesh)) act.save_session();
  if (ImGui::MenuItem("Save session as...", "Ctrl+Shift+S", false, mesh)) act.browse(FilePurpose::SaveSession);
  ImGui::Separator();
  if (ImGui::MenuItem("Open mesh...")) act.browse(FilePurpose::OpenMesh);
  if (ImGui::MenuItem("Open cage or lattice...", "Ctrl+Shift+O", false, mesh)) act.browse(FilePurpose::OpenCage);
  if (ImGui::MenuItem("Open pose (the cage or lattice, moved)...", nullptr, false, f.editable))
    act.browse(FilePurpose::OpenPose);
  if (ImGui::MenuItem("Add local cage...", nullptr, false,
                      doc.cage.valid() && doc.mode != Mode::Ffd && doc.mode != Mode::VectorField))
    act.browse(FilePurpose::OpenLocalCage);
  const bool any_recent = f.recent && !f.recent->empty();
  if (ImGui::BeginMenu("Open recent", any_recent)) {
    for (const std::string& r : *f.recent) {
      if (ImGui::MenuItem(std::filesystem::path(r).filename().string().c_str())) act.open_recent(r);
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
    }
    ImGui::EndMenu();
  }
  if (ImGui::MenuItem("Box cage around the mesh", nullptr, false, mesh)) act.box_cage();
  if (ImGui::MenuItem("Make cage (automatic)", nullptr, false, mesh && !f.making_cage)) act.make_cage();
  ImGui::Separator();
  if (ImGui::MenuItem("Export deformed OBJ...", "Ctrl+E", false, mesh)) act.browse(FilePurpose::ExportObj);
  if (ImGui::MenuItem("Export posed cage or lattice...", "Ctrl+Alt+E", false, f.control))
    act.browse(FilePurpose::ExportPosedControl);
  if (ImGui::MenuItem("Export weights (.npy)...", "Ctrl+Shift+E", false, f.binding))
    act.browse(FilePurpose::ExportWeights);
  if (ImGui::MenuItem("Export sequence...", nullptr, false, !doc.track.empty() && f.bound))
    act.browse(FilePurpose::ExportSequence);
  if (ImGui::MenuItem("Screenshot (PNG)...", "F12")) act.browse(FilePurpose::Screenshot);
  ImGui::Separator();
  if (ImGui::MenuItem("Quit", "Ctrl+Q")) act.quit();
}

void edit_menu(const MenuFacts& f, const MenuActions& act) {
  if (ImGui::MenuItem("Undo", "Ctrl+Z", false, f.can_undo)) act.undo();
  if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z / Ctrl+Y", false, f.can_redo)) act.redo();
  ImGui::Separator();
  if (ImGui::MenuItem("Select all", "A", false, f.editable)) act.select_all(true);
  if (ImGui::MenuItem("Select none", "Alt+A", false, f.editable)) act.select_all(false);
  ImGui::Separator();
  if (ImGui::MenuItem("Reset pose", nullptr, false, f.editable)) act.reset_pose();
}

void view_menu(const Document& doc, UiState& ui, const MenuFacts& f, const MenuActions& act) {
  if (ImGui::MenuItem("Frame selection", "F")) act.frame(false);
  if (ImGui::MenuItem("Frame all", "Home")) act.frame(true);
  if (ImGui::MenuItem("Reset camera", nullptr, false, doc.mesh != nullptr)) act.reset_camera();
  ImGui::Separator();
  ImGui::MenuItem("Flat shading", nullptr, &ui.flat);
  ImGui::MenuItem("Wireframe overlay", "Z", &ui.wireframe);
  ImGui::MenuItem("Weight view", "V", &ui.weight_view);
  ImGui::MenuItem("Show mesh", nullptr, &ui.show_mesh);
  ImGui::MenuItem("Show cage / lattice", nullptr, &ui.show_control);
  if (f.show_outside && ImGui::MenuItem("Vertices outside the cage", nullptr, f.show_outside)) act.outside_toggled();
  ImGui::MenuItem("Cage faces", nullptr, &ui.show_control_faces);
  if (f.show_timeline) ImGui::MenuItem("Timeline", nullptr, f.show_timeline);
}

}  // namespace

void draw_menu_bar(const Document& doc, UiState& ui, const MenuFacts& facts, const MenuActions& act) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    file_menu(doc, facts, act);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    edit_menu(facts, act);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    view_menu(doc, ui, facts, act);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Shortcuts", "F1")) ui.show_help = true;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

}  // namespace cd::editor
