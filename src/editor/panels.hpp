#pragma once
// Panels as free functions over the document, the UI state and the actions
// they may ask for (the polyscope way): they read and set Document through
// its setters and never reach into App.
#include <functional>

#include "editor/bind_service.hpp"
#include "editor/document.hpp"

namespace cd::editor {

struct UiState;
struct WorkflowUi;

// What a panel may ask the application to do.
struct Actions {
  std::function<void()> rebind;          // bind again, when automatic binding is on
  std::function<void()> remake_lattice;  // a new rest lattice from the dims and padding (then rebind)
  std::function<void(Mode)> set_mode;    // another method (binds, enters the vector-field mode, ...)
};

// The last drawn item's centre, in screen pixels, to ui.item_centres[name].
void note_item_centre(UiState& ui, const char* name);

// A button (width 0: fitted to the label) whose centre goes to
// ui.item_centres under its label, for the tests that click it.
bool labelled_button(UiState& ui, const char* label, float width = 0.0f);

// "(?)" on the current line, text as its tooltip.
void help_marker(const char* text);

// The methods as radio buttons with their keys; those not in this build are
// greyed out.
void draw_method_selector(const Document& doc, const UiState& ui, const Actions& act);

// The method's parameters (FFD: lattice cells, basis, padding; harmonic: the
// grid, whose slider centre goes to ui.grid_field for tests) or a line on
// what it does, and a note when vector-field strokes sit on top. Not for the
// vector-field mode, whose panel is the tool's (vfield.cpp).
void draw_method_panel(Document& doc, UiState& ui, const Actions& act);

// The automatic cage while it is made (its task), for the cage buttons.
struct CageProgress {
  bool running = false;
  double fraction = 0.0;  // 0 to 1
  std::string stage;      // empty: not known yet
  double elapsed = 0.0;   // seconds
};

// What the cage buttons may ask the application to do.
struct CageActions {
  std::function<void()> box_cage, browse_cage, make_cage, cancel_make;
};

// In the cage modes (not FFD, not the vector field): "Box cage", "Open
// cage..." and "Make cage" (disabled without a mesh and while a cage is made;
// its centre goes to ui.item_centres for the tests)
// with the vertex budget wf.auto_cage_vertices, then while a cage is made its
// stage, progress and Cancel.
void draw_cage_buttons(const Document& doc, UiState& ui, WorkflowUi& wf, const CageProgress& making,
                       const CageActions& act);

// What the bind section shows beyond the bind service.
struct BindFacts {
  bool usable = false;          // the binding in use fits the scene
  bool loading = false;         // files are being read
  double load_fraction = 0.0;   // 0: unknown (the bar sweeps)
  std::string load_label;       // what is being read ("Open", "Open cage", ...)
  double now = 0.0;             // seconds, for the sweeping bar
};

// How long a bind runs before its progress shows, in seconds: a shorter one
// (most rebinds of a mesh of tens of thousands of vertices) would only flash
// the bar, and on a software rasteriser each frame drawn takes the cores the
// bind runs on.
inline constexpr double kBindProgressDelay = 0.2;

// The bind section of the side panel (not in the vector-field mode): Bind,
// auto-bind, then the running bind's stage, progress and Cancel once it has
// run kBindProgressDelay, or the binding in use with its notes, or why there
// is none; and the files being read, if any.
void draw_bind_section(const Document& doc, UiState& ui, const BindService& bind, const BindFacts& facts,
                       const std::function<void()>& bind_now, const std::function<void()>& cancel);

// The display section: shading, wireframe, the weight view, the cage.
void draw_display_section(UiState& ui);

// What the status bar shows beyond the document and the UI state.
struct StatusFacts {
  int control_points = -1;  // of the control being edited; -1: none editable
  int outside = 0;          // mesh vertices outside the rest control
  double bind_seconds = 0;  // the last bind's time
};

// The bar along the window's bottom: the mesh, the control, the vertices
// outside, the bind and deform times, and where the last frame's time went
// (every part in the tooltip).
void draw_status_bar(const Document& doc, const UiState& ui, const StatusFacts& facts);

// The shortcuts window (Help > Shortcuts) while ui.show_help is set; its
// close button clears it.
void draw_shortcuts(UiState& ui);

}  // namespace cd::editor
