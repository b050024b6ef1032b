// Editor tests of what a new user met on real meshes: the frame loop sleeps
// when nothing changes, a vector-field edit starts from an FFD pose, the
// harmonic grid rebinds, a new cage drops the old cage's edits, a session
// joins the recent files, the "No cage" dialog changes nothing behind it, and
// no window shows through the file browser; a bind gets its share of a
// busy machine.
// The real binary under Xvfb driven through xdotool (as editor_tests.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

fs::path workdir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("cagedeform_fixes_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "config" / "cagedeform");
  std::ofstream(d / "config" / "cagedeform" / "editor.json") << R"({"window_width": 1240, "window_height": 760})";
  return d;
}

std::string asset(const std::string& name) { return std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/" + name; }

// The columns of each frame's line of the --frame-log file, after the first
// `skip` frames.
std::vector<std::vector<std::string>> logged_frame_columns(const fs::path& log, int skip = 0) {
  std::vector<std::vector<std::string>> out;
  std::ifstream in(log);
  std::string line;
  for (int n = 0; std::getline(in, line);) {
    if (line.empty() || line[0] == '#' || n++ < skip) continue;
    std::istringstream f(line);
    out.emplace_back(std::istream_iterator<std::string>(f), std::istream_iterator<std::string>());
  }
  return out;
}

// Frames logged (lines of the --frame-log file) so far.
int logged_frames(const fs::path& log) { return static_cast<int>(logged_frame_columns(log).size()); }

// The state after the editor's first bind of its scene.
json wait_for_first_bind(Editor& ed) {
  return ed.wait_for([](const json& s) { return is_bound(s) && s.value("binds_done", 0) >= 1; }, 120s,
                     "the default scene bound");
}

// Presses Ctrl+B (after 300 ms, so the press is not taken for part of the
// last one) and returns the state once bind number k has ended.
json rebind_with_ctrl_b(Editor& ed, int k, std::chrono::seconds timeout) {
  std::this_thread::sleep_for(300ms);
  xdo("key ctrl+b");
  return ed.wait_for([k](const json& s) { return is_bound(s) && s.value("binds_done", 0) >= k; }, timeout,
                     "bound again with Ctrl+B");
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return 1e30;
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

// Idle (bound, no input, nothing running), the loop sleeps on events: over
// three seconds it draws at most a couple of frames (it drew four a second
// while polling with a timeout), and it answers input at once afterwards.
// With unsaved changes it still sleeps until the recovery copy is due (it
// used to wake once a second to look).
TEST(Fixes, IdleSleeps) {
  const fs::path dir = workdir("idle");
  const fs::path log = dir / "frames.txt";
  Editor ed(dir, {"--frame-log", log.string()});
  const json s0 = settled_default_scene(ed);
  std::this_thread::sleep_for(9s);  // messages expire (8 s at most), the last input is old
  const int n0 = logged_frames(log);
  std::this_thread::sleep_for(3s);
  const int n1 = logged_frames(log);
  EXPECT_LE(n1 - n0, 2) << "frames drawn in 3 s of idle";
  // input still wakes it: select all with A
  xdo("key a");
  const json s1 = ed.wait_for(
      [&](const json& s) { return s["control"]["selected"].size() == s0["control"]["points"].size() / 3; }, 5s,
      "A selects every point");
  // the frame's log line is written after its state snapshot: give it a moment
  for (int k = 0; k < 40 && logged_frames(log) <= n1; ++k) std::this_thread::sleep_for(50ms);
  EXPECT_GT(logged_frames(log), n1);
  // with unsaved changes (every point moved by G X 1) it sleeps too: the
  // loop wakes when the recovery copy is due (30 s), not to look for it
  for (const char* k : {"g", "x", "1", "Return"}) xdo(std::string("key ") + k);
  ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "G X 1");
  std::this_thread::sleep_for(9s);
  const int n2 = logged_frames(log);
  std::this_thread::sleep_for(4s);
  EXPECT_LE(logged_frames(log) - n2, 1) << "frames drawn in 4 s of idle with unsaved changes";
}

// Vector field over an FFD pose: pose a lattice point, press 5: the mesh
// stays as the lattice posed it (the strokes' base is that pose), and it is
// bound without a "posed but not bound" warning.
TEST(Fixes, VectorFieldOnFfdPose) {
  const fs::path dir = workdir("vf_ffd");
  const std::string lattice = (dir / "lattice.obj").string();
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " lattice --mesh " + asset("default_mesh.obj") +
                          " --dims 3x3x3 -o " + lattice + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  Editor ed(dir, {asset("default_mesh.obj"), lattice});
  const json s0 = ed.wait_for([](const json& s) { return is_bound(s) && s.value("mode", "") == "ffd"; }, 120s,
                              "the lattice bound");
  std::this_thread::sleep_for(500ms);
  const json r = ed.state();
  const auto rest = vec(r["deformed"]);
  const int i = isolated_point(r);
  ASSERT_GE(i, 0);
  const json s1 = select_and_drag_x(ed, r, i, 80.0, 1);
  const json posed = ed.wait_for([&](const json& s) { return is_bound(s) && max_abs_diff(vec(s["deformed"]), rest) > 0; },
                                 10s, "the pose deforms the mesh");
  const auto D = vec(posed["deformed"]);
  const double moved = max_abs_diff(D, rest);
  ASSERT_GT(moved, 1e-3);
  xdo("key 5");
  const json s2 = ed.wait_for([](const json& s) { return s.value("mode", "") == "vfield"; }, 10s, "vector-field mode");
  std::this_thread::sleep_for(500ms);
  const json s3 = ed.state();
  EXPECT_TRUE(s3["vf"]["on_deformation"].get<bool>()) << "the strokes start from the lattice's deformation";
  EXPECT_EQ(s3["vf"]["under"].get<std::string>(), "ffd");
  // the same vertices as the FFD pose drew (float, from the double base)
  EXPECT_LT(max_abs_diff(vec(s3["deformed"]), D), 1e-5 * std::max(1.0, moved)) << "the mesh keeps the FFD pose";
  EXPECT_GT(max_abs_diff(vec(s3["deformed"]), rest), 0.5 * moved) << "not the undeformed mesh";
  EXPECT_EQ(slurp((dir / "stderr.txt").string()).find("posed but not bound"), std::string::npos);
}

// With auto-bind on, a new harmonic grid size typed into the slider binds
// again on that grid (the tooltip's promise).
TEST(Fixes, HarmonicGridRebinds) {
  const fs::path dir = workdir("grid");
  Editor ed(dir, {"--method", "harmonic", "--grid", "16"});
  const json s0 = ed.wait_for([](const json& s) { return is_bound(s) && s.value("binding_grid", 0) == 16; }, 120s,
                              "bound on a 16-cell grid");
  std::this_thread::sleep_for(500ms);
  const json s1 = ed.state();
  const auto g = vec(s1["grid_field"]);
  ASSERT_GT(g[0], 0.0);
  auto [x, y] = ed.screen(s1, g[0], g[1]);
  move_to(x, y);
  xdo("keydown ctrl");
  xdo("click 1");  // Ctrl+click: type a value into the slider
  xdo("keyup ctrl");
  std::this_thread::sleep_for(300ms);
  xdo("key ctrl+a");
  xdo("type 20");
  xdo("key Return");
  const json s2 = ed.wait_for([](const json& s) { return is_bound(s) && s.value("binding_grid", 0) == 20; }, 120s,
                              "bound again on a 20-cell grid");
  EXPECT_EQ(s2.value("binding_grid", 0), 20);
}

// Opening another cage over a posed one asks first; once the user agrees,
// the old cage's edits are gone: nothing to undo, Ctrl+Z leaves the new cage
// at rest.
TEST(Fixes, NewCageDropsOldEdits) {
  const fs::path dir = workdir("new_cage");
  fs::copy_file(asset("default_cage.obj"), dir / "other_cage.obj");
  Editor ed(dir, {});
  const json s0 = settled_default_scene(ed);
  const json s1 = select_and_drag_x(ed, s0, isolated_point(s0), 60.0, 1);
  ASSERT_EQ(s1.value("undo_steps", 0), 1);
  xdo("key ctrl+shift+o");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("type other_cage.obj");
  xdo("key Return");
  // the cage in use is posed: the editor asks first, and keeps the pose meanwhile
  const json sp = ed.wait_for([](const json& s) { return s["session"].value("replace_pending", false); }, 30s,
                              "the question before the posed cage is replaced");
  ASSERT_TRUE(sp["session"].value("replace_pending", false));
  EXPECT_EQ(vec(sp["control"]["points"]), vec(s1["control"]["points"]));
  const json sb = ed.wait_for([](const json& s) { return s["session"]["discard_button"][0].get<double>() > 0; }, 10s,
                              "the question's buttons on screen");
  std::this_thread::sleep_for(300ms);
  const auto b = vec(ed.state()["session"]["discard_button"]);
  auto [bx, by] = ed.screen(sp, b[0], b[1]);
  move_to(bx, by);
  xdo("click 1");
  const json s2 = ed.wait_for(
      [](const json& s) {
        return is_bound(s) && s.value("control_source", std::string()).find("other_cage.obj") != std::string::npos;
      },
      60s, "the other cage bound");
  EXPECT_EQ(s2.value("undo_steps", -1), 0) << "the old cage's edit is gone from the history";
  const auto rest = vec(s2["control"]["rest"]);
  EXPECT_EQ(vec(s2["control"]["points"]), rest);
  xdo("key ctrl+z");
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(vec(ed.state()["control"]["points"]), rest);
}

// A saved session is in the recent files (written when the editor quits).
TEST(Fixes, SessionInRecentFiles) {
  const fs::path dir = workdir("recent");
  {
    Editor ed(dir, {});
    const json s0 = settled_default_scene(ed);
    select_and_drag_x(ed, s0, isolated_point(s0), 40.0, 1);
    xdo("key ctrl+s");
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(200ms);
    xdo("key Return");
    ed.wait_for([](const json& s) { return !s["session"]["path"].get<std::string>().empty(); }, 10s,
                "the session saved");
    xdo("key ctrl+q");
    ASSERT_EQ(ed.wait_exit(20s), 0);
  }
  const json cfg = json::parse(slurp((dir / "config" / "cagedeform" / "editor.json").string()));
  const auto recent = cfg.value("recent_files", std::vector<std::string>{});
  bool found = false;
  for (const auto& r : recent) found |= fs::path(r).filename() == "default_mesh.json";
  EXPECT_TRUE(found) << cfg.dump();
}

// A mesh without a cage: the "No cage" dialog opens, the method stays as it
// was (MVC, the default), and keys do not reach the editor behind it.
TEST(Fixes, NoCageDialogChangesNothing) {
  const fs::path dir = workdir("no_cage");
  Editor ed(dir, {asset("default_mesh.obj")});
  const json s0 = ed.wait_for([](const json& s) { return !s.value("mesh_path", std::string()).empty(); }, 60s,
                              "the mesh loaded");
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(ed.state().value("mode", ""), "mvc") << "the method does not change behind the dialog";
  xdo("key 1");
  xdo("key 3");
  std::this_thread::sleep_for(800ms);
  EXPECT_EQ(ed.state().value("mode", ""), "mvc") << "number keys do not reach the editor behind the dialog";
}

// Numpad 1 and 7 (Blender): the front and top views, orthographic: control
// points that differ only in depth (z for the front view, y for the top)
// land on the same pixel, and world +x runs to the right.
TEST(Fixes, NumpadViews) {
  const fs::path dir = workdir("numpad");
  Editor ed(dir, {});
  settled_default_scene(ed);
  struct Case {
    const char* key;
    int depth_axis;
  };
  for (const Case c : {Case{"KP_1", 2}, Case{"KP_7", 1}}) {
    xdo(std::string("key ") + c.key);
    const json s = ed.wait_for([](const json& j) { return j.value("ortho", false); }, 10s, "an orthographic view");
    std::this_thread::sleep_for(300ms);
    const json t = ed.state();
    const auto P = vec(t["control"]["points"]), S = vec(t["control"]["screen"]);
    const int n = int(P.size() / 3);
    int pairs = 0;
    double worst = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        bool same = std::abs(P[3 * i + c.depth_axis] - P[3 * j + c.depth_axis]) > 1e-6;
        for (int a = 0; a < 3; ++a)
          if (a != c.depth_axis) same = same && std::abs(P[3 * i + a] - P[3 * j + a]) < 1e-9;
        if (!same) continue;
        ++pairs;
        worst = std::max(worst, std::hypot(S[3 * i] - S[3 * j], S[3 * i + 1] - S[3 * j + 1]));
      }
    ASSERT_GT(pairs, 3) << c.key;
    EXPECT_LT(worst, 0.5) << c.key << ": points one behind the other share a pixel";
    // +x to the right: the point of largest x is right of the one of smallest x
    int lo = 0, hi = 0;
    for (int i = 0; i < n; ++i) {
      if (P[3 * i] < P[3 * lo]) lo = i;
      if (P[3 * i] > P[3 * hi]) hi = i;
    }
    EXPECT_GT(S[3 * hi], S[3 * lo] + 50) << c.key;
    xdo("key KP_5");  // back to perspective for the next view
    ed.wait_for([](const json& j) { return !j.value("ortho", true); }, 10s, "perspective again");
  }
}

