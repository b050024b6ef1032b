// The editor's edits of the control (selection, transforms, the undo
// history), framing, export and the file browser's actions.
#include "editor/app.hpp"
#include <imgui.h>
#include <omp.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#include <tuple>
#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "core/io/npy.hpp"
#include "core/lattice.hpp"
#include "core/resources.hpp"
#include "editor/colormap.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

// ------------------------------------------------------------------ editing

// In vector-field mode, the control under the strokes (the lattice when they
// sit on an FFD pose), so the base the strokes start from is that pose.
ControlState& App::active() {
  if (local_editing()) return doc_.locals[lc_.active].state;
  return parent_editing() ? doc_.parent : bound_control();
}
const ControlState& App::active() const {
  if (local_editing()) return doc_.locals[lc_.active].state;
  return parent_editing() ? doc_.parent : bound_control();
}

bool App::has_editable_control() const { return doc_.mode != Mode::VectorField && active().valid(); }

void App::selection_changed() {
  changed_ = true;
}

void App::select_all(bool on) {
  if (!has_editable_control()) return;
  auto& c = active();
  std::fill(c.selected.begin(), c.selected.end(), on ? 1 : 0);
  selection_changed();
}

void App::apply_transform(const MatrixX3d& base, const GizmoTransform& T, const glm::dvec3& centre) {
  const ControlState* held = pose_edit_.target(doc_);
  if (!held || base.rows() != held->size()) return;
  const ControlState& c = *held;
  std::vector<int> sel;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) sel.push_back(i);
  if (sel.empty()) return;
  // soft selection: every point moves by its falloff weight's share
  Eigen::VectorXd w = Eigen::VectorXd::Zero(c.size());
  if (ui_.soft_radius > 0.0f) {
    w = soft_selection_weights(base, sel, ui_.soft_radius, static_cast<Falloff>(ui_.falloff));
  } else {
    for (int i : sel) w[i] = 1.0;
  }
  std::vector<int> edited;
  MatrixX3d P = c.posed;
  for (int i = 0; i < c.size(); ++i) {
    if (w[i] <= 0.0) continue;
    const glm::dvec3 p(base(i, 0), base(i, 1), base(i, 2));
    const glm::dvec3 q = p + w[i] * (T.apply(p, centre) - p);
    P.row(i) << q.x, q.y, q.z;
    edited.push_back(i);
  }
  // symmetry: partners across the rest shape's mid-plane get the reflection
  if (ui_.mirror) {
    const MirrorMap map = shape_mirror_pairs(c.rest->points, ui_.mirror_axis);
    mirror_edit(P, map, edited);
  }
  pose_edit_.preview(doc_, P);
  changed_ = true;
}

void App::begin_pose_edit() {
  pose_edit_.begin(doc_, active_which(), local_editing() ? active().version : 0);
}

void App::commit_pose_edit(std::string label) {
  pose_edit_.commit(doc_, history_, std::move(label));
  changed_ = true;
}

void App::cancel_pose_edit() {
  pose_edit_.cancel(doc_);
  changed_ = true;
}

void App::set_pose_as_edit(const MatrixX3d& posed, std::string label) {
  begin_pose_edit();
  pose_edit_.preview(doc_, posed);
  commit_pose_edit(std::move(label));
}

void App::push_history(Edit e) {
  history_.push(std::move(e));
  changed_ = true;
}

void App::undo() {
  while (auto taken = history_.take_undo()) {
    Edit e = std::move(*taken);
    if (e.which == Which::Keys) {
      doc_.apply(e, false);
      ++track_edits_;
      notify("Undid " + e.label + ".");
      history_.undone(std::move(e));
      changed_ = true;
      return;
    }
    if (e.which == Which::Mesh) {
      if (!doc_.mesh || e.before.rows() != doc_.mesh->num_vertices() || !e.strokes_before) continue;
      // the snapshot holds while the base is the one it was taken on
      const bool same_base = e.version == scene_.vf_base_serial;
      vf_set_strokes(*e.strokes_before, same_base ? &e.before : nullptr);
      history_.undone(std::move(e));
      return;
    }
    if (e.which == Which::Rest) {
      if (!rest_undo(e, false)) continue;  // stale
      history_.undone(std::move(e));
      return;
    }
    if (!doc_.apply(e, false)) continue;  // stale
    history_.undone(std::move(e));
    changed_ = true;
    return;
  }
  notify("Nothing to undo.");
}

