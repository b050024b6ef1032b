// Editor test of the mesh vertices outside the rest cage: a convex cage made
// a little short along x so the mesh's ends poke through. The editor's count
// equals the test's own (a point is inside a convex cage when it is behind
// every face's plane), its screenshot has orange points where the outside
// vertices project and none around the inside ones, and the status bar shows
// the count in orange; with a cage around the whole mesh there is no orange.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <thread>

#include "core/cage.hpp"
#include "core/io/mesh_io.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

// Rows of V outside the convex, outward-oriented cage (V, F): in front of
// some face's plane.
std::vector<int> outside_convex(const cd::Control& cage, const cd::MatrixX3d& V) {
  std::vector<int> out;
  for (int i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d p = V.row(i).transpose();
    for (int f = 0; f < cage.faces.rows(); ++f) {
      const Eigen::Vector3d a = cage.points.row(cage.faces(f, 0)).transpose();
      const Eigen::Vector3d b = cage.points.row(cage.faces(f, 1)).transpose();
      const Eigen::Vector3d c = cage.points.row(cage.faces(f, 2)).transpose();
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.dot(p - a) > 1e-9 * n.norm()) {
        out.push_back(i);
        break;
      }
    }
  }
  return out;
}

bool orange(const unsigned char* p) { return p[0] > 200 && p[1] > 60 && p[1] < 160 && p[2] < 70; }

struct Shot {
  std::vector<unsigned char> rgb;
  int w = 0, h = 0;
  json state;
  const unsigned char* at(int x, int y) const { return rgb.data() + (std::size_t(y) * w + x) * 3; }
};

Shot screenshot(const fs::path& dir, const std::string& cage, const std::string& name) {
  Shot s;
  const std::string png = (dir / name).string();
  Editor ed(dir, {std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj", cage, "--screenshot", png});
  EXPECT_EQ(ed.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
  int n = 0;
  unsigned char* px = stbi_load(png.c_str(), &s.w, &s.h, &n, 3);
  EXPECT_NE(px, nullptr);
  if (!px) return s;
  s.rgb.assign(px, px + std::size_t(s.w) * s.h * 3);
  stbi_image_free(px);
  s.state = ed.state();
  return s;
}

// Window pixel of each row of V in the state's view.
std::vector<Eigen::Vector2d> project(const json& s, const cd::MatrixX3d& V) {
  const auto M = vec(s["view_projection"]);  // column-major
  const auto vp = vec(s["viewport"]);
  std::vector<Eigen::Vector2d> q(V.rows());
  for (int i = 0; i < V.rows(); ++i) {
    double c[4];
    for (int r = 0; r < 4; ++r) c[r] = M[r] * V(i, 0) + M[4 + r] * V(i, 1) + M[8 + r] * V(i, 2) + M[12 + r];
    q[i] = {vp[0] + (c[0] / c[3] * 0.5 + 0.5) * vp[2], vp[1] + (0.5 - c[1] / c[3] * 0.5) * vp[3]};
  }
  return q;
}

bool orange_near(const Shot& s, const Eigen::Vector2d& p, int r) {
  const int x = int(std::lround(p.x())), y = int(std::lround(p.y()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u >= 0 && v >= 0 && u < s.w && v < s.h && orange(s.at(u, v))) return true;
    }
  return false;
}

// Orange pixels in the status bar (the window's last 28 rows).
int orange_in_status_bar(const Shot& s) {
  int n = 0;
  for (int y = s.h - 28; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) n += orange(s.at(x, y));
  return n;
}

}  // namespace

TEST(Outside, VerticesThroughTheCageDrawnAndCounted) {
  const fs::path dir = window_workdir("cagedeform_outside", "shot");
  const cd::Mesh mesh = cd::read_mesh(std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj");
  const cd::Control full = cd::make_ellipsoid_cage(mesh.V, 16, 9, 0.02);
  ASSERT_TRUE(outside_convex(full, mesh.V).empty());
  // shorten along x about the centre until a few vertices poke through
  const double cx = 0.5 * (mesh.V.col(0).minCoeff() + mesh.V.col(0).maxCoeff());
  cd::Control short_cage = full;
  std::vector<int> out;
  for (double f = 0.8; f > 0.3 && int(out.size()) < 20; f -= 0.004) {
    short_cage.points.col(0) = (full.points.col(0).array() - cx) * f + cx;
    out = outside_convex(short_cage, mesh.V);
  }
  ASSERT_GE(out.size(), 20u);
  ASSERT_LT(out.size(), std::size_t(mesh.V.rows() / 10));
  cd::write_points_obj((dir / "full.obj").string(), full.points, &full.faces);
  cd::write_points_obj((dir / "short.obj").string(), short_cage.points, &short_cage.faces);

  const Shot poke = screenshot(dir, (dir / "short.obj").string(), "short.png");
  ASSERT_FALSE(poke.rgb.empty());
  EXPECT_EQ(poke.state["outside"]["count"].get<int>(), int(out.size()));
  const auto q = project(poke.state, mesh.V);
  int near_out = 0;
  for (int v : out) near_out += orange_near(poke, q[v], 3);
  EXPECT_GT(near_out, int(0.3 * out.size())) << "orange points where the outside vertices are";
  // around inside vertices far (on screen) from every outside one: no orange
  std::vector<char> is_out(mesh.V.rows(), 0);
  for (int v : out) is_out[v] = 1;
  int far = 0, far_orange = 0;
  for (int v = 0; v < mesh.V.rows(); v += 7) {
    if (is_out[v]) continue;
    double d = 1e9;
    for (int o : out) d = std::min(d, (q[v] - q[o]).norm());
    if (d < 20) continue;
    ++far;
    far_orange += orange_near(poke, q[v], 2);
  }
  ASSERT_GT(far, 100);
  EXPECT_LT(far_orange, std::max(1, far / 100));
  EXPECT_GT(orange_in_status_bar(poke), 20) << "the count, in orange, in the status bar";

  const Shot whole = screenshot(dir, (dir / "full.obj").string(), "full.png");
  ASSERT_FALSE(whole.rgb.empty());
  EXPECT_EQ(whole.state["outside"]["count"].get<int>(), 0);
  const auto qw = project(whole.state, mesh.V);
  int any = 0;
  for (int v : out) any += orange_near(whole, qw[v], 3);
  EXPECT_EQ(any, 0);
  EXPECT_EQ(orange_in_status_bar(whole), 0);
  fs::remove_all(dir);
}