// Blender's G/R/S with an axis lock and a typed value, each one edit:
// G X 0.25 moves the selected point by exactly 0.25 along x; with every
// point selected, S X 2 doubles x about the centre; R Z 90 turns the
// points a quarter about z through the centre. Esc puts them back.
TEST(Fixes, ModalTransformsTyped) {
  const fs::path dir = workdir("modal");
  Editor ed(dir, {});
  const json s0 = settled_default_scene(ed);
  const auto P0 = vec(s0["control"]["points"]);
  const int n = int(P0.size() / 3);
  const int i = isolated_point(s0);
  const auto scr = vec(s0["control"]["screen"]);
  auto [cx, cy] = ed.screen(s0, scr[3 * i], scr[3 * i + 1]);
  move_to(cx, cy);
  xdo("click 1");
  ed.wait_for([&](const json& s) { return s["control"]["selected"] == json::array({i}); }, 10s, "selected");
  for (const char* k : {"g", "x", "0", "period", "2", "5", "Return"}) xdo(std::string("key ") + k);
  const json s1 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "G X 0.25");
  auto P = vec(s1["control"]["points"]);
  for (int v = 0; v < n; ++v)
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(P[3 * v + a], P0[3 * v + a] + (v == i && a == 0 ? 0.25 : 0.0));
  // every point: scale x by 2 about the centre, then rotate 90 degrees about z
  xdo("key ctrl+z");
  ed.wait_for([](const json& s) { return s.value("undo_steps", 1) == 0; }, 10s, "undo");
  move_to(cx + 300, cy);  // away from the panels, so the keys reach the viewport
  xdo("key a");
  ed.wait_for([&](const json& s) { return int(s["control"]["selected"].size()) == n; }, 10s, "all selected");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v = 0; v < n; ++v) c += Eigen::Vector3d(P0[3 * v], P0[3 * v + 1], P0[3 * v + 2]) / n;
  for (const char* k : {"s", "x", "2", "Return"}) xdo(std::string("key ") + k);
  const json s2 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "S X 2");
  P = vec(s2["control"]["points"]);
  double err = 0;
  for (int v = 0; v < n; ++v) {
    err = std::max(err, std::abs(P[3 * v] - (c.x() + 2 * (P0[3 * v] - c.x()))));
    err = std::max({err, std::abs(P[3 * v + 1] - P0[3 * v + 1]), std::abs(P[3 * v + 2] - P0[3 * v + 2])});
  }
  EXPECT_LT(err, 1e-12);
  // the panel's fields show the last scale, so Apply repeats it
  EXPECT_EQ(s2["fields"]["scale"], json::array({2.0, 1.0, 1.0}));
  const auto P1 = P;
  for (const char* k : {"r", "z", "9", "0", "Return"}) xdo(std::string("key ") + k);
  const json s3 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 2; }, 10s, "R Z 90");
  P = vec(s3["control"]["points"]);
  err = 0;
  for (int v = 0; v < n; ++v) {  // (x, y) - c -> (-(y - cy), x - cx): counter-clockwise about +z
    err = std::max(err, std::abs(P[3 * v] - (c.x() - (P1[3 * v + 1] - c.y()))));
    err = std::max(err, std::abs(P[3 * v + 1] - (c.y() + (P1[3 * v] - c.x()))));
    err = std::max(err, std::abs(P[3 * v + 2] - P1[3 * v + 2]));
  }
  EXPECT_LT(err, 1e-9);
  const auto rot = vec(s3["fields"]["rotate"]);
  EXPECT_NEAR(rot[0], 0.0, 1e-4);
  EXPECT_NEAR(rot[1], 0.0, 1e-4);
  EXPECT_NEAR(rot[2], 90.0, 1e-4) << "the rotate field shows the last rotation";
  // Esc cancels: G, move the mouse, Esc: the points stay where they were
  xdo("key g");
  move_to(cx + 360, cy + 40);
  xdo("key Escape");
  std::this_thread::sleep_for(500ms);
  const json s4 = ed.state();
  EXPECT_EQ(vec(s4["control"]["points"]), P);
  EXPECT_EQ(s4.value("undo_steps", 0), 2);
}

