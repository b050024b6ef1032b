// The mesh as drawn (mesh_view.hpp): normals on new positions, weight
// colours on a new binding or selection, and the buffers that changed.
#include "editor/mesh_view.hpp"

#include <algorithm>

#include "editor/colormap.hpp"
#include "editor/draw_order.hpp"
#include "editor/renderer.hpp"

namespace cd::editor {

void MeshView::set_positions(const std::shared_ptr<const Mesh>& mesh, MatrixX3f P) {
  deformed_ = std::move(P);
  positions_written(mesh);
}

void MeshView::positions_written(const std::shared_ptr<const Mesh>& mesh) {
  if (normals_mesh_ != mesh) {
    normal_solver_.set_topology(mesh->F, mesh->num_vertices());
    normals_mesh_ = mesh;
  }
  normal_solver_.compute(deformed_, normals_);
  ++positions_serial_;
}

namespace {

// The weights of the selected points of c summed per vertex (#V).
std::vector<float> selected_weights(int n, const Binding* b, const ControlState& c) {
  std::vector<float> w(n, 0.0f);
  if (!b) return w;
  std::vector<int> sel;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) sel.push_back(i);
  if (b->num_vertices != n) return w;
  return b->weight_sums(sel);
}

}  // namespace

void MeshView::set_draw_order(const std::shared_ptr<const Mesh>& mesh, MatrixX3i F) {
  ordered_mesh_ = mesh;
  draw_order_ = std::move(F);
}

int MeshView::upload(Renderer& r, const std::shared_ptr<const Mesh>& mesh, const Weights& weights) {
  positions_sent_ = false;
  if (!mesh) return 0;
  int sent = 0;
  if (uploaded_mesh_ != mesh) {
    r.set_mesh_topology(ordered_mesh_ == mesh ? draw_order_ : triangles_in_draw_order(mesh->F, mesh->V));
    ordered_mesh_ = nullptr;
    draw_order_.resize(0, 3);
    ++sent;
    uploaded_mesh_ = mesh;
    uploaded_serial_ = positions_serial_ - 1;  // the positions go again
    colours_valid_ = false;                    // a new vertex count starts grey
  }
  if (uploaded_serial_ != positions_serial_) {
    r.set_mesh_positions(deformed_, normals_);
    ++sent;
    uploaded_serial_ = positions_serial_;
    positions_sent_ = true;
  }
  if (!weights.on || !weights.control) return sent;
  WeightKey key{weights.binding, weights.binding_serial, weights.control->version, weights.control->selected};
  if (colours_valid_ && key == uploaded_weights_) return sent;
  const int n = mesh->num_vertices();
  const std::vector<float> w = selected_weights(n, weights.binding, *weights.control);
  float lo = 0, hi = 0;
  for (float x : w) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  weight_min_ = lo;
  weight_max_ = hi;
  std::vector<float> rgb(static_cast<size_t>(n) * 3);
  for (int v = 0; v < n; ++v) {
    const glm::vec3 col = diverging_color(w[v], lo, hi);
    rgb[3 * v] = col.r;
    rgb[3 * v + 1] = col.g;
    rgb[3 * v + 2] = col.b;
  }
  r.set_mesh_colors(rgb);
  ++sent;
  uploaded_weights_ = std::move(key);
  colours_valid_ = true;
  return sent;
}

}  // namespace cd::editor
