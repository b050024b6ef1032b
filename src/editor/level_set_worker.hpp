#pragma once
// The vector-field mode's level set, kept off the UI thread (no GL).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/levelset/level_set.hpp"
#include "core/methods/vector_field.hpp"
#include "editor/task.hpp"

namespace cd::editor {

// A level set and the surface extracted from it.
struct LevelSetView {
  LevelSet grid;
  MatrixX3d V;  // #V by 3, the extracted surface
  MatrixX3i F;  // #F by 3
  double volume = 0.0, volume0 = 0.0;  // of the extracted surface; volume0 when voxelised
  int steps = 0, cfl_steps = 0;        // the strokes' steps advected so far, and their CFL sub-steps
  std::int64_t voxels_touched = 0;     // by the last sub-stroke
  std::vector<std::string> warnings;   // from voxelising (an open surface, ...)
};

// The level set of the vector-field mode ("Volume (level set)"): voxelised
// from a surface on a worker, then advected one sub-stroke at a time. The
// steps dragged while the worker is busy wait, and go to it together as the
// next sub-stroke once it is free, so the UI thread never waits for the
// worker and no step is lost. Each sub-stroke advects a copy of the grid, so
// the view shown stays valid until the next one lands.
class LevelSetWorker {
 public:
  // Drops the level set and any work in flight, then voxelises the closed
  // surface (V #V by 3, F #F by 3) on the worker, voxel size
  // diagonal(V) / voxels_per_diagonal. Throws InvalidInput in a build
  // without OpenVDB.
  void start(MatrixX3d V, MatrixX3i F, int voxels_per_diagonal);
  // Drops the level set, the steps waiting and any work in flight.
  void stop();
  // One step of a stroke (before: the tool before the step). Sent now when
  // the worker is free, else when it is next free; ignored before the
  // first voxelisation has landed.
  void push_step(const VfTool& before, const VfStep& step);

  // What a poll found: a new view landed, or the worker failed (one sentence;
  // the level set is dropped).
  struct Polled {
    bool landed = false;
    std::string error;
  };
  // Takes the worker's result if it finished, then sends the steps waiting.
  Polled poll();

  const std::shared_ptr<const LevelSetView>& view() const { return view_; }
  bool running() const { return task_.running(); }
  double fraction() const { return task_.fraction(); }
  std::string stage() const { return task_.stage(); }
  double last_seconds() const { return last_seconds_; }  // of the last result that landed
  int waiting_steps() const { return static_cast<int>(pending_.steps.size()); }

 private:
  void send();

  Task<LevelSetView> task_;
  std::shared_ptr<const LevelSetView> view_;
  VfStroke pending_;  // the steps not sent yet; start is the tool before the first
  double last_seconds_ = 0.0;
};

}  // namespace cd::editor
