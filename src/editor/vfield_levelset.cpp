// Vector-field mode, "Volume (level set)": the worker that voxelises and
// advects the level set (LevelSetWorker, level_set_worker.hpp) wired to the
// editor, and its extracted surface drawn in place of the mesh. While the
// user drags, the tool follows the cursor at once; the frame loop never waits
// for the worker. The mesh's own strokes are not touched: the level set is a
// separate result, written with "Export surface".
#include <Eigen/Geometry>
#include <cmath>

#include "editor/app.hpp"

namespace cd::editor {

void App::ls_set_enabled(bool on) {
  vf_.level_set = on;
  ls_.stop();
  if (on && doc_.mesh) {
    const MatrixX3d V = scene_.vf_positions.rows() == doc_.mesh->num_vertices() ? scene_.vf_positions : doc_.mesh->V;
    try {
      ls_.start(V, doc_.mesh->F, vf_.ls_voxels_per_diagonal);
    } catch (const std::exception& e) {
      vf_.level_set = false;
      error(e.what());
    }
  }
  ls_upload();
}

void App::ls_poll() {
  const LevelSetWorker::Polled r = ls_.poll();
  if (!r.error.empty()) {
    error(r.error);
    vf_.level_set = false;
  }
  if (r.landed)
    for (const std::string& w : ls_.view()->warnings) notify(w, true);
  if (r.landed || !r.error.empty()) ls_upload();
}

void App::ls_upload() {
  std::vector<float> xyz, rgba;
  if (ls_.view() && vf_.level_set && doc_.mode == Mode::VectorField) {
    const MatrixX3d& V = ls_.view()->V;
    const MatrixX3i& F = ls_.view()->F;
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
  return vf_.level_set && ls_.view() && doc_.mode == Mode::VectorField;
}

}  // namespace cd::editor
