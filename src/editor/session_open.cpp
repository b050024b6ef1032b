// Opening a session (File > Open session, a recovery copy): its mesh and
// control load on the worker, then the document, camera, levels, local cages
// and strokes are set from it.
#include <algorithm>
#include <filesystem>

#include "core/cage.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"
#include "editor/app.hpp"
#include "editor/autosave_interval.hpp"

namespace cd::editor {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The mode of a session's method name; MVC when the name is not known.
Mode mode_of_method(const std::string& name) {
  for (const auto& m : modes())
    if (name == m.method) return m.mode;
  if (name == "vector_field") return Mode::VectorField;
  return Mode::Mvc;
}

}  // namespace

void App::open_session(const std::string& path, bool from_recovery) {
  Session s = load_session(path);  // throws the core's sentence for a bad file
  std::string source = path;
  if (from_recovery) {
    source.clear();
    try {
      const json j = json::parse(read_file(path));
      if (j.contains("recovery")) source = j["recovery"].value("source", std::string());
    } catch (const std::exception&) {
    }
  }
  cancel_bind();
  wf_.playing = false;
  if (!from_recovery) config_.add_recent(path);
  loader_label_ = "Opening " + fs::path(path).filename().string();
  SceneFiles files{s.mesh_path, nullptr, s.control_kind == "none" ? std::string() : s.control_path,
                   s.control_kind == "lattice" ? ControlKind::Lattice : ControlKind::Cage};
  loader_.start([files](Progress& progress) { return load_scene(files, progress); });
  pending_session_ = std::move(s);
  pending_old_mesh_ = doc_.mesh.get();
  pending_session_path_ = source;
  pending_from_recovery_ = from_recovery;
  if (!from_recovery) config_.last_folder = fs::path(path).parent_path().string();
}

void App::poll_session() {
  if (!pending_session_ || loader_.running() || pending_install_) return;
  if (doc_.mesh && doc_.mesh.get() != pending_old_mesh_) {
    act("Open session", [&] { apply_session(*pending_session_); });
  }
  pending_session_.reset();  // applied, or its files failed to load (the message is shown)
}

void App::apply_session(const Session& s) {
  const json editor = s.camera.is_object() && s.camera.contains("editor") ? s.camera["editor"] : json::object();
  // a session with strokes but no editor state (written by hand or a script)
  // opens in vector-field mode, which shows them
  const Mode mode = mode_of_method(editor.value("mode", s.strokes.empty() ? s.method : std::string("vfield")));
  const Mode under = mode_of_method(editor.value("vf_under", s.method));
  doc_.set_grid(s.bind_options.grid);
  doc_.set_basis(s.bind_options.basis == "bspline" ? 1 : 0);
  ui_.auto_bind = editor.value("auto_bind", ui_.auto_bind);
  doc_.set_lattice_padding(editor.value("lattice_padding", doc_.lattice_padding));
  wf_.first_frame = editor.value("first_frame", wf_.first_frame);
  wf_.last_frame = std::max(wf_.first_frame, editor.value("last_frame", wf_.last_frame));
  wf_.frame = std::clamp(editor.value("frame", wf_.frame), wf_.first_frame, wf_.last_frame);
  wf_.fps = editor.value("fps", wf_.fps);
  ui_.soft_radius = std::max(0.0f, editor.value("soft_radius", 0.0f));
  ui_.falloff = std::clamp(editor.value("falloff", 0), 0, 2);
  ui_.mirror = editor.value("mirror", false);
  ui_.mirror_axis = std::clamp(editor.value("mirror_axis", 0), 0, 2);
  doc_.set_track(s.keyframes);
  wf_.interpolation = doc_.track.interpolation() == Interpolation::CatmullRom ? 1 : 0;

  ControlState& c = s.control_kind == "lattice" ? doc_.lattice : doc_.cage;
  if (c.valid() && s.control_kind != "none") {
    if (s.rest_points.rows() > 0 && !s.rest_edited &&
        (s.rest_points.rows() != c.rest->points.rows() ||
         (s.rest_points - c.rest->points).cwiseAbs().maxCoeff() >
             1e-6 * std::max(1.0, c.rest->points.cwiseAbs().maxCoeff())))
      notify(s.control_path + " changed since the session was saved (its rest points differ); the pose may not fit.",
             true);
    if (s.posed_points.rows() == c.size()) doc_.set_points(c, s.posed_points);
    else if (s.posed_points.rows() > 0)
      notify("the session poses " + std::to_string(s.posed_points.rows()) + " control points but " + s.control_path +
                 " has " + std::to_string(c.size()) + "; the rest pose is used.",
             true);
  }
  if (s.camera.is_object() && s.camera.contains("target")) {
    const auto& t = s.camera["target"];
    camera_.target = glm::dvec3(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
    camera_.distance = s.camera.value("distance", camera_.distance);
    camera_.yaw = s.camera.value("yaw", camera_.yaw);
    camera_.pitch = s.camera.value("pitch", camera_.pitch);
    camera_.fov_y = s.camera.value("fov_y", camera_.fov_y);
    camera_.scene_radius = s.camera.value("scene_radius", camera_.scene_radius);
  }
  levels_apply_session(s);
  ui_.prompt_no_cage = false;
  // the strokes apply on top of the under mode's deformation: bind it first,
  // enter vector-field mode when the binding is there (workflow_frame)
  doc_.set_strokes(s.strokes);
  scene_.vf_base = scene_.vf_positions = MatrixX3d();
  ++scene_.vf_positions_serial;
  scene_.vf_base_key = {};
  const Mode first = mode == Mode::VectorField ? (under == Mode::VectorField ? Mode::Mvc : under) : mode;
  if (doc_.mode == Mode::VectorField) doc_.set_mode(first);  // leave it without recording an under mode
  if (first != doc_.mode) set_mode(first);
  vf_under_ = first == Mode::VectorField ? Mode::Mvc : (mode == Mode::VectorField ? first : under);
  pending_vf_entry_ = mode == Mode::VectorField;
  if (ui_.auto_bind || pending_vf_entry_) request_bind();

  wf_.session_path = pending_session_path_;
  autosaver_.emplace(wf_.session_path, autosave_interval());
  wf_.dirty = pending_from_recovery_;
  if (pending_from_recovery_) autosaver_->mark_changed();
  saved_ = take_snapshot();
  changed_ = true;
  notify(pending_from_recovery_ ? "Restored the unsaved work." : "Opened the session " + pending_session_path_);
}

}  // namespace cd::editor
