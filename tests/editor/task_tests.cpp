// The editor's background jobs (editor/task.hpp): the hook that wakes the UI
// loop runs once as each job ends, done, failed or cancelled, and a result
// says how long it waited for the poll that took it.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "editor/task.hpp"

namespace {

std::atomic<int> g_wakes{0};
void count_wake() { ++g_wakes; }

// Polls t until it gives a result or 10 s have passed.
template <class T>
std::optional<cd::editor::TaskResult<T>> poll_until_done(cd::editor::Task<T>& t) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    if (auto r = t.poll()) return r;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::nullopt;
}

}  // namespace

TEST(Task, EachEndWakesTheLoopOnceAndTheWaitForThePollIsMeasured) {
  cd::editor::task_done_hook().store(&count_wake);
  g_wakes = 0;
  {
    cd::editor::Task<int> t;
    t.start([](cd::Progress&) { return 7; });
    const auto t0 = std::chrono::steady_clock::now();
    while (g_wakes.load() == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_EQ(g_wakes.load(), 1);  // woken before anyone polled
    std::this_thread::sleep_for(std::chrono::milliseconds(60));
    const auto r = t.poll();
    ASSERT_TRUE(r.has_value());
    ASSERT_NE(r->value, nullptr);
    EXPECT_EQ(*r->value, 7);
    EXPECT_GE(r->waited, 0.055);  // the 60 ms slept between the end and the poll
    EXPECT_LT(r->waited, 5.0);

    t.start([](cd::Progress&) -> int { throw std::runtime_error("no."); });
    const auto failed = poll_until_done(t);
    ASSERT_TRUE(failed.has_value());
    EXPECT_EQ(failed->value, nullptr);
    EXPECT_EQ(failed->error, "no.");
    EXPECT_EQ(g_wakes.load(), 2);

    // cancelled: it ends (and wakes) when the job notices, and gives no result
    std::atomic<bool> started{false};
    t.start([&started](cd::Progress& p) {
      started = true;
      while (true) {
        p.check();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      return 0;
    });
    while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    t.cancel();
    const auto t1 = std::chrono::steady_clock::now();
    while (g_wakes.load() < 3 && std::chrono::steady_clock::now() - t1 < std::chrono::seconds(10))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    EXPECT_EQ(g_wakes.load(), 3);
    EXPECT_FALSE(t.poll().has_value());
  }
  cd::editor::task_done_hook().store(nullptr);
  cd::editor::Task<int> quiet;
  quiet.start([](cd::Progress&) { return 1; });
  ASSERT_TRUE(poll_until_done(quiet).has_value());
  EXPECT_EQ(g_wakes.load(), 3);  // no hook: nothing called
}
