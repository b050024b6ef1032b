// Local cages in the editor's panel and viewport (local_cages.hpp): the
// selector of the cage the gizmo edits, a local cage's falloff, add and
// remove; the local cages not edited drawn in their colour; the test hook.
#include <imgui.h>

#include <filesystem>

#include "editor/app.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

namespace {
void item_centre(float out[2]) {
  out[0] = 0.5f * (ImGui::GetItemRectMin().x + ImGui::GetItemRectMax().x);
  out[1] = 0.5f * (ImGui::GetItemRectMin().y + ImGui::GetItemRectMax().y);
}
}  // namespace

void App::locals_draw_panel() {
  const int n = static_cast<int>(doc_.locals.size());
  if (n > 0) {
    ImGui::TextDisabled("cages at the fine level%s", lc_.binder.running() ? " (binding...)" : "");
    if (ImGui::Selectable(("fine: " + fs::path(doc_.cage.source).filename().string()).c_str(),
                          !local_editing() && !parent_editing())) {
      set_local_active(-1);
      lv_.parent_active = false;
    }
    item_centre(lc_.row_centres[0]);
    for (int i = 0; i < n; ++i) {
      ImGui::PushID(i);
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(kLocalCageColor.r, kLocalCageColor.g, kLocalCageColor.b, 1.0f));
      if (ImGui::Selectable(("local: " + fs::path(doc_.locals[i].meta.path).filename().string()).c_str(),
                            lc_.active == i))
        set_local_active(i);
      ImGui::PopStyleColor();
      if (i + 1 < 8) item_centre(lc_.row_centres[i + 1]);
      ImGui::PopID();
    }
    if (local_editing()) {
      const LocalCage& c = doc_.locals[lc_.active];
      float f = static_cast<float>(c.meta.falloff);
      ImGui::SetNextItemWidth(120.0f * ui_.ui_scale);
      ImGui::SliderFloat("falloff", &f, 0.0f, 1.0f, "%.2f");
      // rebound once the slider is let go, not at every step of it
      if (ImGui::IsItemDeactivatedAfterEdit() && doc_.set_local_falloff(lc_.active, f)) changed_ = true;
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The blend width as a fraction of the cage's size: 0 moves the whole mesh as this cage "
                          "says, larger fades it out more gently towards the cage's surface.");
      ImGui::SameLine();
      if (ImGui::Button("Remove")) remove_local_cage(lc_.active);
    }
  }
  if (ImGui::Button("Add local cage...")) open_browser(FilePurpose::OpenLocalCage);
  item_centre(lc_.add_button);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A closed cage around part of the mesh, beside this cage: it moves what is inside it.");
}

void App::locals_upload() {
  if (!renderer_) return;
  const bool show = doc_.cage.valid() && doc_.mode != Mode::Ffd && doc_.mode != Mode::VectorField;
  std::vector<float> xyz;
  if (show)
    for (int i = 0; i < static_cast<int>(doc_.locals.size()); ++i) {
      if (i == lc_.active) continue;  // drawn as the control being edited
      const ControlState& c = doc_.locals[i].state;
      for (const auto& [a, b] : c.edges)
        for (int v : {a, b})
          scene_.origin.push(xyz, c.posed(v, 0), c.posed(v, 1), c.posed(v, 2));
    }
  if (!lc_.lines_dirty && xyz == lc_.lines_seen) return;
  lc_.lines_dirty = false;
  lc_.lines_seen = xyz;
  renderer_->set_local_lines(xyz);
  ++upload_count_;
}

void App::locals_state(nlohmann::json& j) const {
  nlohmann::json l;
  l["count"] = doc_.locals.size();
  l["active"] = local_editing() ? lc_.active : -1;
  l["bound"] = stack_usable() && !lc_.binder.running();
  l["binding"] = lc_.binder.running();
  nlohmann::json cages = nlohmann::json::array();
  for (const LocalCage& c : doc_.locals)
    cages.push_back({{"points", std::vector<double>(c.state.posed.data(), c.state.posed.data() + c.state.posed.size())},
                     {"falloff", c.meta.falloff},
                     {"method", c.meta.method}});
  l["cages"] = cages;
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i <= std::min<int>(static_cast<int>(doc_.locals.size()), 7); ++i)
    rows.push_back({lc_.row_centres[i][0], lc_.row_centres[i][1]});
  l["rows"] = rows;
  l["add_button"] = {lc_.add_button[0], lc_.add_button[1]};
  j["locals"] = l;
}

}  // namespace cd::editor
