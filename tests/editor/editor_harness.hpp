#pragma once
// The harness of the editor tests: the real `cagedeform` binary as a child
// process under the test's Xvfb display, with its own config, state and
// working folders, observed through its --state-file snapshots and driven
// with xdotool as a person would.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/io/mesh_io.hpp"

#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace cd::editor_test {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace std::chrono_literals;

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs `xdotool args`; fails the test if xdotool fails.
inline void xdo(const std::string& args) {
  const std::string cmd = std::string(XDOTOOL) + " " + args;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// The pixels of the screen rectangle (x, y, w, h) of the test's X display, as
// the X server holds them (no part of the editor involved): RGB, row-major,
// top to bottom. Empty when the display cannot be read.
inline std::vector<unsigned char> grab_screen(int x, int y, int w, int h) {
  std::vector<unsigned char> rgb;
  Display* d = XOpenDisplay(nullptr);
  if (!d) return rgb;
  XImage* img = XGetImage(d, DefaultRootWindow(d), x, y, unsigned(w), unsigned(h), AllPlanes, ZPixmap);
  if (img) {
    rgb.reserve(size_t(w) * h * 3);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c) {
        const unsigned long p = XGetPixel(img, c, r);
        rgb.insert(rgb.end(), {(unsigned char)((p >> 16) & 255), (unsigned char)((p >> 8) & 255), (unsigned char)(p & 255)});
      }
    XDestroyImage(img);
  }
  XCloseDisplay(d);
  return rgb;
}

