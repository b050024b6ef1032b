#pragma once
// The editor's one undo history: typed edits on an undo side and a redo side,
// with one cap in bytes over the undo side. No GL, no ImGui: App applies the
// edits (editing.cpp); this class only keeps them in order.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/keyframes.hpp"
#include "core/methods/vector_field.hpp"
#include "core/types.hpp"

namespace cd::editor {

// Mesh: vector-field strokes; Keys: the timeline; Parent: the coarse cage; Rest: the fine cage's rest shape;
// Local: a local cage (Edit::version names it)
enum class Which { Cage = 0, Lattice = 1, Mesh = 2, Keys = 3, Parent = 4, Rest = 5, Local = 6 };

struct Edit {
  Which which;
  std::uint64_t version;  // Cage/Lattice: the control's version; Mesh: Scene::vf_base_serial
  MatrixX3d before, after;
  std::string label;
  // Mesh edits: the recorded strokes before and after (replayed when the
  // base under them changed since, so undo still gives the right positions).
  std::shared_ptr<const std::vector<VfStroke>> strokes_before, strokes_after;
  // Keys edits: the keyframe track before and after.
  std::shared_ptr<const KeyframeTrack> track_before, track_after;
  std::size_t bytes() const;  // what it holds in memory, roughly (for the history's cap)
  // Rest edits: before/after are the rest points, version names their
  // RestExtra in LevelsUi::rest_extras (bindings and drawn points).
};
// The undo history's one cap: the oldest edits go once the history holds more.
inline constexpr std::size_t kHistoryBytes = std::size_t(512) << 20;

class History {
 public:
  explicit History(std::size_t cap_bytes = kHistoryBytes) : cap_(cap_bytes) {}

  // A new edit: onto the undo side; the redo side is cleared; then the oldest
  // undo edits are dropped while the undo side holds more than the cap in
  // Edit::bytes() and more than one edit (the newest edit always stays, even
  // when it alone is larger than the cap).
  void push(Edit e);
  // The newest edit of the undo (redo) side, removed from it; nullopt when
  // that side is empty. The caller applies it and hands it on with undone()
  // (redone()), or drops it when it no longer applies.
  std::optional<Edit> take_undo();
  std::optional<Edit> take_redo();
  void undone(Edit e) { redo_.push_back(std::move(e)); }  // an applied undo: onto the redo side
  void redone(Edit e) { undo_.push_back(std::move(e)); }  // an applied redo: back onto the undo side

  std::size_t undo_size() const { return undo_.size(); }
  std::size_t redo_size() const { return redo_.size(); }
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  const Edit* undo_back() const { return undo_.empty() ? nullptr : &undo_.back(); }  // null: empty
  const std::deque<Edit>& undo_edits() const { return undo_; }  // oldest first
  std::size_t undo_bytes() const;  // the sum of Edit::bytes() over the undo side
  std::size_t cap_bytes() const { return cap_; }

  void clear() { undo_.clear(), redo_.clear(); }
  void pop_undo_back() { if (!undo_.empty()) undo_.pop_back(); }  // the newest undo edit goes
  // Removes the edits on both sides for which pred(const Edit&) is true.
  template <class Pred>
  void erase_if(Pred pred) {
    std::erase_if(undo_, pred);
    std::erase_if(redo_, pred);
  }
  // Calls f(Edit&) on every edit, the undo side then the redo side.
  template <class F>
  void for_each(F f) {
    for (Edit& e : undo_) f(e);
    for (Edit& e : redo_) f(e);
  }

 private:
  std::deque<Edit> undo_, redo_;  // oldest first; back() is the next to undo (redo)
  std::size_t cap_;
};

}  // namespace cd::editor
