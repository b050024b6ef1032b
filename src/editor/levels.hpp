#pragma once
// The editor's cage hierarchy (core/cage_stack.hpp): a coarse cage above the
// cage the mesh is bound to. The coarse cage is bound to the fine cage's rest
// points on a worker; moving it moves the fine cage by the displacement form
// (fine as drawn = fine rest + coarse displacement + the fine cage's own
// edit), and the mesh follows the fine cage through its binding. The level
// selector picks which cage the gizmo edits; the other is drawn faded.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "core/deformer.hpp"
#include "core/rest_edit.hpp"
#include "core/session.hpp"
#include "editor/task.hpp"

namespace cd::editor {

// What a rest edit keeps besides the rest points: the bindings of both rest
// shapes (undo needs no rebind) and the drawn points before and after.
struct RestExtra {
  std::shared_ptr<const Binding> binding_before, binding_after;
  MatrixX3d posed_before, posed_after;
};

struct LevelsUi {
  // The coarse cage: its rest (shared with bind jobs), posed points, edges,
  // selection (a ControlState, declared in app.hpp, lives in App).
  std::string parent_method = "mvc";
  bool parent_active = false;  // the gizmo edits the coarse cage
  // The coarse cage's binding of the fine cage's rest points and what it was
  // computed for (the two controls' versions).
  std::shared_ptr<const Binding> binding;
  std::uint64_t bound_fine_version = 0, bound_parent_version = 0;
  Task<Binding> binder;
  std::uint64_t bind_fine_version = 0, bind_parent_version = 0;  // of the running job
  // The coarse displacement now in the fine cage's drawn points (#C_fine by 3),
  // for the fine cage of version fine_version, and the coarse pose it came from.
  MatrixX3d applied;
  std::uint64_t fine_version = 0;
  MatrixX3d parent_posed_seen;
  MatrixX3d ghost_seen;  // the faded level's points last uploaded
  bool ghost_dirty = true;

  // Rest-shape editing: gizmo edits of the fine cage move its rest shape.
  bool rest_mode = false;
  MatrixX3d rest_seen;        // the drawn points the rest last followed
  bool rest_pending = false;  // a rest edit in progress (committed to the history at drag end)
  MatrixX3d rest_before, posed_before;  // at its start
  std::shared_ptr<const Binding> binding_before;
  Task<RestFindings> checker;  // check_rest of the edited rest shape
  RestFindings findings;
  std::uint64_t findings_version = 0;
  std::map<std::uint64_t, RestExtra> rest_extras;  // by the rest edit's Edit::version
  std::uint64_t rest_serial = 0;
  bool rest_edited = false;  // the fine cage's rest differs from its file (sessions say so)
  // What an opened session had that the editor does not show (coarser levels
  // above the first): written back unchanged on save.
  std::vector<std::vector<SessionCage>> kept_levels;  // coarsest first, above the shown coarse cage
  std::vector<SessionCage> kept_siblings;  // the shown coarse level's other cages
  double kept_falloff = 0.0;  // the fine cage's falloff (0: global), as the session had it
};

}  // namespace cd::editor
