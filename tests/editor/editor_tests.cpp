// Editor tests: the real binary under Xvfb (the ctest command wraps this
// program in xvfb-run), driven through xdotool with real mouse and keyboard
// events. The editor's --state-file snapshots tell the test where things are
// on screen (the camera matrix, the projected control points, the gizmo's
// handles) and what the editor holds (posed points, deformed vertices).
#include <gtest/gtest.h>
#include <stb_image.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/cage.hpp"
#include "core/deformer.hpp"
#include "core/io/mesh_io.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

fs::path make_workdir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("cagedeform_editor_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "config");
  return d;
}

}  // namespace

// 1. The screenshot is not blank, and mesh pixels are where the mesh projects.
TEST(Editor, Screenshot) {
  const fs::path dir = make_workdir("screenshot");
  const std::string png = (dir / "shot.png").string();
  Editor ed(dir, {"--screenshot", png});
  ASSERT_EQ(ed.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(png.c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  ASSERT_EQ(w, 1280);
  ASSERT_EQ(h, 800);
  auto at = [&](int x, int y) { return px + (static_cast<size_t>(y) * w + x) * 3; };

  // not blank: many distinct colours and a real spread of brightness
  std::set<int> colours;
  double sum = 0, sum2 = 0;
  for (int y = 0; y < h; y += 2)
    for (int x = 0; x < w; x += 2) {
      const unsigned char* p = at(x, y);
      colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
      const double l = (p[0] + p[1] + p[2]) / 3.0;
      sum += l;
      sum2 += l * l;
    }
  const double count = (w / 2.0) * (h / 2.0);
  const double stddev = std::sqrt(sum2 / count - (sum / count) * (sum / count));
  EXPECT_GT(colours.size(), 500u);
  EXPECT_GT(stddev, 10.0);

  // where the mesh projects
  const json s = ed.state();
  ASSERT_FALSE(s.is_null());
  ASSERT_TRUE(s.value("bound", false)) << "the screenshot is taken after the bind";
  const auto M = vec(s["view_projection"]);  // column-major
  const auto vp = vec(s["viewport"]);
  const cd::Mesh mesh = cd::read_mesh(s["mesh_path"].get<std::string>());
  const auto P = vec(s["deformed"]);
  ASSERT_EQ(P.size(), size_t(mesh.num_vertices()) * 3);
  auto project = [&](const Eigen::Vector3d& p) {
    double c[4];
    for (int r = 0; r < 4; ++r) c[r] = M[0 * 4 + r] * p.x() + M[1 * 4 + r] * p.y() + M[2 * 4 + r] * p.z() + M[3 * 4 + r];
    return Eigen::Vector2d(vp[0] + (c[0] / c[3] * 0.5 + 0.5) * vp[2], vp[1] + (0.5 - c[1] / c[3] * 0.5) * vp[3]);
  };
  // the mesh is clay (warm); the background, the cage and the panels are not
  auto mesh_like = [&](int x, int y) {
    const unsigned char* p = at(x, y);
    return p[0] > 50 && p[0] > 1.12 * p[2];
  };
  int front = 0, hit = 0;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (int f = 0; f < mesh.num_faces(); ++f) {
    Eigen::Vector2d q[3];
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(f, k);
      const Eigen::Vector3d p(P[3 * v], P[3 * v + 1], P[3 * v + 2]);
      q[k] = project(p);
      lo = lo.cwiseMin(q[k]);
      hi = hi.cwiseMax(q[k]);
      c += p / 3.0;
    }
    // front-facing: counter-clockwise with y up, i.e. clockwise in window pixels
    const double area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
    if (area > -2.0) continue;  // back-facing or tiny on screen
    const Eigen::Vector2d pc = project(c);
    ++front;
    hit += mesh_like(int(pc.x()), int(pc.y()));
  }
  ASSERT_GT(front, 100);
  EXPECT_GT(double(hit) / front, 0.9) << hit << " of " << front << " front-facing triangle centres are mesh-coloured";
  // and nothing mesh-coloured outside the mesh's projection
  int outside = 0, tested = 0;
  for (int y = int(vp[1]); y < int(vp[1] + vp[3]); y += 3)
    for (int x = int(vp[0]); x < int(vp[0] + vp[2]); x += 3) {
      if (x >= lo.x() - 3 && x <= hi.x() + 3 && y >= lo.y() - 3 && y <= hi.y() + 3) continue;
      ++tested;
      outside += mesh_like(x, y);
    }
  ASSERT_GT(tested, 1000);
  EXPECT_LT(double(outside) / tested, 0.002);
  stbi_image_free(px);
}

// 2. Click a cage vertex, drag the gizmo's x arrow by 100 px, the mesh moves
// along +x; undo restores the rest shape exactly; redo moves it again;
// Ctrl+E exports an OBJ whose vertices are the editor's.
TEST(Editor, EndToEnd) {
  const fs::path dir = make_workdir("e2e");
  Editor ed(dir, {});
  json s0 = ed.wait_for(is_bound, 120s, "the default scene bound");
  ASSERT_TRUE(is_bound(s0));
  std::this_thread::sleep_for(500ms);
  s0 = ed.state();
  const auto rest_points = vec(s0["control"]["points"]);
  const auto rest_deformed = vec(s0["deformed"]);

  // click the most isolated cage vertex at its projected position
  const int i = isolated_point(s0);
  ASSERT_GE(i, 0);
  const auto scr = vec(s0["control"]["screen"]);
  auto [cx, cy] = ed.screen(s0, scr[3 * i], scr[3 * i + 1]);
  xdo("mousemove " + std::to_string(cx) + " " + std::to_string(cy));
  std::this_thread::sleep_for(300ms);
  xdo("click 1");
  json s1 = ed.wait_for([&](const json& s) { return s["control"]["selected"] == json::array({i}); }, 10s,
                        "the clicked vertex selected");
  ASSERT_EQ(s1["control"]["selected"], json::array({i}));

  // drag the x arrow 100 px along its screen direction
  const auto c = vec(s1["gizmo"]["centre"]);
  const auto tip = vec(s1["gizmo"]["tips"][0]);
  const double dx = tip[0] - c[0], dy = tip[1] - c[1], len = std::hypot(dx, dy);
  ASSERT_GT(len, 30.0);
  const double ux = dx / len, uy = dy / len;
  auto [gx, gy] = ed.screen(s1, c[0] + 0.7 * dx, c[1] + 0.7 * dy);
  drag(gx, gy, int(std::lround(gx + 100 * ux)), int(std::lround(gy + 100 * uy)));
  json s2 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "one edit on the history");
  const auto moved = vec(s2["control"]["points"]);
  const double mx = moved[3 * i] - rest_points[3 * i];
  EXPECT_GT(mx, 0.0) << "the vertex moves along +x";
  EXPECT_EQ(moved[3 * i + 1], rest_points[3 * i + 1]);
  EXPECT_EQ(moved[3 * i + 2], rest_points[3 * i + 2]);
  for (size_t k = 0; k < moved.size(); ++k)
    if (k / 3 != size_t(i)) {
      EXPECT_EQ(moved[k], rest_points[k]) << "only the selected vertex moves";
    }
  // it moved by what 100 px along the arrow means on screen
  const auto scr2 = vec(s2["control"]["screen"]);
  EXPECT_NEAR(std::hypot(scr2[3 * i] - scr[3 * i], scr2[3 * i + 1] - scr[3 * i + 1]), 100.0, 6.0);
  // the mesh followed: along +x only
  const auto def = vec(s2["deformed"]);
  double sum_dx = 0, max_dx = 0, max_off = 0;
  for (size_t v = 0; v < def.size() / 3; ++v) {
    sum_dx += def[3 * v] - rest_deformed[3 * v];
    max_dx = std::max(max_dx, def[3 * v] - rest_deformed[3 * v]);
    max_off = std::max({max_off, std::abs(def[3 * v + 1] - rest_deformed[3 * v + 1]),
                        std::abs(def[3 * v + 2] - rest_deformed[3 * v + 2])});
  }
  EXPECT_GT(sum_dx, 0.0);
  EXPECT_GT(max_dx, 0.05 * mx);
  EXPECT_LT(max_off, 1e-4 * std::max(mx, 1.0));

  // undo: exactly the rest shape
  xdo("key ctrl+z");
  json s3 = ed.wait_for([](const json& s) { return s.value("redo_steps", 0) == 1; }, 10s, "undo");
  EXPECT_EQ(vec(s3["control"]["points"]), rest_points);
  EXPECT_EQ(vec(s3["deformed"]), rest_deformed);
  // redo: moved again, the same way
  xdo("key ctrl+shift+z");
  json s4 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "redo");
  EXPECT_EQ(vec(s4["control"]["points"]), moved);
  EXPECT_EQ(vec(s4["deformed"]), def);

  // export through the shortcut: the browser proposes a name, Enter saves
  xdo("key ctrl+e");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the export browser");
  std::this_thread::sleep_for(200ms);
  xdo("key Return");
  const fs::path out = dir / "default_mesh_deformed.obj";
  for (int k = 0; k < 100 && !fs::exists(out); ++k) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(fs::exists(out)) << "Ctrl+E, Enter writes " << out;
  const cd::Mesh exported = cd::read_mesh(out.string());
  ASSERT_EQ(size_t(exported.num_vertices()) * 3, def.size());
  double err = 0;
  for (int v = 0; v < exported.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(exported.V(v, k) - def[3 * v + k]));
  EXPECT_LT(err, 1e-5);
  EXPECT_TRUE(ed.alive());
}

