#pragma once
// The vector-field mode's section of the side panel as a free function over
// the document, the tool and what the mode measured: the tool (translate,
// bend, twist) and its two radii, the volume and its drift, the strokes and
// what they sit on, and the level-set option with its voxel size, progress
// and surface.
#include <functional>
#include <string>

#include "core/methods/vector_field.hpp"  // VfTool
#include "editor/document.hpp"

namespace cd::editor {

struct UiState;

// What the section shows that is not in the document.
struct VfFacts {
  double mesh_diagonal = 1.0;  // the radii sliders' range
  // volume of the mesh the strokes move; volume0 == 0: not measured yet
  double volume0 = 0.0, volume = 0.0, stroke_volume0 = 0.0;
  double step_ms = 0.0;  // the last step of the stroke being drawn
  int steps = 0;
  std::string under;  // the label of the deformation the strokes sit on; empty: the undeformed mesh
  // the level set (strokes move a voxel level set instead of the vertices)
  bool level_set = false;
  bool ls_running = false;  // being voxelised or advected on the worker
  double ls_fraction = 0.0;
  std::string ls_stage;
  bool ls_shown = false;  // a surface has been extracted
  long long ls_voxels = 0, ls_triangles = 0;
  double ls_volume = 0.0, ls_volume0 = 0.0, ls_seconds = 0.0;
  int ls_steps = 0, ls_cfl_steps = 0, ls_waiting = 0;
};

// What the section may ask the application to do.
struct VfActions {
  std::function<void()> tool_resized;    // a radius changed: redraw the tool's spheres
  std::function<void()> remove_strokes;  // back to what the strokes started from, as one edit
  std::function<void(bool)> set_level_set;
  std::function<void()> export_surface;  // the level set's surface as OBJ
};

// Draws the section; the tool's kind and radii (inner < outer, kept at least
// 5% apart) and the voxels per diagonal (64..512) are edited in place. The
// centres of the tool kinds, the radii sliders ("inner r", "outer r"), "Remove
// the strokes" and the level-set toggle ("Volume (level set)") go to
// ui.item_centres.
void draw_vf_section(const Document& doc, UiState& ui, VfTool& tool, int& voxels_per_diagonal, const VfFacts& f,
                     const VfActions& act);

}  // namespace cd::editor
