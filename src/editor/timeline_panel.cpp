// The timeline panel (timeline_panel.hpp).
#include "editor/timeline_panel.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "editor/panels.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {

void draw_timeline(const Document& doc, UiState& ui, WorkflowUi& wf, const TimelineFacts& facts,
                   const TimelineActions& act) {
  if (!wf.show_timeline) return;
  const ImGuiStyle& style = ImGui::GetStyle();
  const float h = 2.0f * ImGui::GetFrameHeight() + style.ItemSpacing.y + 2.0f * style.WindowPadding.y;
  // the timeline takes the bottom of the viewport
  Viewport& vp = ui.viewport;
  vp.h = std::max(1.0f, vp.h - h);
  ImGui::SetNextWindowPos(ImVec2(vp.x, vp.y + vp.h));
  ImGui::SetNextWindowSize(ImVec2(vp.w, h));
  ImGui::Begin("##timeline", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
  const float s = ui.ui_scale;
  const bool editable = facts.editable;

  // row 1: transport and the frame slider with the key markers
  if (ImGui::Button(wf.playing ? "Pause" : "Play", ImVec2(60 * s, 0))) act.toggle_playback();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Space (with the mouse over the viewport)");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##first", ImGuiDir_Left)) act.go_to_frame(wf.first_frame);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("First frame (Shift+Left)");
  ImGui::SameLine();
  if (ImGui::ArrowButton("##last", ImGuiDir_Right)) act.go_to_frame(wf.last_frame);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Last frame (Shift+Right)");
  ImGui::SameLine();
  int frame = wf.frame;
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##frame", &frame, wf.first_frame, wf.last_frame, "frame %d")) act.go_to_frame(frame);
  {
    // key markers where the slider's grab would sit for each key frame (ImGui 1.86's layout)
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float pad = 2.0f, range = float(wf.last_frame - wf.first_frame);
    const float slider = (b.x - a.x) - 2 * pad;
    const float grab = std::max(slider / (range + 1.0f), style.GrabMinSize);
    const float x0 = a.x + pad + grab * 0.5f, usable = slider - grab;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    for (const auto& k : doc.track.keys()) {
      if (k.frame < wf.first_frame || k.frame > wf.last_frame) continue;
      const float x = x0 + (range > 0 ? usable * float(k.frame - wf.first_frame) / range : 0.0f);
      const float y = b.y - 4 * s, r = 4 * s;
      dl->AddQuadFilled(ImVec2(x, y - r), ImVec2(x + r, y), ImVec2(x, y + r), ImVec2(x - r, y),
                        k.frame == wf.frame ? IM_COL32(255, 214, 64, 255) : IM_COL32(240, 170, 60, 230));
    }
  }

  // row 2: range, keys, interpolation, export
  ImGui::SetNextItemWidth(90 * s);
  if (ImGui::InputInt("##start", &wf.first_frame, 1, 10)) {
    wf.first_frame = std::clamp(wf.first_frame, 0, wf.last_frame);
    wf.frame = std::max(wf.frame, wf.first_frame);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Start frame");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90 * s);
  if (ImGui::InputInt("##end", &wf.last_frame, 1, 10)) {
    wf.last_frame = std::max(wf.last_frame, wf.first_frame);
    wf.frame = std::min(wf.frame, wf.last_frame);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("End frame");
  ImGui::SameLine();
  ImGui::BeginDisabled(!editable);
  if (ImGui::Button("Set key (K)")) act.set_key();
  ImGui::SameLine();
  const bool has_key = std::any_of(doc.track.keys().begin(), doc.track.keys().end(),
                                   [&](const Keyframe& k) { return k.frame == wf.frame; });
  ImGui::BeginDisabled(!has_key);
  if (ImGui::Button("Delete key")) act.delete_key();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("Alt+K");
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  ImGui::SameLine();
  const char* interp[] = {"Linear", "Catmull-Rom"};
  ImGui::SetNextItemWidth(120 * s);
  if (ImGui::Combo("##interp", &wf.interpolation, interp, 2))
    act.set_interpolation(wf.interpolation == 1 ? Interpolation::CatmullRom : Interpolation::Linear);
  ImGui::SameLine();
  if (facts.exporting) {
    char label[64];
    std::snprintf(label, sizeof label, "exporting %.0f%%", facts.export_fraction * 100.0);
    ImGui::ProgressBar(float(facts.export_fraction), ImVec2(160 * s, 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel##sequence")) act.cancel_export();
  } else {
    ImGui::BeginDisabled(doc.track.empty() || !facts.bound);
    if (labelled_button(ui, "Export sequence...")) act.export_sequence();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip(doc.track.empty() ? "Set a key first." : "One OBJ per frame from start to end; #### is the frame.");
    ImGui::EndDisabled();
  }
  // the count where it fits whole (a narrow window has no room for it; the
  // keys still show on the track)
  char keys[32];
  std::snprintf(keys, sizeof keys, "%zu keys", doc.track.keys().size());
  ImGui::SameLine();
  if (ImGui::GetContentRegionAvail().x >= ImGui::CalcTextSize(keys).x) ImGui::TextDisabled("%s", keys);
  ImGui::End();
}

}  // namespace cd::editor
