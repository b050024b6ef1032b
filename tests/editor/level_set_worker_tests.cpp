// The vector-field mode's level set on its worker (editor/level_set_worker.hpp),
// without GL: a unit sphere voxelised, then moved rigidly by a tool whose
// inner sphere holds it whole. Checked against the closed-form volume and the
// distance moved, worked out by hand: no step dragged while the worker is
// busy is lost, and the steps waiting are counted.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "core/errors.hpp"
#include "editor/level_set_worker.hpp"
#include "test_util.hpp"

namespace {

using cd::editor::LevelSetWorker;

// Polls until the worker is idle with nothing waiting (at most 120 s).
void settle(LevelSetWorker& w) {
  const auto t0 = std::chrono::steady_clock::now();
  while (w.running() || w.waiting_steps() > 0) {
    const LevelSetWorker::Polled r = w.poll();
    ASSERT_EQ(r.error, "");
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(120)) << "the worker did not finish";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  w.poll();
}

double mean_x(const cd::MatrixX3d& V) { return V.col(0).mean(); }

}  // namespace

TEST(LevelSetWorker, StepsDraggedWhileBusyWaitAndAllArrive) {
  cd::MatrixX3d V;
  cd::MatrixX3i F;
  cd::test::make_icosphere(4, V, F);
  LevelSetWorker w;
#ifndef CAGEDEFORM_HAVE_LEVELSET
  EXPECT_THROW(w.start(V, F, 64), cd::InvalidInput);
  GTEST_SKIP() << "built without OpenVDB";
#else
  w.start(V, F, 64);  // voxel = 2 sqrt(3) / 64, about 0.054
  EXPECT_TRUE(w.running());
  cd::VfTool tool;
  tool.r_inner = 2.0;  // holds the whole unit sphere: it moves rigidly
  tool.r_outer = 3.0;
  const auto drag = [&](int n) {
    for (int i = 0; i < n; ++i) {
      const cd::VfStep step = cd::VfStep::translate(Eigen::Vector3d(0.02, 0, 0));
      const cd::VfTool before = tool;
      tool = cd::vf_tool_at(tool, step, 1.0);
      w.push_step(before, step);
    }
  };
  drag(10);  // while voxelising: nothing to advect yet, so they wait
  EXPECT_EQ(w.waiting_steps(), 10);
  EXPECT_EQ(w.view(), nullptr);
  settle(w);
  ASSERT_NE(w.view(), nullptr);
  const double ball = 4.0 / 3.0 * std::numbers::pi;
  const double h = 2.0 * std::sqrt(3.0) / 64.0;
  EXPECT_NEAR(w.view()->volume0, ball, 0.03 * ball);  // the voxelised icosphere (itself 0.6% under the ball)
  EXPECT_EQ(w.view()->steps, 10);
  EXPECT_NEAR(mean_x(w.view()->V), 0.2, h);
  EXPECT_NEAR(w.view()->volume, w.view()->volume0, 0.01 * ball);

  // steps dragged while a sub-stroke is being advected wait for it, then go together
  drag(1);
  EXPECT_TRUE(w.running());  // sent at once: the worker was free
  EXPECT_EQ(w.waiting_steps(), 0);
  drag(5);
  EXPECT_EQ(w.waiting_steps(), 5);
  settle(w);
  EXPECT_EQ(w.view()->steps, 16);
  EXPECT_NEAR(mean_x(w.view()->V), 0.32, h);
  EXPECT_GT(w.last_seconds(), 0.0);

  w.stop();
  EXPECT_EQ(w.view(), nullptr);
  EXPECT_FALSE(w.running());
  drag(2);  // nothing started: ignored
  EXPECT_EQ(w.waiting_steps(), 0);
#endif
}
