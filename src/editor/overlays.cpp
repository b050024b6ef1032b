// Drawn over the viewport (overlays.hpp).
#include "editor/overlays.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "editor/ui_state.hpp"
#include "editor/colormap.hpp"

namespace cd::editor {

void draw_weight_legend(const UiState& ui, float lo, float hi, bool any_selected) {
  const Viewport& vp = ui.viewport;
  const float s = ui.ui_scale;
  const float w = 18 * s, h = 180 * s;
  const ImVec2 p0(vp.x + vp.w - 90 * s, vp.y + vp.h - h - 30 * s);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  dl->AddRectFilled(ImVec2(p0.x - 8 * s, p0.y - 26 * s), ImVec2(p0.x + 84 * s, p0.y + h + 12 * s),
                    IM_COL32(20, 20, 24, 170), 4 * s);
  dl->AddText(ImVec2(p0.x - 2 * s, p0.y - 22 * s), IM_COL32(230, 230, 230, 255), "weight");
  // The mesh's colour map scales positive weights by the largest and
  // negative ones by the most negative (diverging_color): the bar shows the
  // same, positives over the top part and negatives under the bottom part,
  // each with its own full ramp, so the bar's colours are the mesh's.
  const bool neg = lo < -1e-6f, pos = hi > 1e-6f;
  const float split = neg && pos ? 0.5f : (neg ? 0.0f : 1.0f);  // fraction of the bar above zero
  const int steps = 48;
  for (int i = 0; i < steps; ++i) {
    const float t0 = float(i) / steps, t1 = float(i + 1) / steps, t = 0.5f * (t0 + t1);
    const float v = t < split ? hi * (1.0f - t / split) : lo * ((t - split) / std::max(1e-6f, 1.0f - split));
    const glm::vec3 c = diverging_color(v, lo, hi);
    dl->AddRectFilled(ImVec2(p0.x, p0.y + t0 * h), ImVec2(p0.x + w, p0.y + t1 * h + 1),
                      ImGui::GetColorU32(ImVec4(c.r, c.g, c.b, 1)));
  }
  char buf[32];
  auto label = [&](float v, float y) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
    dl->AddLine(ImVec2(p0.x + w, y), ImVec2(p0.x + w + 4 * s, y), IM_COL32(230, 230, 230, 255));
    dl->AddText(ImVec2(p0.x + w + 7 * s, y - 7 * s), IM_COL32(230, 230, 230, 255), buf);
  };
  // labels at least half a bar apart: they never overlap
  if (pos) label(hi, p0.y);
  label(0.0f, p0.y + h * split);
  if (neg) label(lo, p0.y + h);
  if (!any_selected)
    dl->AddText(ImVec2(vp.x + 12 * s, vp.y + vp.h - 24 * s), IM_COL32(230, 230, 230, 255),
                "Weight view: select a control point to see its weights.");
}

void draw_toasts(UiState& ui, double now) {
  std::erase_if(ui.toasts, [&](const UiState::Toast& t) { return t.until < now; });
  if (ui.toasts.empty()) return;
  const Viewport& vp = ui.viewport;
  ImGui::SetNextWindowPos(ImVec2(vp.x + vp.w - 12 * ui.ui_scale, vp.y + 12 * ui.ui_scale), ImGuiCond_Always,
                          ImVec2(1, 0));
  ImGui::SetNextWindowBgAlpha(0.85f);
  ImGui::Begin("##toasts", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoInputs);
  ImGui::PushTextWrapPos(420 * ui.ui_scale);
  for (const auto& t : ui.toasts) {
    if (t.warning) ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.35f, 1), "%s", t.text.c_str());
    else ImGui::TextUnformatted(t.text.c_str());
  }
  ImGui::PopTextWrapPos();
  ImGui::End();
}

}  // namespace cd::editor
