// The document's revision and the mesh view, through the real editor: a
// selection is no document change; the weight view's colours follow the
// selection (their range is the selected point's column of the weights the
// editor exports, read back by the test); a gizmo edit and its undo each bump
// the revision, and the undo gives back the points as they were. Neither a
// selection nor the weight view deforms the mesh; the undo deforms it exactly
// once, back to the positions it had before the edit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/io/npy.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;
using namespace std::chrono_literals;

namespace {

// Ctrl+Shift+E, Return (the browser's proposed dir/default_mesh_weights.npy):
// the exported #V by #C weights.
cd::MatrixXfR export_weights(Editor& ed, const fs::path& dir) {
  const fs::path out = dir / "default_mesh_weights.npy";
  if (!export_with(ed, out, "ctrl+shift+e")) return {};
  return cd::read_npy(out.string());
}

// What the colours' range must be for point i: the column's extremes, and 0
// (the colour scale always spans zero).
std::pair<double, double> column_range(const cd::MatrixXfR& W, int i) {
  return {std::min(0.0f, W.col(i).minCoeff()), std::max(0.0f, W.col(i).maxCoeff())};
}

}  // namespace

TEST(Views, WeightViewFollowsTheSelectionRevisionFollowsTheEdits) {
  const fs::path dir = window_workdir("views", "weights");
  Editor ed(dir, {});
  const json s0 = settled_default_scene(ed);
  const std::uint64_t r0 = s0["revision"].get<std::uint64_t>();
  const cd::MatrixXfR W = export_weights(ed, dir);
  const int n = int(s0["control"]["points"].size() / 3);
  ASSERT_EQ(W.cols(), n);

  const int i = isolated_point(s0);
  ASSERT_GE(i, 0);
  const json s1 = click_control_point(ed, s0, i);
  EXPECT_EQ(s1["revision"].get<std::uint64_t>(), r0) << "a selection is not a document change";
  const std::uint64_t d0 = s0["deforms"].get<std::uint64_t>();
  EXPECT_EQ(s1["deforms"].get<std::uint64_t>(), d0) << "a selection does not deform the mesh";

  xdo("key v");
  const auto [lo, hi] = column_range(W, i);
  ASSERT_GT(hi, 0.0);
  const json s2 = ed.wait_for(
      [&](const json& s) { return s.value("weight_view", false) && s["weight_range"][1].get<double>() > 0; }, 10s,
      "the weight view coloured");
  EXPECT_NEAR(s2["weight_range"][0].get<double>(), lo, 1e-6);
  EXPECT_NEAR(s2["weight_range"][1].get<double>(), hi, 1e-6);

  // another point: the colours are recomputed for its column
  int j = -1;
  for (int k = 0; k < n && j < 0; ++k)
    if (k != i && std::abs(column_range(W, k).second - hi) > 1e-3) j = k;
  ASSERT_GE(j, 0);
  const json s3 = click_control_point(ed, s2, j);
  const auto [lo_j, hi_j] = column_range(W, j);
  const json s4 = ed.wait_for(
      [&](const json& s) { return std::abs(s["weight_range"][1].get<double>() - hi_j) < 1e-6; }, 10s,
      "the colours of the second point");
  EXPECT_NEAR(s4["weight_range"][0].get<double>(), lo_j, 1e-6);
  EXPECT_EQ(s4["revision"].get<std::uint64_t>(), r0);
  EXPECT_EQ(s4["deforms"].get<std::uint64_t>(), d0) << "the weight view does not deform the mesh";

  // an edit bumps the revision, its undo again and restores the points
  drag_gizmo_arrow(ed, s4, 0, 60);
  const json s5 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "the edit");
  EXPECT_GT(s5["revision"].get<std::uint64_t>(), r0);
  EXPECT_NE(vec(s5["control"]["points"]), vec(s0["control"]["points"]));
  std::this_thread::sleep_for(700ms);  // the release's own deformation (strokes back on top) is done
  const json s5b = ed.state();
  EXPECT_GT(s5b["deforms"].get<std::uint64_t>(), d0);
  xdo("key ctrl+z");
  ed.wait_for([](const json& s) { return s.value("redo_steps", 0) == 1; }, 10s, "the undo");
  std::this_thread::sleep_for(700ms);
  const json s6 = ed.state();
  EXPECT_GT(s6["revision"].get<std::uint64_t>(), s5["revision"].get<std::uint64_t>());
  EXPECT_EQ(vec(s6["control"]["points"]), vec(s0["control"]["points"]));
  EXPECT_EQ(s6["deforms"].get<std::uint64_t>(), s5b["deforms"].get<std::uint64_t>() + 1)
      << "the undo deforms the mesh exactly once";
  const std::vector<double> p0 = vec(s0["deformed"]), p6 = vec(s6["deformed"]);
  ASSERT_EQ(p6.size(), p0.size());
  double err = 0;
  for (size_t k = 0; k < p0.size(); ++k) err = std::max(err, std::abs(p6[k] - p0[k]));
  EXPECT_LT(err, 1e-5) << "the undone mesh is the mesh before the edit";
}
