#pragma once
// What is drawn over the viewport rather than in a panel: the weight view's
// legend and the messages (toasts). Free functions over the UI state.
namespace cd::editor {

struct UiState;

// The weight view's colour bar at the viewport's lower right: the mesh's
// diverging map over [lo, hi] (weights of the selected control point; blue
// under zero, red over), labelled at hi, 0 and lo; and a hint in the lower
// left when no control point is selected.
void draw_weight_legend(const UiState& ui, float lo, float hi, bool any_selected);

// The messages at the viewport's upper right, warnings in amber; drops those
// whose time (UiState::Toast::until, in glfwGetTime seconds) is before now.
void draw_toasts(UiState& ui, double now);

}  // namespace cd::editor
