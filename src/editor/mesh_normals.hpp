#pragma once
// Area-weighted smooth vertex normals of a triangle mesh, recomputed every
// frame of a drag: the vertex-to-face incidence (CSR) is built once per
// topology, then each vertex gathers the cross products of its faces, so
// rows are independent and run as oneTBB tasks with no atomics.
#include <vector>

#include "core/mesh.hpp"

namespace cd::editor {

class VertexNormals {
 public:
  // F: #F by 3 vertex indices into 0..num_vertices-1.
  void set_topology(const MatrixX3i& F, int num_vertices);
  // P: #V by 3 positions (num_vertices rows); N: #V by 3 unit normals (a
  // vertex whose faces all have zero area gets (0, 0, 0)).
  void compute(const MatrixX3f& P, MatrixX3f& N);

 private:
  const MatrixX3i* faces_ = nullptr;
  std::vector<int> start_, incident_;  // faces of vertex v: incident_[start_[v] .. start_[v+1])
  MatrixX3f face_n_;                   // #F by 3, unnormalised (twice the area)
};

}  // namespace cd::editor
