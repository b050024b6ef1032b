// Editor tests of several cages. The cage hierarchy: a session with a coarse cage above the
// fine one, driven with xdotool (Page Up / Page Down pick the level, drags
// move points, Ctrl+Z undoes), saved and exported; the headless replay of the
// saved session gives the exported vertices, and the saved poses are what the
// edits left (the fine cage's own edit undone, the first coarse edit kept).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/cage.hpp"
#include "core/io/mesh_io.hpp"
#include "core/io/npy.hpp"
#include "core/session.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

json wait_level(Editor& ed, const char* level) {
  return ed.wait_for([&](const json& s) { return s.contains("levels") && s["levels"]["active"] == level; }, 10s,
                     "the level switched");
}

// Clicks control point i of the active level and drags the gizmo's x arrow
// by px pixels; returns the state once the edit is on the history.
json click_and_drag(Editor& ed, const json& s0, int i, double px, int undo_after) {
  const auto scr = vec(s0["control"]["screen"]);
  auto [cx, cy] = ed.screen(s0, scr[3 * i], scr[3 * i + 1]);
  xdo("mousemove " + std::to_string(cx) + " " + std::to_string(cy));
  std::this_thread::sleep_for(250ms);
  xdo("click 1");
  const json s1 = ed.wait_for([&](const json& s) { return s["control"]["selected"] == json::array({i}); }, 10s,
                              "the clicked vertex selected");
  const auto c = vec(s1["gizmo"]["centre"]), tip = vec(s1["gizmo"]["tips"][0]);
  const double dx = tip[0] - c[0], dy = tip[1] - c[1], len = std::hypot(dx, dy);
  auto [gx, gy] = ed.screen(s1, c[0] + 0.7 * dx, c[1] + 0.7 * dy);
  drag(gx, gy, int(std::lround(gx + px * dx / len)), int(std::lround(gy + px * dy / len)));
  return ed.wait_for([&](const json& s) { return s.value("undo_steps", 0) == undo_after; }, 10s, "the edit");
}

// As click_and_drag, the drag along the x arrow towards (toward > 0) or away
// from (toward < 0) the centroid of the control's projected points.
json drag_radially(Editor& ed, const json& s0, int i, double px, double toward, int undo_after) {
  const auto scr = vec(s0["control"]["screen"]);
  const int n = int(scr.size() / 3);
  double mx = 0, my = 0;
  for (int k = 0; k < n; ++k) {
    mx += scr[3 * k] / n;
    my += scr[3 * k + 1] / n;
  }
  auto [cx, cy] = ed.screen(s0, scr[3 * i], scr[3 * i + 1]);
  xdo("mousemove " + std::to_string(cx) + " " + std::to_string(cy));
  std::this_thread::sleep_for(250ms);
  xdo("click 1");
  const json s1 = ed.wait_for([&](const json& s) { return s["control"]["selected"] == json::array({i}); }, 10s,
                              "the clicked vertex selected");
  const auto c = vec(s1["gizmo"]["centre"]), tip = vec(s1["gizmo"]["tips"][0]);
  double dx = tip[0] - c[0], dy = tip[1] - c[1];
  const double len = std::hypot(dx, dy);
  dx /= len;
  dy /= len;
  const double sign = ((mx - scr[3 * i]) * dx + (my - scr[3 * i + 1]) * dy) * toward >= 0 ? 1.0 : -1.0;
  auto [gx, gy] = ed.screen(s1, c[0] + 0.7 * dx * len, c[1] + 0.7 * dy * len);
  drag(gx, gy, int(std::lround(gx + sign * px * dx)), int(std::lround(gy + sign * px * dy)));
  return ed.wait_for([&](const json& s) { return s.value("undo_steps", 0) == undo_after; }, 10s, "the edit");
}

}  // namespace

