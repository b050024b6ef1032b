// The test hooks, apart from the frame loop: the --state-file snapshot (what
// the editor holds and where things are on screen) and PNG screenshots.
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
#include "core/weight_storage.hpp"
#include "editor/app.hpp"
#include "editor/gl.hpp"

namespace cd::editor {

void App::capture(const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k)
        rgb[(static_cast<size_t>(y) * w + x) * 3 + k] = px[(static_cast<size_t>(h - 1 - y) * w + x) * 4 + k];
  // encode to memory, then write atomically
  std::vector<unsigned char> png;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(ctx);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
      },
      &png, w, h, 3, rgb.data(), w * 3);
  if (png.empty()) throw IOError("cannot encode the screenshot " + path + ".");
  write_file_atomically(
      path, [&](std::ostream& os) { os.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())); },
      true);
}

// Popups and modals count as windows, tooltips and child windows do not.
void App::note_drawn_windows() {
  std::vector<DrawnWindow> drawn;
  for (ImGuiWindow* w : ImGui::GetCurrentContext()->Windows) {
    const bool top_level = !(w->Flags & (ImGuiWindowFlags_ChildWindow | ImGuiWindowFlags_Tooltip));
    if (top_level && w->Active && !w->Hidden) drawn.push_back({w->Name, {w->Pos.x, w->Pos.y, w->Size.x, w->Size.y}});
  }
  drawn_windows_ = std::move(drawn);
}

nlohmann::json App::state_json(bool with_mesh) const {
  nlohmann::json j;
  int wx = 0, wy = 0, ww = 0, wh = 0;
  glfwGetWindowPos(window_, &wx, &wy);
  glfwGetWindowSize(window_, &ww, &wh);
  j["window_pos"] = {wx, wy};
  j["window_size"] = {ww, wh};
  const Viewport& vp = ui_.viewport;
  j["viewport"] = {vp.x, vp.y, vp.w, vp.h};
  const glm::dmat4 M = camera_.view_projection(vp);
  std::vector<double> m(glm::value_ptr(M), glm::value_ptr(M) + 16);
  j["view_projection"] = m;  // column-major
  j["mode"] = mode_info(doc_.mode).method;
  j["revision"] = doc_.revision();
  j["deforms"] = deform_.count();  // deformations of the mesh computed so far
  j["weight_view"] = ui_.weight_view;
  j["weight_range"] = {mesh_view_.weight_min(), mesh_view_.weight_max()};  // of the colours last sent
  j["bound"] = binding_usable();
  j["binding_method"] = bind_.binding() ? bind_.binding()->method : "";
  j["binding_grid"] = bind_.binding() ? bind_.grid() : 0;
  j["bind_seconds"] = bind_.seconds();
  j["binds_done"] = bind_.completed();
  j["weight_matrices_reused"] = weight_matrices_reused();
  j["grid_field"] = {ui_.grid_field[0], ui_.grid_field[1]};
  j["idle_waits"] = idle_waits_;
  j["bind_running"] = bind_.running();
  j["loading"] = loader_.running();
  j["undo_steps"] = history_.undo_size();
  j["redo_steps"] = history_.redo_size();
  j["error"] = ui_.error_pending ? ui_.error_message : "";
  j["gizmo_mode"] = int(gizmo_.mode);
  j["ortho"] = camera_.ortho;
  j["modal"] = int(modal_.kind);
  if (modal_.active()) {
    j["modal_axis"] = modal_.axis;
    j["modal_axis_local"] = modal_.axis_local;
  }
  j["fields"] = {{"rotate", {ui_.rotate_deg[0], ui_.rotate_deg[1], ui_.rotate_deg[2]}},
                 {"scale", {ui_.scale[0], ui_.scale[1], ui_.scale[2]}}};
  j["browser_open"] = browser_.visible();
  j["windows"] = nlohmann::json::array();
  for (const DrawnWindow& w : drawn_windows_) {
    j["windows"].push_back(w.name);
    j["window_rects"][w.name] = {w.rect[0], w.rect[1], w.rect[2], w.rect[3]};
  }
  j["gizmo_options"] = {{"local", ui_.local_axes}, {"pivot", ui_.pivot}, {"cursor_set", ui_.cursor_set},
                        {"cursor", {ui_.cursor.x, ui_.cursor.y, ui_.cursor.z}}};
  if (has_editable_control()) {
    const auto& c = active();
    std::vector<double> pts(c.posed.data(), c.posed.data() + c.posed.size());
    std::vector<double> rest(c.rest->points.data(), c.rest->points.data() + c.rest->points.size());
    std::vector<double> scr;
    for (int i = 0; i < c.size(); ++i) {
      glm::dvec3 s(0.0);
      camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s);
      scr.insert(scr.end(), {s.x, s.y, s.z});
    }
    std::vector<int> sel;
    for (int i = 0; i < c.size(); ++i)
      if (c.selected[i]) sel.push_back(i);
    j["control"] = {{"points", pts}, {"rest", rest}, {"screen", scr}, {"selected", sel}};
    if (!sel.empty()) {
      const glm::dvec3 cc = ui_.drag == UiState::Drag::Gizmo ? ui_.gizmo_centre : pivot_point();
      glm::dvec3 s(0.0);
      camera_.project(cc, vp, s);
      nlohmann::json g;
      g["centre"] = {s.x, s.y};
      g["pivot"] = {cc.x, cc.y, cc.z};
      for (int a = 0; a < 3; ++a) {
        const glm::dvec2 t = gizmo_.axis_tip(camera_, vp, cc, a);
        g["tips"].push_back({t.x, t.y});
        const glm::dvec3 ax = gizmo_.frame[a];
        g["axes"].push_back({ax.x, ax.y, ax.z});
        glm::dvec2 q[4];
        if (gizmo_.mode == GizmoMode::Translate && gizmo_.plane_quad(camera_, vp, cc, a, q))
          g["planes"].push_back({{q[0].x, q[0].y}, {q[1].x, q[1].y}, {q[2].x, q[2].y}, {q[3].x, q[3].y}});
        else
          g["planes"].push_back(nullptr);
      }
      j["gizmo"] = g;
    }
  }
  j["shader_dir"] = shader_dir_;
  if (doc_.mesh) {
    j["mesh_path"] = doc_.mesh->path;
    if (with_mesh) {
      // world positions: the drawn ones plus the render origin, in double
      const MatrixX3d w = scene_.origin.world(mesh_view_.deformed());
      j["deformed"] = std::vector<double>(w.data(), w.data() + w.size());
    }
  }
  workflow_state(j);
  levels_state(j);
  locals_state(j);
  j["outside"] = {{"count", outside_count()}, {"shown", ov_.show}};
  return j;
}

void App::note_state_changes() {
  // the mesh's JSON not while a drag runs: it takes longer than the frame
  // (the snapshot with it follows the release)
  const bool with_mesh = ui_.drag == UiState::Drag::None && !modal_.active();
  std::string print = state_json(false).dump();
  print += with_mesh ? " with the mesh" : " without the mesh";
  if (print != state_written_) state_stale_ = true;
  state_print_ = std::move(print);
}

void App::write_state_file() {
  const bool with_mesh = ui_.drag == UiState::Drag::None && !modal_.active();
  const std::string text = state_json(with_mesh).dump();
  state_written_ = state_print_;
  try {
    write_file_atomically(options_.state_path, [&](std::ostream& os) { os << text; });
  } catch (const std::exception&) {
  }
}

}  // namespace cd::editor
