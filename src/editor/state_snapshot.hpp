#pragma once
// Pieces of the --state-file snapshot that the tests read, as free functions
// over what they describe (no App): a control's points on screen, the
// gizmo's handles, the windows ImGui drew, and the PNG screenshot.
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "editor/camera.hpp"
#include "editor/control_state.hpp"
#include "editor/gizmo.hpp"

struct GLFWwindow;

namespace cd::editor {

// A top-level window ImGui drew: its name and rectangle (x, y, width,
// height in window pixels).
struct DrawnWindow {
  std::string name;
  float rect[4];
  bool operator==(const DrawnWindow& o) const;
};

// The popups, modals and windows ImGui drew this frame, back to front;
// tooltips and child windows are left out. Needs a current ImGui frame.
std::vector<DrawnWindow> drawn_windows();

// {"points", "rest"}: c's posed and rest points, each #P x 3 column-major
// (all x, then all y, then all z); "screen": each posed point projected
// through cam into vp (x, y in window pixels, z depth; row by row);
// "selected": the indices selected. Needs c.valid().
nlohmann::json control_snapshot(const ControlState& c, const Camera& cam, const Viewport& vp);

// The gizmo drawn at centre: "centre" (window pixels), "pivot" (world),
// "tips" and "axes" for x, y, z, and "planes" (the translate mode's plane
// handles as four window-pixel corners; null where an axis has none).
nlohmann::json gizmo_snapshot(const Gizmo& g, const Camera& cam, const Viewport& vp, const glm::dvec3& centre);

// The back buffer of window as an RGB PNG at path, written atomically.
// Throws IOError when it cannot be encoded or written.
void capture_png(GLFWwindow* window, const std::string& path);

}  // namespace cd::editor
