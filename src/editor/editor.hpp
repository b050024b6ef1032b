#pragma once
// Entry point of the interactive editor (the `cagedeform` binary with no
// subcommand). Owned by the editor library; the app only fills LaunchOptions.
#include <string>

namespace cd::editor {

struct LaunchOptions {
  std::string mesh_path;        // empty: the bundled default scene
  std::string cage_path;        // empty: default cage / offer a lattice or box cage
  std::string screenshot_path;  // non-empty: bind, render one 1280x800 frame, save PNG, exit
  std::string frame_log_path;   // non-empty: append one line per frame with its time in ms
  std::string method;           // initial mode: ffd, mvc, harmonic, green, wachspress, biharmonic(_exact), vfield; empty: the scene's
  int grid = 0;                 // harmonic grid resolution; 0: the default (64)
  // Test hook: after every frame in which the scene, camera or selection
  // changed, write a JSON snapshot (camera matrix, window position, control
  // points and their screen positions, gizmo handles, deformed vertices).
  std::string state_path;
};

// Opens the window and runs the frame loop until the user quits. Returns the
// process exit code (non-zero when the window or GL context cannot be made).
int run(const LaunchOptions& options);

}  // namespace cd::editor
