#pragma once
// Background work for the editor (bind, load): one function runs on its own
// std::jthread with a cd::Progress; the UI thread polls for the result each
// frame. Starting a new job cancels the running one without waiting for it:
// the old thread retires and is joined once it has noticed the cancel, so the
// UI thread never blocks on a slow method.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "core/errors.hpp"
#include "core/progress.hpp"

namespace cd::editor {

// Called on the worker's thread as each job ends (done, failed or
// cancelled), so that a UI loop asleep in glfwWaitEvents wakes at once to
// take the result instead of at its next timeout; null: nothing is called.
// The editor sets glfwPostEmptyEvent, which any thread may call.
inline std::atomic<void (*)()>& task_done_hook() {
  static std::atomic<void (*)()> hook{nullptr};
  return hook;
}

template <class T>
struct TaskResult {
  std::shared_ptr<T> value;  // null when the job failed
  std::string error;         // one sentence when it failed
  double seconds = 0.0;
  std::uint64_t tag = 0;  // what the caller attached to the job
  double waited = 0.0;    // seconds from the job's end to the poll that took it
};

template <class T>
class Task {
 public:
  using Function = std::function<T(Progress&)>;

  Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;
  ~Task() {
    cancel();
    for (auto& r : retiring_) r.thread.join();
    if (current_.thread.joinable()) current_.thread.join();
  }

  // Cancels the running job (if any) and starts fn.
  void start(Function fn, std::uint64_t tag = 0) {
    cancel();
    reap();
    auto state = std::make_shared<State>();
    state->tag = tag;
    state->t0 = std::chrono::steady_clock::now();
    current_.state = state;
    current_.thread = std::jthread([state, fn = std::move(fn)] {
      lower_priority();
      try {
        state->value = std::make_shared<T>(fn(state->progress));
      } catch (const Cancelled&) {
        state->cancelled = true;
      } catch (const std::exception& e) {
        state->error = e.what();
      } catch (...) {
        state->error = "an unknown error stopped the computation.";
      }
      state->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - state->t0).count();
      state->done.store(true, std::memory_order_release);
      if (void (*wake)() = task_done_hook().load()) wake();
    });
  }

  // Asks the running job to stop; it retires at once from the caller's view.
  void cancel() {
    if (!current_.state) return;
    current_.state->progress.cancel();
    retiring_.push_back(std::move(current_));
    current_ = Running{};
  }

  bool running() const { return current_.state != nullptr; }
  double fraction() const { return current_.state ? current_.state->progress.fraction() : 0.0; }
  std::string stage() const { return current_.state ? current_.state->progress.stage() : std::string(); }
  double elapsed() const {
    if (!current_.state) return 0.0;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - current_.state->t0).count();
  }
  std::uint64_t tag() const { return current_.state ? current_.state->tag : 0; }
  // Threads of cancelled jobs that have not finished yet.
  int retiring() const {
    int n = 0;
    for (const auto& r : retiring_) n += r.state->done.load() ? 0 : 1;
    return n;
  }

  // The result of the current job once it is done (exactly once); joins
  // finished retired threads.
  std::optional<TaskResult<T>> poll() {
    reap();
    if (!current_.state || !current_.state->done.load(std::memory_order_acquire)) return std::nullopt;
    current_.thread.join();
    auto s = current_.state;
    current_ = Running{};
    if (s->cancelled) return std::nullopt;
    const double since_start = std::chrono::duration<double>(std::chrono::steady_clock::now() - s->t0).count();
    return TaskResult<T>{s->value, s->error, s->seconds, s->tag, std::max(0.0, since_start - s->seconds)};
  }

 private:
  struct State {
    Progress progress;
    std::atomic<bool> done{false};
    std::shared_ptr<T> value;
    std::string error;
    bool cancelled = false;
    double seconds = 0.0;
    std::uint64_t tag = 0;
    std::chrono::steady_clock::time_point t0;
  };
  struct Running {
    std::shared_ptr<State> state;
    std::jthread thread;
  };
  // The worker, and the OpenMP team it starts (whose threads inherit its
  // nice value), runs at nice kWorkerNice: an ordinary thread that a waking
  // UI or GL driver thread (nice 0) preempts and outweighs three to one on a
  // shared core (CFS weights 1024 : 335), yet one that still gets a quarter of
  // a core against each busy process of the user's. SCHED_IDLE kept frames a
  // few milliseconds shorter but gave the bind no CPU at all while anything
  // else ran: with two busy loops in the editor's session, armadillo's MVC
  // bind took 2.6-3.8 s there against 0.24-0.39 s at nice 5.
  static constexpr int kWorkerNice = 5;
  static void lower_priority() {
#ifdef __linux__
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kWorkerNice);
#endif
  }
  void reap() {
    for (auto it = retiring_.begin(); it != retiring_.end();) {
      if (it->state->done.load(std::memory_order_acquire)) {
        it->thread.join();
        it = retiring_.erase(it);
      } else {
        ++it;
      }
    }
  }
  Running current_;
  std::vector<Running> retiring_;
};

}  // namespace cd::editor
