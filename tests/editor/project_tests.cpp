// Editor tests of sessions, autosave/recovery, soft selection and keyframes:
// the real binary under Xvfb driven through xdotool (as editor_tests.cpp),
// checked against the files it writes and the command line's replay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/io/mesh_io.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

fs::path make_workdir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("cagedeform_project_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "config" / "cagedeform");
  // a window that fits the 1280x800 Xvfb screen, timeline included
  std::ofstream(d / "config" / "cagedeform" / "editor.json") << R"({"window_width": 1240, "window_height": 760})";
  return d;
}

// What `cagedeform ARGS` prints on stderr (the "error: " prefix removed).
std::string cli_error(const fs::path& dir, const std::string& args) {
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " " + args + " 2> " + (dir / "cli.txt").string();
  EXPECT_NE(std::system(cmd.c_str()), 0) << cmd;
  std::string s = slurp((dir / "cli.txt").string());
  if (s.rfind("error: ", 0) == 0) s = s.substr(7);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

double max_diff(const cd::MatrixX3d& a, const cd::MatrixX3d& b) {
  if (a.rows() != b.rows()) return 1e30;
  return (a - b).cwiseAbs().maxCoeff();
}


// Whether a window whose title matches the regex appears within 5 s (the
// title reaches the X server a frame or two after the state file says so).
bool window_titled(const std::string& regex) {
  const std::string cmd = std::string(XDOTOOL) + " search --name '" + regex + "' > /dev/null";
  for (int k = 0; k < 50; ++k) {
    if (std::system(cmd.c_str()) == 0) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

// `cagedeform session dir/default_mesh.json -o dir/replay.obj`: its vertices.
cd::MatrixX3d replay(const fs::path& dir) {
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " session " + (dir / "default_mesh.json").string() + " -o " +
                          (dir / "replay.obj").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return cd::read_mesh((dir / "replay.obj").string()).V;
}

// The editor's deformed vertices from a state snapshot (#V by 3).
cd::MatrixX3d from_state(const json& s) {
  const auto d = vec(s["deformed"]);
  return Eigen::Map<const cd::MatrixX3d>(d.data(), Eigen::Index(d.size() / 3), 3);
}

}  // namespace

// Ctrl+S after a drag saves a session whose headless replay gives the mesh
// the editor exports; the title loses its "*"; Ctrl+O reopens the pose.
TEST(Project, SaveReplayOpen) {
  const fs::path dir = make_workdir("save");
  json rest;
  cd::MatrixX3d exported_V;
  std::vector<double> moved;
  {
    Editor ed(dir, {});
    json s0 = settled_default_scene(ed);
    EXPECT_FALSE(s0["session"]["dirty"].get<bool>());
    const int i = isolated_point(s0);
    ASSERT_GE(i, 0);
    const json s2 = select_and_drag_x(ed, s0, i, 80, 1);
    moved = vec(s2["control"]["points"]);
    EXPECT_GT(moved[3 * i] - vec(s0["control"]["points"])[3 * i], 0.0);
    EXPECT_TRUE(s2["session"]["dirty"].get<bool>()) << "the drag is an unsaved change";
    EXPECT_TRUE(window_titled("\\*")) << "the title shows * for unsaved changes";

    xdo("key ctrl+s");  // untitled: the browser proposes default_mesh.json
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(200ms);
    xdo("key Return");
    const json s3 = ed.wait_for([](const json& s) { return !s["session"]["path"].get<std::string>().empty(); }, 10s,
                                "the session saved");
    EXPECT_FALSE(s3["session"]["dirty"].get<bool>());
    ASSERT_TRUE(fs::exists(dir / "default_mesh.json"));
    EXPECT_TRUE(window_titled("^default_mesh.json - cagedeform$")) << "the title names the session without *";

    exported_V = export_through_browser(ed, dir);
    ASSERT_GT(exported_V.rows(), 0);
  }
  // the command line replays the session to the same vertices
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " session " + (dir / "default_mesh.json").string() + " -o " +
                          (dir / "replay.obj").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const cd::MatrixX3d replay_V = cd::read_mesh((dir / "replay.obj").string()).V;
  EXPECT_LT(max_diff(replay_V, exported_V), 1e-5);

  // a fresh editor opens the session with Ctrl+O: the pose comes back
  Editor ed(dir, {});
  settled_default_scene(ed);
  xdo("key ctrl+o");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("type default_mesh.json");
  xdo("key Return");
  const json s4 = ed.wait_for(
      [&](const json& s) {
        return is_bound(s) && s["session"]["path"].get<std::string>().find("default_mesh.json") != std::string::npos &&
               vec(s["control"]["points"]) == moved;
      },
      30s, "the session reopened with its pose");
  EXPECT_FALSE(s4["session"]["dirty"].get<bool>());
  const auto def = vec(s4["deformed"]);
  double err = 0;
  for (int v = 0; v < exported_V.rows(); ++v)
    for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(exported_V(v, k) - def[3 * v + k]));
  EXPECT_LT(err, 1e-5);
  ed.kill_now();

  // `cagedeform S.json` opens the session too
  Editor ed2(dir, {"default_mesh.json"});
  ed2.wait_for([&](const json& s) { return is_bound(s) && vec(s["control"]["points"]) == moved; }, 30s,
               "the session opened from the command line");
}

// Quitting (Ctrl+Q) with unsaved changes keeps them in the recovery copy.
TEST(Project, QuitKeepsWork) {
  const fs::path dir = make_workdir("quit");
  Editor ed(dir, {});
  json s0 = settled_default_scene(ed);
  select_and_drag_x(ed, s0, isolated_point(s0), 60, 1);
  xdo("key ctrl+q");
  for (int k = 0; k < 100 && ed.alive(); ++k) std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(ed.alive());
  int copies = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "state" / "recovery", ec))
    copies += e.path().string().find(".recovery.json") != std::string::npos;
  EXPECT_EQ(copies, 1);
}

