#include "editor/history.hpp"

namespace cd::editor {

std::size_t Edit::bytes() const {
  std::size_t b = sizeof(Edit) + label.size() + std::size_t(before.size() + after.size()) * sizeof(double);
  for (const auto* s : {strokes_before.get(), strokes_after.get()})
    if (s)
      for (const VfStroke& k : *s) b += sizeof(VfStroke) + k.steps.size() * sizeof(VfStep);
  for (const auto* t : {track_before.get(), track_after.get()})
    if (t) b += sizeof(KeyframeTrack) + t->keys().size() * (sizeof(Keyframe) + std::size_t(t->num_points()) * 3 * sizeof(double));
  return b;
}

void History::push(Edit e) {
  undo_.push_back(std::move(e));
  redo_.clear();
  std::size_t total = undo_bytes();
  while (undo_.size() > 1 && total > cap_) {
    total -= undo_.front().bytes();
    undo_.pop_front();
  }
}

std::optional<Edit> History::take_undo() {
  if (undo_.empty()) return std::nullopt;
  Edit e = std::move(undo_.back());
  undo_.pop_back();
  return e;
}

std::optional<Edit> History::take_redo() {
  if (redo_.empty()) return std::nullopt;
  Edit e = std::move(redo_.back());
  redo_.pop_back();
  return e;
}

std::size_t History::undo_bytes() const {
  std::size_t total = 0;
  for (const Edit& x : undo_) total += x.bytes();
  return total;
}

}  // namespace cd::editor