// A frame that would show what the screen shows already is neither drawn nor
// swapped: mouse moves over an empty corner of the viewport make the loop run
// its settling frames (0.3 s after each input), and at most a few of them are
// drawn (the frame log's `presented`; all of them were before). The window's
// pixels, read from the X server, are the same before and after.
TEST(Fixes, FramesThatChangeNothingAreNotDrawn) {
  const fs::path dir = workdir("unchanged");
  const fs::path log = dir / "frames.txt";
  Editor ed(dir, {"--frame-log", log.string()});
  const json s0 = settled_default_scene(ed);
  const std::vector<double> vp = vec(s0["viewport"]);
  const int x = int(vp[0]) + 30, y = int(vp[1]) + int(vp[3]) - 30;  // the bottom-left corner: background
  move_to(x, y);
  std::this_thread::sleep_for(5s);  // the loading message expires, the outside count has landed
  const std::vector<unsigned char> before = grab_screen(0, 0, 1240, 760);
  ASSERT_FALSE(before.empty());
  const int n0 = logged_frames(log);
  for (int k = 1; k <= 10; ++k) {
    xdo("mousemove " + std::to_string(x + 2 * (k % 3)) + " " + std::to_string(y - 2 * (k % 2)));
    std::this_thread::sleep_for(40ms);
  }
  move_to(x, y);
  std::this_thread::sleep_for(600ms);
  int frames = 0, presented = 0;
  for (const auto& col : logged_frame_columns(log, n0)) {
    ASSERT_GE(col.size(), 16u);
    ++frames;
    presented += col[15] == "1";
  }
  std::printf("%d frames after the mouse moves, %d of them drawn\n", frames, presented);
  EXPECT_GE(frames, 10) << "the moves are input: the loop runs its frames";
  EXPECT_LE(presented, 3);
  EXPECT_TRUE(grab_screen(0, 0, 1240, 760) == before) << "the screen changed";
}