// An unsaved edit is autosaved after the interval; after a kill the next start
// offers it, and Enter (Restore) brings the edit back, still unsaved.
TEST(Project, Recovery) {
  const fs::path dir = make_workdir("recovery");
  std::vector<double> moved;
  {
    Editor ed(dir, {}, 1.0);
    json s0 = settled_default_scene(ed);
    EXPECT_TRUE(s0["session"]["recoveries"].empty());
    const json s2 = select_and_drag_x(ed, s0, isolated_point(s0), 60, 1);
    moved = vec(s2["control"]["points"]);
    const json s3 = ed.wait_for([](const json& s) { return !s["session"]["autosaved"].get<std::string>().empty(); },
                                10s, "an autosave");
    EXPECT_TRUE(fs::exists(s3["session"]["autosaved"].get<std::string>()));
    EXPECT_EQ(fs::path(s3["session"]["autosaved"].get<std::string>()).parent_path(), dir / "state" / "recovery");
    ed.kill_now();
  }
  Editor ed(dir, {}, 1.0);
  ed.wait_for([](const json& s) { return s.contains("session") && s["session"]["recoveries"].size() == 1; }, 60s,
              "the recovery copy offered");
  ed.wait_for(is_bound, 120s, "the default scene bound");
  std::this_thread::sleep_for(500ms);
  xdo("key Return");
  const json s4 = ed.wait_for([&](const json& s) { return is_bound(s) && vec(s["control"]["points"]) == moved; }, 30s,
                              "the edit restored");
  EXPECT_TRUE(s4["session"]["dirty"].get<bool>()) << "restored work is unsaved until saved";
  EXPECT_TRUE(s4["session"]["recoveries"].empty());
}

