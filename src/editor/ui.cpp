// The panels wired to the application: the menu bar, the side panel (the
// method, its parameters, bind, selection and numeric entry, display), the
// status bar, the messages, the weight legend and the popups. The panels
// themselves are free functions (panels.hpp, menu_bar.hpp, popups.hpp,
// overlays.hpp); what stays here is what they are given and may ask for.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>

#include "core/errors.hpp"
#include "editor/app.hpp"
#include "editor/menu_bar.hpp"
#include "editor/overlays.hpp"
#include "editor/panels.hpp"
#include "editor/popups.hpp"
#include "editor/selection_panel.hpp"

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
  draw_popups(ui_, browser_.visible(),
              {[this] { set_mode(Mode::Ffd); }, [this] { act("Box cage", [&] { make_box_cage_action(); }); },
               [this] {
                 if (doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField) set_mode(Mode::Mvc);
                 act("Make cage", [&] { make_auto_cage_action(); });
               },
               [this] { open_browser(FilePurpose::OpenCage); },
               [this](const std::string& p) { act("Open", [&] { open_files(p, ""); }); },
               [this](const std::string& p) { act("Open cage", [&] { open_cage(p); }); },
               [this](const std::string& p) { act("Open pose", [&] { open_pose(p); }); }});
  if (auto chosen = browser_.draw(config_)) on_browser_chosen(browser_.purpose(), *chosen);
}

void App::draw_menu() {
  MenuFacts f;
  f.editable = has_editable_control();
  f.control = active().valid();
  f.binding = bind_.binding() != nullptr;
  f.bound = binding_usable();
  f.making_cage = auto_cage_task_.running();
  f.can_undo = history_.can_undo();
  f.can_redo = history_.can_redo();
  f.recent = &config_.recent_files;
  f.show_outside = &ov_.show;
  f.show_timeline = &wf_.show_timeline;
  MenuActions a;
  a.browse = [this](FilePurpose p) { open_browser(p); };
  a.open_recent = [this](const std::string& p) { open_any(p); };
  a.save_session = [this] { save_session_or_ask(); };
  a.box_cage = [this] { act("Box cage", [&] { make_box_cage_action(); }); };
  a.make_cage = [this] { act("Make cage", [&] { make_auto_cage_action(); }); };
  a.quit = [this] { quit_ = true; };
  a.undo = [this] { undo(); };
  a.redo = [this] { redo(); };
  a.reset_pose = [this] { set_pose_as_edit(active().rest->points, "Reset pose"); };
  a.select_all = [this](bool on) { select_all(on); };
  a.frame = [this](bool all) { frame_selection(all); };
  a.reset_camera = [this] {
    camera_.reset(camera_.target, camera_.scene_radius / 1.6 * 1.15);
    frame_selection(true);
  };
  a.outside_toggled = [this] { ov_.points_dirty = true; };
  draw_menu_bar(doc_, ui_, f, a);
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
  draw_levels();
  // ---- parameters of the mode
  if (doc_.mode == Mode::VectorField) vf_draw_panel();
  else draw_method_panel(doc_, ui_, actions);
  draw_cage_buttons(doc_, ui_, wf_,
                    {auto_cage_task_.running(), auto_cage_task_.fraction(), auto_cage_task_.stage(),
                     auto_cage_task_.elapsed()},
                    {[this] { act("Box cage", [&] { make_box_cage_action(); }); },
                     [this] { open_browser(FilePurpose::OpenCage); },
                     [this] { act("Make cage", [&] { make_auto_cage_action(); }); },
                     [this] {
                       auto_cage_task_.cancel();
                       notify("Make cage: cancelled.");
                     }});
  ImGui::Spacing();

  draw_bind_section(doc_, ui_, bind_,
                    {binding_usable(), loader_.running(), loader_.fraction(), loader_label_, glfwGetTime()},
                    [this] { request_bind(); }, [this] { cancel_bind(); });

  if (has_editable_control()) {
    SelectionFacts f;
    f.lattice = doc_.mode == Mode::Ffd;
    f.centre = selection_centre(active());
    f.scene_radius = camera_.scene_radius;
    f.undo = history_.undo_size();
    f.redo = history_.redo_size();
    SelectionActions a;
    a.move_centre = [this, centre = f.centre](const glm::dvec3& to) {  // this frame's centre, as shown
      if (!pose_edit_.active()) begin_pose_edit();
      GizmoTransform T;
      T.translation = to - centre;
      apply_transform(active().posed, T, centre);
    };
    a.move_done = [this] { commit_pose_edit("Move"); };
    a.rotate_scale = [this](const GizmoTransform& T) {
      begin_pose_edit();
      apply_transform(pose_edit_.before(), T, pivot());
      commit_pose_edit("Rotate/scale");
    };
    draw_selection_section(active(), ui_, gizmo_.mode, f, a);
  }
  ImGui::Spacing();

  draw_display_section(ui_);
  ImGui::End();
}

}  // namespace cd::editor
