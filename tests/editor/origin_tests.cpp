// Editor test of the render-local origin: the default scene moved to
// (2e4, -1.5e4, 3e4) (mesh and cage alike, as millimetres far from a
// machine's origin) is drawn, picked, dragged and exported as the same scene
// at the origin. Float spacing at |x| ~ 3e4 is ~2e-3, about a pixel of this
// view: drawn in world float, the mesh would be quantised (jagged outline,
// shading noise from the quantised normals). Run against the binary before
// the render origin (editor2 at 004dc61), this test fails three ways: 6.8% of
// the pixels differ, the 3D cursor (a ray cast on the drawn mesh) lands
// 2.8e-4 off, the far mesh's positions are 9.8e-4 off. The cage-vertex click
// and the gizmo drag matched there too: they project control points in
// double.
#include <gtest/gtest.h>
#include <stb_image.h>
#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "core/io/mesh_io.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

const Eigen::RowVector3d kOffset(2e4, -1.5e4, 3e4);

// Copies the OBJ at src to dst with every "v x y z" line moved by t (printed
// with 17 digits, so the file holds the translated doubles); other lines as
// they are.
std::string translated_obj(const std::string& src, const fs::path& dst, const Eigen::RowVector3d& t) {
  std::ifstream in(src);
  std::ofstream out(dst);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream ss(line.substr(2));
      double x, y, z;
      ss >> x >> y >> z;
      char buf[128];
      std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g", x + t[0], y + t[1], z + t[2]);
      out << buf << "\n";
    } else {
      out << line << "\n";
    }
  }
  return dst.string();
}

struct SceneFiles {
  std::string mesh, cage;
};
SceneFiles scene_at(const fs::path& dir, const Eigen::RowVector3d& t) {
  const std::string assets = std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/";
  return {translated_obj(assets + "default_mesh.obj", dir / "default_mesh.obj", t),
          translated_obj(assets + "default_cage.obj", dir / "default_cage.obj", t)};
}

struct Image {
  int w = 0, h = 0;
  std::vector<unsigned char> rgb;
};
Image screenshot(const fs::path& dir, const SceneFiles& f) {
  const std::string png = (dir / "shot.png").string();
  Editor ed(dir, {f.mesh, f.cage, "--screenshot", png});
  EXPECT_EQ(ed.wait_exit(120s), 0) << slurp((dir / "stderr.txt").string());
  Image im;
  int n = 0;
  unsigned char* px = stbi_load(png.c_str(), &im.w, &im.h, &n, 3);
  EXPECT_NE(px, nullptr) << png;
  if (px) im.rgb.assign(px, px + size_t(im.w) * im.h * 3);
  stbi_image_free(px);
  return im;
}

// What a person does with the scene: Shift+right click where the mesh's
// box centre projects (the 3D cursor lands where the ray hits the drawn
// mesh), export at rest (Ctrl+E, Return), then click the most isolated cage
// vertex and drag the gizmo's x arrow 80 px.
struct Session {
  Eigen::Vector3d cursor = Eigen::Vector3d::Constant(NAN);
  int clicked = -1;
  std::vector<double> rest_points, moved_points, moved_deformed;
  cd::MatrixX3d exported;
};
Session edit(const fs::path& dir, const SceneFiles& f) {
  Session r;
  Editor ed(dir, {f.mesh, f.cage});
  const json s0 = settled_default_scene(ed);
  r.rest_points = vec(s0["control"]["points"]);
  const auto M = vec(s0["view_projection"]);  // column-major, world
  const auto vp = vec(s0["viewport"]);
  const cd::MatrixX3d V = cd::read_mesh(f.mesh).V;
  const Eigen::RowVector3d mc = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff());
  double h[4];
  for (int k = 0; k < 4; ++k) h[k] = M[k] * mc.x() + M[4 + k] * mc.y() + M[8 + k] * mc.z() + M[12 + k];
  auto [px, py] = ed.screen(s0, vp[0] + (h[0] / h[3] * 0.5 + 0.5) * vp[2], vp[1] + (0.5 - h[1] / h[3] * 0.5) * vp[3]);
  move_to(px, py);
  xdo("keydown shift");
  xdo("click 3");
  xdo("keyup shift");
  const json sc = ed.wait_for([](const json& s) { return s["gizmo_options"]["cursor_set"].get<bool>(); }, 10s,
                              "the 3D cursor");
  const auto& c = sc["gizmo_options"]["cursor"];
  r.cursor = {c[0].get<double>(), c[1].get<double>(), c[2].get<double>()};
  r.exported = export_through_browser(ed, dir);
  std::this_thread::sleep_for(300ms);
  const json s1 = ed.state();
  r.clicked = isolated_point(s1);
  if (r.clicked < 0) return r;
  const json s2 = select_and_drag_x(ed, s1, r.clicked, 80.0, 1);
  r.moved_points = vec(s2["control"]["points"]);
  r.moved_deformed = vec(s2["deformed"]);
  return r;
}

}  // namespace