void App::redo() {
  while (auto taken = history_.take_redo()) {
    Edit e = std::move(*taken);
    if (e.which == Which::Keys) {
      doc_.apply(e, true);
      ++track_edits_;
      notify("Redid " + e.label + ".");
      history_.redone(std::move(e));
      changed_ = true;
      return;
    }
    if (e.which == Which::Mesh) {
      if (!doc_.mesh || e.after.rows() != doc_.mesh->num_vertices() || !e.strokes_after) continue;
      const bool same_base = e.version == scene_.vf_base_serial;
      vf_set_strokes(*e.strokes_after, same_base ? &e.after : nullptr);
      history_.redone(std::move(e));
      return;
    }
    if (e.which == Which::Rest) {
      if (!rest_undo(e, true)) continue;
      history_.redone(std::move(e));
      return;
    }
    if (!doc_.apply(e, true)) continue;  // stale
    history_.redone(std::move(e));
    changed_ = true;
    return;
  }
  notify("Nothing to redo.");
}

// What unsaved-change detection compares from frame to frame (project.cpp).
App::DocSnapshot App::take_snapshot() const {
  DocSnapshot s;
  s.mesh = doc_.mesh.get();
  s.cage_version = doc_.cage.version;
  s.lattice_version = doc_.lattice.version;
  s.cage_posed = doc_.cage.posed;
  s.lattice_posed = doc_.lattice.posed;
  s.mode = doc_.mode;
  s.grid = doc_.grid;
  s.basis = doc_.basis;
  s.keys = int(doc_.track.keys().size());
  s.undo = history_.undo_size();
  s.redo = history_.redo_size();
  s.undo_back = history_.can_undo() ? static_cast<const void*>(history_.undo_back()->after.data()) : nullptr;
  s.track_edits = track_edits_;
  for (const LocalCage& c : doc_.locals) s.locals += std::to_string(c.state.version) + ':' + std::to_string(c.meta.falloff) + ' ';
  return s;
}

void App::frame_selection(bool all) {
  MatrixX3d pts;
  const auto& c = active();
  if (!all && has_editable_control() && c.num_selected() > 0) {
    pts.resize(c.num_selected(), 3);
    int k = 0;
    for (int i = 0; i < c.size(); ++i)
      if (c.selected[i]) pts.row(k++) = c.posed.row(i);
  } else if (doc_.mesh) {
    pts = scene_.origin.world(mesh_view_.deformed());
    if (has_editable_control()) {
      MatrixX3d both(pts.rows() + c.size(), 3);
      both << pts, c.posed;
      pts = both;
    }
  }
  if (pts.rows() == 0) return;
  const Box b = bounding_box(pts);
  double r = 0.5 * b.diagonal();
  if (pts.rows() == 1 || r < camera_.scene_radius * 0.05) r = camera_.scene_radius * 0.15;
  camera_.frame(glm::dvec3(b.center().x(), b.center().y(), b.center().z()), r);
  changed_ = true;
}

// ------------------------------------------------------------------ export

void App::export_obj(const std::string& path) {
  if (!doc_.mesh) throw InvalidInput("there is no mesh to export; open one first.");
  // what a session replays: the control's deformation (in double: V_rest
  // plus the displacement), then the strokes
  MatrixX3d P;
  bool layered = false;
  if (doc_.mode != Mode::VectorField && deform_mesh(P)) {
    layered = !doc_.vf_strokes.empty();
    if (layered) apply_strokes(P, doc_.vf_strokes);
  } else if (doc_.mode == Mode::VectorField && scene_.vf_positions.rows() == doc_.mesh->num_vertices()) {
    P = scene_.vf_positions;
  } else {
    P = scene_.origin.world(mesh_view_.deformed());
    layered = doc_.mode != Mode::VectorField && !doc_.vf_strokes.empty() && !deformed_layered_;
    if (layered) apply_strokes(P, doc_.vf_strokes);
  }
  write_obj(path, *doc_.mesh, P);
  last_save_folder_ = fs::path(path).parent_path().string();
  notify("Exported " + path +
         (layered ? " with the " + std::to_string(doc_.vf_strokes.size()) + " vector-field strokes on top" : ""));
}

