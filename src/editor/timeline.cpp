// The timeline under the viewport: keyframes of the control points (set,
// delete, linear or Catmull-Rom in between), playback that poses the control
// every frame, and the export of the deformed mesh at every frame as numbered
// OBJ files (core/keyframes.hpp).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "editor/app.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

void App::draw_timeline() {
  if (!wf_.show_timeline) return;
  const ImGuiStyle& style = ImGui::GetStyle();
  const float h = 2.0f * ImGui::GetFrameHeight() + style.ItemSpacing.y + 2.0f * style.WindowPadding.y;
  // the timeline takes the bottom of the viewport
  Viewport& vp = ui_.viewport;
  vp.h = std::max(1.0f, vp.h - h);
  ImGui::SetNextWindowPos(ImVec2(vp.x, vp.y + vp.h));
  ImGui::SetNextWindowSize(ImVec2(vp.w, h));
  ImGui::Begin("##timeline", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
  const float s = ui_.ui_scale;
  const bool editable = has_editable_control();

  // row 1: transport and the frame slider with the key markers
  if (ImGui::Button(wf_.playing ? "Pause" : "Play", ImVec2(60 * s, 0))) toggle_playback();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Space (with the mouse over the viewport)");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##first", ImGuiDir_Left)) {
    wf_.playing = false;
    set_frame(wf_.first_frame);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("First frame (Shift+Left)");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##last", ImGuiDir_Right)) {
    wf_.playing = false;
    set_frame(wf_.last_frame);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Last frame (Shift+Right)");
  ImGui::SameLine();
  int frame = wf_.frame;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##frame", &frame, wf_.first_frame, wf_.last_frame, "frame %d")) {
    wf_.playing = false;
    set_frame(frame);
  }
  {
    // key markers where the slider's grab would sit for each key frame (ImGui 1.86's layout)
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float pad = 2.0f, range = float(wf_.last_frame - wf_.first_frame);
    const float slider = (b.x - a.x) - 2 * pad;
    const float grab = std::max(slider / (range + 1.0f), style.GrabMinSize);
    const float x0 = a.x + pad + grab * 0.5f, usable = slider - grab;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    for (const auto& k : doc_.track.keys()) {
      if (k.frame < wf_.first_frame || k.frame > wf_.last_frame) continue;
      const float x = x0 + (range > 0 ? usable * float(k.frame - wf_.first_frame) / range : 0.0f);
      const float y = b.y - 4 * s, r = 4 * s;
      dl->AddQuadFilled(ImVec2(x, y - r), ImVec2(x + r, y), ImVec2(x, y + r), ImVec2(x - r, y),
                        k.frame == wf_.frame ? IM_COL32(255, 214, 64, 255) : IM_COL32(240, 170, 60, 230));
    }
  }

  // row 2: range, keys, interpolation, export
  ImGui::SetNextItemWidth(90 * s);
  if (ImGui::InputInt("##start", &wf_.first_frame, 1, 10)) {
    wf_.first_frame = std::clamp(wf_.first_frame, 0, wf_.last_frame);
    wf_.frame = std::max(wf_.frame, wf_.first_frame);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Start frame");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90 * s);
  if (ImGui::InputInt("##end", &wf_.last_frame, 1, 10)) {
    wf_.last_frame = std::max(wf_.last_frame, wf_.first_frame);
    wf_.frame = std::min(wf_.frame, wf_.last_frame);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("End frame");
  ImGui::SameLine();
  ImGui::BeginDisabled(!editable);
  if (ImGui::Button("Set key (K)")) act("Set key", [&] { set_key_action(); });
  ImGui::SameLine();
  const bool has_key = std::any_of(doc_.track.keys().begin(), doc_.track.keys().end(),
                                   [&](const Keyframe& k) { return k.frame == wf_.frame; });
  ImGui::BeginDisabled(!has_key);
  if (ImGui::Button("Delete key")) act("Delete key", [&] { delete_key_action(); });
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Alt+K");
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  ImGui::SameLine();
  const char* interp[] = {"Linear", "Catmull-Rom"};
  ImGui::SetNextItemWidth(120 * s);
  if (ImGui::Combo("##interp", &wf_.interpolation, interp, 2)) {
    doc_.set_interpolation(wf_.interpolation == 1 ? Interpolation::CatmullRom : Interpolation::Linear);
    ++track_edits_;
    set_frame(wf_.frame);
  }
  ImGui::SameLine();
  if (sequence_task_.running()) {
    char label[64];
    std::snprintf(label, sizeof label, "exporting %.0f%%", sequence_task_.fraction() * 100.0);
    ImGui::ProgressBar(float(sequence_task_.fraction()), ImVec2(160 * s, 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel##sequence")) sequence_task_.cancel();
  } else {
    ImGui::BeginDisabled(doc_.track.empty() || !binding_usable());
    if (ImGui::Button("Export sequence...")) open_browser(FilePurpose::ExportSequence);
    wf_.export_button[0] = 0.5f * (ImGui::GetItemRectMin().x + ImGui::GetItemRectMax().x);
    wf_.export_button[1] = 0.5f * (ImGui::GetItemRectMin().y + ImGui::GetItemRectMax().y);
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip(doc_.track.empty() ? "Set a key first." : "One OBJ per frame from start to end; #### is the frame.");
    ImGui::EndDisabled();
  }
  // the count where it fits whole (a narrow window has no room for it; the
  // keys still show on the track)
  char keys[32];
  std::snprintf(keys, sizeof keys, "%zu keys", doc_.track.keys().size());
  ImGui::SameLine();
  if (ImGui::GetContentRegionAvail().x >= ImGui::CalcTextSize(keys).x) ImGui::TextDisabled("%s", keys);
  ImGui::End();
}

void App::set_frame(double f) {
  wf_.frame = int(std::floor(f + 1e-9));
  state_dirty_ = true;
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
  state_dirty_ = true;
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
  state_dirty_ = true;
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
