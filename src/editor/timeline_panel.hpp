#pragma once
// The timeline under the viewport as a free function over the document (its
// keyframe track), the UI state (the viewport it takes the bottom of) and the
// timeline's own settings, with the actions it may ask for.
#include <functional>

#include "core/keyframes.hpp"
#include "editor/document.hpp"

namespace cd::editor {

struct UiState;
struct WorkflowUi;

// What the timeline shows beyond the document and its settings.
struct TimelineFacts {
  bool editable = false;         // a control to key is there (Set key is enabled)
  bool bound = false;            // a binding to export the sequence through
  bool exporting = false;        // a sequence export runs
  double export_fraction = 0.0;  // its progress, 0 to 1
};

// What the timeline may ask the application to do.
struct TimelineActions {
  std::function<void()> toggle_playback;
  std::function<void(int)> go_to_frame;  // stop playing, pose the control at that frame
  std::function<void()> set_key, delete_key;  // at the current frame
  std::function<void(Interpolation)> set_interpolation;
  std::function<void()> export_sequence, cancel_export;
};

// Two rows at the bottom of ui.viewport, which it shortens by their height:
// play / first / last and the frame slider with a marker per key; the range,
// Set key / Delete key, the interpolation, the sequence export (or its
// progress and Cancel) and the key count where it fits. Nothing when
// wf.show_timeline is off. Writes the export button's centre to wf (tests).
void draw_timeline(const Document& doc, UiState& ui, WorkflowUi& wf, const TimelineFacts& facts,
                   const TimelineActions& act);

}  // namespace cd::editor
