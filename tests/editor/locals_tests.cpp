// Editor tests of local cages (core/cage_stack.hpp's multi-cage blend), driven
// with xdotool: a session's local cage is drawn in its own colour (read off a
// screenshot's pixels), picked in the Levels panel, its vertex dragged with
// the gizmo, undone and redone; saved and exported, the headless replay of
// the saved session gives the exported vertices. A local cage added through
// the panel's "Add local cage..." does the same.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/cage.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "core/session.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

const std::string kMesh = std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj";

// The default mesh's fine cage (fine.obj) and a local cage around the
// vertices of its last third along x (local.obj), written into dir.
struct Scene {
  cd::Mesh mesh;
  cd::Control fine, local;
};
Scene write_scene(const fs::path& dir) {
  Scene sc;
  sc.mesh = cd::read_mesh(kMesh);
  sc.fine = cd::make_ellipsoid_cage(sc.mesh.V, 10, 6, 0.05);
  const double x0 = sc.mesh.V.col(0).minCoeff(), x1 = sc.mesh.V.col(0).maxCoeff();
  std::vector<int> rows;
  for (int v = 0; v < sc.mesh.V.rows(); ++v)
    if (sc.mesh.V(v, 0) > x0 + 0.66 * (x1 - x0)) rows.push_back(v);
  const cd::MatrixX3d part = sc.mesh.V(rows, Eigen::all);
  sc.local = cd::make_ellipsoid_cage(part, 8, 5, 0.08);
  cd::write_points_obj((dir / "fine.obj").string(), sc.fine.points, &sc.fine.faces);
  cd::write_points_obj((dir / "local.obj").string(), sc.local.points, &sc.local.faces);
  const cd::Control coarse = cd::make_ellipsoid_cage(sc.mesh.V, 6, 4, 0.6);
  cd::write_points_obj((dir / "coarse.obj").string(), coarse.points, &coarse.faces);
  return sc;
}

void save_scene(const fs::path& dir, const std::string& name, bool with_local, bool with_coarse = false) {
  cd::Session s;
  if (with_coarse) {
    cd::SessionCage pc;
    pc.path = (dir / "coarse.obj").string();
    s.levels.push_back({pc});
  }
  s.mesh_path = kMesh;
  s.control_path = (dir / "fine.obj").string();
  if (with_local) {
    cd::SessionCage lc;
    lc.path = (dir / "local.obj").string();
    lc.method = "mvc";
    lc.falloff = 0.15;
    s.local_cages.push_back(lc);
  }
  cd::save_session((dir / name).string(), s);
}

bool locals_bound(const json& s, int count) {
  return is_bound(s) && s.contains("locals") && s["locals"]["count"] == count && s["locals"]["bound"].get<bool>();
}

// The fraction of points (#P by 3, world) whose projection in state s has a
// local-cage-coloured (magenta) pixel within 2 pixels in the screenshot png.
double magenta_near(const std::string& png, const json& s, const cd::MatrixX3d& P) {
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(png.c_str(), &w, &h, &n, 3);
  EXPECT_NE(px, nullptr);
  if (!px) return 0;
  const auto M = vec(s["view_projection"]);  // column-major
  const auto vp = vec(s["viewport"]);
  int hits = 0, seen = 0;
  for (int i = 0; i < P.rows(); ++i) {
    double c[4];
    for (int r = 0; r < 4; ++r) c[r] = M[r] * P(i, 0) + M[4 + r] * P(i, 1) + M[8 + r] * P(i, 2) + M[12 + r];
    const int x = int(std::lround(vp[0] + (c[0] / c[3] * 0.5 + 0.5) * vp[2]));
    const int y = int(std::lround(vp[1] + (0.5 - c[1] / c[3] * 0.5) * vp[3]));
    if (x < 3 || y < 3 || x >= w - 3 || y >= h - 3) continue;
    ++seen;
    bool hit = false;
    for (int dy = -2; dy <= 2 && !hit; ++dy)
      for (int dx = -2; dx <= 2 && !hit; ++dx) {
        const unsigned char* p = px + (std::size_t(y + dy) * w + (x + dx)) * 3;
        hit = p[0] > 150 && p[2] > 110 && p[1] < 0.6 * p[0] && p[2] > 1.4 * p[1];
      }
    hits += hit;
  }
  stbi_image_free(px);
  return seen ? double(hits) / seen : 0.0;
}

