// The editor's model side: loading, binding, deforming, editing, undo, export.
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

App::App(LaunchOptions options) : options_(std::move(options)) {}

App::~App() {
  if (frame_log_) std::fclose(frame_log_);
}

void App::notify(std::string text, bool warning) {
  ui_.toasts.push_back({std::move(text), glfwGetTime() + (warning ? 8.0 : 4.0), warning});
  redraw_frames_ = std::max(redraw_frames_, 2);
}

void App::error(std::string text) {
  if (!options_.screenshot_path.empty()) std::cerr << "error: " << text << "\n";
  ui_.error_message = std::move(text);
  ui_.error_pending = true;
  changed_ = true;
}

void App::act(const char* what, const std::function<void()>& f) {
  try {
    f();
  } catch (const Cancelled&) {
    notify(std::string(what) + ": cancelled.");
  } catch (const std::exception& e) {
    error(e.what());
  }
}

std::string App::asset_path(const std::string& name) const {
  const ResourceSearch assets = find_asset_dir();
  std::error_code ec;
  if (assets.found.empty() || !fs::exists(assets.found / name, ec)) return {};
  return (assets.found / name).string();
}

// ------------------------------------------------------------------ loading

void App::open_files(const std::string& mesh_path, const std::string& cage_path) {
  cancel_bind();
  loader_label_ = "Loading " + fs::path(mesh_path).filename().string();
  const std::string m = mesh_path, c = cage_path;
  loader_.start([m, c](Progress& progress) { return load_scene({m, nullptr, c, ControlKind::FromFile}, progress); });
  if (!is_default_scene_) {
    config_.add_recent(mesh_path);
    if (!cage_path.empty()) config_.add_recent(cage_path);
  }
}

void App::open_cage(const std::string& path) {
  if (!doc_.mesh) throw InvalidInput("open a mesh before its cage (" + path + ").");
  loader_label_ = "Loading cage " + fs::path(path).filename().string();
  auto mesh = doc_.mesh;
  loader_.start([path, mesh](Progress& progress) {
    return load_scene({"", mesh, path, ControlKind::FromFile}, progress);
  });
  config_.add_recent(path);
}

void App::open_any(const std::string& path) {
  if (fs::path(path).extension() == ".json") act("Open", [&] { open_session(path, false); });
  else if (!doc_.mesh) act("Open", [&] { open_files(path, ""); });
  else ui_.dropped_path = path;
}

void App::open_pose(const std::string& path) {
  if (!has_editable_control()) throw InvalidInput("open a cage or a lattice before a pose of it (" + path + ").");
  auto& c = active();
  const MatrixX3d V = read_mesh(path).V;
  if (V.rows() != c.size())
    throw InvalidInput(path + " has " + std::to_string(V.rows()) + " vertices but the " +
                       (c.rest->is_lattice() ? "lattice" : "cage") + " has " + std::to_string(c.size()) +
                       "; a pose is the same cage or lattice with its points moved.");
  set_pose_as_edit(V, "Load pose");
  notify("Posed the " + std::string(c.rest->is_lattice() ? "lattice" : "cage") + " from " +
         fs::path(path).filename().string());
  config_.add_recent(path);
}

void App::install_loaded(LoadedScene& loaded) {
  if (ask_before_replacing(loaded)) return;  // unsaved changes: the user decides first
  for (const auto& w : loaded.warnings) notify(w, true);
  if (loaded.mesh) {
    // a new mesh: controls, history and binding of the old one go
    scene_ = Scene{};
    bind_.forget();
    remove_parent_cage();
    locals_apply_session(Session{});  // local cages belong to their mesh
    lv_.kept_falloff = 0.0;
    history_.clear();
    doc_.set_mesh(loaded.mesh, fs::path(loaded.mesh->path).filename().string());
    scene_.origin.o = bounding_box(loaded.mesh->V).center().transpose();
    mesh_view_.set_positions(doc_.mesh, scene_.origin.local(loaded.mesh->V));
    mesh_view_.set_draw_order(doc_.mesh, std::move(loaded.draw_order));
    const Box b = bounding_box(loaded.mesh->V);
    const double radius = 0.5 * b.diagonal();
    camera_.reset(glm::dvec3(b.center().x(), b.center().y(), b.center().z()), radius * 1.15);
    camera_.scene_radius = radius * 1.6;
  }
  if (loaded.control) {
    if (loaded.control_is_lattice) {
      doc_.set_control(Which::Lattice, loaded.control, lattice_edges(*loaded.control->lattice),
                       loaded.control_source);
      doc_.set_lattice_dims(loaded.control->lattice->dims);
      doc_.set_mode(Mode::Ffd);
    } else {
      set_cage(loaded.control, loaded.control_source);
      if (doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField) {
        if (!options_.method.empty() && options_.method != "ffd") {
        } else {
          doc_.set_mode(Mode::Mvc);
        }
      }
    }
  } else if (loaded.mesh) {
    // no cage: offer one at once; the method stays as it is until the user
    // picks (a lattice at once only when FFD is the method asked for)
    ui_.prompt_no_cage = true;
    if (doc_.mode == Mode::Ffd) make_lattice(false);
  }
  changed_ = true;
  overlay_dirty_ = true;
  if (doc_.mode == Mode::VectorField) vf_enter();
  if (ui_.auto_bind) request_bind();
}

