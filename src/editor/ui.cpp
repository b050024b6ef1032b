// The panels: menu bar, side panel (mode, parameters, bind, selection,
// display), status bar, messages, the weight legend.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "core/errors.hpp"
#include "editor/app.hpp"
#include "editor/overlays.hpp"
#include "editor/panels.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

void App::draw_ui() {
  draw_menu();
  draw_side_panel();
  draw_status_bar(doc_, ui_, {has_editable_control() ? active().size() : -1, outside_count(), bind_.seconds()});
  // the viewport: what the panels leave
  const ImGuiViewport* mv = ImGui::GetMainViewport();
  const float top = ImGui::GetFrameHeight();
  const float bottom = ImGui::GetFrameHeight() + 4.0f * ui_.ui_scale;
  ui_.viewport = Viewport{ui_.panel_width, top, std::max(1.0f, mv->Size.x - ui_.panel_width),
                          std::max(1.0f, mv->Size.y - top - bottom)};
  workflow_draw();  // the timeline takes the bottom of the viewport
  if (ui_.weight_view && binding_usable())
    draw_weight_legend(ui_, mesh_view_.weight_min(), mesh_view_.weight_max(), active().num_selected() > 0);
  draw_toasts(ui_, glfwGetTime());
  draw_popups();
  if (auto chosen = browser_.draw(config_)) on_browser_chosen(browser_.purpose(), *chosen);
}