// A rebind shorter than the progress bar's delay (0.2 s: harmonic on a 64^3
// grid, the default scene, about 0.05 s) draws no frame while it runs: the
// panels would only flash its bar, and each frame drawn takes the cores the
// bind runs on. The frames the loop
// runs meanwhile (the key's) are all left undrawn (`presented` 0 in the frame
// log); with the bar shown at once, one of them was drawn. A longer bind
// still shows its bar (Editor.Responsiveness, and the progress-label tests).
TEST(Fixes, AQuickRebindFlashesNoProgressBar) {
  const fs::path dir = workdir("quick");
  const fs::path log = dir / "frames.txt";
  Editor ed(dir, {"--method", "harmonic", "--grid", "64", "--frame-log", log.string()});
  wait_for_first_bind(ed);
  std::this_thread::sleep_for(2s);  // the outside count after the first bind, the settling frames
  int tested = 0;
  for (int k = 2; k <= 5; ++k) {
    const int n0 = logged_frames(log);
    const json s = rebind_with_ctrl_b(ed, k, 60s);
    std::this_thread::sleep_for(300ms);
    int during = 0, drawn = 0;
    for (const auto& col : logged_frame_columns(log, n0)) {
      ASSERT_GE(col.size(), 17u);
      if (col[3] != "1") continue;  // bind_running
      ++during;
      drawn += col[15] == "1";
    }
    const double seconds = s.value("bind_seconds", 1.0);
    std::printf("rebind %d: %.3f s, %d frames ran during it, %d drawn\n", k, seconds, during, drawn);
    if (seconds >= 0.18 || during == 0) continue;  // the bar was due (a loaded machine), or no frame ran
    ++tested;
    EXPECT_EQ(drawn, 0) << "rebind " << k;
  }
  if (tested == 0) GTEST_SKIP() << "no rebind was both under 0.18 s and long enough for a frame to run";
}