void App::set_cage(std::shared_ptr<const Control> cage, std::string source) {
  auto edges = cage_edges(*cage);
  doc_.set_control(Which::Cage, std::move(cage), std::move(edges), std::move(source));
  // edits of the old cage no longer apply
  history_.erase_if([](const Edit& e) { return e.which == Which::Cage; });
  changed_ = true;
}

void App::make_box_cage_action() {
  if (!doc_.mesh) throw InvalidInput("open a mesh first; the box cage is built around it.");
  const Box b = bounding_box(doc_.mesh->V);
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.05 * b.diagonal());
  set_cage(std::make_shared<Control>(make_box_cage(b.min - pad, b.max + pad, 2)), "box cage");
  if (doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField) doc_.set_mode(Mode::Mvc);
  if (ui_.auto_bind) request_bind();
}

void App::make_lattice(bool keep_pose) {
  if (!doc_.mesh) return;
  std::array<int, 3> dims{doc_.lattice_dims[0], doc_.lattice_dims[1], doc_.lattice_dims[2]};
  const LatticeSpec spec = fit_lattice(doc_.mesh->V, dims, doc_.lattice_padding);
  auto& L = doc_.lattice;
  const bool same = keep_pose && L.valid() && L.rest->lattice && L.rest->lattice->dims == spec.dims;
  // edits of the old lattice no longer apply
  if (!same) history_.erase_if([](const Edit& e) { return e.which == Which::Lattice; });
  doc_.set_control(Which::Lattice, std::make_shared<Control>(cd::make_lattice(spec)), lattice_edges(spec),
                   "lattice " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]),
                   same);
  changed_ = true;
}

void App::set_mode(Mode m) {
  if (m == doc_.mode) return;
  if (m == Mode::VectorField) vf_under_ = doc_.mode;  // the strokes go on top of this mode's deformation
  doc_.set_mode(m);
  overlay_dirty_ = true;
  ls_upload();  // the level-set surface shows in the vector-field mode only
  if (m == Mode::VectorField) vf_enter();
  if (m == Mode::Ffd && !doc_.lattice.valid()) make_lattice(false);
  if (m != Mode::Ffd && m != Mode::VectorField && !doc_.cage.valid() && doc_.mesh) ui_.prompt_no_cage = true;
  changed_ = true;
  if (ui_.auto_bind) request_bind();
}

// ------------------------------------------------------------------ binding

void App::cancel_bind() { bind_.cancel(); }

void App::request_bind() {
  // in vector-field mode: the control under the strokes, unless its binding
  // is already there (the strokes then start from its pose)
  const bool vf = doc_.mode == Mode::VectorField;
  const Mode m = vf ? vf_under_ : doc_.mode;
  if (vf && (m == Mode::VectorField || binding_fits(bound_control(), bound_which()))) return;
  const Deformer* d = find_deformer(mode_info(m).method);
  if (!d) {
    cancel_bind();
    notify(std::string(mode_info(m).label) + " is not available in this build yet.", true);
    return;
  }
  const ControlState& c = bound_control();
  if (!doc_.mesh || !c.valid()) return;
  BindOptions opt;
  opt.grid = doc_.grid;
  opt.basis = doc_.basis == 0 ? "bernstein" : "bspline";
  // every core: the worker runs below the UI's priority (Task, nice 5), so
  // the UI thread and the GL driver's threads preempt it when a frame is
  // drawn, and the loop sleeps while nothing changes
  opt.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  bind_.start(d, doc_.mesh, c.rest, opt, {bound_which(), c.version, m == Mode::Harmonic ? opt.grid : 0});
}

bool App::binding_fits(const ControlState& c, Which which) const {
  return bind_.fits(c, which, doc_.mesh ? doc_.mesh->num_vertices() : -1);
}

bool App::binding_usable() const {
  return doc_.mode != Mode::VectorField && binding_fits(bound_control(), bound_which());
}

template <class Matrix>
bool App::deform_bound_impl(const ControlState& c, Matrix& out) const {
  const Binding& binding = *bind_.binding();
  const Deformer* d = find_deformer(binding.method);
  if (!d) d = find_deformer(bind_.method());
  if (!d) return false;
  if constexpr (std::is_same_v<Matrix, MatrixX3f>)
    deform_pose(*d, binding, c, scene_.origin.o, out);  // for drawing: relative to the origin
  else
    deform_pose(*d, binding, c, out);
  return true;
}

bool App::deform_bound(const ControlState& c, MatrixX3f& out) const { return deform_bound_impl(c, out); }
bool App::deform_bound(const ControlState& c, MatrixX3d& out) const { return deform_bound_impl(c, out); }

