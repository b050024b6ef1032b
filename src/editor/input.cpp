// The editor's keyboard shortcuts and viewport mouse input: selection, the
// gizmo, box select, camera navigation.
#include "editor/editor.hpp"
#include <imgui.h>
#include <imgui_internal.h>  // GetTopMostPopupModal
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <stb_image_write.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>
#include "core/io/atomic_file.hpp"
#include "core/resources.hpp"
#include "editor/app.hpp"
#include "editor/selection_panel.hpp"
#include "editor/gl.hpp"

namespace cd::editor {

// ------------------------------------------------------------------ input

void App::handle_shortcuts() {
  std::vector<KeyEvent> keys = std::move(keys_);
  keys_.clear();
  ImGuiIO& io = ImGui::GetIO();
  if (browser_.visible()) return;
  // a modal dialog (no cage, error, replace?) takes every key: nothing
  // changes behind it
  if (ImGui::GetTopMostPopupModal() != nullptr) return;
  // Escape closes an open menu, combo or context popup, and only that (ImGui's
  // keyboard navigation, which would, is off: the letters and arrows are the
  // viewport's shortcuts)
  const bool popup_open = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId);
  for (const KeyEvent& k : keys) {
    if (popup_open && k.key == GLFW_KEY_ESCAPE) {
      ImGui::ClosePopupToLevel(0, true);
      continue;
    }
    if (!io.WantTextInput && modal_key(k)) continue;  // G/R/S running: axis locks, typed values
    if (workflow_shortcut(k)) continue;  // sessions, timeline, soft selection
    if (levels_shortcut(k)) continue;    // Page Up / Page Down: the cage level
    if (!io.WantTextInput && gizmo_shortcut(k)) continue;  // L, period: the gizmo's axes and pivot
    const bool ctrl = k.mods & GLFW_MOD_CONTROL, shift = k.mods & GLFW_MOD_SHIFT, alt = k.mods & GLFW_MOD_ALT;
    // Blender's numpad views (Ctrl: the opposite side), 5: orthographic on/off
    if (!io.WantTextInput && (k.key == GLFW_KEY_KP_1 || k.key == GLFW_KEY_KP_3 || k.key == GLFW_KEY_KP_7)) {
      camera_.set_view(k.key == GLFW_KEY_KP_1 ? Camera::View::Front
                       : k.key == GLFW_KEY_KP_3 ? Camera::View::Right
                                                : Camera::View::Top,
                       ctrl);
      continue;
    }
    if (!io.WantTextInput && k.key == GLFW_KEY_KP_5) {
      camera_.ortho = !camera_.ortho;
      continue;
    }
    // application shortcuts work unless a text field has the keyboard
    if (ctrl) {
      if (io.WantTextInput) continue;
      switch (k.key) {
        case GLFW_KEY_Z: shift ? redo() : undo(); break;
        case GLFW_KEY_Y: redo(); break;
        case GLFW_KEY_E:
          open_browser(alt     ? FilePurpose::ExportPosedControl
                       : shift ? FilePurpose::ExportWeights
                               : FilePurpose::ExportObj);
          break;
        // Ctrl+S and Ctrl+O (sessions) are taken by workflow_shortcut above.
        case GLFW_KEY_O: open_browser(FilePurpose::OpenCage); break;
        case GLFW_KEY_B: request_bind(); break;
        case GLFW_KEY_Q: quit_ = true; break;
        default: break;
      }
      continue;
    }
    if (io.WantCaptureKeyboard) continue;
    switch (k.key) {
      case GLFW_KEY_W: gizmo_.mode = GizmoMode::Translate; break;
      case GLFW_KEY_E: gizmo_.mode = GizmoMode::Rotate; break;
      case GLFW_KEY_T: gizmo_.mode = GizmoMode::Scale; break;
      case GLFW_KEY_G: case GLFW_KEY_R: case GLFW_KEY_S: modal_begin(k.key); break;
      case GLFW_KEY_F: frame_selection(false); break;
      case GLFW_KEY_HOME: frame_selection(true); break;
      case GLFW_KEY_A: select_all(!alt); break;
      case GLFW_KEY_Z: ui_.wireframe = !ui_.wireframe; break;
      case GLFW_KEY_V: ui_.weight_view = !ui_.weight_view; break;
      case GLFW_KEY_F12: open_browser(FilePurpose::Screenshot); break;
      case GLFW_KEY_F1: ui_.show_help = !ui_.show_help; break;
      case GLFW_KEY_ESCAPE:
        if (ui_.drag == UiState::Drag::Gizmo) {
          cancel_pose_edit();
          gizmo_.end_drag();
          ui_.drag = UiState::Drag::None;
        } else if (bind_.running()) {
          cancel_bind();
        }
        break;
      case GLFW_KEY_1: case GLFW_KEY_2: case GLFW_KEY_3: case GLFW_KEY_4: case GLFW_KEY_5:
      case GLFW_KEY_6:
        set_mode(modes()[k.key - GLFW_KEY_1].mode);
        break;
      default: break;
    }
  }
}