// `cagedeform session dir/session` gives the exported vertices (to 1e-6 of
// the diagonal diag), and they moved from the rest mesh V.
void expect_replayed(const fs::path& dir, const std::string& session, const cd::MatrixX3d& exported,
                     const cd::MatrixX3d& V, double diag) {
  const std::string cmd = std::string(CAGEDEFORM_BIN) + " session " + (dir / session).string() + " -o " +
                          (dir / "replay.obj").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const cd::MatrixX3d replayed = cd::read_mesh((dir / "replay.obj").string()).V;
  ASSERT_EQ(replayed.rows(), exported.rows());
  EXPECT_LT((replayed - exported).cwiseAbs().maxCoeff(), 1e-6 * diag);
  EXPECT_GT((replayed - V).cwiseAbs().maxCoeff(), 1e-3 * diag);
}

// Ctrl+S (to the session's file), then Ctrl+E: the exported vertices.
cd::MatrixX3d save_and_export(Editor& ed, const fs::path& dir) {
  xdo("key ctrl+s");
  ed.wait_for([](const json& s) { return !s["session"]["dirty"].get<bool>(); }, 10s, "the session saved");
  return export_through_browser(ed, dir);
}

// Clicks the selector's row r (0: the fine cage, 1 + i: local cage i) and
// waits until the editor edits that cage.
json pick_row(Editor& ed, const json& s, int r) {
  const auto row = vec(s["locals"]["rows"][r]);
  auto [x, y] = ed.screen(s, row[0], row[1]);
  move_to(x, y);
  xdo("click 1");
  ed.wait_for([&](const json& t) { return t["locals"]["active"] == r - 1; }, 10s, "the cage picked");
  std::this_thread::sleep_for(300ms);
  return ed.state();
}

}  // namespace

