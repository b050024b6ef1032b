#pragma once
// One Dear ImGui context for tests, with no window, no GL and no renderer:
// frames are drawn with frame(), and the mouse and keys are fed to ImGui's
// input the way the GLFW backend would.
#include <imgui.h>
#include <imgui_internal.h>  // GetTopMostPopupModal

#include <array>
#include <functional>
#include <string>

namespace cd::editor_test {

constexpr int kEscape = 256, kEnter = 257, kPadEnter = 335;  // the GLFW key codes ImGui is mapped to

// One ImGui context, frames drawn with draw() and no renderer.
class Headless {
 public:
  Headless() {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(1280, 800);
    io.IniFilename = nullptr;
    io.DeltaTime = 1.0f / 60.0f;
    io.KeyMap[ImGuiKey_Escape] = kEscape;
    io.KeyMap[ImGuiKey_Enter] = kEnter;
    io.KeyMap[ImGuiKey_KeyPadEnter] = kPadEnter;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~Headless() { ImGui::DestroyContext(); }
  Headless(const Headless&) = delete;
  Headless& operator=(const Headless&) = delete;

  // One frame: draw, then the name of the modal on top (empty: none).
  std::string frame(const std::function<void()>& draw) {
    ImGui::NewFrame();
    draw();
    const ImGuiWindow* top = ImGui::GetTopMostPopupModal();
    const std::string name = top ? top->Name : "";
    ImGui::Render();
    return name;
  }
  // A key pressed for one frame, then released.
  std::string key(int code, const std::function<void()>& draw) {
    ImGui::GetIO().KeysDown[code] = true;
    frame(draw);
    ImGui::GetIO().KeysDown[code] = false;
    return frame(draw);
  }
  // A left click at p: hover, press, release (ImGui's buttons act on release).
  std::string click(std::array<float, 2> p, const std::function<void()>& draw) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(p[0], p[1]);
    frame(draw);
    io.MouseDown[0] = true;
    frame(draw);
    io.MouseDown[0] = false;
    return frame(draw);
  }
};

}  // namespace cd::editor_test
