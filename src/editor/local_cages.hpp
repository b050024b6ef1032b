#pragma once
// Local cages in the editor (core/cage_stack.hpp, multi-cage): cages beside
// the fine cage at its level, each blended in by its falloff. With local
// cages the mesh is deformed through cd::bind_stack / cd::stack_deform (the
// coarse cage, if any, above the level of the fine cage and the local
// cages), exactly as `cagedeform session` replays a saved session. The level
// selector picks the cage the gizmo edits; the others are drawn in their
// own colour.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/cage_stack.hpp"
#include "core/session.hpp"
#include "editor/control_state.hpp"
#include "editor/task.hpp"

namespace cd::editor {

struct LocalsUi {
  // the cages themselves are the document's (Document::locals)
  int active = -1;  // the local cage the gizmo edits; -1: none (the fine or the coarse cage)
  // the stack's binding and what it was computed for (App::stack_key)
  Task<StackBinding> binder;
  std::shared_ptr<const StackBinding> binding;
  std::uint64_t binding_serial = 0;  // bumps whenever binding is replaced or dropped
  std::string bound_key, bind_key;
  MatrixX3d parent_seen;  // the coarse pose the local cages last followed
  bool lines_dirty = true;
  std::vector<float> lines_seen;  // the lines last uploaded
};

}  // namespace cd::editor