void App::draw_menu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open session...", "Ctrl+O")) open_browser(FilePurpose::OpenSession);
    if (ImGui::MenuItem("Save session", "Ctrl+S", false, doc_.mesh != nullptr)) save_session_or_ask();
    if (ImGui::MenuItem("Save session as...", "Ctrl+Shift+S", false, doc_.mesh != nullptr))
      open_browser(FilePurpose::SaveSession);
    ImGui::Separator();
    if (ImGui::MenuItem("Open mesh...")) open_browser(FilePurpose::OpenMesh);
    if (ImGui::MenuItem("Open cage or lattice...", "Ctrl+Shift+O", false, doc_.mesh != nullptr))
      open_browser(FilePurpose::OpenCage);
    if (ImGui::MenuItem("Open pose (the cage or lattice, moved)...", nullptr, false, has_editable_control()))
      open_browser(FilePurpose::OpenPose);
    if (ImGui::MenuItem("Add local cage...", nullptr, false,
                        doc_.cage.valid() && doc_.mode != Mode::Ffd && doc_.mode != Mode::VectorField))
      open_browser(FilePurpose::OpenLocalCage);
    if (ImGui::BeginMenu("Open recent", !config_.recent_files.empty())) {
      for (const auto& r : config_.recent_files) {
        if (ImGui::MenuItem(fs::path(r).filename().string().c_str())) open_any(r);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Box cage around the mesh", nullptr, false, doc_.mesh != nullptr))
      act("Box cage", [&] { make_box_cage_action(); });
    if (ImGui::MenuItem("Make cage (automatic)", nullptr, false, doc_.mesh != nullptr && !auto_cage_task_.running()))
      act("Make cage", [&] { make_auto_cage_action(); });
    ImGui::Separator();
    if (ImGui::MenuItem("Export deformed OBJ...", "Ctrl+E", false, doc_.mesh != nullptr))
      open_browser(FilePurpose::ExportObj);
    if (ImGui::MenuItem("Export posed cage or lattice...", "Ctrl+Alt+E", false, active().valid()))
      open_browser(FilePurpose::ExportPosedControl);
    if (ImGui::MenuItem("Export weights (.npy)...", "Ctrl+Shift+E", false, bind_.binding() != nullptr))
      open_browser(FilePurpose::ExportWeights);
    if (ImGui::MenuItem("Export sequence...", nullptr, false, !doc_.track.empty() && binding_usable()))
      open_browser(FilePurpose::ExportSequence);
    if (ImGui::MenuItem("Screenshot (PNG)...", "F12")) open_browser(FilePurpose::Screenshot);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) quit_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, history_.can_undo())) undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z / Ctrl+Y", false, history_.can_redo())) redo();
    ImGui::Separator();
    if (ImGui::MenuItem("Select all", "A")) select_all(true);
    if (ImGui::MenuItem("Select none", "Alt+A")) select_all(false);
    ImGui::Separator();
    if (ImGui::MenuItem("Reset pose", nullptr, false, has_editable_control())) {
      auto& c = active();
      set_pose_as_edit(c.rest->points, "Reset pose");
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame selection", "F")) frame_selection(false);
    if (ImGui::MenuItem("Frame all", "Home")) frame_selection(true);
    if (ImGui::MenuItem("Reset camera") && doc_.mesh) {
      camera_.reset(camera_.target, camera_.scene_radius / 1.6 * 1.15);
      frame_selection(true);
    }
    ImGui::Separator();
    ImGui::MenuItem("Flat shading", nullptr, &ui_.flat);
    ImGui::MenuItem("Wireframe overlay", "Z", &ui_.wireframe);
    ImGui::MenuItem("Weight view", "V", &ui_.weight_view);
    ImGui::MenuItem("Show mesh", nullptr, &ui_.show_mesh);
    ImGui::MenuItem("Show cage / lattice", nullptr, &ui_.show_control);
    if (ImGui::MenuItem("Vertices outside the cage", nullptr, &ov_.show)) ov_.points_dirty = true;
    ImGui::MenuItem("Cage faces", nullptr, &ui_.show_control_faces);
    ImGui::MenuItem("Timeline", nullptr, &wf_.show_timeline);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Shortcuts")) ui_.show_help = true;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void App::draw_side_panel() {
  const ImGuiViewport* mv = ImGui::GetMainViewport();
  const float top = ImGui::GetFrameHeight();
  const float bottom = ImGui::GetFrameHeight() + 4.0f * ui_.ui_scale;
  const float h = mv->Size.y - top - bottom;
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(330.0f * ui_.ui_scale, h), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(240.0f * ui_.ui_scale, h), ImVec2(mv->Size.x * 0.5f, h));
  ImGui::Begin("##side", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  ui_.panel_width = ImGui::GetWindowWidth();

  const Actions actions{[this] { if (ui_.auto_bind) request_bind(); },
                        [this] {
                          act("Lattice", [&] {
                            make_lattice(false);
                            if (ui_.auto_bind) request_bind();
                          });
                        },
                        [this](Mode m) { set_mode(m); }};
  draw_method_selector(doc_, ui_, actions);
  levels_draw_panel();
  // ---- parameters of the mode
  if (doc_.mode == Mode::VectorField) vf_draw_panel();
  else draw_method_panel(doc_, ui_, actions);
  if (doc_.mode != Mode::Ffd && doc_.mode != Mode::VectorField) {
    if (ImGui::Button("Box cage")) act("Box cage", [&] { make_box_cage_action(); });
    ImGui::SameLine();
    if (ImGui::Button("Open cage...")) open_browser(FilePurpose::OpenCage);
    draw_auto_cage_controls();
  }
  ImGui::Spacing();

  // ---- bind
  if (doc_.mode != Mode::VectorField) {
  ImGui::TextDisabled("BIND");
  if (ImGui::Button("Bind", ImVec2(80.0f * ui_.ui_scale, 0))) request_bind();
  ImGui::SameLine();
  ImGui::Checkbox("auto-bind", &ui_.auto_bind);
  help_marker("Bind again whenever the method, its parameters or the cage change.");
  if (bind_.running()) {
    const double f = bind_.fraction();
    // the stage on its own wrapped line: a centred bar label loses both ends
    char label[64];
    const std::string st = bind_.stage();
    ImGui::TextWrapped("%s", st.empty() ? bind_.method().c_str() : st.c_str());
    std::snprintf(label, sizeof label, "%.0f%%  %.1fs", f * 100.0, bind_.elapsed());
    ImGui::ProgressBar(static_cast<float>(f), ImVec2(-80.0f * ui_.ui_scale, 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(-1, 0))) cancel_bind();
    if (bind_.binding()) ImGui::TextDisabled("the previous binding stays in use meanwhile");
  } else if (binding_usable()) {
    ImGui::Text("Bound: %s, %.2f s", bind_.binding()->method.c_str(), bind_.seconds());
    if (!bind_.binding()->outside_note.empty() || !bind_.binding()->quad_note.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.8f, 0.4f, 1));
      if (!bind_.binding()->outside_note.empty()) ImGui::TextWrapped("%s", bind_.binding()->outside_note.c_str());
      if (!bind_.binding()->quad_note.empty()) ImGui::TextWrapped("%s", bind_.binding()->quad_note.c_str());
      ImGui::PopStyleColor();
    }
  } else if (!bind_.last_error().empty()) {
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "Bind failed");
  } else {
    ImGui::TextDisabled("not bound");
  }
  }
  if (loader_.running()) {
    const float t = static_cast<float>(glfwGetTime());
    ImGui::ProgressBar(loader_.fraction() > 0.0 ? float(loader_.fraction()) : std::fmod(t, 1.0f),
                       ImVec2(-1, 0), (loader_label_ + "...").c_str());
  }
  ImGui::Spacing();

  // ---- selection and numeric entry
  if (has_editable_control()) {
    auto& c = active();
    ImGui::TextDisabled("SELECTION");
    ImGui::Text("%d of %d %s selected", c.num_selected(), c.size(), doc_.mode == Mode::Ffd ? "lattice points" : "cage vertices");
    if (ImGui::RadioButton("Move (W)", gizmo_.mode == GizmoMode::Translate)) gizmo_.mode = GizmoMode::Translate;
    ImGui::SameLine();
    if (ImGui::RadioButton("Rotate (E)", gizmo_.mode == GizmoMode::Rotate)) gizmo_.mode = GizmoMode::Rotate;
    ImGui::SameLine();
    if (ImGui::RadioButton("Scale (T)", gizmo_.mode == GizmoMode::Scale)) gizmo_.mode = GizmoMode::Scale;
    draw_gizmo_options();
    if (c.num_selected() > 0) {
      static_assert(sizeof(float) == 4);
      const glm::dvec3 centre = selection_centre();
      float pos[3] = {float(centre.x), float(centre.y), float(centre.z)};
      ImGui::SetNextItemWidth(-70);
      if (ImGui::DragFloat3(c.num_selected() == 1 ? "position" : "centre", pos, float(camera_.scene_radius * 0.002), 0, 0, "%.4f")) {
        if (!pose_edit_.active()) begin_pose_edit();
        GizmoTransform T;
        T.translation = glm::dvec3(pos[0], pos[1], pos[2]) - centre;
        apply_transform(c.posed, T, centre);
      }
      if (ImGui::IsItemDeactivatedAfterEdit()) commit_pose_edit("Move");
      ImGui::SetNextItemWidth(-70);
      ImGui::InputFloat3("rotate", ui_.rotate_deg, "%.1f");
      ImGui::SetNextItemWidth(-70);
      ImGui::InputFloat3("scale", ui_.scale, "%.3f");
      if (ImGui::Button("Apply rotate + scale")) {
        begin_pose_edit();
        glm::dmat4 R(1.0);
        R = glm::rotate(R, glm::radians(double(ui_.rotate_deg[2])), glm::dvec3(0, 0, 1));
        R = glm::rotate(R, glm::radians(double(ui_.rotate_deg[1])), glm::dvec3(0, 1, 0));
        R = glm::rotate(R, glm::radians(double(ui_.rotate_deg[0])), glm::dvec3(1, 0, 0));
        GizmoTransform T;
        T.linear = glm::dmat3(R) * glm::dmat3(glm::dvec3(ui_.scale[0], 0, 0), glm::dvec3(0, ui_.scale[1], 0),
                                              glm::dvec3(0, 0, ui_.scale[2]));
        apply_transform(pose_edit_.before(), T, pivot_point());
        commit_pose_edit("Rotate/scale");
      }
    } else {
      ImGui::TextWrapped("Click a point, Shift-click to add, Ctrl-click to toggle, drag a box on empty space, A for all.");
    }
    // room for the label and the help marker after it
    ImGui::SetNextItemWidth(-(ImGui::CalcTextSize("soft radius (?)").x + 2.0f * ImGui::GetStyle().ItemSpacing.x));
    ImGui::SliderFloat("soft radius", &ui_.soft_radius, 0.0f, float(camera_.scene_radius), "%.3f");
    help_marker("Proportional editing: unselected points within this distance of the selection follow with a falloff (0: off).");
    if (ui_.soft_radius > 0.0f) {
      const char* falloffs[] = {"Smooth", "Cosine", "Linear"};
      ImGui::SetNextItemWidth(-90);
      ImGui::Combo("falloff", &ui_.falloff, falloffs, 3);
    }
    ImGui::Checkbox("Mirror", &ui_.mirror);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Symmetric editing: a point's partner across the rest shape's mid-plane (X, Y or Z) "
                        "gets the mirrored move.");
    if (ui_.mirror) {
      ImGui::SameLine();
      ImGui::RadioButton("X", &ui_.mirror_axis, 0);
      ImGui::SameLine();
      ImGui::RadioButton("Y", &ui_.mirror_axis, 1);
      ImGui::SameLine();
      ImGui::RadioButton("Z", &ui_.mirror_axis, 2);
      const double tol = 1e-4 * std::max(1e-12, camera_.scene_radius);
      const MirrorMap map = find_mirror_pairs(c.rest->points, ui_.mirror_axis,
                                              mirror_plane_center(c.rest->points, ui_.mirror_axis), tol);
      if (!map.complete()) ImGui::TextColored(ImVec4(1, 0.8f, 0.35f, 1), "%d points have no mirror partner", int(map.unpaired.size()));
    }
    ImGui::Text("Undo steps: %zu   redo: %zu", history_.undo_size(), history_.redo_size());
  }
  ImGui::Spacing();

  // ---- display
  ImGui::TextDisabled("DISPLAY");
  if (ImGui::RadioButton("Smooth", !ui_.flat)) ui_.flat = false;
  ImGui::SameLine();
  if (ImGui::RadioButton("Flat", ui_.flat)) ui_.flat = true;
  ImGui::SameLine();
  ImGui::Checkbox("Wireframe", &ui_.wireframe);
  ImGui::Checkbox("Weight view", &ui_.weight_view);
  help_marker("Colours the mesh by the weight of the selected control points (summed): red positive, blue negative.");
  ImGui::SameLine();
  ImGui::Checkbox("Cage", &ui_.show_control);
  ImGui::End();
}

