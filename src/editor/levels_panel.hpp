#pragma once
// The side panel's levels section as a free function over the document and
// the UI state: which cage the gizmo edits (the coarse cage, the fine one or a
// local cage beside it), a local cage's falloff, adding and removing cages,
// and the rest-shape editing toggle with its findings.
#include <functional>
#include <string>

#include "editor/document.hpp"

namespace cd::editor {

struct UiState;

// What the section shows that is not in the document.
struct LevelsFacts {
  bool parent_editing = false;   // the coarse cage is the one edited
  int local_active = -1;         // the local cage edited (index into doc.locals), -1: none
  bool parent_binding = false;   // the coarse cage is being bound to the fine one
  bool locals_binding = false;   // the local cages are being bound
  bool rest_mode = false;        // moves edit the fine cage's rest shape
  bool rest_checking = false;    // the rest cage is being checked against the mesh
  std::string rest_findings;     // what the check found; empty: encloses the mesh, no self-crossing
};

// What the section may ask the application to do.
struct LevelsActions {
  std::function<void()> add_coarse, remove_coarse;  // "Add coarse cage..." opens the file browser
  std::function<void()> edit_coarse, edit_fine;     // the gizmo edits that level
  std::function<void(int)> edit_local, remove_local;
  std::function<void(int, double)> set_falloff;     // a local cage's falloff, once the slider is let go
  std::function<void()> add_local;                  // opens the file browser
  std::function<void()> toggle_rest;                // what Ctrl+R does
  std::function<void()> apply_pose_as_rest;
};

// Nothing in the FFD and vector-field modes or without a cage. Otherwise
// "LEVELS": "Add coarse cage..." with one level, or the Coarse / Fine choice
// and "Remove coarse cage" with two; the fine cage and its local cages as
// rows (recorded as "level row 0" for the fine cage and "level row i+1" for
// local cage i), the edited local cage's falloff and Remove ("Remove##local"),
// "Add local cage..."; then, unless the coarse cage is edited, "Edit rest
// shape" with what the check found, and "Apply pose as rest". Each button's,
// row's and toggle's centre goes to ui.item_centres, for the tests.
void draw_levels_section(const Document& doc, UiState& ui, const LevelsFacts& f, const LevelsActions& act);

// The name under which draw_levels_section records row r's centre.
std::string level_row_name(int r);

}  // namespace cd::editor