// The editor as a child process with its own config folder (dir/config),
// state folder (dir/state: recovery copies, none offered from other runs)
// and working folder dir. autosave_seconds > 0 shortens the autosave period.
class Editor {
 public:
  Editor(const fs::path& dir, std::vector<std::string> args, double autosave_seconds = 0) : dir_(dir) {
    state_ = (dir / "state.json").string();
    fs::remove(state_);
    args.insert(args.begin(), CAGEDEFORM_BIN);
    args.push_back("--state-file");
    args.push_back(state_);
    pid_ = fork();
    if (pid_ == 0) {
      if (chdir(dir.c_str()) != 0) _exit(127);
      setenv("XDG_CONFIG_HOME", (dir / "config").c_str(), 1);
      setenv("CAGEDEFORM_STATE_DIR", (dir / "state").c_str(), 1);
      if (autosave_seconds > 0) setenv("CAGEDEFORM_AUTOSAVE_SECONDS", std::to_string(autosave_seconds).c_str(), 1);
      if (!freopen((dir / "stdout.txt").c_str(), "w", stdout) || !freopen((dir / "stderr.txt").c_str(), "w", stderr))
        _exit(127);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Editor() { kill_now(); }
  Editor(const Editor&) = delete;
  Editor& operator=(const Editor&) = delete;

  // SIGTERM (then SIGKILL), as a crash or a killed session: no clean shutdown.
  void kill_now() {
    if (pid_ > 0 && alive()) {
      kill(pid_, SIGTERM);
      for (int i = 0; i < 50 && alive(); ++i) std::this_thread::sleep_for(100ms);
      if (alive()) kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  bool alive() {
    if (pid_ <= 0 || exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  // The exit code once the editor has exited by itself, -1 on timeout.
  int wait_exit(std::chrono::seconds timeout) {
    const auto t0 = std::chrono::steady_clock::now();
    while (alive() && std::chrono::steady_clock::now() - t0 < timeout) std::this_thread::sleep_for(50ms);
    return exited_ && WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  // The newest snapshot (the editor writes it atomically); null before the first.
  json state() const {
    try {
      return json::parse(slurp(state_));
    } catch (...) {
      return json();
    }
  }
  // Waits until pred(state) holds; fails the test after timeout.
  json wait_for(const std::function<bool(const json&)>& pred, std::chrono::seconds timeout, const char* what) {
    const auto t0 = std::chrono::steady_clock::now();
    json s;
    while (std::chrono::steady_clock::now() - t0 < timeout) {
      s = state();
      if (!s.is_null() && pred(s)) return s;
      if (!alive()) break;
      std::this_thread::sleep_for(50ms);
    }
    ADD_FAILURE() << "timed out waiting for: " << what << "\nstderr: " << slurp((dir_ / "stderr.txt").string());
    return s;
  }
  // Window pixel -> screen pixel.
  std::pair<int, int> screen(const json& s, double x, double y) const {
    return {int(std::lround(s["window_pos"][0].get<double>() + x)), int(std::lround(s["window_pos"][1].get<double>() + y))};
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  std::string state_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

inline std::vector<double> vec(const json& j) { return j.get<std::vector<double>>(); }

inline bool is_bound(const json& s) { return s.value("bound", false) && !s.value("bind_running", true); }

// The cage vertex whose projection is farthest from every other one (and at
// least 40 px inside the viewport).
inline int isolated_point(const json& s) {
  const auto scr = vec(s["control"]["screen"]);
  const auto vp = vec(s["viewport"]);
  const int n = int(scr.size() / 3);
  int best = -1;
  double best_d = -1;
  for (int i = 0; i < n; ++i) {
    const double x = scr[3 * i], y = scr[3 * i + 1];
    if (x < vp[0] + 40 || y < vp[1] + 40 || x > vp[0] + vp[2] - 40 || y > vp[1] + vp[3] - 40) continue;
    double d = 1e9;
    for (int j = 0; j < n; ++j)
      if (j != i) d = std::min(d, std::hypot(scr[3 * j] - x, scr[3 * j + 1] - y));
    if (d > best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

// A left-button drag from (x0, y0) to (x1, y1) in ten moves, paced so the
// editor sees every step.
inline void drag(int x0, int y0, int x1, int y1) {
  xdo("mousemove " + std::to_string(x0) + " " + std::to_string(y0));
  std::this_thread::sleep_for(300ms);
  xdo("mousedown 1");
  std::this_thread::sleep_for(200ms);
  for (int k = 1; k <= 10; ++k) {
    xdo("mousemove " + std::to_string(x0 + (x1 - x0) * k / 10) + " " + std::to_string(y0 + (y1 - y0) * k / 10));
    std::this_thread::sleep_for(60ms);
  }
  std::this_thread::sleep_for(300ms);
  xdo("mouseup 1");
  std::this_thread::sleep_for(300ms);
}

// A fresh working folder for one test, with a config that opens a window
// fitting the 1280x800 Xvfb screen (timeline included).
inline fs::path window_workdir(const std::string& prefix, const std::string& name) {
  fs::path d = fs::temp_directory_path() / (prefix + "_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "config" / "cagedeform");
  std::ofstream(d / "config" / "cagedeform" / "editor.json") << R"({"window_width": 1240, "window_height": 760})";
  return d;
}

// Clicks control point i where state s projects it and waits until it is
// the selection; returns that state.
inline json click_control_point(Editor& ed, const json& s, int i) {
  const auto scr = vec(s["control"]["screen"]);
  auto [cx, cy] = ed.screen(s, scr[3 * i], scr[3 * i + 1]);
  xdo("mousemove " + std::to_string(cx) + " " + std::to_string(cy));
  std::this_thread::sleep_for(300ms);
  xdo("click 1");
  return ed.wait_for([&](const json& t) { return t["control"]["selected"] == json::array({i}); }, 10s,
                     "the clicked vertex selected");
}

// Drags the gizmo's arrow `axis` (0 x, 1 y, 2 z) of state s by px pixels
// along its direction on screen.
inline void drag_gizmo_arrow(Editor& ed, const json& s, int axis, double px) {
  const auto c = vec(s["gizmo"]["centre"]), tip = vec(s["gizmo"]["tips"][axis]);
  const double dx = tip[0] - c[0], dy = tip[1] - c[1], len = std::hypot(dx, dy);
  auto [gx, gy] = ed.screen(s, c[0] + 0.7 * dx, c[1] + 0.7 * dy);
  drag(gx, gy, int(std::lround(gx + px * dx / len)), int(std::lround(gy + px * dy / len)));
}

inline void move_to(int x, int y) {
  xdo("mousemove " + std::to_string(x) + " " + std::to_string(y));
  std::this_thread::sleep_for(250ms);
}

// The state once the default scene is bound and a few frames have settled
// the layout (the panels' sizes, hence the viewport, move in the first ones).
inline json settled_default_scene(Editor& ed) {
  ed.wait_for(is_bound, 120s, "the default scene bound");
  std::this_thread::sleep_for(300ms);
  return ed.state();
}

// Clicks control point i and drags the gizmo's x arrow by px pixels; returns
// the state after the edit landed on the history.
inline json select_and_drag_x(Editor& ed, const json& s0, int i, double px, int undo_after) {
  const json s1 = click_control_point(ed, s0, i);
  drag_gizmo_arrow(ed, s1, 0, px);
  return ed.wait_for([&](const json& s) { return s.value("undo_steps", 0) == undo_after; }, 10s, "the edit");
}

// The export shortcut `keys`, then Return in the browser (its proposed name,
// out): whether out appeared.
inline bool export_with(Editor& ed, const fs::path& out, const std::string& keys) {
  fs::remove(out);
  xdo("key " + keys);
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("key Return");
  for (int k = 0; k < 100 && !fs::exists(out); ++k) std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(fs::exists(out)) << out;
  if (!fs::exists(out)) return false;
  std::this_thread::sleep_for(300ms);
  return true;
}

// Ctrl+E, Return (the browser's proposed dir/default_mesh_deformed.obj): the
// exported vertices, or none when the file did not appear.
inline cd::MatrixX3d export_through_browser(Editor& ed, const fs::path& dir) {
  const fs::path out = dir / "default_mesh_deformed.obj";
  if (!export_with(ed, out, "ctrl+e")) return {};
  return cd::read_mesh(out.string()).V;
}

}  // namespace cd::editor_test
