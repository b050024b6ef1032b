#pragma once
// What the drawn control's GPU buffers (edges and faces, point positions,
// point colours) were last sent from, and which of them to send again: the
// topology when another control is drawn or it was replaced (its version),
// the positions when the document's shape serial moved on, the colours when
// the selection changed. No GL: the caller sends what update() names.
#include <cstdint>
#include <vector>

#include "editor/control_state.hpp"

namespace cd::editor {

class ControlUploads {
 public:
  struct Parts {
    bool topology = false, positions = false, colours = false;
  };
  // The buffers to send for control c now (null or invalid: none is drawn,
  // and topology asks for the drawn control to be cleared), given the
  // document's shape serial; they count as sent from here on. A new
  // topology sends the positions and colours with it.
  Parts update(const ControlState* c, std::uint64_t shape_serial) {
    if (c && !c->valid()) c = nullptr;
    Parts p;
    p.topology = !sent_ || c != control_ || (c && c->version != version_);
    p.positions = c && (p.topology || shape_serial != shape_serial_);
    p.colours = c && (p.topology || c->selected != selected_);
    sent_ = true;
    control_ = c;
    version_ = c ? c->version : 0;
    shape_serial_ = shape_serial;
    if (p.colours) selected_ = c->selected;
    return p;
  }

 private:
  bool sent_ = false;
  const ControlState* control_ = nullptr;
  std::uint64_t version_ = 0, shape_serial_ = 0;
  std::vector<char> selected_;
};

}  // namespace cd::editor