// A session file of a newer format: the in-app message is the sentence the
// command line prints, and the scene stays.
TEST(Project, BadSession) {
  const fs::path dir = make_workdir("badsession");
  {
    std::ofstream f(dir / "future.json");
    f << R"({"format": "cagedeform-session", "format_version": 99, "mesh": {"path": "m.obj"}})";
  }
  const std::string sentence = cli_error(dir, "session " + (dir / "future.json").string() + " -o " + (dir / "o.obj").string());
  ASSERT_FALSE(sentence.empty());
  Editor ed(dir, {});
  const json s0 = settled_default_scene(ed);
  xdo("key ctrl+o");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("type future.json");
  xdo("key Return");
  const json s1 = ed.wait_for([](const json& s) { return !s.value("error", std::string()).empty(); }, 20s,
                              "an error message");
  EXPECT_EQ(s1.value("error", std::string()), sentence);
  EXPECT_EQ(s1["mesh_path"], s0["mesh_path"]);
  EXPECT_TRUE(ed.alive());
}

// Soft selection (O): dragging one cage vertex moves a neighbour by a part of
// the displacement along the same axis, far points not at all; one undo step
// restores every point.
TEST(Project, SoftSelection) {
  const fs::path dir = make_workdir("soft");
  Editor ed(dir, {});
  json s0 = settled_default_scene(ed);
  const auto rest = vec(s0["control"]["points"]);
  const int i = isolated_point(s0);
  const auto scr = vec(s0["control"]["screen"]);
  auto [cx, cy] = ed.screen(s0, scr[3 * i], scr[3 * i + 1]);
  move_to(cx, cy);
  xdo("key o");
  const json so = ed.wait_for([](const json& s) { return s.value("soft_radius", 0.0) > 0.0; }, 10s, "soft selection on");
  const double radius = so["soft_radius"].get<double>();
  const json s2 = select_and_drag_x(ed, so, i, 80, 1);
  const auto moved = vec(s2["control"]["points"]);
  const double mx = moved[3 * i] - rest[3 * i];
  ASSERT_GT(mx, 0.0);
  int partial = 0;
  for (size_t p = 0; p < rest.size() / 3; ++p) {
    if (int(p) == i) continue;
    const double dx = moved[3 * p] - rest[3 * p];
    const double d = std::sqrt(std::pow(rest[3 * p] - rest[3 * i], 2) + std::pow(rest[3 * p + 1] - rest[3 * i + 1], 2) +
                               std::pow(rest[3 * p + 2] - rest[3 * i + 2], 2));
    EXPECT_NEAR(moved[3 * p + 1], rest[3 * p + 1], 1e-12);
    EXPECT_NEAR(moved[3 * p + 2], rest[3 * p + 2], 1e-12);
    if (d >= radius) EXPECT_EQ(dx, 0.0) << "point " << p << " is outside the radius";
    else if (dx > 0.0 && dx < mx) ++partial;
  }
  EXPECT_GT(partial, 0) << "a neighbour follows partially";
  xdo("key ctrl+z");
  const json s3 = ed.wait_for([](const json& s) { return s.value("redo_steps", 0) == 1; }, 10s, "undo");
  EXPECT_EQ(vec(s3["control"]["points"]), rest) << "one undo restores the whole soft edit";
}

