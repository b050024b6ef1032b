// The vector-field mode's level set on a worker (level_set_worker.hpp).
#include "editor/level_set_worker.hpp"

#include <utility>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/progress.hpp"

namespace cd::editor {

#ifdef CAGEDEFORM_HAVE_LEVELSET
namespace {

std::shared_ptr<LevelSetView> make_view(LevelSet grid) {
  auto view = std::make_shared<LevelSetView>();
  view->grid = std::move(grid);
  view->grid.extract(view->V, view->F);
  view->volume = signed_volume(view->V, view->F);
  return view;
}

}  // namespace
#endif

void LevelSetWorker::stop() {
  task_.cancel();
  pending_ = VfStroke{};
  view_.reset();
}

void LevelSetWorker::start(MatrixX3d V, MatrixX3i F, int voxels_per_diagonal) {
  stop();
#ifdef CAGEDEFORM_HAVE_LEVELSET
  const double voxel = bounding_box(V).diagonal() / double(voxels_per_diagonal);
  task_.start([V = std::move(V), F = std::move(F), voxel](Progress& p) {
    p.set_stage("voxelising");
    std::vector<std::string> warnings;
    auto view = make_view(LevelSet::from_mesh(V, F, voxel, &warnings));
    view->warnings = std::move(warnings);
    view->volume0 = view->volume;
    return std::move(*view);
  });
#else
  (void)V;
  (void)F;
  (void)voxels_per_diagonal;
  throw InvalidInput(
      "This build of the editor was made without OpenVDB, so level sets are not available (install "
      "libopenvdb-dev and rebuild).");
#endif
}

void LevelSetWorker::push_step(const VfTool& before, const VfStep& step) {
  if (!view_ && !task_.running()) return;  // nothing voxelised or being voxelised
  if (pending_.steps.empty()) pending_.start = before;
  pending_.steps.push_back(step);
  send();
}

void LevelSetWorker::send() {
#ifdef CAGEDEFORM_HAVE_LEVELSET
  if (task_.running() || !view_ || pending_.steps.empty()) return;
  const std::shared_ptr<const LevelSetView> base = view_;
  const VfStroke sub = std::move(pending_);
  pending_ = VfStroke{};
  task_.start([base, sub](Progress& p) {
    p.set_stage("advecting");
    LevelSet grid = base->grid;  // deep copy: the shown surface stays valid meanwhile
    const LevelSetAdvectResult r = grid.advect(sub, &p);
    p.set_stage("extracting");
    auto view = make_view(std::move(grid));
    view->volume0 = base->volume0;
    view->cfl_steps = base->cfl_steps + r.cfl_steps;
    view->voxels_touched = r.voxels_touched;
    view->steps = base->steps + int(sub.steps.size());
    return std::move(*view);
  });
#endif
}

LevelSetWorker::Polled LevelSetWorker::poll() {
  Polled out;
  if (auto r = task_.poll()) {
    if (r->value) {
      view_ = std::shared_ptr<const LevelSetView>(r->value);
      last_seconds_ = r->seconds;
      out.landed = true;
    } else {
      out.error = r->error;
      stop();
      return out;
    }
  }
  send();  // the steps dragged while the worker was busy
  return out;
}

}  // namespace cd::editor
