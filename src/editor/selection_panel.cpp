// The selection section and the fields' transform (selection_panel.hpp).
#include "editor/selection_panel.hpp"

#include <imgui.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>

#include "core/selection_tools.hpp"
#include "editor/panels.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {

GizmoTransform fields_transform(const UiState& ui) {
  glm::dmat4 R(1.0);
  R = glm::rotate(R, glm::radians(double(ui.rotate_deg[2])), glm::dvec3(0, 0, 1));
  R = glm::rotate(R, glm::radians(double(ui.rotate_deg[1])), glm::dvec3(0, 1, 0));
  R = glm::rotate(R, glm::radians(double(ui.rotate_deg[0])), glm::dvec3(1, 0, 0));
  GizmoTransform T;
  T.linear = glm::dmat3(R) * glm::dmat3(glm::dvec3(ui.scale[0], 0, 0), glm::dvec3(0, ui.scale[1], 0),
                                        glm::dvec3(0, 0, ui.scale[2]));
  return T;
}

void show_in_fields(UiState& ui, const GizmoTransform& T) {
  glm::dmat3 R = T.linear;
  glm::dvec3 S(1.0);
  for (int k = 0; k < 3; ++k) {
    S[k] = glm::length(R[k]);
    if (S[k] > 1e-12) R[k] /= S[k];
  }
  double z = 0, y = 0, x = 0;
  glm::extractEulerAngleZYX(glm::dmat4(R), z, y, x);
  const double deg[3] = {glm::degrees(x), glm::degrees(y), glm::degrees(z)};
  for (int k = 0; k < 3; ++k) {
    ui.rotate_deg[k] = std::abs(deg[k]) < 1e-9 ? 0.0f : float(deg[k]);
    ui.scale[k] = float(S[k]);
  }
}

namespace {

void gizmo_options(UiState& ui) {
  ImGui::TextUnformatted("axes");
  ImGui::SameLine();
  if (ImGui::RadioButton("world", !ui.local_axes)) ui.local_axes = false;
  ImGui::SameLine();
  if (ImGui::RadioButton("local", ui.local_axes)) ui.local_axes = true;
  ImGui::SameLine();
  ImGui::TextDisabled("L");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Local: the gizmo's z axis is the selected vertices' mean normal.");
  ImGui::SetNextItemWidth(170.0f * ui.ui_scale);
  ImGui::Combo("pivot (.)", &ui.pivot, kPivotNames, 3);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("What rotate and scale turn about; the 3D cursor sits where Shift+right click hits the mesh.");
}

void soft_and_mirror(const ControlState& c, UiState& ui, double scene_radius) {
  // room for the label and the help marker after it
  ImGui::SetNextItemWidth(-(ImGui::CalcTextSize("soft radius (?)").x + 2.0f * ImGui::GetStyle().ItemSpacing.x));
  ImGui::SliderFloat("soft radius", &ui.soft_radius, 0.0f, float(scene_radius), "%.3f");
  help_marker("Proportional editing: unselected points within this distance of the selection follow with a falloff (0: off).");
  if (ui.soft_radius > 0.0f) {
    const char* falloffs[] = {"Smooth", "Cosine", "Linear"};
    ImGui::SetNextItemWidth(-90);
    ImGui::Combo("falloff", &ui.falloff, falloffs, 3);
  }
  ImGui::Checkbox("Mirror", &ui.mirror);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Symmetric editing: a point's partner across the rest shape's mid-plane (X, Y or Z) "
                      "gets the mirrored move.");
  if (!ui.mirror) return;
  ImGui::SameLine();
  ImGui::RadioButton("X", &ui.mirror_axis, 0);
  ImGui::SameLine();
  ImGui::RadioButton("Y", &ui.mirror_axis, 1);
  ImGui::SameLine();
  ImGui::RadioButton("Z", &ui.mirror_axis, 2);
  const MirrorMap map = shape_mirror_pairs(c.rest->points, ui.mirror_axis);
  if (!map.complete())
    ImGui::TextColored(ImVec4(1, 0.8f, 0.35f, 1), "%d points have no mirror partner", int(map.unpaired.size()));
}

}  // namespace

void draw_selection_section(const ControlState& c, UiState& ui, GizmoMode& mode, const SelectionFacts& facts,
                            const SelectionActions& act) {
  ImGui::TextDisabled("SELECTION");
  ImGui::Text("%d of %d %s selected", c.num_selected(), c.size(), facts.lattice ? "lattice points" : "cage vertices");
  if (ImGui::RadioButton("Move (W)", mode == GizmoMode::Translate)) mode = GizmoMode::Translate;
  ImGui::SameLine();
  if (ImGui::RadioButton("Rotate (E)", mode == GizmoMode::Rotate)) mode = GizmoMode::Rotate;
  ImGui::SameLine();
  if (ImGui::RadioButton("Scale (T)", mode == GizmoMode::Scale)) mode = GizmoMode::Scale;
  gizmo_options(ui);
  if (c.num_selected() > 0) {
    const glm::dvec3 centre = facts.centre;
    float pos[3] = {float(centre.x), float(centre.y), float(centre.z)};
    ImGui::SetNextItemWidth(-70);
    if (ImGui::DragFloat3(c.num_selected() == 1 ? "position" : "centre", pos, float(facts.scene_radius * 0.002), 0, 0,
                          "%.4f"))
      act.move_centre(glm::dvec3(pos[0], pos[1], pos[2]));
    if (ImGui::IsItemDeactivatedAfterEdit()) act.move_done();
    ImGui::SetNextItemWidth(-70);
    ImGui::InputFloat3("rotate", ui.rotate_deg, "%.1f");
    ImGui::SetNextItemWidth(-70);
    ImGui::InputFloat3("scale", ui.scale, "%.3f");
    if (labelled_button(ui, "Apply rotate + scale")) act.rotate_scale(fields_transform(ui));
  } else {
    ImGui::TextWrapped("Click a point, Shift-click to add, Ctrl-click to toggle, drag a box on empty space, A for all.");
  }
  soft_and_mirror(c, ui, facts.scene_radius);
  ImGui::Text("Undo steps: %zu   redo: %zu", facts.undo, facts.redo);
}

}  // namespace cd::editor
