// frame_look (src/editor/frame_look.hpp): frames that ImGui draws the same
// hash the same, and a frame that differs in anything ImGui would send to the
// GPU (a character of a label, a window's position, a colour, a clip
// rectangle) hashes differently. The draw data are compared by hand: each
// list's vertices, indices and commands copied out and compared byte for byte.
#include "editor/frame_look.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "headless_imgui.hpp"

namespace {

using cd::editor::frame_look;
using cd::editor_test::Headless;

// Everything of ImGui's draw data that reaches the GPU, as bytes.
std::vector<unsigned char> draw_bytes(const ImDrawData* d) {
  std::vector<unsigned char> out;
  auto add = [&out](const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    out.insert(out.end(), c, c + n);
  };
  add(&d->DisplaySize, sizeof d->DisplaySize);
  for (int n = 0; n < d->CmdListsCount; ++n) {
    const ImDrawList* l = d->CmdLists[n];
    add(l->VtxBuffer.Data, l->VtxBuffer.Size * sizeof(ImDrawVert));
    add(l->IdxBuffer.Data, l->IdxBuffer.Size * sizeof(ImDrawIdx));
    for (const ImDrawCmd& c : l->CmdBuffer) {
      add(&c.ClipRect, sizeof c.ClipRect);
      add(&c.ElemCount, sizeof c.ElemCount);
      add(&c.IdxOffset, sizeof c.IdxOffset);
    }
  }
  return out;
}

struct Drawn {
  std::uint64_t look;
  std::vector<unsigned char> bytes;
};

Drawn draw(Headless& im, const std::function<void()>& f) {
  im.frame(f);
  return {frame_look(ImGui::GetDrawData()), draw_bytes(ImGui::GetDrawData())};
}

std::function<void()> window(const std::string& text, float x, ImU32 colour, float clip_w) {
  return [=] {
    ImGui::SetNextWindowPos(ImVec2(x, 20));
    ImGui::SetNextWindowSize(ImVec2(300, 200));
    ImGui::Begin("panel");
    ImGui::TextUnformatted(text.c_str());
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->PushClipRect(ImVec2(x, 20), ImVec2(x + clip_w, 220));
    dl->AddRectFilled(ImVec2(x + 10, 100), ImVec2(x + 200, 150), colour);
    dl->PopClipRect();
    ImGui::End();
  };
}

TEST(FrameLook, TheSameFrameLooksTheSame) {
  Headless im;
  const auto f = window("frame 7.3 ms", 10, IM_COL32(200, 100, 50, 255), 280);
  draw(im, f);  // ImGui's first frame lays the window out
  const Drawn a = draw(im, f), b = draw(im, f);
  ASSERT_FALSE(a.bytes.empty());
  ASSERT_EQ(a.bytes, b.bytes);
  EXPECT_EQ(a.look, b.look);
}

TEST(FrameLook, AnyDifferenceChangesIt) {
  Headless im;
  const auto base = window("frame 7.3 ms", 10, IM_COL32(200, 100, 50, 255), 280);
  const std::function<void()> variants[] = {
      window("frame 7.4 ms", 10, IM_COL32(200, 100, 50, 255), 280),  // one character
      window("frame 7.3 ms", 11, IM_COL32(200, 100, 50, 255), 280),  // one pixel to the right
      window("frame 7.3 ms", 10, IM_COL32(200, 100, 51, 255), 280),  // one colour step
      window("frame 7.3 ms", 10, IM_COL32(200, 100, 50, 255), 120),  // a clip rectangle
  };
  draw(im, base);
  const Drawn ref = draw(im, base);
  std::vector<std::uint64_t> looks{ref.look};
  for (const auto& v : variants) {
    draw(im, v);
    const Drawn d = draw(im, v);
    ASSERT_NE(d.bytes, ref.bytes);
    for (std::uint64_t seen : looks) EXPECT_NE(d.look, seen);
    looks.push_back(d.look);
    draw(im, base);
    EXPECT_EQ(draw(im, base).look, ref.look) << "back to the first frame";
  }
}

TEST(FrameLook, NoDrawDataHashesAsNothing) {
  Headless im;
  const Drawn d = draw(im, window("x", 10, IM_COL32(0, 0, 0, 255), 280));
  EXPECT_EQ(frame_look(nullptr), frame_look(nullptr));
  EXPECT_NE(frame_look(nullptr), d.look);
}

}  // namespace
