#pragma once
// One control the editor draws and edits: a cage or an FFD lattice.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/control.hpp"

namespace cd::editor {

// A cage or a lattice: its rest shape (shared with bind jobs), the posed
// points the user edits, the edges drawn, the selection.
struct ControlState {
  std::shared_ptr<const Control> rest;
  MatrixX3d posed;
  std::vector<std::pair<int, int>> edges;
  std::vector<char> selected;
  std::uint64_t version = 0;  // bumps whenever rest is replaced
  std::string source;         // file it came from, or how it was made

  bool valid() const { return rest != nullptr; }
  int size() const { return static_cast<int>(posed.rows()); }
  int num_selected() const;
};

}  // namespace cd::editor
