// The cage hierarchy in the editor (levels.hpp): the coarse cage's binding
// of the fine cage's rest points, the fine cage following coarse edits by
// displacement, the levels section's wiring, the faded inactive level, sessions.
#include <omp.h>

#include <filesystem>
#include <limits>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "editor/app.hpp"
#include "editor/levels_panel.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

namespace {
constexpr std::uint64_t kNone = std::numeric_limits<std::uint64_t>::max();
}

void App::set_parent_cage(std::shared_ptr<const Control> cage, std::string source) {
  if (cage->is_lattice())
    throw InvalidInput(source + " is an FFD lattice; the coarse level takes a closed cage.");
  if (!doc_.cage.valid())
    throw InvalidInput("open or make the fine cage first; the coarse cage moves its vertices.");
  remove_parent_cage();
  auto edges = polygon_edges(*cage);
  doc_.set_control(Which::Parent, std::move(cage), std::move(edges), std::move(source));
  const ControlState& P = doc_.parent;
  lv_.ghost_dirty = true;
  changed_ = true;
  notify("Coarse cage " + fs::path(P.source).filename().string() +
         ": Page Up edits it, Page Down the fine cage; the mesh follows the fine cage.");
}

void App::remove_parent_cage() {
  ControlState& fine = doc_.cage;
  // the fine cage goes back to its own pose
  if (doc_.parent.valid() && fine.valid() && lv_.fine_version == fine.version && lv_.applied.rows() == fine.size()) {
    doc_.set_points(fine, fine.posed - lv_.applied);
    shift_fine_history(-lv_.applied);
  }
  history_.erase_if([](const Edit& e) { return e.which == Which::Parent; });
  doc_.remove_control(Which::Parent);  // its version is never reused: bindings are keyed on it
  lv_.binder.cancel();
  lv_.binding.reset();
  lv_.bind_fine_version = lv_.bind_parent_version = kNone;
  lv_.applied.resize(0, 3);
  lv_.parent_posed_seen.resize(0, 3);
  lv_.fine_version = fine.version;
  lv_.parent_active = false;
  lv_.kept_levels.clear();
  lv_.kept_siblings.clear();
  lv_.ghost_dirty = true;
  changed_ = true;
}

void App::shift_fine_history(const MatrixX3d& delta) {
  history_.for_each([&](Edit& e) {
    if (e.which == Which::Rest) {
      const auto it = lv_.rest_extras.find(e.version);
      if (it == lv_.rest_extras.end()) return;
      if (it->second.posed_before.rows() == delta.rows()) it->second.posed_before += delta;
      if (it->second.posed_after.rows() == delta.rows()) it->second.posed_after += delta;
      return;
    }
    if (e.which != Which::Cage || e.version != doc_.cage.version) return;
    if (e.before.rows() == delta.rows()) e.before += delta;
    if (e.after.rows() == delta.rows()) e.after += delta;
  });
}

void App::levels_frame() {
  rest_mode_frame();
  if (!doc_.parent.valid()) return;
  ControlState& fine = doc_.cage;
  if (lv_.fine_version != fine.version) {
    // a new fine cage: what the coarse cage applied belonged to the old one
    lv_.fine_version = fine.version;
    lv_.applied = MatrixX3d::Zero(fine.size(), 3);
    lv_.binding.reset();
    lv_.parent_posed_seen.resize(0, 3);
  }
  if (!fine.valid()) return;
  if (auto r = lv_.binder.poll()) {
    if (r->value) {
      lv_.binding = r->value;
      lv_.bound_fine_version = lv_.bind_fine_version;
      lv_.bound_parent_version = lv_.bind_parent_version;
      lv_.parent_posed_seen.resize(0, 3);  // apply the coarse pose now
    } else {
      error(r->error);
    }
  }
  const bool fits = lv_.binding && lv_.bound_fine_version == fine.version &&
                    lv_.bound_parent_version == doc_.parent.version && lv_.binding->num_vertices == fine.size();
  if (!fits) {
    if (lv_.bind_fine_version == fine.version && lv_.bind_parent_version == doc_.parent.version) return;  // running or failed
    const Deformer* d = find_deformer(lv_.parent_method);
    if (!d) d = find_deformer("mvc");
    lv_.bind_fine_version = fine.version;
    lv_.bind_parent_version = doc_.parent.version;
    auto points = std::make_shared<Mesh>();
    points->V = fine.rest->points;
    auto rest = doc_.parent.rest;
    lv_.binder.start([d, points, rest](Progress& p) {
      omp_set_num_threads(1);  // a few hundred points: the UI thread keeps its cores
      return d->bind(*points, *rest, {}, p);
    });
    return;
  }
  if (lv_.parent_posed_seen.rows() == doc_.parent.posed.rows() && lv_.parent_posed_seen == doc_.parent.posed) return;
  lv_.parent_posed_seen = doc_.parent.posed;
  const Deformer* d = find_deformer(lv_.binding->method);
  if (!d) return;
  Control posed = *doc_.parent.rest;
  posed.points = doc_.parent.posed;
  MatrixX3f D;
  try {
    d->displacement(*lv_.binding, posed, D);
  } catch (const std::exception& e) {
    error(e.what());
    return;
  }
  const MatrixX3d now = D.cast<double>();
  const MatrixX3d delta = now - lv_.applied;
  doc_.set_points(fine, fine.posed + delta);
  shift_fine_history(delta);
  lv_.applied = now;
  changed_ = true;
  lv_.ghost_dirty = true;
}

