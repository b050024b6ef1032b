// Local cages in the editor's viewport (local_cages.hpp): the local cages
// not edited drawn in their colour, and the test hook. Their rows in the side
// panel are levels_panel.hpp's.

#include "editor/app.hpp"
#include "editor/levels_panel.hpp"

namespace cd::editor {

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
    rows.push_back(ui_.centre(level_row_name(i)));
  l["rows"] = rows;
  l["add_button"] = ui_.centre("Add local cage...");
  j["locals"] = l;
}

}  // namespace cd::editor
