// Editor test of quad cages: the real binary under Xvfb draws a quad cage
// with its own edges (no diagonals, read off the screenshot's pixels), a
// vertex dragged with the gizmo moves, and File > Export posed cage
// (Ctrl+Alt+E) writes the posed points with the same `f` lines as the file.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/io/mesh_io.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {


struct QuadCage {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 4>> f;
};

// A box around [lo, hi] cut into `segments` along x, ring i turned by
// i * twist radians about the box's x axis (so the side quads are not
// planar and a triangle split of them would show its diagonals):
// (segments + 1) * 4 vertices, 4 * segments + 2 quads, each ordered
// counter-clockwise seen from outside.
QuadCage segmented_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int segments, double twist) {
  QuadCage c;
  auto id = [&](int i, int j, int k) { return i * 4 + j * 2 + k; };
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  for (int i = 0; i <= segments; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const double a = i * twist, y = (j ? hi.y() : lo.y()) - mid.y(), z = (k ? hi.z() : lo.z()) - mid.z();
        c.v.emplace_back(lo.x() + (hi.x() - lo.x()) * i / segments, mid.y() + std::cos(a) * y - std::sin(a) * z,
                         mid.z() + std::sin(a) * y + std::cos(a) * z);
      }
  std::vector<std::array<int, 4>> raw;
  raw.push_back({id(0, 0, 0), id(0, 1, 0), id(0, 1, 1), id(0, 0, 1)});
  raw.push_back({id(segments, 0, 0), id(segments, 1, 0), id(segments, 1, 1), id(segments, 0, 1)});
  for (int i = 0; i < segments; ++i) {
    raw.push_back({id(i, 0, 0), id(i + 1, 0, 0), id(i + 1, 0, 1), id(i, 0, 1)});
    raw.push_back({id(i, 1, 0), id(i + 1, 1, 0), id(i + 1, 1, 1), id(i, 1, 1)});
    raw.push_back({id(i, 0, 0), id(i + 1, 0, 0), id(i + 1, 1, 0), id(i, 1, 0)});
    raw.push_back({id(i, 0, 1), id(i + 1, 0, 1), id(i + 1, 1, 1), id(i, 1, 1)});
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (auto q : raw) {
    const Eigen::Vector3d n = (c.v[q[2]] - c.v[q[0]]).cross(c.v[q[3]] - c.v[q[1]]);
    const Eigen::Vector3d m = 0.25 * (c.v[q[0]] + c.v[q[1]] + c.v[q[2]] + c.v[q[3]]);
    if (n.dot(m - centre) < 0) std::swap(q[1], q[3]);
    c.f.push_back(q);
  }
  return c;
}

std::string write_cage(const fs::path& path, const QuadCage& c) {
  std::ofstream out(path);
  out.precision(17);
  for (const auto& p : c.v) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& q : c.f) out << "f " << q[0] + 1 << ' ' << q[1] + 1 << ' ' << q[2] + 1 << ' ' << q[3] + 1 << '\n';
  return path.string();
}

// The `f` lines of an OBJ, with single spaces.
std::vector<std::string> face_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream ss(line);
    std::string tok, joined;
    ss >> tok;
    if (tok != "f") continue;
    joined = "f";
    while (ss >> tok) joined += " " + tok;
    out.push_back(joined);
  }
  return out;
}

// The editor's cage line colour (0.55, 0.78, 1.0): light blue, blue well above red.
bool cage_coloured(const unsigned char* p) { return p[2] > 200 && p[1] > 150 && p[2] > p[0] + 60; }

QuadCage cage_around_default_mesh() {
  const cd::Mesh mesh = cd::read_mesh(std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj");
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff().transpose(), hi = mesh.V.colwise().maxCoeff().transpose();
  const Eigen::Vector3d pad = 0.15 * (hi - lo);
  return segmented_box(lo - pad, hi + pad, 3, 0.1);
}

}  // namespace