TEST(Levels, DragBothLevelsUndoTwiceSaveReplay) {
  const fs::path dir = fs::temp_directory_path() / ("cagedeform_levels_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "config" / "cagedeform");
  std::ofstream(dir / "config" / "cagedeform" / "editor.json") << R"({"window_width": 1240, "window_height": 760})";
  // The default scene's mesh, a fine cage around it and a coarse one around that.
  const std::string mesh_path = std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj";
  const cd::Mesh mesh = cd::read_mesh(mesh_path);
  const cd::Control fine = cd::make_ellipsoid_cage(mesh.V, 10, 6, 0.05);
  const cd::Control coarse = cd::make_ellipsoid_cage(mesh.V, 6, 4, 0.45);
  cd::write_points_obj((dir / "fine.obj").string(), fine.points, &fine.faces);
  cd::write_points_obj((dir / "coarse.obj").string(), coarse.points, &coarse.faces);
  {
    cd::Session s;
    s.mesh_path = mesh_path;
    s.control_path = (dir / "fine.obj").string();
    cd::SessionCage pc;
    pc.path = (dir / "coarse.obj").string();
    s.levels.push_back({pc});
    cd::save_session((dir / "scene.json").string(), s);
  }
  std::vector<double> coarse_after_first;
  cd::MatrixX3d exported;
  {
    Editor ed(dir, {"scene.json"});
    json s0 = ed.wait_for([](const json& s) { return is_bound(s) && s.contains("levels") && s["levels"]["count"] == 2 &&
                                                     s["levels"]["parent_bound"].get<bool>(); },
                          120s, "the session bound on both levels");
    std::this_thread::sleep_for(300ms);
    s0 = ed.state();
    const auto fine_rest = vec(s0["levels"]["fine_points"]);

    xdo("key Prior");  // Page Up: the coarse level
    json s1 = wait_level(ed, "coarse");
    std::this_thread::sleep_for(200ms);
    s1 = ed.state();
    const int a = isolated_point(s1);
    ASSERT_GE(a, 0);
    json s2 = click_and_drag(ed, s1, a, 70, 1);
    // the fine cage follows the coarse one
    s2 = ed.wait_for([&](const json& s) { return vec(s["levels"]["fine_points"]) != fine_rest; }, 10s,
                     "the fine cage moved with the coarse one");
    std::this_thread::sleep_for(300ms);
    s2 = ed.state();
    coarse_after_first = vec(s2["levels"]["parent_points"]);
    const auto fine_after_first = vec(s2["levels"]["fine_points"]);

    xdo("key Next");  // Page Down: the fine level
    json s3 = wait_level(ed, "fine");
    std::this_thread::sleep_for(200ms);
    s3 = ed.state();
    const int b = isolated_point(s3);
    ASSERT_GE(b, 0);
    click_and_drag(ed, s3, b, 50, 2);

    xdo("key Prior");
    json s4 = wait_level(ed, "coarse");
    std::this_thread::sleep_for(200ms);
    s4 = ed.state();
    int c = isolated_point(s4);
    click_and_drag(ed, s4, c, -60, 3);

    xdo("key ctrl+z");
    ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 2; }, 10s, "the first undo");
    xdo("key ctrl+z");
    json s5 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "the second undo");
    s5 = ed.wait_for([&](const json& s) { return vec(s["levels"]["parent_points"]) == coarse_after_first; }, 10s,
                     "the coarse cage back at its first edit");
    // the fine cage: its own edit undone, the first coarse edit still applied
    s5 = ed.wait_for(
        [&](const json& s) {
          const auto f = vec(s["levels"]["fine_points"]);
          double d = 0;
          for (std::size_t k = 0; k < f.size(); ++k) d = std::max(d, std::abs(f[k] - fine_after_first[k]));
          return d < 1e-9;
        },
        10s, "the fine cage back where the first coarse edit put it");

    xdo("key ctrl+s");  // to scene.json
    ed.wait_for([](const json& s) { return !s["session"]["dirty"].get<bool>(); }, 10s, "the session saved");
    const fs::path out = dir / "default_mesh_deformed.obj";
    xdo("key ctrl+e");
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(200ms);
    xdo("key Return");
    for (int k = 0; k < 100 && !fs::exists(out); ++k) std::this_thread::sleep_for(100ms);
    ASSERT_TRUE(fs::exists(out));
    std::this_thread::sleep_for(300ms);
    exported = cd::read_mesh(out.string()).V;
  }
  // The saved session: the coarse pose of the first drag, the fine cage's own pose at rest.
  const cd::Session saved = cd::load_session((dir / "scene.json").string());
  ASSERT_EQ(saved.levels.size(), 1u);
  const cd::MatrixX3d& cp = saved.levels[0][0].posed_points;
  ASSERT_EQ(std::size_t(cp.size()), coarse_after_first.size());
  for (int r = 0; r < cp.rows(); ++r)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(cp(r, k), coarse_after_first[3 * r + k]);
  EXPECT_LT((saved.posed_points - fine.points).cwiseAbs().maxCoeff(), 1e-9);
  // The headless replay gives the exported vertices, and the mesh did move.
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " session " + (dir / "scene.json").string() + " -o " +
                          (dir / "replay.obj").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const cd::MatrixX3d replayed = cd::read_mesh((dir / "replay.obj").string()).V;
  ASSERT_EQ(replayed.rows(), exported.rows());
  EXPECT_LT((replayed - exported).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((replayed - mesh.V).cwiseAbs().maxCoeff(), 1e-3);
  fs::remove_all(dir);
}

