// The state snapshot's pieces and the screenshot (state_snapshot.hpp).
#include "editor/state_snapshot.hpp"

#include "editor/gl.hpp"  // before GLFW
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>  // the context's window list
#include <stb_image_write.h>

#include <algorithm>
#include <ostream>

#include "core/errors.hpp"
#include "core/io/atomic_file.hpp"

namespace cd::editor {

bool DrawnWindow::operator==(const DrawnWindow& o) const {
  return name == o.name && std::equal(rect, rect + 4, o.rect);
}

std::vector<DrawnWindow> drawn_windows() {
  std::vector<DrawnWindow> drawn;
  for (ImGuiWindow* w : ImGui::GetCurrentContext()->Windows) {
    const bool top_level = !(w->Flags & (ImGuiWindowFlags_ChildWindow | ImGuiWindowFlags_Tooltip));
    if (top_level && w->Active && !w->Hidden) drawn.push_back({w->Name, {w->Pos.x, w->Pos.y, w->Size.x, w->Size.y}});
  }
  return drawn;
}

nlohmann::json control_snapshot(const ControlState& c, const Camera& cam, const Viewport& vp) {
  std::vector<double> pts(c.posed.data(), c.posed.data() + c.posed.size());
  std::vector<double> rest(c.rest->points.data(), c.rest->points.data() + c.rest->points.size());
  std::vector<double> scr;
  scr.reserve(static_cast<std::size_t>(c.size()) * 3);
  for (int i = 0; i < c.size(); ++i) {
    glm::dvec3 s(0.0);
    cam.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s);
    scr.insert(scr.end(), {s.x, s.y, s.z});
  }
  std::vector<int> sel;
  for (int i = 0; i < c.size(); ++i)
    if (c.selected[i]) sel.push_back(i);
  return {{"points", pts}, {"rest", rest}, {"screen", scr}, {"selected", sel}};
}

nlohmann::json gizmo_snapshot(const Gizmo& g, const Camera& cam, const Viewport& vp, const glm::dvec3& centre) {
  glm::dvec3 s(0.0);
  cam.project(centre, vp, s);
  nlohmann::json out;
  out["centre"] = {s.x, s.y};
  out["pivot"] = {centre.x, centre.y, centre.z};
  for (int a = 0; a < 3; ++a) {
    const glm::dvec2 t = g.axis_tip(cam, vp, centre, a);
    out["tips"].push_back({t.x, t.y});
    const glm::dvec3 ax = g.frame[a];
    out["axes"].push_back({ax.x, ax.y, ax.z});
    glm::dvec2 q[4];
    if (g.mode == GizmoMode::Translate && g.plane_quad(cam, vp, centre, a, q))
      out["planes"].push_back({{q[0].x, q[0].y}, {q[1].x, q[1].y}, {q[2].x, q[2].y}, {q[3].x, q[3].y}});
    else
      out["planes"].push_back(nullptr);
  }
  return out;
}

void capture_png(GLFWwindow* window, const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window, &w, &h);
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k)
        rgb[(static_cast<size_t>(y) * w + x) * 3 + k] = px[(static_cast<size_t>(h - 1 - y) * w + x) * 4 + k];
  // encoded in memory, then written atomically
  std::vector<unsigned char> png;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(ctx);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
      },
      &png, w, h, 3, rgb.data(), w * 3);
  if (png.empty()) throw IOError("cannot encode the screenshot " + path + ".");
  write_file_atomically(
      path, [&](std::ostream& os) { os.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())); },
      true);
}

}  // namespace cd::editor