// The screenshot of a quad cage: pixels along each quad's outer edges are
// cage-coloured, pixels along both of its diagonals (away from every edge)
// are not.
TEST(Quads, DrawnWithoutDiagonals) {
  const fs::path dir = window_workdir("cagedeform_quads", "shot");
  const QuadCage cage = cage_around_default_mesh();
  const std::string cage_path = write_cage(dir / "quads.obj", cage);
  const std::string png = (dir / "shot.png").string();
  Editor ed(dir, {std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj", cage_path, "--screenshot", png});
  ASSERT_EQ(ed.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(png.c_str(), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr);
  const json s = ed.state();
  ASSERT_FALSE(s.is_null());
  const auto M = vec(s["view_projection"]);  // column-major
  const auto vp = vec(s["viewport"]);
  const auto pts = vec(s["control"]["points"]);
  ASSERT_EQ(pts.size(), cage.v.size() * 3);
  std::vector<Eigen::Vector2d> q(cage.v.size());
  for (size_t i = 0; i < cage.v.size(); ++i) {
    double c[4];
    for (int r = 0; r < 4; ++r)
      c[r] = M[r] * pts[3 * i] + M[4 + r] * pts[3 * i + 1] + M[8 + r] * pts[3 * i + 2] + M[12 + r];
    q[i] = {vp[0] + (c[0] / c[3] * 0.5 + 0.5) * vp[2], vp[1] + (0.5 - c[1] / c[3] * 0.5) * vp[3]};
  }
  auto inside = [&](const Eigen::Vector2d& p) { return p.x() > 3 && p.y() > 3 && p.x() < w - 4 && p.y() < h - 4; };
  // Any cage-coloured pixel within r pixels of p.
  auto near_cage_colour = [&](const Eigen::Vector2d& p, int r) {
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const int x = int(std::lround(p.x())) + dx, y = int(std::lround(p.y())) + dy;
        if (cage_coloured(px + (size_t(y) * w + x) * 3)) return true;
      }
    return false;
  };
  // Distance from p to the nearest projected cage edge.
  auto edge_distance = [&](const Eigen::Vector2d& p) {
    double d = 1e9;
    for (const auto& f : cage.f)
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d a = q[f[k]], b = q[f[(k + 1) % 4]];
        const double t = std::clamp((p - a).dot(b - a) / std::max(1e-9, (b - a).squaredNorm()), 0.0, 1.0);
        d = std::min(d, (a + t * (b - a) - p).norm());
      }
    return d;
  };
  int edge_samples = 0, edge_hits = 0, diag_samples = 0, diag_hits = 0;
  for (const auto& f : cage.f) {
    for (int k = 0; k < 4; ++k)
      for (double t = 0.2; t <= 0.81; t += 0.1) {
        const Eigen::Vector2d p = q[f[k]] + t * (q[f[(k + 1) % 4]] - q[f[k]]);
        if (!inside(p)) continue;
        ++edge_samples;
        edge_hits += near_cage_colour(p, 2);
      }
    for (int k = 0; k < 2; ++k)
      for (double t = 0.3; t <= 0.71; t += 0.05) {
        const Eigen::Vector2d p = q[f[k]] + t * (q[f[k + 2]] - q[f[k]]);
        if (!inside(p) || edge_distance(p) < 6) continue;
        ++diag_samples;
        diag_hits += near_cage_colour(p, 1);
      }
  }
  stbi_image_free(px);
  ASSERT_GT(edge_samples, 100);
  ASSERT_GT(diag_samples, 40);
  // Edges behind the mesh may be hidden; most are drawn.
  EXPECT_GT(double(edge_hits) / edge_samples, 0.6) << edge_hits << " of " << edge_samples;
  EXPECT_EQ(diag_hits, 0) << diag_hits << " of " << diag_samples << " diagonal samples are cage-coloured";
}

// Drag a vertex of the quad cage, export the posed cage: the OBJ holds the
// editor's posed points and the file's own `f` lines (quads stay quads).
TEST(Quads, ExportPosedCageKeepsTheFaces) {
  const fs::path dir = window_workdir("cagedeform_quads", "export");
  const QuadCage cage = cage_around_default_mesh();
  const std::string cage_path = write_cage(dir / "quads.obj", cage);
  Editor ed(dir, {std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj", cage_path});
  ed.wait_for(is_bound, 120s, "the quad cage bound");
  std::this_thread::sleep_for(300ms);
  const json s0 = ed.state();
  const int i = isolated_point(s0);
  ASSERT_GE(i, 0);
  const json s1 = click_control_point(ed, s0, i);
  drag_gizmo_arrow(ed, s1, 0, 80);
  const json s2 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "the drag landed");
  const auto posed = vec(s2["control"]["points"]);
  EXPECT_GT(std::abs(posed[3 * i] - cage.v[i].x()), 1e-3) << "the dragged vertex moved along x";

  xdo("key ctrl+alt+e");
  ed.wait_for([](const json& s) { return s.value("browser_open", false); }, 10s, "the export browser");
  std::this_thread::sleep_for(200ms);
  xdo("key Return");  // the proposed <mesh>_cage_posed.obj in the working folder
  const fs::path out = dir / "default_mesh_cage_posed.obj";
  for (int k = 0; k < 100 && !fs::exists(out); ++k) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(fs::exists(out)) << slurp((dir / "stderr.txt").string());
  EXPECT_EQ(face_lines(out.string()), face_lines(cage_path));
  const cd::Mesh exported = cd::read_mesh(out.string());
  ASSERT_EQ(size_t(exported.V.rows()) * 3, posed.size());
  double err = 0;
  for (int v = 0; v < exported.V.rows(); ++v)
    for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(exported.V(v, k) - posed[3 * v + k]));
  EXPECT_LT(err, 1e-9);
}

// Quad Green coordinates from the command line's --method: the editor selects
// the method, binds the twisted quad cage with it, and says nothing about
// splitting quads.
TEST(Quads, QgcBindsTheCageAsDrawn) {
  const fs::path dir = window_workdir("cagedeform_quads", "qgc");
  const std::string cage_path = write_cage(dir / "quads.obj", cage_around_default_mesh());
  const std::string png = (dir / "shot.png").string();
  Editor ed(dir, {std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj", cage_path, "--method", "qgc",
                  "--screenshot", png});
  ASSERT_EQ(ed.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
  const json s = ed.state();
  ASSERT_FALSE(s.is_null());
  EXPECT_EQ(s["mode"], "qgc");
  EXPECT_EQ(s["binding_method"], "qgc");
  EXPECT_TRUE(s["bound"].get<bool>());
  EXPECT_EQ(slurp((dir / "stderr.txt").string()).find("split along its diagonal"), std::string::npos);
}