// A rebind of the same mesh and cage writes into the weight matrix of the
// binding it replaced two binds ago (the one just replaced is still drawn
// while the next bind runs), not into freshly faulted memory: Ctrl+B three
// times, and the third bind took a kept matrix.
TEST(Fixes, RebindReusesTheReplacedBindingsStorage) {
  const fs::path dir = workdir("reuse");
  Editor ed(dir, {"--method", "mvc"});
  const json s1 = wait_for_first_bind(ed);
  EXPECT_EQ(s1.value("weight_matrices_reused", -1), 0);
  for (int k = 2; k <= 3; ++k) rebind_with_ctrl_b(ed, k, 120s);
  const json s3 = ed.state();
  EXPECT_EQ(s3.value("binding_method", ""), "mvc");
  EXPECT_GE(s3.value("weight_matrices_reused", 0), 1);
}

// A bind that ends while the loop sleeps wakes it: the frame that takes the
// result comes within a frame or two of the bind's end, not at the loop's
// next progress redraw (four a second). Without the wake-up the wait would
// be spread over 0..250 ms, so four rebinds all under 100 ms would happen by
// chance 2.6% of the time.
TEST(Fixes, AFinishedBindWakesTheSleepingLoop) {
  const fs::path dir = workdir("wake");
  Editor ed(dir, {"--method", "harmonic", "--grid", "160"});
  wait_for_first_bind(ed);
  for (int k = 2; k <= 5; ++k) {
    const json s = rebind_with_ctrl_b(ed, k, 120s);
    const double bind = s.value("bind_seconds", 0.0), waited = s.value("bind_waited", 1.0);
    std::printf("rebind %d: %.3f s, taken %.1f ms after it ended\n", k, bind, waited * 1000.0);
    ASSERT_GT(bind, 0.3) << "the bind is too short for the loop to fall asleep during it";
    EXPECT_LT(waited, 0.1) << "rebind " << k;
  }
}