// 3. While a slow bind runs, the editor keeps drawing and answering the
// camera: every frame logged during the bind takes under 50 ms.
TEST(Editor, Responsiveness) {
  const fs::path dir = make_workdir("responsive");
  std::vector<std::string> args;
  std::string what;
  if (cd::find_deformer("harmonic")) {
    args = {"--method", "harmonic", "--grid", "128"};
    what = "harmonic bind on a 128^3 grid";
  } else {
    // the slowest bind available: MVC of a dense sphere against a fine box cage
    const int rings = 300, segs = 600;
    cd::MatrixX3d V((rings - 1) * segs + 2, 3);
    std::vector<Eigen::Vector3i> tris;
    V.row(0) << 0, 1, 0;
    for (int r = 1; r < rings; ++r)
      for (int s = 0; s < segs; ++s) {
        const double th = M_PI * r / rings, ph = 2 * M_PI * s / segs;
        V.row(1 + (r - 1) * segs + s) << std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph);
      }
    const int last = int(V.rows()) - 1;
    V.row(last) << 0, -1, 0;
    auto id = [&](int r, int s) { return 1 + (r - 1) * segs + (s % segs); };
    for (int s = 0; s < segs; ++s) tris.emplace_back(0, id(1, s + 1), id(1, s));
    for (int r = 1; r < rings - 1; ++r)
      for (int s = 0; s < segs; ++s) {
        tris.emplace_back(id(r, s), id(r, s + 1), id(r + 1, s + 1));
        tris.emplace_back(id(r, s), id(r + 1, s + 1), id(r + 1, s));
      }
    for (int s = 0; s < segs; ++s) tris.emplace_back(id(rings - 1, s), id(rings - 1, s + 1), last);
    cd::MatrixX3i F(tris.size(), 3);
    for (size_t t = 0; t < tris.size(); ++t) F.row(t) = tris[t].transpose();
    cd::write_points_obj((dir / "sphere.obj").string(), V, &F);
    const cd::Control cage = cd::make_box_cage(Eigen::Vector3d::Constant(-1.2), Eigen::Vector3d::Constant(1.2), 10);
    cd::write_points_obj((dir / "box.obj").string(), cage.points, &cage.faces);
    args = {(dir / "sphere.obj").string(), (dir / "box.obj").string(), "--method", "mvc"};
    what = "MVC bind of 180k vertices to a 600-vertex cage";
  }
  const std::string log = (dir / "frames.txt").string();
  args.push_back("--frame-log");
  args.push_back(log);
  Editor ed(dir, args);
  json s = ed.wait_for([](const json& j) { return j.value("bind_running", false); }, 120s, "the bind started");
  ASSERT_TRUE(s.value("bind_running", false));
  // orbit the camera with the middle button while the bind runs
  const auto vp = vec(s["viewport"]);
  auto [x0, y0] = ed.screen(s, vp[0] + vp[2] / 2, vp[1] + vp[3] / 2);
  xdo("mousemove " + std::to_string(x0) + " " + std::to_string(y0));
  xdo("mousedown 2");
  for (int k = 0; k < 20; ++k) {
    xdo("mousemove " + std::to_string(x0 + 8 * k) + " " + std::to_string(y0));
    std::this_thread::sleep_for(50ms);
  }
  xdo("mouseup 2");
  ed.wait_for(is_bound, 600s, what.c_str());
  // frames logged while the bind ran
  std::ifstream in(log);
  std::string line;
  int during = 0;
  double worst = 0;
  long worst_frame = -1;
  // The frame that launches the bind is the one that installs the freshly
  // loaded scene (GPU upload, first use of the shaders, which llvmpipe
  // compiles then); interval k covers frame k-1's work. So a frame counts
  // once the bind has already been running for the two frames before it.
  int bind_run = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    long frame;
    double interval, work;
    int binding, loading;
    int retiring = 0;
    double wait = 0;  // the time the loop slept waiting for events (nothing to draw): not the frame's
    ls >> frame >> interval >> work >> binding >> loading >> retiring >> wait;
    interval -= wait;
    bind_run = binding && !loading ? bind_run + 1 : 0;
    if (bind_run > 2) {
      ++during;
      if (interval > worst) {
        worst = interval;
        worst_frame = frame;
      }
    }
  }
  RecordProperty("worst_frame_ms", std::to_string(worst));
  std::printf("%s: %d frames during the bind, worst %.1f ms (frame %ld)\n", what.c_str(), during, worst, worst_frame);
  EXPECT_GT(during, 20) << "the viewport kept rendering during the bind";
  EXPECT_LT(worst, 50.0) << "frame " << worst_frame;
}