// Keys at frames 1 and 11 (K), frame 6 poses the control halfway (linear);
// "Export sequence..." writes one OBJ per frame, frame 6 as the editor shows it.
TEST(Project, Keyframes) {
  const fs::path dir = make_workdir("keys");
  Editor ed(dir, {});
  json s0 = settled_default_scene(ed);
  const auto rest = vec(s0["control"]["points"]);
  const int i = isolated_point(s0);
  const auto scr = vec(s0["control"]["screen"]);
  auto [cx, cy] = ed.screen(s0, scr[3 * i], scr[3 * i + 1]);
  move_to(cx, cy);
  xdo("click 1");  // the viewport takes the focus
  ed.wait_for([&](const json& s) { return s["control"]["selected"] == json::array({i}); }, 10s, "selected");
  xdo("key k");
  ed.wait_for([](const json& s) { return s["timeline"]["keys"] == json::array({1}); }, 10s, "a key at frame 1");
  for (int k = 0; k < 10; ++k) xdo("key Right");
  ed.wait_for([](const json& s) { return s["timeline"]["frame"] == 11; }, 10s, "frame 11");
  const json s2 = select_and_drag_x(ed, ed.state(), i, 80, 2);  // the key is on the history too
  const auto moved = vec(s2["control"]["points"]);
  xdo("key k");
  ed.wait_for([](const json& s) { return s["timeline"]["keys"] == json::array({1, 11}); }, 10s, "keys at 1 and 11");
  for (int k = 0; k < 5; ++k) xdo("key Left");
  const json s3 = ed.wait_for([](const json& s) { return s["timeline"]["frame"] == 6; }, 10s, "frame 6");
  std::this_thread::sleep_for(300ms);
  const json s4 = ed.state();
  const auto half = vec(s4["control"]["points"]);
  for (size_t k = 0; k < rest.size(); ++k) EXPECT_NEAR(half[k], 0.5 * (rest[k] + moved[k]), 1e-9);

  const auto b = vec(s4["timeline"]["export_button"]);
  auto [bx, by] = ed.screen(s4, b[0], b[1]);
  move_to(bx, by);
  xdo("click 1");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("key Return");  // the proposed name default_mesh_####.obj, frames 1..48
  const fs::path f6 = dir / "default_mesh_0006.obj", f48 = dir / "default_mesh_0048.obj";
  for (int k = 0; k < 300 && !fs::exists(f48); ++k) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(fs::exists(f6));
  ASSERT_TRUE(fs::exists(f48));
  EXPECT_FALSE(fs::exists(dir / "default_mesh_0049.obj"));
  const cd::MatrixX3d V6 = cd::read_mesh(f6.string()).V;
  const auto def = vec(s4["deformed"]);
  ASSERT_EQ(size_t(V6.rows()) * 3, def.size());
  double err = 0;
  for (int v = 0; v < V6.rows(); ++v)
    for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(V6(v, k) - def[3 * v + k]));
  EXPECT_LT(err, 1e-5);

  // keys are undoable: Ctrl+Z takes the key at 11 back, Ctrl+Shift+Z sets it again
  move_to(cx, cy);  // the viewport has the keyboard
  xdo("key ctrl+z");
  ed.wait_for([](const json& s) { return s["timeline"]["keys"] == json::array({1}); }, 10s, "the key at 11 undone");
  xdo("key ctrl+shift+z");
  ed.wait_for([](const json& s) { return s["timeline"]["keys"] == json::array({1, 11}); }, 10s, "the key redone");
}

// "Make cage" builds an automatic cage on the worker thread, uses it as the
// cage and binds it; the document is then unsaved.
TEST(Project, AutoCage) {
  const fs::path dir = make_workdir("autocage");
  Editor ed(dir, {});
  json s0 = settled_default_scene(ed);
  const auto b = vec(s0["auto_cage"]["button"]);
  auto [bx, by] = ed.screen(s0, b[0], b[1]);
  move_to(bx, by);
  xdo("click 1");
  const json s1 = ed.wait_for(
      [](const json& s) {
        return is_bound(s) && s.value("control_source", std::string()).rfind("automatic cage", 0) == 0;
      },
      120s, "the automatic cage bound");
  const size_t n = s1["control"]["points"].size() / 3;
  EXPECT_GE(n, 8u);
  EXPECT_LE(n, 200u);
  EXPECT_FALSE(s1["auto_cage"]["running"].get<bool>());
  EXPECT_TRUE(s1["session"]["dirty"].get<bool>());
  EXPECT_EQ(s1.value("error", std::string()), "");
}