// A bind gets its share of the CPU while other work keeps both cores busy:
// with two spinning threads beside the editor (in its session, so in its
// scheduling group), a harmonic rebind takes at most 10 times what it took on
// the quiet machine. Fair shares make it 4 times at nice 5 against nice 0; a
// worker that runs only when nothing else wants a core (SCHED_IDLE) took 30
// times and more.
TEST(Fixes, ABindUnderLoadGetsItsShare) {
  const fs::path dir = workdir("load");
  Editor ed(dir, {"--method", "harmonic", "--grid", "128"});
  wait_for_first_bind(ed);
  auto rebind = [&](int k) { return rebind_with_ctrl_b(ed, k, 60s).value("bind_seconds", 0.0); };
  const double quiet = rebind(2);
  ASSERT_GT(quiet, 0.2) << "the bind is too short to time";
  std::atomic<bool> stop{false};
  std::vector<std::jthread> busy;
  for (int t = 0; t < 2; ++t)
    busy.emplace_back([&stop] {
      volatile double x = 1.0;
      while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
    });
  const double loaded = rebind(3);
  stop = true;
  busy.clear();
  std::printf("harmonic 128^3 rebind: %.3f s quiet, %.3f s beside two busy threads (%.1fx)\n", quiet, loaded,
              loaded / quiet);
  EXPECT_LT(loaded, 10.0 * quiet);
}

