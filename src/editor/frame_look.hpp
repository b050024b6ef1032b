#pragma once
// What a frame's panels look like, as a 64-bit fingerprint of Dear ImGui's
// draw data, so that a frame showing exactly what the last presented one
// showed need not be drawn and swapped again. No GL.
#include <cstdint>

struct ImDrawData;

namespace cd::editor {

// A hash of everything ImGui would send to the GPU for d: each list's
// vertices (position, uv, colour) and indices, each command's clip
// rectangle, texture, offsets, count and callback, in order, with the
// display's position, size and framebuffer scale. Equal draw data hashes
// equal; any difference in those bytes changes it with probability
// 1 - 2^-64. d may be null (hashes as no lists) and must be the data of a
// finished ImGui::Render().
std::uint64_t frame_look(const ImDrawData* d);

}  // namespace cd::editor
