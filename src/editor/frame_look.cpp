#include "editor/frame_look.hpp"

#include <imgui.h>

#include <cstring>

namespace cd::editor {

namespace {

// 64-bit multiply-xorshift mixing of 8-byte words; each run of bytes goes in
// after its length, its tail zero-padded: fast enough for the ~1 MB of a
// busy frame.
struct Hasher {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  void word(std::uint64_t w) {
    h ^= w + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
  }
  void bytes(const void* p, std::size_t n) {
    word(n);
    const auto* c = static_cast<const unsigned char*>(p);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, c + i, 8);
      word(w);
    }
    if (i < n) {
      std::uint64_t w = 0;
      std::memcpy(&w, c + i, n - i);
      word(w);
    }
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
};

}  // namespace

std::uint64_t frame_look(const ImDrawData* d) {
  Hasher h;
  if (!d || !d->Valid) {
    h.word(0);
    return h.h;
  }
  h.value(d->DisplayPos);
  h.value(d->DisplaySize);
  h.value(d->FramebufferScale);
  h.word(static_cast<std::uint64_t>(d->CmdListsCount));
  for (int n = 0; n < d->CmdListsCount; ++n) {
    const ImDrawList* l = d->CmdLists[n];
    h.bytes(l->VtxBuffer.Data, static_cast<std::size_t>(l->VtxBuffer.Size) * sizeof(ImDrawVert));
    h.bytes(l->IdxBuffer.Data, static_cast<std::size_t>(l->IdxBuffer.Size) * sizeof(ImDrawIdx));
    h.word(static_cast<std::uint64_t>(l->CmdBuffer.Size));
    for (const ImDrawCmd& c : l->CmdBuffer) {
      h.value(c.ClipRect);
      h.value(c.TextureId);
      h.word(c.VtxOffset);
      h.word(c.IdxOffset);
      h.word(c.ElemCount);
      h.value(c.UserCallback);
      h.value(c.UserCallbackData);
    }
  }
  return h.h;
}

}  // namespace cd::editor
