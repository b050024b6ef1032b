// Vector-field mode, "Volume (level set)" (core/levelset/level_set.hpp): the
// surface is voxelised into an OpenVDB level set on a worker; while the user
// drags, the tool follows the cursor at once and the steps collect into a
// sub-stroke; whenever the worker is free, the sub-stroke collected so far
// goes to it (advected on a copy of the grid, then re-extracted), and the
// surface shown is replaced when the sub-stroke lands. The frame loop never
// waits for the worker, so the view stays responsive however slow the
// advection is. The mesh's own strokes are not touched: the level set is a
// separate result, written with "Export surface".

#include <Eigen/Geometry>
#include <cmath>

#include "core/geometry.hpp"
#include "core/progress.hpp"
#include "editor/app.hpp"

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

void App::ls_set_enabled(bool on) {
  vf_.level_set = on;
  ls_task_.cancel();
  ls_pending_ = VfStroke{};
  ls_view_.reset();
  ls_upload();
  if (!on || !doc_.mesh) return;
#ifdef CAGEDEFORM_HAVE_LEVELSET
  const MatrixX3d V = scene_.vf_positions.rows() == doc_.mesh->num_vertices() ? scene_.vf_positions : doc_.mesh->V;
  const MatrixX3i F = doc_.mesh->F;
  const double voxel = bounding_box(V).diagonal() / double(vf_.ls_voxels_per_diagonal);
  ls_task_.start([V, F, voxel](Progress& p) {
    p.set_stage("voxelising");
    std::vector<std::string> warnings;
    auto view = make_view(LevelSet::from_mesh(V, F, voxel, &warnings));
    view->warnings = std::move(warnings);
    view->volume0 = view->volume;
    return std::move(*view);
  });
#else
  vf_.level_set = false;
  error("This build of the editor was made without OpenVDB, so level sets are not available (install libopenvdb-dev and rebuild).");
#endif
}

void App::ls_push_step(const VfTool& before, const VfStep& step) {
  if (ls_pending_.steps.empty()) ls_pending_.start = before;
  ls_pending_.steps.push_back(step);
  ls_send();
}

void App::ls_send() {
#ifdef CAGEDEFORM_HAVE_LEVELSET
  if (ls_task_.running() || !ls_view_ || ls_pending_.steps.empty()) return;
  const std::shared_ptr<const LevelSetView> base = ls_view_;
  const VfStroke sub = std::move(ls_pending_);
  ls_pending_ = VfStroke{};
  ls_task_.start([base, sub](Progress& p) {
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

void App::ls_poll() {
  if (auto r = ls_task_.poll()) {
    if (r->value) {
      ls_view_ = std::shared_ptr<const LevelSetView>(r->value);
      ls_last_seconds_ = r->seconds;
      for (const std::string& w : ls_view_->warnings) notify(w, true);
      ls_upload();
    } else {
      error(r->error);
      vf_.level_set = false;
      ls_view_.reset();
      ls_upload();
    }
  }
  ls_send();  // the steps dragged while the worker was busy
}

void App::ls_upload() {
  std::vector<float> xyz, rgba;
  if (ls_view_ && vf_.level_set && doc_.mode == Mode::VectorField) {
    const MatrixX3d& V = ls_view_->V;
    const MatrixX3i& F = ls_view_->F;
    xyz.reserve(static_cast<std::size_t>(F.rows()) * 9);
    rgba.reserve(static_cast<std::size_t>(F.rows()) * 12);
    const Eigen::Vector3d light = Eigen::Vector3d(0.35, 0.55, 0.75).normalized();
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      const float shade = float(0.35 + 0.65 * std::abs(n.dot(light)));  // two-sided Lambert
      for (const Eigen::Vector3d* p : {&a, &b, &c}) {
        scene_.origin.push(xyz, p->x(), p->y(), p->z());
        rgba.insert(rgba.end(), {0.62f * shade, 0.78f * shade, 0.70f * shade, 1.0f});
      }
    }
  }
  if (renderer_) renderer_->set_solid_triangles(xyz, rgba);
  ++upload_count_;
}

bool App::ls_shown() const {
  return vf_.level_set && ls_view_ && doc_.mode == Mode::VectorField;
}

}  // namespace cd::editor
