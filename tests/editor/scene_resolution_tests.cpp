// The software rasteriser's scene resolution during drags: an edit drag keeps
// the divisor it started with, whatever its frames take; a view drag halves
// the resolution while a bind runs or when full frames are slow.
#include <gtest/gtest.h>

#include <vector>

#include "editor/scene_resolution.hpp"

namespace {

using cd::editor::scene_divisor;

// The divisors of an edit drag whose full frames took ms[k] before frame k.
std::vector<int> edit_drag(const std::vector<double>& ms) {
  int held = 0;
  std::vector<int> out;
  for (double m : ms) out.push_back(scene_divisor(true, false, false, true, m, held));
  return out;
}

TEST(SceneResolution, AnEditDragKeepsTheDivisorItStartedWith) {
  // starts fast: full resolution to the end, though frames cross 15 and 20 ms
  EXPECT_EQ(edit_drag({12, 14.9, 21.9, 25, 16}), std::vector<int>({1, 1, 1, 1, 1}));
  // a still frame of 17 ms: an edit frame costs more, so half resolution
  EXPECT_EQ(edit_drag({17, 12}), std::vector<int>({2, 2}));
  // starts slow: half resolution to the end, though frames get fast
  EXPECT_EQ(edit_drag({35, 12, 10, 30}), std::vector<int>({2, 2, 2, 2}));
}

TEST(SceneResolution, TheNextDragDecidesAgain) {
  int held = 0;
  EXPECT_EQ(scene_divisor(true, false, false, true, 30, held), 2);
  EXPECT_EQ(scene_divisor(true, false, false, false, 30, held), 1);  // released: full resolution
  EXPECT_EQ(held, 0);
  EXPECT_EQ(scene_divisor(true, false, false, true, 12, held), 1);  // a new drag, fast frames
}

TEST(SceneResolution, ViewDragsHalveWhileABindRunsOrWhenSlowAndHardwareNever) {
  int held = 0;
  EXPECT_EQ(scene_divisor(true, true, true, false, 5, held), 2);
  EXPECT_EQ(scene_divisor(true, true, false, false, 25, held), 2);
  EXPECT_EQ(scene_divisor(true, true, false, false, 15, held), 1);
  EXPECT_EQ(scene_divisor(true, false, true, false, 50, held), 1);  // nothing dragged
  EXPECT_EQ(scene_divisor(false, true, true, true, 50, held), 1);   // a GPU
  EXPECT_EQ(scene_divisor(false, false, false, true, 50, held), 1);
}

}  // namespace
