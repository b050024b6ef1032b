// The editor's bind service (src/editor/bind_service.hpp) starts a bind only
// when the editor launches it, once the frame that asked for it is drawn: a
// queued bind counts as running but computes nothing, a cancelled one never
// runs, and a launched one installs its binding for the key it was asked for.
// The binding is checked by hand: mean value coordinates reproduce affine
// maps, so posing the cage by x -> A x + t moves every point to A x + t.
#include "editor/bind_service.hpp"

#include "no_gl_guard.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>

#include "core/cage.hpp"

namespace {

using namespace std::chrono_literals;
using cd::editor::BindKey;
using cd::editor::BindService;
using cd::editor::Which;

struct Scene {
  std::shared_ptr<const cd::Mesh> mesh;
  std::shared_ptr<const cd::Control> cage;
};

// 200 points inside [-1, 1]^3 (no faces) and that box as the cage.
Scene boxed_points() {
  auto m = std::make_shared<cd::Mesh>();
  m->V = cd::MatrixX3d::Random(200, 3) * 0.8;
  m->F = cd::MatrixX3i::Zero(0, 3);
  auto c = std::make_shared<cd::Control>(cd::make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), 2));
  return {m, c};
}

// Polls until the bind ends (true) or 20 s pass (false).
bool wait_for_result(BindService& b) {
  for (auto t0 = std::chrono::steady_clock::now(); std::chrono::steady_clock::now() - t0 < 20s;) {
    if (auto r = b.poll()) return r->value != nullptr;
    std::this_thread::sleep_for(2ms);
  }
  return false;
}

class BindServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mvc = cd::find_deformer("mvc");
    if (!mvc) GTEST_SKIP() << "mvc is not in this build";
    s = boxed_points();
  }
  const cd::Deformer* mvc = nullptr;
  Scene s;
  BindService bind;
};

// A bind of 200 points takes about a millisecond once started; 300 ms after
// start() without launch() it has not ended, and none has been counted.
TEST_F(BindServiceTest, AQueuedBindComputesNothingUntilLaunched) {
  bind.start(mvc, s.mesh, s.cage, cd::BindOptions{}, BindKey{Which::Cage, 7, 0});
  EXPECT_TRUE(bind.running());
  EXPECT_EQ(bind.fraction(), 0.0);
  std::this_thread::sleep_for(300ms);
  EXPECT_FALSE(bind.poll().has_value());
  EXPECT_EQ(bind.completed(), 0);
  EXPECT_EQ(bind.binding(), nullptr);
  EXPECT_TRUE(bind.running());

  bind.launch();
  ASSERT_TRUE(wait_for_result(bind));
  EXPECT_FALSE(bind.running());
  EXPECT_EQ(bind.completed(), 1);
  EXPECT_EQ(bind.key().version, 7u);
  ASSERT_NE(bind.binding(), nullptr);

  const Eigen::Matrix3d A = (Eigen::Matrix3d() << 1.4, 0.2, 0.0, -0.1, 0.8, 0.3, 0.0, 0.1, 1.1).finished();
  const Eigen::RowVector3d t(0.3, -0.2, 0.5);
  cd::Control posed = *s.cage;
  posed.points = (s.cage->points * A.transpose()).rowwise() + t;
  cd::MatrixX3d P;
  mvc->deform(*bind.binding(), posed, P);
  const cd::MatrixX3d expected = (s.mesh->V * A.transpose()).rowwise() + t;
  EXPECT_LT((P - expected).cwiseAbs().maxCoeff(), 1e-5);
}

// Cancelled while queued, the bind never runs: launching afterwards starts
// nothing, and nothing is left retiring.
TEST_F(BindServiceTest, ABindCancelledBeforeItsLaunchNeverRuns) {
  bind.start(mvc, s.mesh, s.cage, cd::BindOptions{}, BindKey{Which::Cage, 1, 0});
  bind.cancel();
  EXPECT_FALSE(bind.running());
  bind.launch();
  EXPECT_FALSE(bind.running());
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(bind.poll().has_value());
  EXPECT_EQ(bind.completed(), 0);
  EXPECT_EQ(bind.retiring(), 0);
}

// A second start() replaces the queued bind: one launch runs only the second,
// whose key the binding carries.
TEST_F(BindServiceTest, TheLastQueuedBindIsTheOneThatRuns) {
  bind.start(mvc, s.mesh, s.cage, cd::BindOptions{}, BindKey{Which::Cage, 1, 0});
  bind.start(mvc, s.mesh, s.cage, cd::BindOptions{}, BindKey{Which::Cage, 2, 0});
  bind.launch();
  ASSERT_TRUE(wait_for_result(bind));
  EXPECT_EQ(bind.key().version, 2u);
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(bind.poll().has_value());
  EXPECT_EQ(bind.completed(), 1);
}

}  // namespace