TEST(Origin, FarSceneDrawnPickedDraggedExportedAsAtTheOrigin) {
  const fs::path near_dir = window_workdir("cagedeform_origin", "near");
  const fs::path far_dir = window_workdir("cagedeform_origin", "far");
  const SceneFiles near_files = scene_at(near_dir, Eigen::RowVector3d::Zero());
  const SceneFiles far_files = scene_at(far_dir, kOffset);
  const cd::MatrixX3d V_near = cd::read_mesh(near_files.mesh).V, V_far = cd::read_mesh(far_files.mesh).V;
  const double diag = (V_near.colwise().maxCoeff() - V_near.colwise().minCoeff()).norm();

  // The test can tell: world float positions of the far mesh are off by
  // up to half the float spacing there, ~1e-3 of a mesh ~2.4 across.
  const double world_float_err = ((V_far.cast<float>().cast<double>() - V_far).cwiseAbs().maxCoeff());
  EXPECT_GT(world_float_err, 2e-4 * diag) << "the offset is not far enough to show float rounding";

  // (a) the screenshots: at least 99% of the pixels identical (every
  // channel within 2 of 255), and the mesh covers a good part of the view
  const Image a = screenshot(near_dir, near_files), b = screenshot(far_dir, far_files);
  ASSERT_EQ(a.w, b.w);
  ASSERT_EQ(a.h, b.h);
  ASSERT_GT(a.w * a.h, 0);
  long same = 0, mesh_px = 0;
  const long n = long(a.w) * a.h;
  for (long p = 0; p < n; ++p) {
    const unsigned char *x = &a.rgb[3 * p], *y = &b.rgb[3 * p];
    same += std::abs(x[0] - y[0]) <= 2 && std::abs(x[1] - y[1]) <= 2 && std::abs(x[2] - y[2]) <= 2;
    mesh_px += x[0] > 50 && x[0] > 1.12 * x[2];  // clay-coloured
  }
  EXPECT_GT(double(mesh_px) / n, 0.03) << "the mesh is drawn";
  EXPECT_GE(double(same) / n, 0.99) << n - same << " of " << n << " pixels differ";
  std::printf("screenshots: %ld of %ld pixels differ (mesh %ld px), world-float rounding %.3g\n", n - same, n,
              mesh_px, world_float_err);
  std::fflush(stdout);  // before the next fork: the child's freopen would flush it again

  // (b) the same clicks select the same vertex, the same drag moves it by
  // the same amount; (c) the rest export gives back the input vertices
  const Session sn = edit(near_dir, near_files), sf = edit(far_dir, far_files);
  ASSERT_GE(sn.clicked, 0);
  // the ray hits the drawn mesh at the same place
  EXPECT_LT((sf.cursor - kOffset.transpose() - sn.cursor).norm(), 1e-6 * diag)
      << "near cursor " << sn.cursor.transpose() << ", far " << sf.cursor.transpose();
  EXPECT_EQ(sf.clicked, sn.clicked) << "the far scene projects its vertices where the near one does";
  ASSERT_EQ(sn.moved_points.size(), sf.moved_points.size());
  ASSERT_EQ(sn.moved_points.size(), sn.rest_points.size());
  ASSERT_FALSE(sn.moved_points.empty());
  const int i = sn.clicked;
  const double near_dx = sn.moved_points[3 * i] - sn.rest_points[3 * i];
  const double far_dx = sf.moved_points[3 * i] - sf.rest_points[3 * i];
  EXPECT_GT(near_dx, 0.02 * diag) << "the drag moved the vertex";
  EXPECT_NEAR(far_dx, near_dx, 1e-6 * diag);
  for (size_t k = 0; k < sn.moved_points.size(); ++k)
    EXPECT_NEAR(sf.moved_points[k] - kOffset[k % 3], sn.moved_points[k], 1e-6 * diag) << "point coordinate " << k;
  ASSERT_EQ(sf.moved_deformed.size(), sn.moved_deformed.size());
  double mesh_err = 0;
  for (size_t k = 0; k < sn.moved_deformed.size(); ++k)
    mesh_err = std::max(mesh_err, std::abs(sf.moved_deformed[k] - kOffset[k % 3] - sn.moved_deformed[k]));
  EXPECT_LT(mesh_err, 1e-5 * diag) << "the far mesh follows the drag as the near one";

  ASSERT_EQ(sf.exported.rows(), V_far.rows());
  double rel = 0;
  for (int v = 0; v < V_far.rows(); ++v) rel = std::max(rel, (sf.exported.row(v) - V_far.row(v)).norm() / V_far.row(v).norm());
  EXPECT_LE(rel, 1e-9) << "the rest export gives back the input vertices";
  std::printf("3D cursor difference %.3g; drag: near dx %.9g, far dx %.9g; deformed mesh difference %.3g; "
              "rest export relative error %.3g\n",
              (sf.cursor - kOffset.transpose() - sn.cursor).norm(), near_dx, far_dx, mesh_err, rel);
  std::fflush(stdout);
}
