// The --state-file snapshot (what the editor holds and where things are on
// screen) composed from its pieces (state_snapshot.hpp, workflow_state,
// levels_state, locals_state), and when it is written.
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"
#include "core/weight_storage.hpp"
#include "editor/app.hpp"

namespace cd::editor {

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
  j["bind_waited"] = bind_.waited();  // from the bind's end to the frame that took it
  j["binds_done"] = bind_.completed();
  j["weight_matrices_reused"] = weight_matrices_reused();
  j["grid_field"] = {ui_.grid_field[0], ui_.grid_field[1]};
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
    j["control"] = control_snapshot(active(), camera_, vp);
    if (active().num_selected() > 0)
      j["gizmo"] = gizmo_snapshot(gizmo_, camera_, vp,
                                  ui_.drag == UiState::Drag::Gizmo ? ui_.gizmo_centre : pivot());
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
