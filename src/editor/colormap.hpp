#pragma once
// Diverging colour map for weights (Moreland's cool-warm): zero is a light
// neutral, positive weights go to red scaled by the largest weight, negative
// weights to blue scaled by the most negative one, so that small negative
// weights (MVC outside convex regions) stand out instead of vanishing.
#include <algorithm>
#include <glm/glm.hpp>

namespace cd::editor {

// The colour of marked mesh vertices (those outside the rest cage) and of
// their count in the status bar.
inline const glm::vec4 kMarkerColor{1.0f, 0.45f, 0.0f, 1.0f};

// The colour of the local cages' lines and of their rows in the side panel.
inline const glm::vec4 kLocalCageColor{1.0f, 0.25f, 0.85f, 1.0f};

inline glm::vec3 diverging_color(float w, float wmin, float wmax) {
  const glm::vec3 cold(0.230f, 0.299f, 0.754f), mid(0.865f, 0.865f, 0.865f), warm(0.706f, 0.016f, 0.150f);
  const glm::vec3 cold_half(0.552f, 0.690f, 0.996f), warm_half(0.958f, 0.604f, 0.482f);
  auto ramp = [](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, float t) {
    t = std::clamp(t, 0.0f, 1.0f);
    return t < 0.5f ? glm::mix(a, b, t * 2.0f) : glm::mix(b, c, t * 2.0f - 1.0f);
  };
  constexpr float kZero = 1e-6f;
  if (w > kZero && wmax > kZero) return ramp(mid, warm_half, warm, w / wmax);
  if (w < -kZero && wmin < -kZero) return ramp(mid, cold_half, cold, w / wmin);
  return mid;
}

}  // namespace cd::editor
