// Soft selection and mirror editing around the gizmo edit (App::apply_transform
// applies the falloff and the mirror; core/selection_tools.hpp): the O toggle,
// the viewport drawing of the radius and of the weights, and the one-time
// report of control points without a mirror partner.
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "core/geometry.hpp"
#include "editor/app.hpp"

namespace cd::editor {

void App::toggle_soft_selection() {
  if (ui_.soft_radius > 0.0f) {
    wf_.soft_radius_off = ui_.soft_radius;
    ui_.soft_radius = 0.0f;
    notify("Soft selection off.");
  } else {
    float r = wf_.soft_radius_off;
    // a radius that reaches the neighbours of a point in a typical cage
    if (r <= 0.0f && has_editable_control()) r = float(0.3 * bounding_box(active().rest->points).diagonal());
    if (r <= 0.0f) r = float(0.3 * camera_.scene_radius);
    ui_.soft_radius = r;
    char text[96];
    std::snprintf(text, sizeof text, "Soft selection on (radius %.3g).", r);
    notify(text);
  }
  changed_ = true;
}

void App::report_mirror_pairs() {
  if (!ui_.mirror || !has_editable_control()) {
    wf_.mirror_reported = 0;
    return;
  }
  const ControlState& c = active();
  const std::uint64_t key = (c.version << 4) | (std::uint64_t(active_which()) << 2) | std::uint64_t(ui_.mirror_axis & 3);
  if (key == wf_.mirror_reported) return;
  wf_.mirror_reported = key;
  act("Mirror", [&] {
    const MatrixX3d& P = c.rest->points;
    const int a = std::clamp(ui_.mirror_axis, 0, 2);
    const MirrorMap map = shape_mirror_pairs(P, a);
    if (!map.complete()) notify(map.report(), true);
  });
}

void App::draw_falloff() {
  if (ui_.soft_radius <= 0.0f || !has_editable_control()) return;
  const ControlState& c = active();
  std::vector<int> sel;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) sel.push_back(i);
  if (sel.empty()) return;
  // the weights the edit uses: from where the drag started
  const bool dragging = ui_.drag == UiState::Drag::Gizmo && pose_edit_.active() && pose_edit_.before().rows() == c.size();
  const MatrixX3d& base = dragging ? pose_edit_.before() : c.posed;
  const Eigen::VectorXd w = soft_selection_weights(base, sel, ui_.soft_radius, static_cast<Falloff>(ui_.falloff));
  const Viewport& vp = ui_.viewport;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  dl->PushClipRect(ImVec2(vp.x, vp.y), ImVec2(vp.x + vp.w, vp.y + vp.h), true);
  // the radius: a circle around each selected point (around their centre when many)
  auto ring = [&](const glm::dvec3& p) {
    glm::dvec3 s;
    if (!camera_.project(p, vp, s)) return;
    const double px = camera_.pixel_size_at(p, vp);
    if (px <= 0) return;
    dl->AddCircle(ImVec2(float(s.x), float(s.y)), float(ui_.soft_radius / px), IM_COL32(255, 190, 80, 150), 64, 1.5f);
  };
  if (sel.size() <= 12)
    for (int i : sel) ring(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)));
  else
    ring(selection_centre(active()));
  // the points that follow partially, tinted from blue (little) to orange (much)
  const float s = ui_.ui_scale;
  for (int i = 0; i < c.size(); ++i) {
    if (c.selected[i] || w[i] <= 0.0) continue;
    glm::dvec3 q;
    if (!camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, q)) continue;
    const float t = float(w[i]);
    const ImU32 col = IM_COL32(int(90 + 165 * t), int(140 + 50 * t), int(255 - 200 * t), 235);
    dl->AddCircleFilled(ImVec2(float(q.x), float(q.y)), (3.0f + 4.0f * t) * s, col);
  }
  dl->PopClipRect();
}

}  // namespace cd::editor
