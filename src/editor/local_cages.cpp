// Local cages in the editor (local_cages.hpp): the stack they form with the
// fine cage (and the coarse cage above it), its binding on a worker, the
// deformation through it, the local cages following coarse edits, sessions.
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <thread>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/lattice.hpp"
#include "core/session_json.hpp"
#include "editor/app.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

namespace {

// The cage's own pose (rest + its edit): the points as drawn minus what the
// coarse level put there.
MatrixX3d own_pose(const ControlState& c, const MatrixX3d& applied) {
  if (applied.rows() == c.size()) return c.posed - applied;
  return c.posed;
}

}  // namespace

std::string App::stack_key() const {
  // in vector-field mode: the cage mode under the strokes
  const Mode m = doc_.mode == Mode::VectorField ? vf_under_ : doc_.mode;
  if (doc_.locals.empty() || !doc_.mesh || !doc_.cage.valid() || m == Mode::Ffd || m == Mode::VectorField)
    return "";
  std::ostringstream k;
  k << static_cast<const void*>(doc_.mesh.get()) << ' ' << doc_.cage.version << ' ' << mode_info(m).method
    << ' ' << doc_.grid << ' ' << doc_.basis << ' ' << lv_.kept_falloff;
  if (doc_.parent.valid()) k << " p" << doc_.parent.version << ' ' << lv_.parent_method;
  for (const LocalCage& c : doc_.locals)
    k << " l" << c.state.version << ' ' << c.meta.method << ' ' << c.meta.falloff << ' ' << c.meta.bind_options.grid
      << ' ' << c.meta.bind_options.basis;
  return k.str();
}

bool App::stack_usable() const {
  if (!lc_.binding || lc_.bound_key.empty()) return false;
  return lc_.bound_key == stack_key();
}

CageStack App::current_stack() const {
  const auto method = [](const std::string& name) {
    const Deformer* d = find_deformer(name);
    if (!d) throw InvalidInput("this build has no method " + name + "; choose another for the cage.");
    return d;
  };
  CageStack st;
  if (doc_.parent.valid()) {
    StackCage p;
    p.name = doc_.parent.source;
    p.method = method(lv_.parent_method);
    p.rest = *doc_.parent.rest;
    p.posed = doc_.parent.posed;
    st.levels.push_back({std::move(p)});
  }
  std::vector<StackCage> level;
  StackCage m;
  m.name = doc_.cage.source;
  m.method = method(mode_info(doc_.mode == Mode::VectorField ? vf_under_ : doc_.mode).method);
  m.options.grid = doc_.grid;
  m.options.basis = doc_.basis == 0 ? "bernstein" : "bspline";
  m.options.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  m.rest = *doc_.cage.rest;
  const bool applied = doc_.parent.valid() && lv_.fine_version == doc_.cage.version;
  m.posed = own_pose(doc_.cage, applied ? lv_.applied : MatrixX3d());
  m.falloff = lv_.kept_falloff;
  level.push_back(std::move(m));
  for (const LocalCage& c : doc_.locals) {
    StackCage l;
    l.name = fs::path(c.meta.path).filename().string();
    l.method = method(c.meta.method);
    l.options = c.meta.bind_options;
    l.rest = *c.state.rest;
    l.posed = own_pose(c.state, c.applied);
    l.falloff = c.meta.falloff;
    level.push_back(std::move(l));
  }
  st.levels.push_back(std::move(level));
  return st;
}

bool App::deform_mesh(MatrixX3d& P) const {
  if (stack_usable()) {
    omp_set_num_threads(1);  // a few weight products; a running bind keeps the other cores
    stack_deform(*lc_.binding, current_stack(), P);
    return true;
  }
  return binding_usable() && deform_bound(bound_control(), P);
}

