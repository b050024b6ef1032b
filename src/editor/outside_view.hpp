#pragma once
// The mesh vertices outside the rest control (generalized winding number of
// the rest cage < 1/2, as `cagedeform check` counts them; outside the box for
// an FFD lattice), found on a worker for each new mesh or rest shape, drawn as
// orange points where the deformation puts them and counted in the status bar
// for as long as they are outside.
#include <cstdint>
#include <vector>

#include "editor/task.hpp"

namespace cd::editor {

struct OutsideUi {
  Task<std::vector<int>> task;
  std::vector<int> rows;  // indices of the outside vertices, ascending
  // what rows (and the running task) were found for: the mesh, the control (Which) and its version
  const void* mesh = nullptr;
  int which = -1;
  std::uint64_t version = 0;
  bool known = false;        // rows belong to the control in use
  const void* job_mesh = nullptr;
  int job_which = -1;
  std::uint64_t job_version = 0;
  bool points_dirty = true;  // the deformed positions changed since the points were uploaded
  bool show = true;          // View > Vertices outside the cage
};

}  // namespace cd::editor
