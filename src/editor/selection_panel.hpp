#pragma once
// The side panel's selection section as a free function over the control
// being edited and the UI state, and the rotate / scale fields' transform
// (R S, R = Rz Ry Rx in degrees, S diagonal) in both directions.
#include <cstddef>
#include <functional>

#include <glm/glm.hpp>

#include "editor/control_state.hpp"
#include "editor/gizmo.hpp"

namespace cd::editor {

struct UiState;

// The fields' transform: linear = Rz(z) Ry(y) Rx(x) diag(sx, sy, sz) from
// ui.rotate_deg = (x, y, z) and ui.scale, no translation.
GizmoTransform fields_transform(const UiState& ui);

// The fields showing T.linear = R S (a rotation times a diagonal scale, as the
// gizmo and G/R/S make): the column lengths are the scales, the Euler angles
// those of the normalised columns, so fields_transform gives T.linear back.
void show_in_fields(UiState& ui, const GizmoTransform& T);

// What the section shows beyond the control and the UI state.
struct SelectionFacts {
  bool lattice = false;         // the control is the FFD lattice (its points are "lattice points")
  glm::dvec3 centre{0.0};       // the selected points' mean
  double scene_radius = 1.0;    // the drag step of the centre field and the soft radius's range
  std::size_t undo = 0, redo = 0;
};

// What the section may ask the application to do.
struct SelectionActions {
  // The centre field dragged: the selection previewed moved so that its
  // centre is there (a pose edit begins when none runs); done commits it.
  std::function<void(const glm::dvec3&)> move_centre;
  std::function<void()> move_done;
  std::function<void(const GizmoTransform&)> rotate_scale;  // one edit: T about the pivot
};

// The count selected, the gizmo mode (mode), its axes (world or local) and
// pivot (ui.local_axes, ui.pivot), the centre field, the rotate and
// scale fields with "Apply rotate + scale" (its centre goes to
// ui.item_centres), the soft selection, the mirror with the count of points
// its rest shape leaves unpaired (shape_mirror_pairs), the undo depth.
void draw_selection_section(const ControlState& c, UiState& ui, GizmoMode& mode, const SelectionFacts& facts,
                            const SelectionActions& act);

}  // namespace cd::editor