// The shortcuts window (F1) stays under the file browser and does not show
// through it: ImGui's display order (through the state file) puts the browser
// on top, and the screen's pixels over the browser's lists, read from the X
// server, are the same with the shortcuts open behind it as without them.
TEST(Fixes, ShortcutsStayUnderTheFileBrowser) {
  const fs::path dir = workdir("shortcuts");
  Editor ed(dir, {});
  settled_default_scene(ed);
  auto has = [](const json& s, const std::string& name) {
    for (const auto& w : s.value("windows", json::array()))
      if (w.get<std::string>() == name) return true;
    return false;
  };
  // the browser opened over what is on screen now: the pixels of its upper
  // part (its title, the folder and the lists; not the name field's caret)
  auto browser_pixels = [&](json* out) {
    xdo("mousemove 20 790");
    xdo("key ctrl+o");
    ed.wait_for([&](const json& s) { return has(s, "File browser"); }, 10s, "the file browser");
    std::this_thread::sleep_for(800ms);
    const json s = ed.state();
    *out = s;
    const auto r = s["window_rects"]["File browser"];
    auto [x, y] = ed.screen(s, r[0].get<double>(), r[1].get<double>());
    const int w = int(r[2].get<double>()), h = int(r[3].get<double>()) - 110;
    auto px = grab_screen(x, y, w, h);
    xdo("key Escape");
    ed.wait_for([&](const json& t) { return !has(t, "File browser"); }, 10s, "the browser closed");
    return px;
  };
  json without, with;
  const auto clean = browser_pixels(&without);
  ASSERT_FALSE(clean.empty()) << "the X display cannot be read";
  xdo("key F1");
  ed.wait_for([&](const json& s) { return has(s, "Shortcuts"); }, 10s, "the shortcuts window");
  const auto over = browser_pixels(&with);
  const auto windows = with.value("windows", json::array());
  ASSERT_FALSE(windows.empty());
  EXPECT_EQ(windows.back().get<std::string>(), "File browser") << "drawn above the browser: " << windows.dump();
  ASSERT_TRUE(has(with, "Shortcuts")) << windows.dump();
  ASSERT_EQ(with["window_rects"]["File browser"], without["window_rects"]["File browser"]);
  ASSERT_EQ(over.size(), clean.size());
  size_t differ = 0;
  for (size_t i = 0; i < over.size(); i += 3)
    differ += over[i] != clean[i] || over[i + 1] != clean[i + 1] || over[i + 2] != clean[i + 2];
  EXPECT_EQ(differ, 0u) << "pixels of the browser that change with the shortcuts window behind it, of "
                        << over.size() / 3;
  ed.wait_for([&](const json& s) { return has(s, "Shortcuts"); }, 10s, "the shortcuts window back");
}
