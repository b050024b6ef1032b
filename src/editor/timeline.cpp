// The timeline's actions: keyframes of the control points (set, delete,
// linear or Catmull-Rom in between), playback that poses the control every
// frame, and the export of the deformed mesh at every frame as numbered OBJ
// files (core/keyframes.hpp). The panel itself is timeline_panel.cpp.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "editor/app.hpp"
#include "editor/timeline_panel.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

void App::draw_timeline() {
  const TimelineFacts facts{has_editable_control(), binding_usable(), sequence_task_.running(),
                            sequence_task_.fraction()};
  TimelineActions acts;
  acts.toggle_playback = [this] { toggle_playback(); };
  acts.go_to_frame = [this](int f) {
    wf_.playing = false;
    set_frame(f);
  };
  acts.set_key = [this] { act("Set key", [&] { set_key_action(); }); };
  acts.delete_key = [this] { act("Delete key", [&] { delete_key_action(); }); };
  acts.set_interpolation = [this](Interpolation i) {
    doc_.set_interpolation(i);
    ++track_edits_;
    set_frame(wf_.frame);
  };
  acts.export_sequence = [this] { open_browser(FilePurpose::ExportSequence); };
  acts.cancel_export = [this] { sequence_task_.cancel(); };
  cd::editor::draw_timeline(doc_, ui_, wf_, facts, acts);
}

void App::set_frame(double f) {
  wf_.frame = int(std::floor(f + 1e-9));
  changed_ = true;
  if (doc_.track.empty() || !has_editable_control()) return;
  ControlState& c = bound_control();
  if (doc_.track.num_points() != c.size()) return;
  doc_.set_points(c, doc_.track.evaluate(f));
  // a pose from the track is not an edit of the document
  (doc_.mode == Mode::Ffd ? saved_.lattice_posed : saved_.cage_posed) = c.posed;
}

// The track becomes `after`, as an edit on the undo history (Ctrl+Z brings
// the old keys back; the pose on screen stays as it is).
void App::push_track_edit(KeyframeTrack after, std::string label) {
  Edit e;
  e.which = Which::Keys;
  e.version = 0;
  e.label = std::move(label);
  e.track_before = std::make_shared<const KeyframeTrack>(doc_.track);
  e.track_after = std::make_shared<const KeyframeTrack>(after);
  doc_.set_track(std::move(after));
  push_history(std::move(e));
  ++track_edits_;
  changed_ = true;
}

void App::set_key_action() {
  if (!has_editable_control()) throw InvalidInput("keys pose a cage or a lattice; open or make one first.");
  KeyframeTrack t = doc_.track;
  t.set_interpolation(wf_.interpolation == 1 ? Interpolation::CatmullRom : Interpolation::Linear);
  t.set_key(wf_.frame, bound_control().posed);
  push_track_edit(std::move(t), "the key at frame " + std::to_string(wf_.frame));
  notify("Key set at frame " + std::to_string(wf_.frame) + ".");
}

void App::delete_key_action() {
  KeyframeTrack t = doc_.track;
  if (!t.remove_key(wf_.frame)) {
    notify("There is no key at frame " + std::to_string(wf_.frame) + ".");
    return;
  }
  push_track_edit(std::move(t), "the deletion of the key at frame " + std::to_string(wf_.frame));
  notify("Key at frame " + std::to_string(wf_.frame) + " deleted.");
}

void App::toggle_playback() {
  wf_.playing = !wf_.playing;
  if (wf_.playing) {
    if (wf_.frame >= wf_.last_frame) wf_.frame = wf_.first_frame;
    wf_.play_position = wf_.frame;
    wf_.play_clock = glfwGetTime();
  }
  changed_ = true;
}

void App::advance_playback() {
  if (!wf_.playing) return;
  if (ui_.drag == UiState::Drag::Gizmo) {
    wf_.playing = false;  // the user takes over
    return;
  }
  const double now = glfwGetTime();
  wf_.play_position += (now - wf_.play_clock) * wf_.fps;
  wf_.play_clock = now;
  const double span = double(wf_.last_frame - wf_.first_frame + 1);
  if (wf_.play_position >= wf_.last_frame + 1.0)
    wf_.play_position = wf_.first_frame + std::fmod(wf_.play_position - wf_.first_frame, span);
  set_frame(std::min(wf_.play_position, double(wf_.last_frame)));
  last_activity_ = now;  // keep frames coming
}

void App::export_sequence(const std::string& pattern) {
  if (doc_.track.empty()) throw InvalidInput("the timeline has no keys; set one with K before exporting a sequence.");
  if (!binding_usable()) throw InvalidInput("the control is not bound yet; bind it before exporting a sequence.");
  const Deformer* d = find_deformer(bind_.binding()->method);
  if (!d) throw InvalidInput("the method " + bind_.binding()->method + " is not available in this build.");
  auto mesh = doc_.mesh;
  auto binding = bind_.binding();
  auto rest = bound_control().rest;
  KeyframeTrack track = doc_.track;
  track.set_interpolation(wf_.interpolation == 1 ? Interpolation::CatmullRom : Interpolation::Linear);
  const int first = wf_.first_frame, last = wf_.last_frame;
  const std::vector<VfStroke> strokes = doc_.vf_strokes;  // on top of every frame, as the session replays
  sequence_task_.start([=](Progress& p) {
    return export_frame_sequence(*mesh, *d, *binding, *rest, track, first, last, pattern, p, &strokes);
  });
  last_save_folder_ = fs::path(pattern).parent_path().string();
}

}  // namespace cd::editor