// Mode 5's "Volume (level set)": the toggle voxelises the surface on the
// worker; a drag on the surface advects it in sub-strokes while the editor
// keeps drawing frames; the surface keeps its volume; the mesh's strokes are
// untouched.
TEST(Project, VectorFieldLevelSet) {
  const fs::path dir = make_workdir("levelset");
  Editor ed(dir, {});
  settled_default_scene(ed);
  xdo("key 5");
  // the toggle's position is known once the mode's panel has been laid out
  const json s0 = ed.wait_for(
      [](const json& s) {
        return s["mode"] == "vfield" && s.contains("level_set") && vec(s["level_set"]["toggle"])[1] > 0;
      },
      10s, "vector-field mode and its panel");
  std::this_thread::sleep_for(300ms);
  const auto t = vec(ed.state()["level_set"]["toggle"]);
  auto [tx, ty] = ed.screen(s0, t[0], t[1]);
  move_to(tx, ty);
  xdo("click 1");
  const json s1 = ed.wait_for(
      [](const json& s) {
        return s["level_set"]["enabled"].get<bool>() && !s["level_set"]["running"].get<bool>() &&
               s["level_set"]["triangles"].get<int>() > 0;
      },
      120s, "the level set voxelised");
  EXPECT_GT(s1["level_set"]["voxels"].get<long long>(), 1000);
  const double v0 = s1["level_set"]["volume0"].get<double>();
  EXPECT_GT(v0, 0.0);
  const auto vp = vec(s1["viewport"]);
  auto [x0, y0] = ed.screen(s1, vp[0] + 0.5 * vp[2], vp[1] + 0.5 * vp[3]);
  drag(x0, y0, x0 + 40, y0 - 20);
  const json s2 = ed.wait_for(
      [](const json& s) {
        return s["level_set"]["steps"].get<int>() > 0 && !s["level_set"]["running"].get<bool>() &&
               s["level_set"]["pending_steps"].get<int>() == 0 && !s["vf"]["stroking"].get<bool>();
      },
      300s, "the stroke advected");
  EXPECT_TRUE(s2["vf"]["placed"].get<bool>());
  EXPECT_EQ(s2["vf"]["strokes"], 0) << "level-set strokes do not move the mesh";
  EXPECT_NEAR(s2["level_set"]["volume"].get<double>(), v0, 0.02 * v0);
  EXPECT_EQ(s2.value("error", std::string()), "");
}

// Opening another mesh over unsaved changes asks first; Cancel keeps the edit.
TEST(Project, AskBeforeReplacing) {
  const fs::path dir = make_workdir("replace");
  fs::copy_file(fs::path(CAGEDEFORM_SOURCE_DIR) / "assets" / "default_mesh.obj", dir / "other.obj");
  Editor ed(dir, {});
  json s0 = settled_default_scene(ed);
  const auto edited = vec(select_and_drag_x(ed, s0, isolated_point(s0), 60, 1)["control"]["points"]);
  xdo("key ctrl+o");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("type other.obj");
  xdo("key Return");
  ed.wait_for([](const json& s) { return s["session"]["replace_pending"].get<bool>(); }, 20s, "the question");
  std::this_thread::sleep_for(300ms);
  xdo("key Escape");
  const json s1 = ed.wait_for([](const json& s) { return !s["session"]["replace_pending"].get<bool>(); }, 10s,
                              "Cancel");
  std::this_thread::sleep_for(300ms);
  const json s2 = ed.state();
  EXPECT_EQ(s2["mesh_path"], s0["mesh_path"]);
  EXPECT_EQ(vec(s2["control"]["points"]), edited) << "the edit is kept";
  EXPECT_TRUE(s2["session"]["dirty"].get<bool>());
}

