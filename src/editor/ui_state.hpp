#pragma once
// What the panels and the viewport input read and write besides the document
// (the polyscope style: one struct each): display switches, the gizmo's
// options, the drag in progress, messages, the frame's measurements, and the
// session, timeline and automatic-cage settings. No GL, GLFW or ImGui.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/session.hpp"
#include "editor/camera.hpp"
#include "editor/gizmo.hpp"

namespace cd::editor {

// What rotate and scale turn about (UiState::pivot).
inline constexpr const char* kPivotNames[3] = {"median point", "bounding box centre", "3D cursor"};

// Where the last frame's time went, in milliseconds (the status bar).
struct FrameTimes {
  double ui_ms = 0, deform_ms = 0, upload_ms = 0, scene_ms = 0, imgui_ms = 0, swap_ms = 0;
  int scene_div = 1;  // the scene's resolution divisor (scene_resolution.hpp)
};

// Everything the panels and the viewport input read and write.
struct UiState {
  bool auto_bind = true;
  bool flat = false, wireframe = false, weight_view = false;
  bool show_control = true, show_control_faces = true, show_mesh = true;
  // soft selection and symmetry (core/selection_tools.hpp)
  float soft_radius = 0.0f;  // 0: hard selection
  int falloff = 0;           // Falloff::Smooth, Cosine, Linear
  bool mirror = false;
  int mirror_axis = 0;
  float grid_field[2] = {0, 0};  // centre of the harmonic grid slider (window pixels; tests)
  // the gizmo's axes and pivot (gizmo_options.cpp)
  bool local_axes = false;  // the selection's normal frame instead of the world's
  int pivot = 0;            // an index into kPivotNames
  glm::dvec3 cursor{0.0};   // the 3D cursor (Shift+right click on the mesh)
  bool cursor_set = false;
  std::optional<glm::dvec3> placed_cursor() const {
    return cursor_set ? std::optional<glm::dvec3>(cursor) : std::nullopt;
  }
  float rotate_deg[3] = {0, 0, 0};
  float scale[3] = {1, 1, 1};

  enum class Drag { None, Orbit, Pan, Dolly, Gizmo, Box, Click };
  Drag drag = Drag::None;
  glm::dvec2 drag_start{0.0}, last_mouse{0.0};
  glm::dvec3 gizmo_centre{0.0};
  GizmoPart hovered = GizmoPart::None;
  int click_modifiers = 0;  // 1 shift, 2 ctrl

  std::string error_message;  // shown in a modal
  bool error_pending = false;
  struct Toast {
    std::string text;
    double until;
    bool warning;
  };
  std::vector<Toast> toasts;

  bool prompt_no_cage = false;  // offer lattice / box cage
  std::string dropped_path;     // a single dropped file waiting for "mesh or cage?"
  bool show_help = false;
  bool half_res_warmed = false;      // the software half-resolution path has run once
  int edit_div = 0;                  // an edit drag's scene divisor, held to its end (0: none)

  // measurements for the status bar: the last deformation, and the last
  // frame that deformed, uploaded or drew the scene, with the running mean of
  // those frames' work (a frame that only refreshes the panels changes none)
  double deform_ms = 0.0, normals_ms = 0.0;
  FrameTimes times;
  double work_ms = 0.0;
  float panel_width = 330.0f;
  Viewport viewport;
  float ui_scale = 1.0f;
  // where the popups' buttons were last drawn, by label: their centres
  // (window pixels), for the tests that click them
  std::map<std::string, std::array<float, 2>> item_centres;
  // item_centres[label], or (0, 0) before it was drawn
  std::array<float, 2> centre(const std::string& label) const {
    const auto it = item_centres.find(label);
    return it == item_centres.end() ? std::array<float, 2>{0, 0} : it->second;
  }
};

// The document (session file, unsaved changes, recovery offers), the timeline
// and the automatic cage as the user sets them up (project.cpp, timeline.cpp,
// soft_select.cpp, autocage_action.cpp); soft selection and mirror settings
// live in UiState.
struct WorkflowUi {
  int auto_cage_vertices = 200;
  // the document
  std::string session_path;  // empty: unsaved ("untitled")
  bool dirty = false;        // unsaved changes; the title shows "*"
  std::vector<RecoveryInfo> recoveries;  // offered at start-up, newest first
  bool started = false;
  std::string title;
  double last_autosave_check = 0.0;
  // timeline
  bool show_timeline = true;
  int frame = 1, first_frame = 1, last_frame = 48;
  int interpolation = 0;  // 0 linear, 1 Catmull-Rom
  bool playing = false;
  double play_position = 1.0;  // fractional frame while playing
  double play_clock = 0.0;     // glfwGetTime() of the last playback step
  float fps = 24.0f;
  // soft selection (UiState::soft_radius > 0 is on) and the mirror report
  float soft_radius_off = 0.0f;  // the radius O turns back on; 0: a fraction of the control's size
  std::uint64_t mirror_reported = 0;  // (control version, axis) whose pairing was reported
};

}  // namespace cd::editor
