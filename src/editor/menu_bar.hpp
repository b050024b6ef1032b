#pragma once
// The main menu bar (File, Edit, View, Help) as a free function over the
// document and the UI state, with what it shows beyond them and the actions
// it may ask for.
#include <functional>
#include <string>
#include <vector>

#include "editor/document.hpp"
#include "editor/file_browser.hpp"

namespace cd::editor {

struct UiState;

// What the menu shows beyond the document and the UI state.
struct MenuFacts {
  bool editable = false;       // a control whose points can be selected and posed
  bool control = false;        // a control in use (its posed copy can be exported)
  bool binding = false;        // a binding exists (its weights can be exported)
  bool bound = false;          // the binding fits the scene (a sequence can be exported)
  bool making_cage = false;    // the automatic cage runs
  bool can_undo = false, can_redo = false;
  const std::vector<std::string>* recent = nullptr;  // newest first
  bool* show_outside = nullptr;   // View > Vertices outside the cage
  bool* show_timeline = nullptr;  // View > Timeline
};

// What the menu may ask the application to do.
struct MenuActions {
  std::function<void(FilePurpose)> browse;      // the file browser for that purpose
  std::function<void(const std::string&)> open_recent;
  std::function<void()> save_session;           // to its file, else through the browser
  std::function<void()> box_cage, make_cage, quit;
  std::function<void()> undo, redo, reset_pose;
  std::function<void(bool)> select_all;         // true: all, false: none
  std::function<void(bool)> frame;              // true: everything, false: the selection
  std::function<void()> reset_camera;
  std::function<void()> outside_toggled;        // after View > Vertices outside the cage
};

// The menu bar along the window's top; a disabled item names its shortcut too.
void draw_menu_bar(const Document& doc, UiState& ui, const MenuFacts& facts, const MenuActions& act);

}  // namespace cd::editor