void App::export_weights(const std::string& path) {
  if (!bind_.binding()) throw InvalidInput("there are no weights to export yet; bind first.");
  write_npy(path, bind_.binding()->weights().cast<float>());
  last_save_folder_ = fs::path(path).parent_path().string();
  notify("Exported the " + std::to_string(bind_.binding()->num_vertices) + " x " +
         std::to_string(bind_.binding()->num_controls) + " weights to " + path);
}

void App::open_browser(FilePurpose p) {
  if (workflow_browser(p)) return;  // sessions, frame sequences
  // open dialogs start where the user last opened a file; save dialogs where
  // the user last saved one, else in the working folder (never in assets/)
  const bool save = p == FilePurpose::ExportObj || p == FilePurpose::ExportWeights || p == FilePurpose::Screenshot ||
                    p == FilePurpose::SaveSession || p == FilePurpose::ExportPosedControl;
  const std::string folder = save ? last_save_folder_ : config_.last_folder;
  const std::vector<std::string> meshes = {".obj", ".off", ".ply", ".stl"};
  std::string stem = doc_.mesh ? fs::path(doc_.mesh->path).stem().string() : "mesh";
  switch (p) {
    case FilePurpose::OpenMesh: browser_.show("Open mesh", p, false, folder, "", meshes); break;
    case FilePurpose::OpenCage: browser_.show("Open cage or lattice", p, false, folder, "", meshes); break;
    case FilePurpose::OpenParentCage: browser_.show("Open the coarse cage", p, false, folder, "", meshes); break;
    case FilePurpose::OpenLocalCage:
      browser_.show("Open a local cage (a closed cage around part of the mesh)", p, false, folder, "", meshes);
      break;
    case FilePurpose::OpenPose:
      browser_.show("Open a pose: the cage or lattice in use, moved (OBJ)", p, false, folder, "", meshes);
      break;
    case FilePurpose::ExportObj:
      browser_.show("Export the deformed mesh as OBJ", p, true, folder, stem + "_deformed.obj", {".obj"});
      break;
    case FilePurpose::ExportWeights:
      browser_.show("Export the weights (.npy, #V by #C float32)", p, true, folder, stem + "_weights.npy", {".npy"});
      break;
    case FilePurpose::ExportPosedControl:
      browser_.show("Export the posed cage or lattice (OBJ, as drawn: quads stay quads)", p, true, folder,
                    stem + (active().rest && active().rest->is_lattice() ? "_lattice_posed.obj" : "_cage_posed.obj"),
                    {".obj"});
      break;
    case FilePurpose::Screenshot:
      browser_.show("Save a screenshot (PNG)", p, true, folder, "screenshot.png", {".png"});
      break;
    default: break;
  }
}

void App::on_browser_chosen(FilePurpose p, const std::string& path) {
  if (workflow_chosen(p, path)) return;
  act("File", [&] {
    switch (p) {
      case FilePurpose::OpenMesh: open_files(path, ""); break;
      case FilePurpose::OpenCage: open_cage(path); break;
      case FilePurpose::OpenParentCage: set_parent_cage(std::make_shared<Control>(load_cage(path)), path); break;
      case FilePurpose::OpenLocalCage: add_local_cage(path); break;
      case FilePurpose::OpenPose: open_pose(path); break;
      case FilePurpose::ExportObj: export_obj(path); break;
      case FilePurpose::ExportWeights: export_weights(path); break;
      case FilePurpose::ExportPosedControl: export_posed_control(path); break;
      case FilePurpose::Screenshot:
        pending_capture_ = path;
        last_save_folder_ = fs::path(path).parent_path().string();
        break;
      default: break;
    }
  });
}

}  // namespace cd::editor
