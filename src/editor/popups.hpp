#pragma once
// The modal popups as a free function over the UI state, with the actions
// they may ask for: the error message, "No cage" (what to deform
// with), and the dropped file (mesh, cage or pose).
#include <functional>
#include <string>


namespace cd::editor {

struct UiState;

// What the popups may ask the application to do. Each runs after the popup
// closed; none runs when it is dismissed (Escape, Close, Cancel).
struct PopupActions {
  std::function<void()> use_lattice;     // "No cage": the FFD lattice around the mesh
  std::function<void()> box_cage;        // "No cage": an enclosing box cage
  std::function<void()> make_cage;       // "No cage": the automatic cage, bound with MVC
  std::function<void()> browse_cage;     // "No cage": the file browser for a cage
  std::function<void(const std::string&)> open_mesh, open_cage, open_pose;  // the dropped file as
};

// The popups, opened from ui: the error modal while ui.error_pending (OK,
// Enter or Escape clears it), "No cage" once ui.prompt_no_cage is set and
// nothing else is on screen (browser_visible: the file browser is), and the
// dropped-file question while ui.dropped_path is set (Escape cancels). Every
// modal takes the keyboard from the viewport while it is open. Their buttons'
// centres go to ui.item_centres. Then the shortcuts window.
void draw_popups(UiState& ui, bool browser_visible, const PopupActions& act);

}  // namespace cd::editor
