#pragma once
// One interactive change of a control's pose: the path every viewport tool
// and panel button takes to change the points of a cage, lattice, coarse or
// local cage. It takes hold of the control (which and version, as the
// history names it) and its points when it begins; the tool previews points
// through the document while it runs; it ends either as one Edit on the
// history (commit) or with the points put back (cancel). No GL.
#include <cstdint>
#include <string>

#include "editor/document.hpp"
#include "editor/history.hpp"

namespace cd::editor {

class PoseEdit {
 public:
  // Takes hold of the control `which` of doc (Cage, Lattice, Parent; Local
  // with `version` naming the local cage) and its points now. A pose edit
  // already running is dropped as it stands (neither pushed nor put back).
  void begin(const Document& doc, Which which, std::uint64_t local_version = 0);
  bool active() const { return active_; }
  Which which() const { return which_; }
  // The points when it began (#C by 3); empty when not active.
  const MatrixX3d& before() const { return before_; }
  // The control it holds in doc; nullptr when not active, or when that
  // control was replaced or removed since it began (the edit is stale).
  ControlState* target(Document& doc) const;
  // The held control's points become posed (Document::set_points); false,
  // and no change, when stale, of the wrong size, or the same points.
  bool preview(Document& doc, const MatrixX3d& posed);
  // The control it holds took a new version and kept its points (a new rest
  // shape of as many points, Document::set_control with keep_pose): it is
  // held under `to` from now on. No change unless it holds (which, from).
  void follow_version(Which which, std::uint64_t from, std::uint64_t to);
  // Ends, pushing Edit{which, version, before, the points now, label} onto
  // history when the points differ from before. True when it pushed; false
  // (nothing pushed) when unchanged, stale or not active.
  bool commit(Document& doc, History& history, std::string label);
  // Ends with the held control's points back at before (when not stale).
  void cancel(Document& doc);

 private:
  bool active_ = false;
  Which which_ = Which::Cage;
  std::uint64_t version_ = 0;
  MatrixX3d before_;
};

}  // namespace cd::editor
