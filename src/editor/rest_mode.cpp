// Editing the fine cage's rest shape (fitting the cage to the mesh before
// posing): with "Edit rest shape" on, every change of the drawn points also
// moves the rest points, the binding is recomputed on the worker (a new job
// replaces the running one, so it keeps up with a drag) and core's
// check_rest reports mesh vertices outside and self-intersection live. A
// drag is one undoable rest edit; undo restores the previous rest shape and
// its binding without a rebind. "Apply pose as rest" makes the cage's own
// pose its rest shape. The toggle and the findings are drawn by
// levels_panel.hpp.
#include "core/errors.hpp"
#include "editor/app.hpp"

namespace cd::editor {

namespace {
bool same(const MatrixX3d& a, const MatrixX3d& b) { return a.rows() == b.rows() && a == b; }

// Pushes the rest edit from before to after (rest points) with its extra,
// dropping the extras no recorded edit names any more.
void push_rest_edit(History& history, LevelsUi& lv, MatrixX3d before, MatrixX3d after, std::string label,
                    RestExtra extra) {
  Edit e;
  e.which = Which::Rest;
  e.version = ++lv.rest_serial;
  e.before = std::move(before);
  e.after = std::move(after);
  e.label = std::move(label);
  lv.rest_extras[e.version] = std::move(extra);
  history.push(std::move(e));
  std::erase_if(lv.rest_extras, [&](const auto& kv) {
    for (const Edit& x : history.undo_edits())
      if (x.which == Which::Rest && x.version == kv.first) return false;
    return true;
  });
}
}  // namespace

void App::set_fine_rest(const MatrixX3d& points, std::shared_ptr<const Binding> binding) {
  ControlState& c = doc_.cage;
  auto rest = std::make_shared<Control>(*c.rest);
  rest->points = points;
  const bool followed = lv_.fine_version == c.version;
  const std::uint64_t old_version = c.version;
  doc_.set_control(Which::Cage, rest, c.edges, c.source, true);  // the pose, the selection and the edges stay
  pose_edit_.follow_version(Which::Cage, old_version, c.version);  // a drag in rest mode goes on
  if (followed) lv_.fine_version = c.version;  // the coarse displacement in the drawn points stays
  lv_.rest_edited = true;
  if (binding && binding->num_controls == c.size() && same(binding->rest.points, points)) {
    bind_.adopt(std::move(binding), Which::Cage, c.version);
  } else {
    request_bind();
  }
  auto mesh = doc_.mesh;
  lv_.findings_version = c.version;
  lv_.checker.start([mesh, rest](Progress&) { return check_rest(*rest, mesh->V); }, c.version);
  changed_ = true;
  lv_.ghost_dirty = true;
}

void App::rest_mode_frame() {
  ControlState& c = doc_.cage;
  if (auto r = lv_.checker.poll()) {
    if (r->value && r->tag == c.version) lv_.findings = *r->value;
    changed_ = true;
  }
  if (!lv_.rest_mode || !c.valid() || !doc_.mesh || doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField ||
      parent_editing() || local_editing()) {
    lv_.rest_seen = c.posed;
    return;
  }
  if (lv_.rest_seen.rows() != c.posed.rows()) lv_.rest_seen = c.posed;
  if (!same(c.posed, lv_.rest_seen)) {
    if (!lv_.rest_pending) {
      lv_.rest_pending = true;
      lv_.rest_before = c.rest->points;
      lv_.posed_before = lv_.rest_seen;
      lv_.binding_before = binding_fits(c, Which::Cage) ? bind_.binding() : nullptr;
    }
    const MatrixX3d delta = c.posed - lv_.rest_seen;
    lv_.rest_seen = c.posed;
    set_fine_rest(c.rest->points + delta, nullptr);
  }
  if (lv_.rest_pending && ui_.drag == UiState::Drag::None) {
    lv_.rest_pending = false;
    // the gizmo recorded the drag as a pose edit: the rest edit replaces it
    if (history_.can_undo() && history_.undo_back()->which == Which::Cage) history_.pop_undo_back();
    if (same(lv_.rest_before, c.rest->points)) return;  // cancelled
    push_rest_edit(history_, lv_, lv_.rest_before, c.rest->points, "rest edit",
                   {lv_.binding_before, nullptr, lv_.posed_before, c.posed});
    changed_ = true;
  }
}

bool App::rest_undo(Edit& e, bool redo) {
  ControlState& c = doc_.cage;
  // valid while the rest is the shape the edit left (undo) or started from (redo)
  const auto it = lv_.rest_extras.find(e.version);
  if (!c.valid() || it == lv_.rest_extras.end() || !same(c.rest->points, redo ? e.before : e.after)) return false;
  RestExtra& x = it->second;
  const std::shared_ptr<const Binding> now = binding_fits(c, Which::Cage) ? bind_.binding() : nullptr;
  if (redo) {
    if (now) x.binding_before = now;
    set_fine_rest(e.after, x.binding_after);
    doc_.set_points(c, x.posed_after);
  } else {
    if (now) x.binding_after = now;
    set_fine_rest(e.before, x.binding_before);
    doc_.set_points(c, x.posed_before);
  }
  lv_.rest_seen = c.posed;
  lv_.rest_pending = false;
  notify(std::string(redo ? "Redid " : "Undid ") + e.label + ".");
  return true;
}

void App::apply_pose_as_rest_action() {
  ControlState& c = doc_.cage;
  if (!c.valid() || !doc_.mesh) throw InvalidInput("open a mesh and a cage first; there is no pose to apply.");
  MatrixX3d applied = MatrixX3d::Zero(c.size(), 3);
  if (doc_.parent.valid() && lv_.fine_version == c.version && lv_.applied.rows() == c.size()) applied = lv_.applied;
  const MatrixX3d rest = c.posed - applied;  // the cage's own pose
  if (same(rest, c.rest->points)) {
    notify("The cage is at its rest shape already.");
    return;
  }
  const MatrixX3d before = c.rest->points;
  RestExtra extra{binding_fits(c, Which::Cage) ? bind_.binding() : nullptr, nullptr, c.posed, c.posed};
  set_fine_rest(rest, nullptr);
  push_rest_edit(history_, lv_, before, rest, "apply pose as rest", std::move(extra));
  lv_.rest_seen = c.posed;
  notify("The pose is the cage's rest shape now; the mesh is rebound to it.");
}

}  // namespace cd::editor