void App::locals_frame() {
  if (auto r = lc_.binder.poll()) {
    if (r->value) {
      lc_.binding = r->value;
      ++lc_.binding_serial;
      lc_.bound_key = lc_.bind_key;
      lc_.parent_seen.resize(0, 3);  // follow the coarse pose now
      changed_ = true;
      // the fine cage's own notes came with its binding
      const std::string fine = doc_.cage.source + ": ";
      for (const std::string& n : lc_.binding->notes)
        if (n.rfind(fine, 0) != 0) notify(n, true);
    } else {
      error(r->error);
    }
  }
  const std::string key = stack_key();
  if (key.empty()) return;
  if (key != lc_.bound_key && key != lc_.bind_key) {
    lc_.bind_key = key;
    try {
      auto stack = std::make_shared<const CageStack>(current_stack());
      auto mesh = doc_.mesh;
      lc_.binder.start([stack, mesh](Progress& p) {
        omp_set_num_threads(std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
        return bind_stack(*stack, *mesh, p);
      });
    } catch (const std::exception& e) {
      error(e.what());
    }
    changed_ = true;
    return;
  }
  if (!stack_usable() || !doc_.parent.valid()) return;
  if (lc_.parent_seen.rows() == doc_.parent.posed.rows() && lc_.parent_seen == doc_.parent.posed) return;
  lc_.parent_seen = doc_.parent.posed;
  // each local cage as drawn: rest + the coarse displacement of its rest points + its own edit
  const CageStack stack = current_stack();
  const auto disp = cage_displacements(*lc_.binding, stack);
  for (std::size_t i = 0; i < doc_.locals.size(); ++i) {
    const MatrixX3d from_coarse = disp.back()[i + 1] - stack.levels.back()[i + 1].own_edit();
    const MatrixX3d delta = doc_.follow_coarse(static_cast<int>(i), from_coarse);
    if (delta.cwiseAbs().maxCoeff() == 0.0) continue;
    shift_local_history(doc_.locals[i], delta);
    lc_.lines_dirty = true;
  }
  changed_ = true;
}

void App::shift_local_history(const LocalCage& c, const MatrixX3d& delta) {
  history_.for_each([&](Edit& e) {
    if (e.which != Which::Local || e.version != c.state.version) return;
    if (e.before.rows() == delta.rows()) e.before += delta;
    if (e.after.rows() == delta.rows()) e.after += delta;
  });
}

void App::set_local_active(int i) {
  if (i >= static_cast<int>(doc_.locals.size())) i = -1;
  if (i == lc_.active) return;
  lc_.active = i;
  if (i >= 0) lv_.parent_active = false;
  lv_.ghost_dirty = lc_.lines_dirty = true;
  changed_ = true;
}

void App::add_local_cage(const std::string& path) {
  if (!doc_.cage.valid() || doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField)
    throw InvalidInput("open or make a cage and use a cage method first; a local cage sits beside it.");
  std::vector<std::string> warnings;
  auto rest = std::make_shared<Control>(load_cage(path, &warnings));
  if (rest->is_lattice()) throw InvalidInput(path + " is an FFD lattice; a local cage is a closed cage.");
  for (const auto& w : warnings) notify(w, true);
  SessionCage meta;
  meta.path = path;
  meta.kind = "cage";
  meta.method = mode_info(doc_.mode).method;
  meta.falloff = 0.1;
  meta.rest_points = rest->points;
  set_local_active(doc_.add_local(rest, std::move(meta)));
  lc_.lines_dirty = true;
  notify("Local cage " + fs::path(path).filename().string() +
         ": it moves the mesh inside it, blended out towards its surface (falloff in the Levels panel).");
}

void App::remove_local_cage(int i) {
  if (i < 0 || i >= static_cast<int>(doc_.locals.size())) return;
  const std::uint64_t v = doc_.locals[i].state.version;
  const auto stale = [v](const Edit& e) { return e.which == Which::Local && e.version == v; };
  history_.erase_if(stale);
  doc_.remove_local(i);
  lc_.active = -1;
  lv_.ghost_dirty = lc_.lines_dirty = changed_ = true;
}

void App::locals_to_session(Session& s) const {
  s.local_cages.clear();
  if (s.control_kind != "cage") return;
  for (const LocalCage& c : doc_.locals) {
    SessionCage sc = c.meta;
    sc.rest_points = c.state.rest->points;
    sc.posed_points = own_pose(c.state, c.applied);
    s.local_cages.push_back(std::move(sc));
  }
}

void App::locals_apply_session(const Session& s) {
  const auto local = [](const Edit& e) { return e.which == Which::Local; };
  history_.erase_if(local);
  lc_.binder.cancel();
  doc_.clear_locals();
  lc_.active = -1;
  lc_.binding.reset();
  ++lc_.binding_serial;
  lc_.bound_key.clear();
  lc_.bind_key.clear();
  lc_.parent_seen.resize(0, 3);
  lc_.lines_dirty = true;
  for (const SessionCage& sc : s.local_cages) {
    try {
      const Deformer* d = find_deformer(sc.method);
      if (!d) throw InvalidInput("the local cage " + sc.path + " uses the method " + sc.method + ", not in this build.");
      auto rest = std::make_shared<Control>(
          session_detail::load_session_control(sc.path, sc.kind, *d, sc.rest_points, sc.rest_edited));
      doc_.add_local(rest, sc);
    } catch (const std::exception& e) {
      notify(std::string(e.what()) + " The session is saved without this local cage.", true);
    }
  }
}

}  // namespace cd::editor
