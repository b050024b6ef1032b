#pragma once
// The resolution divisor of the 3D scene on a software rasteriser (llvmpipe):
// 2 draws it at half resolution and stretches it, 1 at full. No GL.
namespace cd::editor {

// The last full frame's scene time over which a drag is drawn at half
// resolution: a view drag redraws what was drawn, an edit drag also deforms,
// uploads and shades every vertex again, about 5 ms more a frame.
inline constexpr double kHalfResolutionViewMs = 20.0;
inline constexpr double kHalfResolutionEditMs = 15.0;

// Chooses the divisor for this frame. A view drag (orbit, pan, dolly, wheel)
// is drawn at half resolution while a bind runs or when the last full frame
// took over 20 ms. An edit drag (gizmo, G/R/S) takes its divisor once, when
// it starts, from the last full frame then (half resolution over 15 ms: an
// edit frame also deforms, uploads and shades every vertex again, so its
// scene costs about 5 ms more than the still frame it is judged from), and
// keeps it to its end: a frame crossing the line in the middle of a drag
// would otherwise switch resolution there, and on a mesh whose time is
// vertex work the first switched frame costs more than it saves. edit_div
// holds the drag's divisor between frames (0 when no edit drag runs).
inline int scene_divisor(bool software, bool navigating, bool bind_running, bool editing, double full_scene_ms,
                         int& edit_div) {
  if (!editing) edit_div = 0;
  else if (edit_div == 0) edit_div = software && full_scene_ms > kHalfResolutionEditMs ? 2 : 1;
  if (!software) return 1;
  if (navigating && (bind_running || full_scene_ms > kHalfResolutionViewMs)) return 2;
  return editing ? edit_div : 1;
}

}  // namespace cd::editor
