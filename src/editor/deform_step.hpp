#pragma once
// When the deformed mesh is computed again: it is computed for a key (what the
// positions depend on) and again only when the key of now differs from the
// one of the last computation. No GL, no ImGui.
#include <Eigen/Core>
#include <cstdint>

#include "core/deformer.hpp"
#include "editor/control_state.hpp"

namespace cd::editor {

// What the deformed positions are computed from.
struct DeformKey {
  std::uint64_t shape = 0;          // Document::shape_serial(): mesh, controls, poses, strokes, method
  std::uint64_t binding = 0;        // BindService::serial(): the binding in use
  std::uint64_t stack_binding = 0;  // the local cages' stack binding (LocalsUi::binding_serial)
  std::uint64_t vf_positions = 0;   // Scene::vf_positions_serial: the vector-field positions
  // The strokes may be replayed on top of the control's deformation (no
  // gizmo drag, no playback); they are left off while this is false.
  bool layering = false;
  bool operator==(const DeformKey&) const = default;
};

class DeformStep {
 public:
  // True when nothing was computed yet, when a serial of now differs from the
  // last computation's, or when layering is allowed now and was not then (the
  // strokes go back on top once a drag or playback ends). Layering turning
  // off alone does not re-deform: the positions shown stay valid.
  bool due(const DeformKey& now) const {
    if (!computed_) return true;
    DeformKey a = last_, b = now;
    a.layering = b.layering = false;
    return !(a == b) || (now.layering && !last_.layering);
  }
  // The positions are being computed for k (called before computing, so a
  // computation that fails is not retried until something changes).
  void computing(const DeformKey& k) {
    last_ = k;
    computed_ = true;
    ++count_;
  }
  std::uint64_t count() const { return count_; }  // computations so far
  const DeformKey& last() const { return last_; }

 private:
  DeformKey last_;
  bool computed_ = false;
  std::uint64_t count_ = 0;
};

// The mesh through binding b with c's posed points, by deformer d (#V by 3):
// float and relative to origin for drawing, or double in world coordinates.
// Small products run on the calling thread alone (an OpenMP team costs more
// than the work). Preconditions: b was computed by d for c's rest control
// (b.num_controls == c.size()).
void deform_pose(const Deformer& d, const Binding& b, const ControlState& c, const Eigen::RowVector3d& origin,
                 MatrixX3f& out);
void deform_pose(const Deformer& d, const Binding& b, const ControlState& c, MatrixX3d& out);

}  // namespace cd::editor
