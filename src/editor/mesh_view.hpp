#pragma once
// The mesh as drawn: the deformed positions (#V by 3, relative to the render
// origin), their normals, the weight colours and the GPU buffers they go to.
// Each part is redone only when what it was computed from changed: the mesh
// (topology), the positions (a serial bumped by set_positions), the weights
// shown (the binding's identity, the selection of the control it binds, the
// weight-view flag).
#include <cstdint>
#include <memory>
#include <vector>

#include "core/deformer.hpp"
#include "core/mesh.hpp"
#include "editor/control_state.hpp"
#include "editor/mesh_normals.hpp"

namespace cd::editor {

class Renderer;

class MeshView {
 public:
  // New positions of mesh's vertices (#V by 3, relative to the render
  // origin); their area-weighted normals are computed at once.
  void set_positions(const std::shared_ptr<const Mesh>& mesh, MatrixX3f P);
  // The positions to fill in place (deform_bound writes #V by 3 into them);
  // call positions_written() after, which recomputes the normals.
  MatrixX3f& positions_to_write() { return deformed_; }
  void positions_written(const std::shared_ptr<const Mesh>& mesh);
  const MatrixX3f& deformed() const { return deformed_; }  // #V by 3, relative to the origin
  const MatrixX3f& normals() const { return normals_; }    // #V by 3 unit normals
  // mesh's triangles in draw order (triangles_in_draw_order, computed where
  // the mesh was read), for upload() to send instead of sorting them itself
  void set_draw_order(const std::shared_ptr<const Mesh>& mesh, MatrixX3i F);

  // What the weight colours show: the summed weights of the selected points
  // of control c through binding b (null: no usable binding, all zero).
  struct Weights {
    bool on = false;  // the weight view is shown; off: colours are not recomputed
    const Binding* binding = nullptr;
    std::uint64_t binding_serial = 0;  // BindService::serial(): a new binding at the same address is another
    const ControlState* control = nullptr;
  };
  // Sends to r what changed since the last call: the topology when the mesh
  // is another one (colours start grey), the positions and normals when
  // set_positions ran since, the colours when the weights shown changed.
  // Returns the number of buffers sent; positions_sent() says whether the
  // positions were among them.
  int upload(Renderer& r, const std::shared_ptr<const Mesh>& mesh, const Weights& w);
  bool positions_sent() const { return positions_sent_; }
  float weight_min() const { return weight_min_; }  // of the colours last sent
  float weight_max() const { return weight_max_; }

 private:
  MatrixX3f deformed_, normals_;
  VertexNormals normal_solver_;
  std::shared_ptr<const Mesh> normals_mesh_;   // the mesh normal_solver_ has the topology of
  std::shared_ptr<const Mesh> uploaded_mesh_;  // the topology on the GPU
  std::shared_ptr<const Mesh> ordered_mesh_;   // the mesh draw_order_ is of
  MatrixX3i draw_order_;
  std::uint64_t positions_serial_ = 0, uploaded_serial_ = 0;
  struct WeightKey {
    const Binding* binding = nullptr;
    std::uint64_t binding_serial = 0, version = 0;
    std::vector<char> selected;
    bool operator==(const WeightKey&) const = default;
  };
  WeightKey uploaded_weights_;
  bool colours_valid_ = false;  // uploaded_weights_ names the colours on the GPU
  bool positions_sent_ = false;
  float weight_min_ = 0.0f, weight_max_ = 0.0f;
};

}  // namespace cd::editor
