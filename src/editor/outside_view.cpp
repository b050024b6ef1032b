// The mesh vertices outside the rest control (outside_view.hpp).
#include <omp.h>

#include "core/geometry.hpp"
#include "editor/app.hpp"

namespace cd::editor {

namespace {

// Indices of the rows of V (#V by 3) outside control c: winding number < 1/2
// for a cage (Jacobson et al. 2013), outside the box for a lattice.
std::vector<int> outside_rows(const Control& c, const MatrixX3d& V, Progress& progress) {
  const int n = static_cast<int>(V.rows());
  std::vector<char> out(n, 0);
  if (c.is_lattice()) {
    const Eigen::Vector3d lo = c.lattice->origin, hi = c.lattice->origin + c.lattice->extent;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = V.row(i).transpose();
      out[i] = (p.array() < lo.array()).any() || (p.array() > hi.array()).any();
    }
  } else if (c.num_faces() > 0) {
#pragma omp parallel for schedule(dynamic, 256)
    for (int i = 0; i < n; ++i) {
      if (progress.cancelled()) continue;
      out[i] = winding_number(c.points, c.faces, V.row(i).transpose()) < 0.5;
    }
  }
  progress.check();
  std::vector<int> rows;
  for (int i = 0; i < n; ++i)
    if (out[i]) rows.push_back(i);
  return rows;
}

}  // namespace

void App::outside_frame() {
  if (auto r = ov_.task.poll()) {
    if (r->value) {
      ov_.rows = *r->value;
      ov_.mesh = ov_.job_mesh;
      ov_.which = ov_.job_which;
      ov_.version = ov_.job_version;
      ov_.points_dirty = changed_ = true;
    }
  }
  const bool has = doc_.mesh && doc_.mode != Mode::VectorField && bound_control().valid();
  const void* mesh = has ? doc_.mesh.get() : nullptr;
  const int which = has ? static_cast<int>(bound_which()) : -1;
  const std::uint64_t version = has ? bound_control().version : 0;
  const bool known = has && ov_.mesh == mesh && ov_.which == which && ov_.version == version;
  if (known != ov_.known) ov_.points_dirty = changed_ = true;
  ov_.known = known;
  if (!has || known) return;
  // After the bind, not beside it: both run at the workers' priority on the
  // same cores, and the bind is what the user waits for.
  if (bind_.running()) return;
  if (ov_.task.running() && ov_.job_mesh == mesh && ov_.job_which == which && ov_.job_version == version) return;
  ov_.job_mesh = mesh;
  ov_.job_which = which;
  ov_.job_version = version;
  auto m = doc_.mesh;
  auto rest = bound_control().rest;
  ov_.task.start([m, rest](Progress& p) {
    omp_set_num_threads(1);  // one core: the UI and a new bind come first
    return outside_rows(*rest, m->V, p);
  });
}

void App::outside_upload() {
  if (!renderer_ || !ov_.points_dirty) return;
  ov_.points_dirty = false;
  std::vector<float> xyz;
  if (ov_.known && ov_.show && doc_.mesh && mesh_view_.deformed().rows() == doc_.mesh->num_vertices()) {
    xyz.reserve(ov_.rows.size() * 3);
    for (int v : ov_.rows)  // the drawn positions, relative to the render origin already
      for (int k = 0; k < 3; ++k) xyz.push_back(mesh_view_.deformed()(v, k));
  }
  renderer_->set_marker_points(xyz);
  ++upload_count_;
}

int App::outside_count() const { return ov_.known ? static_cast<int>(ov_.rows.size()) : -1; }

}  // namespace cd::editor