void App::poll_tasks() {
  poll_layering();
  ls_poll();
  if (auto r = loader_.poll()) {
    if (r->value) {
      act("Load", [&] { install_loaded(*r->value); });
    } else {
      error(r->error);
    }
  }
  if (auto r = bind_.poll()) {
    if (r->value) {
      changed_ = true;
      if (!r->value->outside_note.empty()) notify(r->value->outside_note, true);
      if (!r->value->quad_note.empty()) notify(r->value->quad_note, true);
      for (const std::string& w : r->value->warnings) error(w);
    } else {
      error(r->error);
    }
  }
}

// ------------------------------------------------------------------ deform

DeformKey App::deform_key() const {
  // the strokes go on top unless the user is dragging the gizmo or playing
  // (replaying strokes every frame would cost the frame rate)
  return {doc_.shape_serial(), bind_.serial(), lc_.binding_serial, scene_.vf_positions_serial,
          ui_.drag != UiState::Drag::Gizmo && !wf_.playing};
}

void App::update_deformation() {
  levels_frame();
  locals_frame();
  outside_frame();
  if (!doc_.mesh) return;
  const DeformKey key = deform_key();
  if (!deform_.due(key)) return;
  deform_.computing(key);
  const auto t0 = glfwGetTime();
  try {
    MatrixX3d P;
    MatrixX3f& D = mesh_view_.positions_to_write();
    if (doc_.mode != Mode::VectorField && stack_usable() && deform_mesh(P)) {
      D = scene_.origin.local(P);
    } else if (binding_usable()) {
      deform_bound(bound_control(), D);
    } else if (doc_.mode == Mode::VectorField) {
      vf_update_base();  // an undo of a control edit changes the base under the strokes
      D = scene_.origin.local(scene_.vf_positions.rows() == doc_.mesh->num_vertices() ? scene_.vf_positions
                                                                                      : doc_.mesh->V);
    } else {
      D = scene_.origin.local(doc_.mesh->V);
    }
    deformed_layered_ = false;
    ++layer_gen_;
    if (doc_.mode != Mode::VectorField && !doc_.vf_strokes.empty() && key.layering) start_layering();
    const double t1 = glfwGetTime();
    mesh_view_.positions_written(doc_.mesh);
    ui_.normals_ms = (glfwGetTime() - t1) * 1000.0;
  } catch (const std::exception& e) {
    error(e.what());
  }
  ui_.deform_ms = (glfwGetTime() - t0) * 1000.0;
  changed_ = true;
}

void App::start_layering() {
  // the strokes start from the double deformation, as the session replays
  MatrixX3d P;
  if (!deform_mesh(P)) P = scene_.origin.world(mesh_view_.deformed());
  std::vector<VfStroke> strokes = doc_.vf_strokes;
  layer_task_.start(
      [P = std::move(P), strokes = std::move(strokes)](Progress& progress) mutable {
        apply_strokes(P, strokes, &progress);
        return P;
      },
      layer_gen_);
}

void App::poll_layering() {
  auto r = layer_task_.poll();
  if (!r) return;
  if (!r->value) {
    error(r->error);
    return;
  }
  // a newer deformation replaced the one the strokes were replayed on
  if (r->tag != layer_gen_ || doc_.mode == Mode::VectorField || !doc_.mesh ||
      r->value->rows() != doc_.mesh->num_vertices())
    return;
  mesh_view_.set_positions(doc_.mesh, scene_.origin.local(*r->value));
  deformed_layered_ = true;
  changed_ = true;
}

void App::upload() {
  vf_update_overlay();
  if (doc_.mesh) {
    const MeshView::Weights w{ui_.weight_view, binding_usable() ? bind_.binding().get() : nullptr, bind_.serial(),
                              &bound_control()};
    const int sent = mesh_view_.upload(*renderer_, doc_.mesh, w);
    upload_count_ += sent;
    if (sent) changed_ = true;
    if (mesh_view_.positions_sent()) ov_.points_dirty = true;
  }
  const ControlState* c = (doc_.mode == Mode::VectorField) ? nullptr : &active();
  const ControlUploads::Parts send = control_uploads_.update(c, doc_.shape_serial());
  if (send.topology) {
    ++upload_count_;
    if (send.positions) renderer_->set_control_topology(c->edges, c->rest->faces);
    else renderer_->clear_control();
  }
  if (send.positions) {
    renderer_->set_control_positions(scene_.origin.local(c->posed));
    ++upload_count_;
  }
  if (send.colours) {
    std::vector<float> rgba(static_cast<size_t>(c->size()) * 4);
    for (int i = 0; i < c->size(); ++i) {
      const bool s = c->selected[i];
      const float col[4] = {s ? 1.0f : 0.92f, s ? 0.62f : 0.95f, s ? 0.10f : 1.0f, 1.0f};
      std::copy(col, col + 4, rgba.begin() + 4 * i);
    }
    renderer_->set_control_colors(rgba);
    ++upload_count_;
  }
  levels_upload();
  locals_upload();
  outside_upload();
}

}  // namespace cd::editor
