// Sessions saved (File > Save session), the autosave clock, the start-up
// offer to restore a recovery copy, the window title, and the per-frame hooks
// that tie sessions, keys and the automatic cage into the frame loop. Opening
// a session is session_open.cpp.
#include <imgui.h>

#include <algorithm>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"
#include "editor/app.hpp"
#include "editor/autosave_interval.hpp"
#include "editor/popups.hpp"

namespace cd::editor {
namespace fs = std::filesystem;
using nlohmann::json;

double autosave_interval() {
  if (const char* e = std::getenv("CAGEDEFORM_AUTOSAVE_SECONDS"); e && *e) {
    char* end = nullptr;
    const double v = std::strtod(e, &end);
    if (end != e && v > 0) return v;
  }
  return 30.0;
}

namespace {

// The recovery copy's sibling holding a generated control ("...recovery.json"
// -> "...recovery.cage.obj").
std::string recovery_control_path(const std::string& recovery, bool lattice) {
  std::string p = recovery;
  const std::string ext = ".json";
  if (p.size() > ext.size() && p.compare(p.size() - ext.size(), ext.size(), ext) == 0) p.resize(p.size() - ext.size());
  return p + (lattice ? ".lattice.obj" : ".cage.obj");
}

void write_control(const std::string& path, const Control& c) {
  if (c.lattice) write_lattice_obj(path, *c.lattice, c.points);
  else write_polygons_obj(path, c.points, cage_polygons(c), "# cagedeform cage");
}

json vec3(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

}  // namespace

// ------------------------------------------------------------------ hooks

void App::workflow_frame() {
  if (!wf_.started) {
    wf_.started = true;
    autosaver_.emplace("", autosave_interval());
    // a screenshot run is not interactive: nothing to offer, nothing to save
    if (options_.screenshot_path.empty()) wf_.recoveries = find_recoveries();
    changed_ = true;
  }
  poll_auto_cage();
  poll_session();
  if (auto r = sequence_task_.poll()) {
    if (r->value && !r->value->empty())
      notify("Exported " + std::to_string(r->value->size()) + " frames: " + fs::path(r->value->front()).filename().string() +
             " ... " + fs::path(r->value->back()).filename().string());
    else if (!r->value)
      error(r->error);
  }
  advance_playback();
  report_mirror_pairs();
  // a session saved in vector-field mode: its strokes go on the under mode's
  // deformation, so the mode is entered once that binding is there (or failed)
  if (pending_vf_entry_ && !pending_session_ && !loader_.running() && !bind_.running()) {
    pending_vf_entry_ = false;
    const bool was_dirty = wf_.dirty;
    set_mode(Mode::VectorField);
    if (!was_dirty) saved_ = take_snapshot();
  }

  // unsaved changes: anything of the document that differs from last frame
  const DocSnapshot now = take_snapshot();
  const bool same = now.mesh == saved_.mesh && now.cage_version == saved_.cage_version &&
                    now.lattice_version == saved_.lattice_version && now.mode == saved_.mode && now.grid == saved_.grid &&
                    now.basis == saved_.basis && now.keys == saved_.keys && now.undo == saved_.undo &&
                    now.redo == saved_.redo && now.undo_back == saved_.undo_back && now.track_edits == saved_.track_edits && now.locals == saved_.locals &&
                    now.cage_posed.rows() == saved_.cage_posed.rows() && now.cage_posed == saved_.cage_posed &&
                    now.lattice_posed.rows() == saved_.lattice_posed.rows() && now.lattice_posed == saved_.lattice_posed;
  if (!same) {
    if (now.mesh != saved_.mesh) {
      // another mesh opened as such: a new, untitled document
      wf_.session_path.clear();
      autosaver_.emplace("", autosave_interval());
      wf_.dirty = false;
      doc_.set_track(KeyframeTrack{});
      wf_.playing = false;
      wf_.soft_radius_off = 0.0f;
    } else {
      wf_.dirty = true;
      autosaver_->mark_changed();
    }
    saved_ = now;
    changed_ = true;
  }

  // autosave: once the copy is due (the interval since the first unsaved
  // change, or since the last copy), and after a failure not again within a second
  if (doc_.mesh && options_.screenshot_path.empty() && ui_.drag != UiState::Drag::Gizmo && autosave_due_in() <= 0.0) {
    wf_.last_autosave_check = glfwGetTime();
    try {
      if (autosaver_->tick(make_session(wf_.session_path, true), std::chrono::steady_clock::now())) changed_ = true;
    } catch (const std::exception& e) {
      notify(std::string("Autosave failed: ") + e.what(), true);
    }
  }
  update_title();
}

double App::autosave_due_in() const {
  if (!autosaver_ || !autosaver_->dirty()) return std::numeric_limits<double>::infinity();
  const double retry = wf_.last_autosave_check + std::min(1.0, autosave_interval()) - glfwGetTime();
  return std::max(autosaver_->seconds_until_due(std::chrono::steady_clock::now()), retry);
}

void App::workflow_draw() {
  draw_timeline();
  draw_falloff();
  offer_recovery();
  show_replace_question();
}

bool App::workflow_shortcut(const KeyEvent& k) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool ctrl = k.mods & GLFW_MOD_CONTROL, shift = k.mods & GLFW_MOD_SHIFT, alt = k.mods & GLFW_MOD_ALT;
  if (ctrl) {
    if (io.WantTextInput) return false;
    if (k.key == GLFW_KEY_S) {
      if (shift) open_browser(FilePurpose::SaveSession);
      else save_session_or_ask();
      return true;
    }
    if (k.key == GLFW_KEY_O && !shift) {
      open_browser(FilePurpose::OpenSession);
      return true;
    }
    return false;
  }
  if (io.WantCaptureKeyboard) return false;
  // the viewport has the focus when no panel has it, or when the mouse is over the viewport
  const bool viewport_focus = !ImGui::IsWindowFocused(ImGuiFocusedFlags_AnyWindow) ||
                              (!io.WantCaptureMouse && ui_.viewport.contains(io.MousePos.x, io.MousePos.y));
  switch (k.key) {
    case GLFW_KEY_K:
      if (alt) act("Delete key", [&] { delete_key_action(); });
      else act("Set key", [&] { set_key_action(); });
      return true;
    case GLFW_KEY_SPACE:
      if (!viewport_focus) return false;
      toggle_playback();
      return true;
    case GLFW_KEY_LEFT:
    case GLFW_KEY_RIGHT:
      if (!viewport_focus) return false;
      wf_.playing = false;
      if (shift) set_frame(k.key == GLFW_KEY_LEFT ? wf_.first_frame : wf_.last_frame);
      else set_frame(std::clamp(wf_.frame + (k.key == GLFW_KEY_LEFT ? -1 : 1), wf_.first_frame, wf_.last_frame));
      return true;
    case GLFW_KEY_O:
      toggle_soft_selection();
      return true;
    case GLFW_KEY_ESCAPE:
      if (auto_cage_task_.running() && ui_.drag != UiState::Drag::Gizmo) {
        auto_cage_task_.cancel();
        notify("Make cage: cancelled.");
        return true;
      }
      return false;
    default: return false;
  }
}

void App::export_posed_control(const std::string& path) {
  const ControlState& c = active();
  if (!c.valid()) throw InvalidInput("there is no cage or lattice to export; open or make one first.");
  Control posed = *c.rest;
  posed.points = c.posed;
  write_control(path, posed);
  last_save_folder_ = fs::path(path).parent_path().string();
  notify("Exported the posed " + std::string(posed.is_lattice() ? "lattice" : "cage") + " to " + path);
}

bool App::workflow_browser(FilePurpose p) {
  std::string stem = doc_.mesh ? fs::path(doc_.mesh->path).stem().string() : "untitled";
  switch (p) {
    case FilePurpose::OpenSession:
      browser_.show("Open a session (.json) or a mesh", p, false, config_.last_folder, "",
                    {".json", ".obj", ".off", ".ply", ".stl"});
      return true;
    case FilePurpose::SaveSession: {
      std::string folder = last_save_folder_, name = stem + ".json";
      if (!wf_.session_path.empty()) {
        folder = fs::path(wf_.session_path).parent_path().string();
        name = fs::path(wf_.session_path).filename().string();
      }
      browser_.show("Save the session", p, true, folder, name, {".json"});
      return true;
    }
    case FilePurpose::ExportSequence:
      browser_.show("Export the frame sequence (#### becomes the frame number)", p, true, last_save_folder_,
                    stem + "_####.obj", {".obj"});
      return true;
    default: return false;
  }
}

bool App::workflow_chosen(FilePurpose p, const std::string& path) {
  switch (p) {
    case FilePurpose::OpenSession:
      act("Open", [&] {
        if (fs::path(path).extension() == ".json") open_session(path, false);
        else open_files(path, "");
      });
      return true;
    case FilePurpose::SaveSession: act("Save session", [&] { save_session_action(path); }); return true;
    case FilePurpose::ExportSequence: act("Export sequence", [&] { export_sequence(path); }); return true;
    default: return false;
  }
}

void App::workflow_state(json& j) const {
  json rec = json::array();
  for (const auto& r : wf_.recoveries) rec.push_back(r.path);
  j["session"] = {{"path", wf_.session_path},
                  {"dirty", wf_.dirty},
                  {"recoveries", rec},
                  {"autosaved", autosaver_ ? autosaver_->last_written() : std::string()},
                  {"replace_pending", pending_install_.has_value()},
                  {"discard_button", ui_.centre("Discard and open")}};
  json keys = json::array();
  for (const auto& k : doc_.track.keys()) keys.push_back(k.frame);
  j["timeline"] = {{"frame", wf_.frame}, {"keys", keys}, {"playing", wf_.playing},
                   {"exporting", sequence_task_.running()},
                   {"export_button", ui_.centre("Export sequence...")}};
  j["soft_radius"] = ui_.soft_radius;
  j["auto_cage"] = {{"running", auto_cage_task_.running()},
                    {"button", ui_.centre("Make cage")}};
  j["control_source"] = has_editable_control() ? active().source : std::string();
  j["vf"] = {{"strokes", doc_.vf_strokes.size()},
             {"under", mode_info(vf_under_).method},
             {"on_deformation", scene_.vf_base_key.binding != nullptr},
             {"layered", deformed_layered_},
             {"placed", vf_.placed},
             {"stroking", vf_.stroking}};
  j["level_set"] = {{"enabled", vf_.level_set},
                    {"toggle", ui_.centre("Volume (level set)")},
                    {"running", ls_.running()},
                    {"pending_steps", ls_.waiting_steps()},
                    {"steps", ls_.view() ? ls_.view()->steps : 0},
                    {"voxels", ls_.view() ? ls_.view()->grid.active_voxels() : 0},
                    {"triangles", ls_.view() ? ls_.view()->F.rows() : 0},
                    {"volume", ls_.view() ? ls_.view()->volume : 0.0},
                    {"volume0", ls_.view() ? ls_.view()->volume0 : 0.0}};
}

void App::workflow_quit() {
  if (!autosaver_ || !autosaver_->dirty() || !doc_.mesh || !options_.screenshot_path.empty()) return;
  try {
    const std::string p = write_recovery(make_session(wf_.session_path, true), wf_.session_path);
    std::cerr << "Unsaved changes are kept in " << p << "; the next start offers to restore them.\n";
  } catch (const std::exception& e) {
    std::cerr << "warning: the unsaved changes could not be kept: " << e.what() << "\n";
  }
}

bool App::ask_before_replacing(const LoadedScene& loaded) {
  if (replace_confirmed_) {
    replace_confirmed_ = false;
    return false;
  }
  // a new mesh over unsaved changes, or a cage or lattice over a posed one
  const bool mesh_over_changes = loaded.mesh && doc_.mesh && wf_.dirty;
  bool over_pose = false;
  if (!loaded.mesh && loaded.control) {
    const ControlState& c = loaded.control_is_lattice ? doc_.lattice : doc_.cage;
    over_pose = c.valid() && c.posed.rows() == c.rest->points.rows() && c.posed != c.rest->points;
  }
  if (!mesh_over_changes && !over_pose) return false;
  pending_install_ = loaded;
  changed_ = true;
  return true;
}

void App::show_replace_question() {
  if (!pending_install_) return;
  ReplaceQuestion q;
  q.document = wf_.session_path.empty() ? "this untitled document" : fs::path(wf_.session_path).filename().string();
  q.mesh = pending_install_->mesh != nullptr;
  q.next = fs::path(q.mesh ? pending_install_->mesh->path : pending_install_->control_source).filename().string();
  q.lattice = pending_install_->control_is_lattice;
  q.can_save = !wf_.session_path.empty();
  const std::array<float, 2> was = ui_.centre("Discard and open");
  const ReplaceChoice choice = draw_replace_prompt(ui_, browser_.visible(), q);
  if (ui_.centre("Discard and open") != was) changed_ = true;  // one more frame, so the test hook sees it
  if (choice == ReplaceChoice::None) return;
  changed_ = true;
  if (choice == ReplaceChoice::Cancel) {
    pending_install_.reset();
    pending_session_.reset();
    return;
  }
  if (choice == ReplaceChoice::SaveAndOpen) {
    act("Save session", [&] { save_session_action(wf_.session_path); });
    if (wf_.dirty) return;  // not saved: the error says why, then the question is asked again
  } else if (autosaver_ && q.mesh) {
    autosaver_->mark_saved();  // the user gave these changes up
  }
  LoadedScene loaded = std::move(*pending_install_);
  pending_install_.reset();
  replace_confirmed_ = true;
  act("Load", [&] { install_loaded(loaded); });
  replace_confirmed_ = false;
}

void App::update_title() {
  std::string name = wf_.session_path.empty() ? (doc_.mesh ? "untitled (" + doc_.mesh_name + ")" : "untitled")
                                              : fs::path(wf_.session_path).filename().string();
  const std::string title = name + (wf_.dirty ? " *" : "") + " - cagedeform";
  if (title != wf_.title) {
    wf_.title = title;
    glfwSetWindowTitle(window_, title.c_str());
  }
}

// ------------------------------------------------------------------ sessions

Session App::make_session(const std::string& session_path, bool recovery) {
  if (!doc_.mesh) throw InvalidInput("there is nothing to save yet; open a mesh first.");
  Session s;
  s.mesh_path = doc_.mesh->path;
  // in vector-field mode: the control and method under the strokes
  const bool ffd = active_which() == Which::Lattice;
  ControlState& c = ffd ? doc_.lattice : doc_.cage;
  s.method = mode_info(doc_.mode == Mode::VectorField ? vf_under_ : doc_.mode).method;
  s.strokes = doc_.vf_strokes;
  s.bind_options.grid = doc_.grid;
  s.bind_options.basis = doc_.basis == 0 ? "bernstein" : "bspline";
  if (c.valid()) {
    s.control_kind = ffd ? "lattice" : "cage";
    std::error_code ec;
    // a control restored from a recovery copy lives in the recovery folder: not a place to refer to
    const bool in_recovery = fs::path(c.source).parent_path() == fs::path(recovery_dir());
    if (fs::is_regular_file(c.source, ec) && !(in_recovery && !recovery)) {
      s.control_path = c.source;
    } else if (!recovery) {
      // a generated control (box, automatic cage, fitted lattice) is saved beside the session
      const fs::path sp(session_path);
      const fs::path file = sp.parent_path() / (sp.stem().string() + (ffd ? "_lattice.obj" : "_cage.obj"));
      write_control(file.string(), *c.rest);
      c.source = file.string();
      s.control_path = c.source;
    } else {
      const std::string file = recovery_control_path(recovery_path(session_path), ffd);
      const std::uint64_t key = (c.version << 2) | (ffd ? 1u : 2u);
      if (key != generated_control_key_ || file != generated_control_path_ || !fs::exists(file, ec)) {
        fs::create_directories(fs::path(file).parent_path(), ec);
        write_control(file, *c.rest);
        generated_control_key_ = key;
        generated_control_path_ = file;
      }
      s.control_path = file;
    }
    s.rest_points = c.rest->points;
    s.posed_points = c.posed;
  } else {
    s.control_kind = "none";
  }
  s.keyframes = doc_.track;
  s.keyframes.set_interpolation(wf_.interpolation == 1 ? Interpolation::CatmullRom : Interpolation::Linear);
  json editor = {{"mode", mode_info(doc_.mode).method},
                 {"vf_under", mode_info(vf_under_).method},
                 {"auto_bind", ui_.auto_bind},
                 {"lattice_dims", {doc_.lattice_dims[0], doc_.lattice_dims[1], doc_.lattice_dims[2]}},
                 {"lattice_padding", doc_.lattice_padding},
                 {"frame", wf_.frame},
                 {"first_frame", wf_.first_frame},
                 {"last_frame", wf_.last_frame},
                 {"fps", wf_.fps},
                 {"soft_radius", ui_.soft_radius},
                 {"falloff", ui_.falloff},
                 {"mirror", ui_.mirror},
                 {"mirror_axis", ui_.mirror_axis}};
  s.camera = {{"target", vec3(camera_.target)}, {"distance", camera_.distance}, {"yaw", camera_.yaw},
              {"pitch", camera_.pitch},         {"fov_y", camera_.fov_y},       {"scene_radius", camera_.scene_radius},
              {"editor", editor}};
  levels_to_session(s);
  return s;
}

void App::save_session_action(const std::string& path) {
  const Session s = make_session(path, false);
  save_session(path, s);
  // the recovery copies of this document (untitled or not) are obsolete now
  if (autosaver_) autosaver_->mark_saved();
  discard_recovery(recovery_control_path(recovery_path(wf_.session_path), false));
  discard_recovery(recovery_control_path(recovery_path(wf_.session_path), true));
  wf_.session_path = path;
  config_.add_recent(path);
  autosaver_.emplace(path, autosave_interval());
  autosaver_->mark_saved();
  wf_.dirty = false;
  saved_ = take_snapshot();
  last_save_folder_ = fs::path(path).parent_path().string();
  changed_ = true;
  update_title();  // now, not next frame: the state file and the title agree
  notify("Saved the session " + path);
}

void App::save_session_or_ask() {
  if (wf_.session_path.empty()) open_browser(FilePurpose::SaveSession);
  else act("Save session", [&] { save_session_action(wf_.session_path); });
}

void App::offer_recovery() {
  if (wf_.recoveries.empty()) return;
  const RecoveryInfo r = wf_.recoveries.front();
  const RecoveryChoice choice = draw_recovery_prompt(ui_, browser_.visible(), r);
  if (choice == RecoveryChoice::None) return;
  wf_.recoveries.erase(wf_.recoveries.begin());
  if (choice == RecoveryChoice::Restore) {
    wf_.recoveries.clear();  // the other copies stay on disk for the next start
    act("Restore", [&] { open_session(r.path, true); });
  } else if (choice == RecoveryChoice::Discard) {
    discard_recovery(r.path);
    discard_recovery(recovery_control_path(r.path, false));
    discard_recovery(recovery_control_path(r.path, true));
  }
  changed_ = true;
}

}  // namespace cd::editor
