#pragma once
// The modal popups as free functions over the UI state, with the actions
// they may ask for: the error message, "No cage" (what to deform
// with), the dropped file (mesh, cage or pose), the question before unsaved
// work is replaced and the offer to restore autosaved work.
#include <functional>
#include <string>

#include "core/session.hpp"  // RecoveryInfo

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

// What is about to replace unsaved work, and what the question may offer.
struct ReplaceQuestion {
  std::string document;   // the session's file name, or "this untitled document"
  std::string next;       // the file name of what would be opened
  bool mesh = true;       // a mesh replaces the document; false: a cage or lattice replaces a posed one
  bool lattice = false;   // (not mesh) the control in use is a lattice
  bool can_save = false;  // the session has a file, so "Save and open" is offered
};
enum class ReplaceChoice { None, SaveAndOpen, DiscardAndOpen, Cancel };

// The "Unsaved changes" modal for q, opened once neither the error nor the
// file browser (browser_visible) is on screen. Returns the button chosen
// (Escape: Cancel), the popup already closed; None while no choice is made.
// The buttons' centres go to ui.item_centres ("Save and open", "Discard and
// open", "Cancel##replace").
ReplaceChoice draw_replace_prompt(UiState& ui, bool browser_visible, const ReplaceQuestion& q);

enum class RecoveryChoice { None, Restore, Discard, Later };

// The "Restore unsaved work?" modal for r, while neither the error nor the
// file browser is on screen. Returns the choice (Enter: Restore, Escape:
// Later), the popup already closed; None while no choice is made. Buttons
// "Restore", "Discard", "Later" (ui.item_centres).
RecoveryChoice draw_recovery_prompt(UiState& ui, bool browser_visible, const RecoveryInfo& r);

}  // namespace cd::editor