void App::handle_viewport_input() {
  ImGuiIO& io = ImGui::GetIO();
  const Viewport& vp = ui_.viewport;
  const glm::dvec2 m(io.MousePos.x, io.MousePos.y);
  const bool in_vp = vp.contains(io.MousePos.x, io.MousePos.y);
  const bool editable = has_editable_control();
  auto& c = active();
  const bool gizmo_on = editable && c.num_selected() > 0;
  if (ui_.drag != UiState::Drag::Gizmo) gizmo_.frame = ui_.local_axes ? selection_axes(active()) : glm::dmat3(1.0);
  if (modal_.active()) {
    modal_update();
    return;
  }
  if (doc_.mode == Mode::VectorField && ui_.drag == UiState::Drag::None && vf_handle_input()) return;

  // continue a drag that started in the viewport, wherever the mouse is now
  if (ui_.drag != UiState::Drag::None) {
    const glm::dvec2 d = m - ui_.last_mouse;
    ui_.last_mouse = m;
    switch (ui_.drag) {
      case UiState::Drag::Orbit: camera_.orbit(d.x, d.y); break;
      case UiState::Drag::Pan: camera_.pan(d.x, d.y, vp); break;
      case UiState::Drag::Dolly: camera_.dolly((d.x - d.y) * 0.02); break;
      case UiState::Drag::Gizmo: {
        const GizmoTransform T = gizmo_.drag(camera_, vp, m, io.KeyCtrl);
        apply_transform(pose_edit_.before(), T, ui_.gizmo_centre);
        show_in_fields(ui_, T);
        break;
      }
      case UiState::Drag::Click:
        if (glm::length(m - ui_.drag_start) > 4.0) ui_.drag = UiState::Drag::Box;
        break;
      default: break;
    }
    if (doc_.mode == Mode::VectorField && ui_.drag == UiState::Drag::Box) ui_.drag = UiState::Drag::Click;
    const bool released = (ui_.drag == UiState::Drag::Gizmo || ui_.drag == UiState::Drag::Box ||
                           ui_.drag == UiState::Drag::Click)
                              ? !io.MouseDown[0]
                              : (!io.MouseDown[0] && !io.MouseDown[1] && !io.MouseDown[2]);
    if (released) {
      if (ui_.drag == UiState::Drag::Gizmo) {
        gizmo_.end_drag();
        const char* names[] = {"Move", "Rotate", "Scale"};
        commit_pose_edit(names[int(gizmo_.mode)]);
      } else if (ui_.drag == UiState::Drag::Click || ui_.drag == UiState::Drag::Box) {
        // pick: nearest point within 10 px (closest to the eye on ties); box: all inside
        const bool shift = ui_.click_modifiers & 1, ctrl = ui_.click_modifiers & 2;
        if (editable) {
          std::vector<int> hits;
          if (ui_.drag == UiState::Drag::Click) {
            int best = -1;
            double best_d = 10.0 * ui_.ui_scale, best_z = 2.0;
            for (int i = 0; i < c.size(); ++i) {
              glm::dvec3 s;
              if (!camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s)) continue;
              const double dd = glm::length(glm::dvec2(s) - m);
              if (dd < best_d - 1.0 || (dd < best_d + 1.0 && s.z < best_z)) {
                best = i;
                best_d = std::min(dd, best_d);
                best_z = s.z;
              }
            }
            if (best >= 0) hits.push_back(best);
          } else {
            const glm::dvec2 lo = glm::min(ui_.drag_start, m), hi = glm::max(ui_.drag_start, m);
            for (int i = 0; i < c.size(); ++i) {
              glm::dvec3 s;
              if (!camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s)) continue;
              if (s.x >= lo.x && s.x <= hi.x && s.y >= lo.y && s.y <= hi.y && s.z > -1 && s.z < 1) hits.push_back(i);
            }
          }
          if (!shift && !ctrl) std::fill(c.selected.begin(), c.selected.end(), 0);
          for (int i : hits) c.selected[i] = ctrl ? !c.selected[i] : 1;
          selection_changed();
        }
      }
      ui_.drag = UiState::Drag::None;
    }
    return;
  }

  if (io.WantCaptureMouse || !in_vp) {
    ui_.hovered = GizmoPart::None;
    return;
  }
  ui_.hovered = gizmo_on ? gizmo_.hit(camera_, vp, pivot(), m) : GizmoPart::None;
  if (io.MouseWheel != 0) camera_.dolly(io.MouseWheel);
  auto start = [&](UiState::Drag d) {
    ui_.drag = d;
    ui_.drag_start = ui_.last_mouse = m;
  };
  if (ImGui::IsMouseClicked(0)) {
    if (io.KeyAlt) {
      start(UiState::Drag::Orbit);
    } else if (ui_.hovered != GizmoPart::None) {
      start(UiState::Drag::Gizmo);
      ui_.gizmo_centre = pivot();
      begin_pose_edit();
      gizmo_.begin_drag(ui_.hovered, camera_, vp, ui_.gizmo_centre, m);
    } else {
      start(UiState::Drag::Click);
      ui_.click_modifiers = (io.KeyShift ? 1 : 0) | (io.KeyCtrl ? 2 : 0);
    }
  } else if (ImGui::IsMouseClicked(2)) {
    start(io.KeyAlt ? UiState::Drag::Pan
                    : io.KeyShift ? UiState::Drag::Pan : io.KeyCtrl ? UiState::Drag::Dolly : UiState::Drag::Orbit);
  } else if (ImGui::IsMouseClicked(1) && io.KeyAlt) {
    start(UiState::Drag::Dolly);
  } else if (ImGui::IsMouseClicked(1) && io.KeyShift) {
    place_cursor(m);
  }
}

}  // namespace cd::editor
