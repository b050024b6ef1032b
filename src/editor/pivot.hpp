#pragma once
// Where the gizmo and the modal transforms (G R S) sit and how they are
// oriented, from a control's selection, as Blender's pivot and orientation
// options have them. No GL, no ImGui.
#include <glm/glm.hpp>
#include <optional>

#include "editor/control_state.hpp"

namespace cd::editor {

// The selected points' mean, posed; the origin when none is selected.
glm::dvec3 selection_centre(const ControlState& c);

// The selection's axes (columns x, y, z): z is the sum of the area-weighted
// normals of the posed faces around each selected vertex (a face counted
// once for each of its selected vertices), normalised; x is the world axis
// least along z, made orthogonal to it; y = z × x. World axes (identity) for
// a lattice, a control without faces or with nothing selected, and when the
// normals cancel (sum under 1e-12 of the control's extent).
glm::dmat3 selection_axes(const ControlState& c);

// What rotate and scale turn about, for pivot 0 (the median point:
// selection_centre), 1 (the centre of the selection's bounding box) or 2
// (the 3D cursor when placed, else the median point).
glm::dvec3 pivot_point(const ControlState& c, int pivot, const std::optional<glm::dvec3>& cursor);

}  // namespace cd::editor