bool App::levels_shortcut(const KeyEvent& k) {
  // Ctrl+R: rest-shape editing of the fine cage on or off
  if (k.key == GLFW_KEY_R && k.mods == GLFW_MOD_CONTROL) {
    if (!doc_.cage.valid() || ui_.drag != UiState::Drag::None || doc_.mode == Mode::Ffd ||
        doc_.mode == Mode::VectorField)
      return false;
    lv_.rest_mode = !lv_.rest_mode;
    lv_.rest_seen = doc_.cage.posed;
    lv_.rest_pending = false;
    if (lv_.rest_mode && doc_.mesh) {
      auto mesh = doc_.mesh;
      auto rest = doc_.cage.rest;
      lv_.findings_version = doc_.cage.version;
      lv_.checker.start([mesh, rest](Progress&) { return check_rest(*rest, mesh->V); }, doc_.cage.version);
    }
    notify(lv_.rest_mode ? "Editing the rest shape: moves fit the cage to the mesh (Ctrl+R to pose again)."
                         : "Posing the cage.");
    changed_ = true;
    return true;
  }
  if (k.mods != 0 || (k.key != GLFW_KEY_PAGE_UP && k.key != GLFW_KEY_PAGE_DOWN)) return false;
  if (!doc_.parent.valid() || ui_.drag != UiState::Drag::None) return false;
  const bool coarse = k.key == GLFW_KEY_PAGE_UP;
  set_local_active(-1);
  if (coarse != lv_.parent_active) {
    lv_.parent_active = coarse;
    lv_.ghost_dirty = true;
    changed_ = true;
  }
  return true;
}

void App::draw_levels() {
  LevelsFacts f;
  f.parent_editing = parent_editing();
  f.local_active = local_editing() ? lc_.active : -1;
  f.parent_binding = lv_.binder.running();
  f.locals_binding = lc_.binder.running();
  f.rest_mode = lv_.rest_mode;
  f.rest_checking = lv_.checker.running();
  if (lv_.rest_mode && !f.rest_checking) f.rest_findings = lv_.findings.summary();
  const auto to_level = [this](bool coarse) {
    const bool was = parent_editing();
    set_local_active(-1);
    lv_.parent_active = coarse;
    if (was != parent_editing()) {
      lv_.ghost_dirty = true;
      changed_ = true;
    }
  };
  LevelsActions a;
  a.add_coarse = [this] { open_browser(FilePurpose::OpenParentCage); };
  a.remove_coarse = [this] { remove_parent_cage(); };
  a.edit_coarse = [to_level] { to_level(true); };
  a.edit_fine = [to_level] { to_level(false); };
  a.edit_local = [this](int i) { set_local_active(i); };
  a.remove_local = [this](int i) { remove_local_cage(i); };
  a.set_falloff = [this](int i, double falloff) {
    if (doc_.set_local_falloff(i, falloff)) changed_ = true;
  };
  a.add_local = [this] { open_browser(FilePurpose::OpenLocalCage); };
  a.toggle_rest = [this] { levels_shortcut({GLFW_KEY_R, GLFW_MOD_CONTROL}); };
  a.apply_pose_as_rest = [this] { act("Apply pose as rest", [&] { apply_pose_as_rest_action(); }); };
  draw_levels_section(doc_, ui_, f, a);
}