// Rest-shape editing: Ctrl+R, a drag moves the rest shape (the mesh stays),
// the editor's exported weights equal those of the edited cage bound from a
// file by the command line, a fold is reported live, undo gives back the
// previous rest shape bound at once; posed on the edited rest and saved, the
// session replays the exported vertices.
TEST(Levels, EditRestShapeRebindsLiveAndUndoes) {
  const fs::path dir = fs::temp_directory_path() / ("cagedeform_rest_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "config" / "cagedeform");
  std::ofstream(dir / "config" / "cagedeform" / "editor.json") << R"({"window_width": 1240, "window_height": 760})";
  const std::string mesh_path = std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj";
  const cd::Mesh mesh = cd::read_mesh(mesh_path);
  const cd::Control fine = cd::make_ellipsoid_cage(mesh.V, 10, 6, 0.05);
  cd::write_points_obj((dir / "fine.obj").string(), fine.points, &fine.faces);
  {
    cd::Session s;
    s.mesh_path = mesh_path;
    s.control_path = (dir / "fine.obj").string();
    cd::save_session((dir / "scene.json").string(), s);
  }
  const auto settled = [](const json& s) {
    return is_bound(s) && s.contains("levels") && !s["levels"]["rest_checking"].get<bool>();
  };
  cd::MatrixX3d exported;
  {
    Editor ed(dir, {"scene.json"});
    json s0 = ed.wait_for(is_bound, 120s, "the session bound");
    std::this_thread::sleep_for(300ms);
    s0 = ed.state();
    const auto rest0 = vec(s0["control"]["rest"]);
    xdo("key ctrl+r");
    s0 = ed.wait_for([&](const json& s) { return s["levels"]["rest_mode"].get<bool>() && settled(s); }, 30s,
                     "rest editing on");
    EXPECT_EQ(s0["levels"]["rest_outside"], 0);
    const int i = isolated_point(s0);
    ASSERT_GE(i, 0);
    drag_radially(ed, s0, i, 60, -1.0, 1);  // outward
    json s1 = ed.wait_for(
        [&](const json& s) { return settled(s) && vec(s["control"]["rest"]) != rest0 && s.value("undo_steps", 0) == 1; },
        30s, "the rest shape moved and rebound");
    std::this_thread::sleep_for(300ms);
    s1 = ed.state();
    const auto rest1 = vec(s1["control"]["rest"]);
    EXPECT_EQ(vec(s1["control"]["points"]), rest1) << "the cage is at its (new) rest shape";
    // the mesh did not move: the rest shape changed, not the pose
    const auto d1 = vec(s1["deformed"]);
    double still = 0;
    for (int v = 0; v < mesh.V.rows(); ++v)
      for (int k = 0; k < 3; ++k) still = std::max(still, std::abs(d1[3 * v + k] - mesh.V(v, k)));
    EXPECT_LT(still, 1e-5);
    // the editor's weights are those of the edited cage bound from a file
    cd::MatrixX3d edited = Eigen::Map<const cd::MatrixX3d>(rest1.data(), Eigen::Index(rest1.size() / 3), 3);
    cd::write_points_obj((dir / "edited.obj").string(), edited, &fine.faces);
    xdo("key ctrl+shift+e");
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(200ms);
    xdo("key Return");
    const fs::path wpath = dir / "default_mesh_weights.npy";
    for (int k = 0; k < 100 && !fs::exists(wpath); ++k) std::this_thread::sleep_for(100ms);
    ASSERT_TRUE(fs::exists(wpath));
    std::this_thread::sleep_for(300ms);
    const std::string cli = std::string(CAGEDEFORM_BIN) + " deform --mesh " + mesh_path + " --cage " +
                            (dir / "edited.obj").string() + " --weights-out " + (dir / "cli_weights.npy").string();
    ASSERT_EQ(std::system(cli.c_str()), 0) << cli;
    const cd::MatrixXfR We = cd::read_npy(wpath.string()), Wc = cd::read_npy((dir / "cli_weights.npy").string());
    ASSERT_EQ(We.rows(), Wc.rows());
    ASSERT_EQ(We.cols(), Wc.cols());
    EXPECT_LT((We - Wc).cwiseAbs().maxCoeff(), 1e-6);

    // a drag far through the mesh leaves vertices outside: reported live
    s1 = ed.state();
    drag_radially(ed, s1, i, 300, 1.0, 2);  // inward, through the mesh
    json s2 = ed.wait_for([&](const json& s) { return settled(s) && s.value("undo_steps", 0) == 2; }, 30s,
                          "the second rest edit checked");
    EXPECT_GT(s2["levels"]["rest_outside"].get<int>() + int(s2["levels"]["rest_self_intersecting"].get<bool>()), 0);
    // undo: the previous rest shape, bound at once (its binding was kept)
    xdo("key ctrl+z");
    json s3 = ed.wait_for([&](const json& s) { return vec(s["control"]["rest"]) == rest1; }, 10s, "the undo");
    EXPECT_TRUE(s3["bound"].get<bool>() && !s3["bind_running"].get<bool>()) << "undo restores the binding, no rebind";
    s3 = ed.wait_for(settled, 30s, "the undo checked");
    EXPECT_EQ(s3["levels"]["rest_outside"], 0);

    // pose on the edited rest, save, export
    xdo("key ctrl+r");
    s3 = ed.wait_for([&](const json& s) { return !s["levels"]["rest_mode"].get<bool>(); }, 10s, "posing again");
    std::this_thread::sleep_for(300ms);
    s3 = ed.state();
    const int j = isolated_point(s3);
    click_and_drag(ed, s3, j, 50, 2);
    xdo("key ctrl+s");
    ed.wait_for([](const json& s) { return !s["session"]["dirty"].get<bool>(); }, 10s, "the session saved");
    const fs::path out = dir / "default_mesh_deformed.obj";
    xdo("key ctrl+e");
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(200ms);
    xdo("key Return");
    for (int k = 0; k < 100 && !fs::exists(out); ++k) std::this_thread::sleep_for(100ms);
    ASSERT_TRUE(fs::exists(out));
    std::this_thread::sleep_for(300ms);
    exported = cd::read_mesh(out.string()).V;
  }
  const cd::Session saved = cd::load_session((dir / "scene.json").string());
  EXPECT_TRUE(saved.rest_edited);
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " session " + (dir / "scene.json").string() + " -o " +
                          (dir / "replay.obj").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const cd::MatrixX3d replayed = cd::read_mesh((dir / "replay.obj").string()).V;
  ASSERT_EQ(replayed.rows(), exported.rows());
  EXPECT_LT((replayed - exported).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((replayed - mesh.V).cwiseAbs().maxCoeff(), 1e-3);
  fs::remove_all(dir);
}
