#include "editor/mesh_normals.hpp"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace cd::editor {

void VertexNormals::set_topology(const MatrixX3i& F, int num_vertices) {
  faces_ = &F;
  start_.assign(static_cast<size_t>(num_vertices) + 1, 0);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++start_[F(f, k) + 1];
  for (int v = 0; v < num_vertices; ++v) start_[v + 1] += start_[v];
  incident_.assign(static_cast<size_t>(start_.back()), 0);
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) incident_[fill[F(f, k)]++] = f;
}

void VertexNormals::compute(const MatrixX3f& P, MatrixX3f& N) {
  const MatrixX3i& F = *faces_;
  const int nf = static_cast<int>(F.rows()), nv = static_cast<int>(start_.size()) - 1;
  face_n_.resize(nf, 3);
  N.resize(nv, 3);
  constexpr int kGrain = 4096;
  tbb::parallel_for(tbb::blocked_range<int>(0, nf, kGrain), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f) {
      const Eigen::Vector3f a = P.row(F(f, 0)), b = P.row(F(f, 1)), c = P.row(F(f, 2));
      face_n_.row(f) = (b - a).cross(c - a).transpose();
    }
  });
  tbb::parallel_for(tbb::blocked_range<int>(0, nv, kGrain), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v < r.end(); ++v) {
      Eigen::RowVector3f n = Eigen::RowVector3f::Zero();
      for (int i = start_[v]; i < start_[v + 1]; ++i) n += face_n_.row(incident_[i]);
      const float l = n.norm();
      N.row(v) = l > 0 ? Eigen::RowVector3f(n / l) : n;
    }
  });
}

}  // namespace cd::editor