TEST(Locals, DrawnDraggedUndoneSavedReplayed) {
  const fs::path dir = window_workdir("cagedeform_locals", "drag");
  const Scene sc = write_scene(dir);
  save_scene(dir, "scene.json", true);
  save_scene(dir, "plain.json", false);
  const double diag = cd::bounding_box(sc.mesh.V).diagonal();

  // drawn in its own colour: magenta at the local cage's vertices, none there without it
  {
    Editor shot(dir, {"scene.json", "--screenshot", (dir / "with.png").string()});
    ASSERT_EQ(shot.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
    EXPECT_GT(magenta_near((dir / "with.png").string(), shot.state(), sc.local.points), 0.7);
  }
  {
    Editor shot(dir, {"plain.json", "--screenshot", (dir / "without.png").string()});
    ASSERT_EQ(shot.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
    EXPECT_LT(magenta_near((dir / "without.png").string(), shot.state(), sc.local.points), 0.05);
  }

  cd::MatrixX3d exported;
  std::vector<double> dragged;
  {
    Editor ed(dir, {"scene.json"});
    json s0 = ed.wait_for([](const json& s) { return locals_bound(s, 1); }, 180s, "the session's stack bound");
    std::this_thread::sleep_for(300ms);
    s0 = ed.state();
    const auto rest = vec(s0["locals"]["cages"][0]["points"]);
    EXPECT_EQ(rest.size(), std::size_t(sc.local.points.size()));
    json s1 = pick_row(ed, s0, 1);
    ASSERT_EQ(vec(s1["control"]["points"]), rest) << "the gizmo edits the local cage";
    const int i = isolated_point(s1);
    ASSERT_GE(i, 0);
    select_and_drag_x(ed, s1, i, 70, 1);
    json s2 = ed.wait_for([&](const json& s) { return vec(s["locals"]["cages"][0]["points"]) != rest &&
                                                      s.contains("deformed"); },
                          10s, "the local cage moved");
    std::this_thread::sleep_for(400ms);
    s2 = ed.state();
    dragged = vec(s2["locals"]["cages"][0]["points"]);
    const auto moved = vec(s2["deformed"]);
    double most = 0;
    for (int v = 0; v < sc.mesh.V.rows(); ++v)
      for (int k = 0; k < 3; ++k) most = std::max(most, std::abs(moved[3 * v + k] - sc.mesh.V(v, k)));
    EXPECT_GT(most, 1e-3 * diag) << "the mesh inside the local cage follows it";

    // undo: the cage and the mesh at rest; redo: both back
    xdo("key ctrl+z");
    ed.wait_for([&](const json& s) { return vec(s["locals"]["cages"][0]["points"]) == rest; }, 10s, "the undo");
    std::this_thread::sleep_for(400ms);
    const auto back = vec(ed.state()["deformed"]);
    double still = 0;
    for (int v = 0; v < sc.mesh.V.rows(); ++v)
      for (int k = 0; k < 3; ++k) still = std::max(still, std::abs(back[3 * v + k] - sc.mesh.V(v, k)));
    EXPECT_LT(still, 1e-6 * diag);
    xdo("key ctrl+shift+z");
    ed.wait_for([&](const json& s) { return vec(s["locals"]["cages"][0]["points"]) == dragged; }, 10s, "the redo");

    exported = save_and_export(ed, dir);
  }
  const cd::Session saved = cd::load_session((dir / "scene.json").string());
  ASSERT_EQ(saved.local_cages.size(), 1u);
  const cd::MatrixX3d& lp = saved.local_cages[0].posed_points;
  ASSERT_EQ(std::size_t(lp.size()), dragged.size());
  for (int r = 0; r < lp.rows(); ++r)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(lp(r, k), dragged[3 * r + k]);
  EXPECT_DOUBLE_EQ(saved.local_cages[0].falloff, 0.15);
  expect_replayed(dir, "scene.json", exported, sc.mesh.V, diag);
  fs::remove_all(dir);
}

TEST(Locals, AddedFromPanelDraggedReplayed) {
  const fs::path dir = window_workdir("cagedeform_locals", "add");
  const Scene sc = write_scene(dir);
  save_scene(dir, "scene.json", false);
  const double diag = cd::bounding_box(sc.mesh.V).diagonal();
  cd::MatrixX3d exported;
  {
    Editor ed(dir, {"scene.json"});
    json s0 = ed.wait_for(is_bound, 120s, "the session bound");
    std::this_thread::sleep_for(300ms);
    s0 = ed.state();
    ASSERT_EQ(s0["locals"]["count"], 0);
    const auto add = vec(s0["locals"]["add_button"]);
    auto [x, y] = ed.screen(s0, add[0], add[1]);
    move_to(x, y);
    xdo("click 1");
    ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
    std::this_thread::sleep_for(300ms);
    xdo("type local.obj");
    xdo("key Return");
    json s1 = ed.wait_for([](const json& s) { return locals_bound(s, 1) && s["locals"]["active"] == 0; }, 180s,
                          "the local cage added, edited and bound");
    std::this_thread::sleep_for(300ms);
    s1 = ed.state();
    EXPECT_EQ(vec(s1["control"]["rest"]).size(), std::size_t(sc.local.points.size()));
    const int i = isolated_point(s1);
    ASSERT_GE(i, 0);
    select_and_drag_x(ed, s1, i, -60, 1);
    std::this_thread::sleep_for(400ms);
    exported = save_and_export(ed, dir);
  }
  const cd::Session saved = cd::load_session((dir / "scene.json").string());
  ASSERT_EQ(saved.local_cages.size(), 1u);
  EXPECT_GT((saved.local_cages[0].posed_points - sc.local.points).cwiseAbs().maxCoeff(), 1e-4 * diag);
  expect_replayed(dir, "scene.json", exported, sc.mesh.V, diag);
  fs::remove_all(dir);
}

// Under a coarse cage: a coarse drag moves the local cage as drawn (by the
// coarse displacement of its rest points), a local drag adds to it; the
// saved own pose and the export agree with the headless replay.
TEST(Locals, UnderCoarseCageReplayed) {
  const fs::path dir = window_workdir("cagedeform_locals", "coarse");
  const Scene sc = write_scene(dir);
  save_scene(dir, "scene.json", true, true);
  const double diag = cd::bounding_box(sc.mesh.V).diagonal();
  cd::MatrixX3d exported;
  {
    Editor ed(dir, {"scene.json"});
    json s0 = ed.wait_for([](const json& s) { return locals_bound(s, 1) && s["levels"]["parent_bound"].get<bool>(); },
                          180s, "the session's stack and levels bound");
    std::this_thread::sleep_for(300ms);
    s0 = ed.state();
    const auto local_rest = vec(s0["locals"]["cages"][0]["points"]);
    xdo("key Prior");  // Page Up: the coarse level
    ed.wait_for([](const json& s) { return s["levels"]["active"] == "coarse"; }, 10s, "the coarse level");
    std::this_thread::sleep_for(300ms);
    json s1 = ed.state();
    const int a = isolated_point(s1);
    ASSERT_GE(a, 0);
    select_and_drag_x(ed, s1, a, 80, 1);
    json s2 = ed.wait_for([&](const json& s) { return vec(s["locals"]["cages"][0]["points"]) != local_rest; }, 10s,
                          "the local cage moved with the coarse one");
    std::this_thread::sleep_for(300ms);
    s2 = pick_row(ed, ed.state(), 1);
    const int b = isolated_point(s2);
    ASSERT_GE(b, 0);
    select_and_drag_x(ed, s2, b, 50, 2);
    std::this_thread::sleep_for(400ms);
    exported = save_and_export(ed, dir);
  }
  const cd::Session saved = cd::load_session((dir / "scene.json").string());
  ASSERT_EQ(saved.local_cages.size(), 1u);
  ASSERT_EQ(saved.levels.size(), 1u);
  // the local cage's own edit is one vertex's: the coarse part is not saved in it
  int moved = 0;
  for (int r = 0; r < sc.local.points.rows(); ++r)
    moved += (saved.local_cages[0].posed_points.row(r) - sc.local.points.row(r)).norm() > 1e-9;
  EXPECT_EQ(moved, 1);
  expect_replayed(dir, "scene.json", exported, sc.mesh.V, diag);
  fs::remove_all(dir);
}

// Vector-field strokes on top: a session with a posed local cage and a
// stroke opens in vector-field mode; the strokes start from the stack's
// deformation, so the export is the headless replay's.
TEST(Locals, StrokesOnTopOfTheStackReplayed) {
  const fs::path dir = window_workdir("cagedeform_locals", "strokes");
  const Scene sc = write_scene(dir);
  const double diag = cd::bounding_box(sc.mesh.V).diagonal();
  {
    cd::Session s;
    s.mesh_path = kMesh;
    s.control_path = (dir / "fine.obj").string();
    cd::SessionCage lc;
    lc.path = (dir / "local.obj").string();
    lc.falloff = 0.15;
    lc.posed_points = sc.local.points;
    lc.posed_points.col(1).array() += 0.08 * diag;  // the local cage lifted
    s.local_cages.push_back(lc);
    cd::VfStroke stroke;
    stroke.start.center = sc.mesh.V.row(0).transpose();
    stroke.start.r_inner = 0.05 * diag;
    stroke.start.r_outer = 0.2 * diag;
    stroke.steps.push_back(cd::VfStep::translate(Eigen::Vector3d(0.0, 0.0, 0.05 * diag)));
    s.strokes.push_back(stroke);
    cd::save_session((dir / "scene.json").string(), s);
  }
  cd::MatrixX3d exported;
  {
    Editor ed(dir, {"scene.json"});
    ed.wait_for([](const json& s) { return s["mode"] == "vfield" && s.contains("locals") &&
                                           s["locals"]["bound"].get<bool>(); },
                180s, "vector-field mode over the bound stack");
    std::this_thread::sleep_for(1000ms);
    exported = export_through_browser(ed, dir);
  }
  expect_replayed(dir, "scene.json", exported, sc.mesh.V, diag);
  fs::remove_all(dir);
}