void App::draw_popups() {
  if (ui_.error_pending && !ImGui::IsPopupOpen("Error")) ImGui::OpenPopup("Error");
  const ImGuiViewport* mv = ImGui::GetMainViewport();
  const ImVec2 centre(mv->Size.x * 0.5f, mv->Size.y * 0.5f);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(320 * ui_.ui_scale, 0), ImVec2(640 * ui_.ui_scale, 600 * ui_.ui_scale));
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(600 * ui_.ui_scale);
    ImGui::TextUnformatted(ui_.error_message.c_str());
    ImGui::PopTextWrapPos();
    ImGui::Spacing();
    ImGui::TextDisabled("Your work is kept.");
    if (ImGui::Button("OK", ImVec2(120 * ui_.ui_scale, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ENTER) ||
        ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
      ui_.error_pending = false;
      state_dirty_ = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (ui_.prompt_no_cage && !ui_.error_pending && !browser_.visible()) {
    ImGui::OpenPopup("No cage");
    ui_.prompt_no_cage = false;
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("No cage", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted("This mesh has no cage. Deform it with:");
    if (ImGui::Button("FFD lattice around the mesh", ImVec2(300 * ui_.ui_scale, 0))) {
      set_mode(Mode::Ffd);
      ImGui::CloseCurrentPopup();
    }
    if (ImGui::Button("Enclosing box cage (MVC)", ImVec2(300 * ui_.ui_scale, 0))) {
      act("Box cage", [&] { make_box_cage_action(); });
      ImGui::CloseCurrentPopup();
    }
    if (ImGui::Button("Make cage (automatic, then MVC)", ImVec2(300 * ui_.ui_scale, 0))) {
      if (doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField) set_mode(Mode::Mvc);
      act("Make cage", [&] { make_auto_cage_action(); });
      ImGui::CloseCurrentPopup();
    }
    if (ImGui::Button("Open a cage file...", ImVec2(300 * ui_.ui_scale, 0))) {
      ImGui::CloseCurrentPopup();
      open_browser(FilePurpose::OpenCage);
    }
    if (ImGui::Button("Close", ImVec2(300 * ui_.ui_scale, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE))
      ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (!ui_.dropped_path.empty() && !ImGui::IsPopupOpen("Open dropped file")) ImGui::OpenPopup("Open dropped file");
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Open dropped file", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("Open %s as", fs::path(ui_.dropped_path).filename().string().c_str());
    if (ImGui::Button("Mesh", ImVec2(120 * ui_.ui_scale, 0))) {
      const std::string p = ui_.dropped_path;
      act("Open", [&] { open_files(p, ""); });
      ui_.dropped_path.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cage / lattice", ImVec2(120 * ui_.ui_scale, 0))) {
      const std::string p = ui_.dropped_path;
      act("Open cage", [&] { open_cage(p); });
      ui_.dropped_path.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Pose", ImVec2(80 * ui_.ui_scale, 0))) {
      const std::string p = ui_.dropped_path;
      act("Open pose", [&] { open_pose(p); });
      ui_.dropped_path.clear();
      ImGui::CloseCurrentPopup();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The cage or lattice in use, moved: the same vertices, posed.");
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(80 * ui_.ui_scale, 0))) {
      ui_.dropped_path.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  draw_shortcuts(ui_);
}

}  // namespace cd::editor