// Vector-field strokes go on top of the cage's deformation and into the
// session: pose the cage, press 5, drag on the surface; the headless replay of
// the saved session gives the exported vertices; undo/redo step the stroke;
// mode 2 shows the stroke on top, also after a re-pose; the session reopens in
// vector-field mode with the stroke applied.
TEST(Project, VectorFieldStrokesInSession) {
  const fs::path dir = make_workdir("vfield");
  cd::MatrixX3d exported_V;
  std::vector<double> cage_only;
  {
    Editor ed(dir, {});
    json s0 = settled_default_scene(ed);
    const int i = isolated_point(s0);
    ASSERT_GE(i, 0);
    select_and_drag_x(ed, s0, i, 80, 1);
    std::this_thread::sleep_for(300ms);
    cage_only = vec(ed.state()["deformed"]);
    EXPECT_GT(max_diff(Eigen::Map<const cd::MatrixX3d>(cage_only.data(), cage_only.size() / 3, 3),
                       Eigen::Map<const cd::MatrixX3d>(vec(s0["deformed"]).data(), cage_only.size() / 3, 3)),
              1e-3)
        << "the cage drag deforms the mesh";

    xdo("key 5");
    const json s1 = ed.wait_for(
        [](const json& s) { return s["mode"] == "vfield" && s["vf"]["on_deformation"].get<bool>(); }, 10s,
        "vector-field mode on the cage's deformation");
    EXPECT_EQ(vec(s1["deformed"]), cage_only) << "the mode starts from what the cage mode showed";

    // click the front-facing triangle nearest the middle of the mesh on screen, drag
    const auto M = vec(s1["view_projection"]);
    const auto vp = vec(s1["viewport"]);
    const cd::Mesh mesh = cd::read_mesh(s1["mesh_path"].get<std::string>());
    auto project = [&](const Eigen::Vector3d& p) {
      double c[4];
      for (int r = 0; r < 4; ++r) c[r] = M[r] * p.x() + M[4 + r] * p.y() + M[8 + r] * p.z() + M[12 + r];
      return Eigen::Vector2d(vp[0] + (c[0] / c[3] * 0.5 + 0.5) * vp[2], vp[1] + (0.5 - c[1] / c[3] * 0.5) * vp[3]);
    };
    auto point = [&](int v) { return Eigen::Vector3d(cage_only[3 * v], cage_only[3 * v + 1], cage_only[3 * v + 2]); };
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
    for (int v = 0; v < mesh.num_vertices(); ++v) mid += project(point(v)) / mesh.num_vertices();
    Eigen::Vector2d best(0, 0);
    double best_d = 1e30;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      Eigen::Vector2d q[3];
      for (int k = 0; k < 3; ++k) q[k] = project(point(mesh.F(f, k)));
      const double area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
      const Eigen::Vector2d c = (q[0] + q[1] + q[2]) / 3.0;
      if (area < -2.0 && (c - mid).norm() < best_d) best_d = (c - mid).norm(), best = c;
    }
    ASSERT_LT(best_d, 1e29);
    auto [x0, y0] = ed.screen(s1, best.x(), best.y());
    drag(x0, y0, x0 + 50, y0 - 25);
    const json s2 = ed.wait_for(
        [](const json& s) { return s["vf"]["strokes"] == 1 && s.value("undo_steps", 0) == 2 && !s["vf"]["stroking"].get<bool>(); },
        10s, "the stroke recorded");
    const auto stroked = vec(s2["deformed"]);
    double most = 0;
    int still = 0;
    for (size_t k = 0; k < stroked.size(); k += 3) {
      const double d = std::hypot(stroked[k] - cage_only[k], stroked[k + 1] - cage_only[k + 1], stroked[k + 2] - cage_only[k + 2]);
      most = std::max(most, d);
      still += d == 0.0;
    }
    EXPECT_GT(most, 1e-3) << "the stroke moves the surface";
    EXPECT_GT(still, int(stroked.size() / 3 / 4)) << "points beyond the tool's support stay on the cage's deformation";

    xdo("key ctrl+s");  // untitled: the browser proposes default_mesh.json
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(200ms);
    xdo("key Return");
    ed.wait_for([](const json& s) { return !s["session"]["path"].get<std::string>().empty(); }, 10s, "the session saved");
    exported_V = export_through_browser(ed, dir);
    ASSERT_GT(exported_V.rows(), 0);

    xdo("key ctrl+z");
    const json s3 = ed.wait_for([](const json& s) { return s["vf"]["strokes"] == 0; }, 10s, "the stroke undone");
    EXPECT_EQ(vec(s3["deformed"]), cage_only);
    xdo("key ctrl+shift+z");
    const json s4 = ed.wait_for([](const json& s) { return s["vf"]["strokes"] == 1; }, 10s, "the stroke redone");
    EXPECT_EQ(vec(s4["deformed"]), stroked);

    const json saved = json::parse(slurp((dir / "default_mesh.json").string()));
    EXPECT_EQ(saved["vector_field"]["strokes"].size(), 1u);
    EXPECT_EQ(saved["method"]["name"], "mvc");
    EXPECT_LT(max_diff(replay(dir), exported_V), 1e-5);

    // back to MVC, pose another cage point, back to 5: the stroke is applied
    // again on the new pose, as the session (saved again with Ctrl+S) replays it
    xdo("key 2");
    const json s5 = ed.wait_for(
        [](const json& s) { return s["mode"] == "mvc" && is_bound(s) && s["vf"]["layered"].get<bool>(); }, 10s,
        "MVC mode with the stroke on top");
    EXPECT_EQ(vec(s5["deformed"]), stroked) << "mode 2 shows the stroke on top of the cage's deformation";
    const auto scr = vec(s5["control"]["screen"]);
    int j = -1;
    double far = 0;
    for (int k = 0; k < int(scr.size() / 3); ++k) {
      const double d = std::hypot(scr[3 * k] - scr[3 * i], scr[3 * k + 1] - scr[3 * i + 1]);
      const bool inside = scr[3 * k] > vp[0] + 40 && scr[3 * k] < vp[0] + vp[2] - 40 && scr[3 * k + 1] > vp[1] + 40 &&
                          scr[3 * k + 1] < vp[1] + vp[3] - 40;
      if (inside && d > far) far = d, j = k;
    }
    ASSERT_GE(j, 0);
    select_and_drag_x(ed, s5, j, -60, 3);
    const json s5b = ed.wait_for([](const json& s) { return s["vf"]["layered"].get<bool>(); }, 10s,
                                 "the stroke back on top after the drag");
    xdo("key 5");
    const json s6 = ed.wait_for(
        [](const json& s) { return s["mode"] == "vfield" && s["vf"]["on_deformation"].get<bool>(); }, 10s,
        "vector-field mode again");
    EXPECT_GT(max_diff(Eigen::Map<const cd::MatrixX3d>(vec(s6["deformed"]).data(), stroked.size() / 3, 3),
                       Eigen::Map<const cd::MatrixX3d>(stroked.data(), stroked.size() / 3, 3)),
              1e-3)
        << "the new pose shows under the stroke";
    EXPECT_EQ(vec(s6["deformed"]), vec(s5b["deformed"])) << "mode 5 shows what mode 2 showed";
    xdo("key ctrl+s");
    ed.wait_for([](const json& s) { return !s["session"]["dirty"].get<bool>(); }, 10s, "the session saved again");
    std::this_thread::sleep_for(300ms);
    exported_V = from_state(ed.state());
    EXPECT_LT(max_diff(replay(dir), exported_V), 1e-5);
  }

  // opening the session: the cage binds, then vector-field mode shows the stroke
  Editor ed(dir, {"default_mesh.json"});
  const json s7 = ed.wait_for(
      [](const json& s) {
        return s["mode"] == "vfield" && s["vf"]["strokes"] == 1 && s["vf"]["on_deformation"].get<bool>();
      },
      60s, "the session reopened in vector-field mode");
  EXPECT_LT(max_diff(from_state(s7), exported_V), 1e-5);
  EXPECT_FALSE(s7["session"]["dirty"].get<bool>());
}