void App::levels_upload() {
  if (!renderer_) return;
  // the levels not edited: with a local cage edited, the fine cage and the coarse one
  std::vector<const ControlState*> ghosts;
  if (doc_.cage.valid() && doc_.mode != Mode::Ffd && doc_.mode != Mode::VectorField) {
    if (local_editing()) ghosts.push_back(&doc_.cage);
    if (doc_.parent.valid()) ghosts.push_back(parent_editing() ? &doc_.cage : &doc_.parent);
    if (local_editing() && doc_.parent.valid()) ghosts.back() = &doc_.parent;
  }
  Eigen::Index rows = 0;
  for (const ControlState* g : ghosts) rows += g->posed.rows();
  MatrixX3d pts(rows, 3);
  rows = 0;
  for (const ControlState* g : ghosts) {
    pts.middleRows(rows, g->posed.rows()) = g->posed;
    rows += g->posed.rows();
  }
  if (!lv_.ghost_dirty && lv_.ghost_seen.rows() == pts.rows() && lv_.ghost_seen == pts) return;
  lv_.ghost_dirty = false;
  lv_.ghost_seen = pts;
  std::vector<float> xyz;
  for (const ControlState* g : ghosts)
    for (const auto& [a, b] : g->edges)
      for (int v : {a, b})
        scene_.origin.push(xyz, g->posed(v, 0), g->posed(v, 1), g->posed(v, 2));
  renderer_->set_ghost_lines(xyz);
  ++upload_count_;
}

void App::levels_state(nlohmann::json& j) const {
  nlohmann::json l;
  l["count"] = doc_.parent.valid() ? 2 : 1;
  l["active"] = parent_editing() ? "coarse" : "fine";
  l["parent_bound"] = lv_.binding != nullptr && lv_.bound_parent_version == doc_.parent.version &&
                      lv_.bound_fine_version == doc_.cage.version && !lv_.binder.running();
  if (doc_.parent.valid()) l["parent_points"] = std::vector<double>(doc_.parent.posed.data(), doc_.parent.posed.data() + doc_.parent.posed.size());
  if (doc_.cage.valid())
    l["fine_points"] = std::vector<double>(doc_.cage.posed.data(), doc_.cage.posed.data() + doc_.cage.posed.size());
  l["rest_mode"] = lv_.rest_mode;
  l["rest_outside"] = lv_.findings.outside_vertices;
  l["rest_self_intersecting"] = lv_.findings.self_intersecting;
  l["rest_checking"] = lv_.checker.running();
  j["levels"] = l;
}

void App::levels_to_session(Session& s) const {
  if (lv_.rest_edited && s.control_kind == "cage" && doc_.cage.valid()) s.rest_edited = true;
  if (s.control_kind == "cage") {
    locals_to_session(s);
    s.control_falloff = lv_.kept_falloff;
    s.levels = lv_.kept_levels;
  }
  if (!doc_.parent.valid() || s.control_kind != "cage" || s.posed_points.rows() != doc_.cage.size()) return;
  SessionCage pc;
  pc.path = doc_.parent.source;
  pc.method = lv_.parent_method;
  pc.rest_points = doc_.parent.rest->points;
  pc.posed_points = doc_.parent.posed;
  std::vector<SessionCage> level{pc};
  level.insert(level.end(), lv_.kept_siblings.begin(), lv_.kept_siblings.end());
  s.levels.push_back(std::move(level));
  // the session keeps the fine cage's own pose; the coarse part is replayed
  if (lv_.fine_version == doc_.cage.version && lv_.applied.rows() == s.posed_points.rows())
    s.posed_points -= lv_.applied;
}

void App::levels_apply_session(const Session& s) {
  remove_parent_cage();
  lv_.rest_edited = false;
  if (s.rest_edited && doc_.cage.valid() && s.control_kind == "cage" && s.rest_points.rows() == doc_.cage.size())
    set_fine_rest(s.rest_points, nullptr);  // the session's edited rest shape, rebound
  if (!s.levels.empty()) {
    if (s.levels.size() > 1 || s.levels.back().size() > 1)
      notify("The editor shows one coarse cage; the session's other coarse levels are kept and replayed by "
             "`cagedeform session`.",
             true);
    const SessionCage& pc = s.levels.back().front();
    std::vector<std::string> warnings;
    auto cage = std::make_shared<Control>(load_cage(pc.path, &warnings));
    for (const auto& w : warnings) notify(w, true);
    set_parent_cage(cage, pc.path);
    lv_.parent_method = pc.method;
    doc_.set_pose(Which::Parent, pc.posed_points);  // when the sizes agree
    // the fine cage holds its own pose: the coarse pose is added once bound
    lv_.fine_version = doc_.cage.version;
    lv_.applied = MatrixX3d::Zero(doc_.cage.size(), 3);
    lv_.kept_levels.assign(s.levels.begin(), s.levels.end() - 1);
    lv_.kept_siblings.assign(s.levels.back().begin() + 1, s.levels.back().end());
  }
  // set after set_parent_cage, which starts from an empty hierarchy
  lv_.kept_falloff = s.control_falloff;
  locals_apply_session(s);
}

}  // namespace cd::editor