// Escape closes an open menu, as in Blender: click File, and the menu's
// window is drawn (the state file's windows); Escape, and it is gone, with
// nothing else changed (the selection and the pose stay).
TEST(Editor, EscapeClosesTheMenu) {
  const fs::path dir = make_workdir("escape_menu");
  Editor ed(dir, {});
  const json s0 = settled_default_scene(ed);
  auto menu_open = [](const json& s) {
    for (const auto& w : s["windows"])
      if (w.get<std::string>().rfind("##Menu_", 0) == 0) return true;
    return false;
  };
  ASSERT_FALSE(menu_open(s0));
  move_to(23, 11);  // "File" in the menu bar (the window is at the screen's corner)
  xdo("click 1");
  ed.wait_for(menu_open, 5s, "the File menu open");
  xdo("key Escape");
  const json s1 = ed.wait_for([&](const json& s) { return !menu_open(s); }, 5s, "the File menu closed by Escape");
  EXPECT_EQ(s1["control"]["points"], s0["control"]["points"]);
  EXPECT_EQ(s1["control"]["selected"], s0["control"]["selected"]);
}

// Bad input: the in-app message is the sentence the command line prints; the
// editor stays alive and keeps the user's edit.
TEST(Editor, BadFile) {
  const fs::path dir = make_workdir("badfile");
  {
    std::ofstream bad(dir / "broken.obj");
    bad << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  }
  // what the command line says about it
  const std::string cli = std::string(CAGEDEFORM_BIN) + " deform --mesh " + (dir / "broken.obj").string() +
                          " --cage " + CAGEDEFORM_SOURCE_DIR + "/assets/default_cage.obj --pose " +
                          CAGEDEFORM_SOURCE_DIR + "/assets/default_cage.obj --method mvc -o " +
                          (dir / "out.obj").string() + " 2> " + (dir / "cli.txt").string();
  EXPECT_NE(std::system(cli.c_str()), 0);
  std::string sentence = slurp((dir / "cli.txt").string());
  ASSERT_EQ(sentence.rfind("error: ", 0), 0u) << sentence;
  sentence = sentence.substr(7);
  while (!sentence.empty() && (sentence.back() == '\n' || sentence.back() == '\r')) sentence.pop_back();

  Editor ed(dir, {});
  json s0 = ed.wait_for(is_bound, 120s, "the default scene bound");
  // an edit: select all (A), drag the x arrow
  const auto vp = vec(s0["viewport"]);
  auto [mx, my] = ed.screen(s0, vp[0] + vp[2] - 30, vp[1] + 30);
  xdo("mousemove " + std::to_string(mx) + " " + std::to_string(my));
  std::this_thread::sleep_for(300ms);
  xdo("key a");
  json s1 = ed.wait_for([](const json& s) { return s.contains("gizmo"); }, 10s, "all selected");
  const auto c = vec(s1["gizmo"]["centre"]), tip = vec(s1["gizmo"]["tips"][0]);
  auto [gx, gy] = ed.screen(s1, c[0] + 0.7 * (tip[0] - c[0]), c[1] + 0.7 * (tip[1] - c[1]));
  drag(gx, gy, gx + 60, gy);
  json s2 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "the edit");
  const auto edited = vec(s2["control"]["points"]);

  // open the broken file through the browser: Ctrl+O, type its name, Enter
  xdo("key ctrl+o");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the file browser");
  std::this_thread::sleep_for(200ms);
  xdo("type broken.obj");
  xdo("key Return");
  json s3 = ed.wait_for([](const json& s) { return !s.value("error", std::string()).empty(); }, 20s,
                        "an error message");
  EXPECT_EQ(s3.value("error", std::string()), sentence);
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(ed.alive());
  const json s4 = ed.state();
  EXPECT_EQ(vec(s4["control"]["points"]), edited) << "the edit is kept";
  EXPECT_EQ(s4["mesh_path"], s0["mesh_path"]) << "the scene is kept";
}
