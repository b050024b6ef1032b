// The vector-field section of the side panel (vf_panel.hpp).
#include "editor/vf_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "editor/panels.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {
namespace {

// The level-set toggle, then its voxel size, or its progress and surface.
void draw_level_set(const Document& doc, UiState& ui, int& voxels_per_diagonal, const VfFacts& f,
                    const VfActions& act) {
  ImGui::Separator();
  bool on = f.level_set;
  ImGui::BeginDisabled(!doc.mesh);
  if (ImGui::Checkbox("Volume (level set)", &on)) act.set_level_set(on);
  note_item_centre(ui, "Volume (level set)");
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Strokes move a voxel level set of the surface (OpenVDB) instead of the mesh's vertices: "
                      "it never tangles and is re-extracted after each sub-stroke, so long pulls stay clean.");
  if (!f.level_set) {
    ImGui::SetNextItemWidth(-90);
    ImGui::SliderInt("voxels/diag", &voxels_per_diagonal, 64, 512);
    return;
  }
  if (f.ls_running) {
    char label[64];
    std::snprintf(label, sizeof label, "%s %.0f%%", f.ls_stage.c_str(), f.ls_fraction * 100.0);
    ImGui::ProgressBar(float(f.ls_fraction), ImVec2(-1, 0), label);
  }
  if (!f.ls_shown) return;
  ImGui::Text("%lld voxels, %lld triangles", f.ls_voxels, f.ls_triangles);
  ImGui::Text("Volume %.5g  drift %+.3f %%", f.ls_volume, volume_drift(f.ls_volume0, f.ls_volume) * 100.0);
  ImGui::Text("%d steps, %d CFL sub-steps; last %.2f s", f.ls_steps, f.ls_cfl_steps, f.ls_seconds);
  if (f.ls_waiting > 0) ImGui::Text("%d steps waiting for the worker", f.ls_waiting);
  if (ImGui::Button("Export surface")) act.export_surface();
}

}  // namespace

void draw_vf_section(const Document& doc, UiState& ui, VfTool& tool, int& voxels_per_diagonal, const VfFacts& f,
                     const VfActions& act) {
  ImGui::TextDisabled("VECTOR FIELD TOOL");
  int kind = int(tool.kind);
  const std::pair<const char*, VfToolKind> kinds[] = {
      {"Translate", VfToolKind::Translate}, {"Bend", VfToolKind::Rotate}, {"Twist", VfToolKind::Twist}};
  for (const auto& [label, k] : kinds) {
    if (k != VfToolKind::Translate) ImGui::SameLine();
    ImGui::RadioButton(label, &kind, int(k));
    note_item_centre(ui, label);
  }
  tool.kind = VfToolKind(kind);
  const double diag = f.mesh_diagonal;
  float ri = float(tool.r_inner), ro = float(tool.r_outer);
  ImGui::SetNextItemWidth(-90);
  if (ImGui::SliderFloat("inner r", &ri, 0.0f, float(0.5 * diag), "%.3f")) {
    tool.r_inner = std::min(double(ri), tool.r_outer * 0.95);
    act.tool_resized();
  }
  note_item_centre(ui, "inner r");
  ImGui::SetNextItemWidth(-90);
  if (ImGui::SliderFloat("outer r", &ro, float(0.01 * diag), float(diag), "%.3f")) {
    tool.r_outer = std::max(double(ro), tool.r_inner * 1.05 + 1e-9);
    act.tool_resized();
  }
  note_item_centre(ui, "outer r");
  ImGui::TextWrapped("Click the surface to place the tool and drag: the inner sphere moves rigidly, "
                     "the shell between the spheres blends. Drag a sphere's outline, Shift+wheel or Alt+wheel to resize.");
  if (f.volume0 != 0.0) {
    const double drift = volume_drift(f.volume0, f.volume) * 100.0;
    const double stroke = volume_drift(f.stroke_volume0, f.volume) * 100.0;
    ImGui::Text("Volume %.5g  (start %.5g)", f.volume, f.volume0);
    ImGui::Text("Drift %+.4f %%   last stroke %+.4f %%", drift, f.stroke_volume0 != 0 ? stroke : 0.0);
    ImGui::Text("Step %.1f ms, %d steps", f.step_ms, f.steps);
  }
  const int n = int(doc.vf_strokes.size());
  if (!f.under.empty())
    ImGui::TextWrapped("%d stroke%s on top of the %s deformation", n, n == 1 ? "" : "s", f.under.c_str());
  else
    ImGui::TextWrapped("%d stroke%s on the undeformed mesh", n, n == 1 ? "" : "s");
  ImGui::BeginDisabled(n == 0);
  if (labelled_button(ui, "Remove the strokes")) act.remove_strokes();
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("Back to the deformation the strokes started from (Ctrl+Z brings them back).");
  draw_level_set(doc, ui, voxels_per_diagonal, f, act);
}

}  // namespace cd::editor
