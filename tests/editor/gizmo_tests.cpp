// Editor tests of the gizmo's orientation and pivot, driven with xdotool and
// read back from the state file: with local axes (L) the z arrow of a
// selected vertex is its area-weighted normal (the test's own sum over the
// cage's faces) and dragging it moves the vertex along that normal; the pivot
// (period) is the selection's bounding-box centre or the 3D cursor (Shift+
// right click on the mesh), and a typed R Z 90 turns the points about it; in
// every view the translate gizmo's plane handles cover no arrow.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "core/cage.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "editor_harness.hpp"

using namespace cd::editor_test;

namespace {

const std::string kMesh = std::string(CAGEDEFORM_SOURCE_DIR) + "/assets/default_mesh.obj";

Eigen::Vector3d v3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

Eigen::Vector3d point(const std::vector<double>& pts, int i) { return {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]}; }

bool in_quad(const Eigen::Vector2d& p, const json& q) {
  int sign = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d a(q[i][0].get<double>(), q[i][1].get<double>());
    const Eigen::Vector2d b(q[(i + 1) % 4][0].get<double>(), q[(i + 1) % 4][1].get<double>());
    const double c = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    const int s = c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    else if (s != sign) return false;
  }
  return true;
}

// Every plane handle the state shows leaves every arrow's shaft (20% to 100%
// of the way from the centre to its tip) uncovered; returns how many are shown.
int planes_clear_of_arrows(const json& s) {
  const json& g = s["gizmo"];
  const Eigen::Vector2d c(g["centre"][0].get<double>(), g["centre"][1].get<double>());
  int shown = 0;
  for (int a = 0; a < 3; ++a) {
    if (g["planes"][a].is_null()) continue;
    ++shown;
    for (int b = 0; b < 3; ++b) {
      const Eigen::Vector2d tip(g["tips"][b][0].get<double>(), g["tips"][b][1].get<double>());
      if ((tip - c).norm() < 15) continue;  // an arrow at the viewer is not drawn
      for (int k = 0; k <= 40; ++k) {
        const Eigen::Vector2d p = c + (0.2 + 0.8 * k / 40.0) * (tip - c);
        EXPECT_FALSE(in_quad(p, g["planes"][a])) << "plane " << a << " covers arrow " << b;
      }
    }
  }
  return shown;
}

// The cage vertices (of state s) in the viewport, most isolated on screen first.
std::vector<int> by_isolation(const json& s) {
  const auto scr = vec(s["control"]["screen"]);
  const auto vp = vec(s["viewport"]);
  const int n = int(scr.size() / 3);
  std::vector<std::pair<double, int>> d;
  for (int i = 0; i < n; ++i) {
    const double x = scr[3 * i], y = scr[3 * i + 1];
    if (x < vp[0] + 60 || y < vp[1] + 60 || x > vp[0] + vp[2] - 60 || y > vp[1] + vp[3] - 60) continue;
    double m = 1e9;
    for (int j = 0; j < n; ++j)
      if (j != i) m = std::min(m, std::hypot(scr[3 * j] - x, scr[3 * j + 1] - y));
    d.emplace_back(-m, i);
  }
  std::sort(d.begin(), d.end());
  std::vector<int> out;
  for (const auto& [m, i] : d) out.push_back(i);
  return out;
}

// The most isolated cage vertex on screen (state s) whose area-weighted
// normal (the sum of (b - a) x (c - a) over its faces, normalised, into n)
// is no world axis (no component above 0.95); -1 when there is none.
int vertex_off_the_axes(const json& s, const cd::Control& cage, Eigen::Vector3d& n) {
  for (int cand : by_isolation(s)) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int f = 0; f < cage.faces.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        if (cage.faces(f, k) == cand) {
          const Eigen::Vector3d a = cage.points.row(cage.faces(f, 0)), b = cage.points.row(cage.faces(f, 1)),
                                c = cage.points.row(cage.faces(f, 2));
          sum += (b - a).cross(c - a);
        }
    n = sum.normalized();
    if (n.cwiseAbs().maxCoeff() <= 0.95) return cand;
  }
  return -1;
}

void click_at(Editor& ed, const json& s, double x, double y, const char* button_args) {
  auto [sx, sy] = ed.screen(s, x, y);
  move_to(sx, sy);
  xdo(button_args);
  std::this_thread::sleep_for(200ms);
}

}  // namespace

TEST(Gizmo, LocalAxesFollowTheNormalPlanesOffTheArrows) {
  const fs::path dir = window_workdir("cagedeform_gizmo", "local");
  const cd::Mesh mesh = cd::read_mesh(kMesh);
  const cd::Control cage = cd::make_ellipsoid_cage(mesh.V, 10, 6, 0.05);
  cd::write_points_obj((dir / "cage.obj").string(), cage.points, &cage.faces);
  Editor ed(dir, {kMesh, (dir / "cage.obj").string()});
  json s0 = settled_default_scene(ed);
  EXPECT_GT(planes_clear_of_arrows(click_control_point(ed, s0, isolated_point(s0))), 0);

  // pick a vertex whose normal is no world axis and whose normal arrow shows
  Eigen::Vector3d n;
  const int i = vertex_off_the_axes(s0, cage, n);
  ASSERT_GE(i, 0);
  json s1 = click_control_point(ed, s0, i);
  xdo("key l");
  s1 = ed.wait_for([](const json& s) { return s["gizmo_options"]["local"].get<bool>() && s.contains("gizmo"); }, 10s,
                   "local axes");
  std::this_thread::sleep_for(200ms);
  s1 = ed.state();
  const Eigen::Vector3d ax = v3(s1["gizmo"]["axes"][0]), ay = v3(s1["gizmo"]["axes"][1]), az = v3(s1["gizmo"]["axes"][2]);
  EXPECT_NEAR(az.dot(n), 1.0, 1e-9) << "local z is the vertex normal";
  EXPECT_NEAR(ax.norm(), 1.0, 1e-9);
  EXPECT_NEAR(ay.norm(), 1.0, 1e-9);
  EXPECT_NEAR(ax.dot(ay), 0.0, 1e-9);
  EXPECT_NEAR(ax.dot(az), 0.0, 1e-9);
  EXPECT_NEAR(ax.cross(ay).dot(az), 1.0, 1e-9) << "right-handed";
  planes_clear_of_arrows(s1);
  const auto c = vec(s1["gizmo"]["centre"]), tip = vec(s1["gizmo"]["tips"][2]);
  ASSERT_GT(std::hypot(tip[0] - c[0], tip[1] - c[1]), 30.0) << "the normal arrow shows on screen";

  const auto before = vec(s1["control"]["points"]);
  drag_gizmo_arrow(ed, s1, 2, 50);
  json s2 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "the drag");
  const auto after = vec(s2["control"]["points"]);
  const Eigen::Vector3d d = point(after, i) - point(before, i);
  const double diag = cd::bounding_box(cage.points).diagonal();
  EXPECT_GT(d.norm(), 1e-3 * diag);
  EXPECT_LT(d.cross(n).norm(), 1e-6 * d.norm()) << "moved along its normal";
  for (int v = 0; v < int(before.size() / 3); ++v) {
    if (v != i) {
      EXPECT_EQ(point(after, v), point(before, v));
    }
  }

  // front view: the planes seen edge-on are hidden, none covers an arrow
  xdo("key KP_1");
  std::this_thread::sleep_for(500ms);
  xdo("key l");  // world axes: two of the three planes are edge-on in this view
  json s3 = ed.wait_for([](const json& s) { return !s["gizmo_options"]["local"].get<bool>(); }, 10s, "world axes");
  std::this_thread::sleep_for(300ms);
  s3 = ed.state();
  EXPECT_EQ(planes_clear_of_arrows(s3), 1) << "only the plane facing the viewer";
  fs::remove_all(dir);
}

TEST(Gizmo, PivotBoundingBoxCentreAndCursor) {
  const fs::path dir = window_workdir("cagedeform_gizmo", "pivot");
  const cd::Mesh mesh = cd::read_mesh(kMesh);
  const cd::Control cage = cd::make_ellipsoid_cage(mesh.V, 10, 6, 0.05);
  cd::write_points_obj((dir / "cage.obj").string(), cage.points, &cage.faces);
  const double diag = cd::bounding_box(cage.points).diagonal();
  Editor ed(dir, {kMesh, (dir / "cage.obj").string()});
  json s0 = settled_default_scene(ed);
  const auto order = by_isolation(s0);
  ASSERT_GE(order.size(), 3u);
  // three vertices whose mean and bounding-box centre differ
  const auto pts0 = vec(s0["control"]["points"]);
  std::vector<int> sel;
  Eigen::Vector3d median, box;
  for (std::size_t a = 0; a < order.size() && sel.empty(); ++a)
    for (std::size_t b = a + 1; b < order.size() && sel.empty(); ++b)
      for (std::size_t c = b + 1; c < order.size() && sel.empty(); ++c) {
        const Eigen::Vector3d p = point(pts0, order[a]), q = point(pts0, order[b]), r = point(pts0, order[c]);
        median = (p + q + r) / 3.0;
        box = 0.5 * (p.cwiseMin(q).cwiseMin(r) + p.cwiseMax(q).cwiseMax(r));
        if ((median - box).head<2>().norm() > 0.05 * diag) sel = {order[a], order[b], order[c]};
      }
  ASSERT_EQ(sel.size(), 3u);
  const auto scr = vec(s0["control"]["screen"]);
  click_at(ed, s0, scr[3 * sel[0]], scr[3 * sel[0] + 1], "click 1");
  for (int k = 1; k < 3; ++k) {
    xdo("keydown shift");
    click_at(ed, s0, scr[3 * sel[k]], scr[3 * sel[k] + 1], "click 1");
    xdo("keyup shift");
  }
  ed.wait_for([](const json& s) { return s["control"]["selected"].size() == 3; }, 10s, "three selected");
  xdo("key period");
  json s1 = ed.wait_for([](const json& s) { return s["gizmo_options"]["pivot"] == 1 && s.contains("gizmo"); }, 10s,
                        "pivot: bounding box centre");
  EXPECT_LT((v3(s1["gizmo"]["pivot"]) - box).norm(), 1e-9 * diag);

  // R Z 90 about the box centre: each point keeps its distance to it, the mean turns about it
  for (const char* k : {"r", "z", "9", "0", "Return"}) xdo(std::string("key ") + k);
  json s2 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 1; }, 10s, "R Z 90");
  const auto pts2 = vec(s2["control"]["points"]);
  Eigen::Vector3d mean2 = Eigen::Vector3d::Zero();
  for (int v : sel) {
    EXPECT_NEAR((point(pts2, v) - box).norm(), (point(pts0, v) - box).norm(), 1e-9 * diag);
    mean2 += point(pts2, v) / 3.0;
  }
  const Eigen::Vector3d turned(box.x() - (median.y() - box.y()), box.y() + (median.x() - box.x()), median.z());
  EXPECT_LT((mean2 - turned).norm(), 1e-9 * diag) << "the mean turned 90 degrees about z through the box centre";
  EXPECT_GT((mean2 - median).norm(), 0.05 * diag);

  // the 3D cursor on the mesh where Shift+right click hits it, then the pivot
  const auto M = vec(s2["view_projection"]);
  const auto vp = vec(s2["viewport"]);
  const Eigen::Vector3d mc = cd::bounding_box(mesh.V).center();
  double h[4];
  for (int r = 0; r < 4; ++r) h[r] = M[r] * mc.x() + M[4 + r] * mc.y() + M[8 + r] * mc.z() + M[12 + r];
  const double px = vp[0] + (h[0] / h[3] * 0.5 + 0.5) * vp[2], py = vp[1] + (0.5 - h[1] / h[3] * 0.5) * vp[3];
  xdo("keydown shift");
  click_at(ed, s2, px, py, "click 3");
  xdo("keyup shift");
  json s3 = ed.wait_for([](const json& s) { return s["gizmo_options"]["cursor_set"].get<bool>(); }, 10s, "the cursor");
  const Eigen::Vector3d cursor = v3(s3["gizmo_options"]["cursor"]);
  // on the mesh's surface (within its bounding box), under the mouse
  const cd::Box mb = cd::bounding_box(mesh.V);
  EXPECT_TRUE((cursor.array() >= mb.min.array() - 1e-6).all() && (cursor.array() <= mb.max.array() + 1e-6).all());
  for (int r = 0; r < 4; ++r) h[r] = M[r] * cursor.x() + M[4 + r] * cursor.y() + M[8 + r] * cursor.z() + M[12 + r];
  EXPECT_NEAR(vp[0] + (h[0] / h[3] * 0.5 + 0.5) * vp[2], px, 1.5);
  EXPECT_NEAR(vp[1] + (0.5 - h[1] / h[3] * 0.5) * vp[3], py, 1.5);
  xdo("key period");
  json s4 = ed.wait_for([](const json& s) { return s["gizmo_options"]["pivot"] == 2; }, 10s, "pivot: cursor");
  std::this_thread::sleep_for(200ms);
  s4 = ed.state();
  EXPECT_LT((v3(s4["gizmo"]["pivot"]) - cursor).norm(), 1e-12 * diag + 1e-12);
  for (const char* k : {"r", "z", "9", "0", "Return"}) xdo(std::string("key ") + k);
  json s5 = ed.wait_for([](const json& s) { return s.value("undo_steps", 0) == 2; }, 10s, "R Z 90 about the cursor");
  const auto pts5 = vec(s5["control"]["points"]);
  for (int v : sel) {
    const Eigen::Vector3d p = point(pts2, v) - cursor, q = point(pts5, v) - cursor;
    EXPECT_NEAR(q.x(), -p.y(), 1e-9 * diag);
    EXPECT_NEAR(q.y(), p.x(), 1e-9 * diag);
    EXPECT_NEAR(q.z(), p.z(), 1e-9 * diag);
  }
  fs::remove_all(dir);
}

// G with X/Y/Z in local axes, as Blender has it: the first press locks to the
// gizmo's (local) axis, the second to the world's, the third frees it. A
// typed G Z 0.3 moves a vertex whose normal is no world axis by 0.3 along
// that normal (the test's own sum over the cage's faces; a world z lock would
// be off by at least 0.3 |n - e_z|), G X 0.3 along local x (the world axis
// least along n, made orthogonal to it), G Z Z 0.3 along world z.
namespace {
void check_axis_locks(const fs::path& dir, const cd::Control& cage);
}

TEST(Gizmo, AxisLocksFollowTheLocalAxes) {
  const fs::path dir = window_workdir("cagedeform_gizmo", "modal_local");
  const cd::Mesh mesh = cd::read_mesh(kMesh);
  const cd::Control cage = cd::make_ellipsoid_cage(mesh.V, 10, 6, 0.05);
  cd::write_points_obj((dir / "cage.obj").string(), cage.points, &cage.faces);
  check_axis_locks(dir, cage);
  fs::remove_all(dir);  // the editor has quit: it writes no state file meanwhile
}

// The body of AxisLocksFollowTheLocalAxes: the editor on kMesh and cage (in
// dir) runs until it returns.
namespace {
void check_axis_locks(const fs::path& dir, const cd::Control& cage) {
  Editor ed(dir, {kMesh, (dir / "cage.obj").string()});
  json s0 = settled_default_scene(ed);
  Eigen::Vector3d n;
  const int i = vertex_off_the_axes(s0, cage, n);
  ASSERT_GE(i, 0);
  int least = 0;
  n.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d x_local = (Eigen::Vector3d::Unit(least) - n(least) * n).normalized();
  ASSERT_GT((n - Eigen::Vector3d::UnitZ()).norm(), 0.3) << "a world z lock would move elsewhere";

  json s1 = click_control_point(ed, s0, i);
  xdo("key l");
  s1 = ed.wait_for([](const json& s) { return s["gizmo_options"]["local"].get<bool>(); }, 10s, "local axes");
  const auto before = vec(s1["control"]["points"]);
  const int nv = int(before.size() / 3);
  // Types keys, waits for the edit, returns vertex i's move and undoes it.
  auto typed_move = [&](std::initializer_list<const char*> keys, const char* what) {
    for (const char* k : keys) xdo(std::string("key ") + k);
    const json s = ed.wait_for([](const json& j) { return j.value("undo_steps", 0) == 1; }, 10s, what);
    const auto after = vec(s["control"]["points"]);
    for (int v = 0; v < nv; ++v) {
      if (v != i) {
        EXPECT_EQ(point(after, v), point(before, v)) << what;
      }
    }
    xdo("key ctrl+z");
    ed.wait_for([](const json& j) { return j.value("undo_steps", 1) == 0; }, 10s, "undo");
    return Eigen::Vector3d(point(after, i) - point(before, i));
  };
  const Eigen::Vector3d dz = typed_move({"g", "z", "0", "period", "3", "Return"}, "G Z 0.3 (local)");
  EXPECT_LT((dz - 0.3 * n).norm(), 1e-9) << "moved " << dz.transpose() << ", the normal is " << n.transpose();
  const Eigen::Vector3d dx = typed_move({"g", "x", "0", "period", "3", "Return"}, "G X 0.3 (local)");
  EXPECT_LT((dx - 0.3 * x_local).norm(), 1e-9) << "moved " << dx.transpose();
  const Eigen::Vector3d dw = typed_move({"g", "z", "z", "0", "period", "3", "Return"}, "G Z Z 0.3 (world)");
  EXPECT_LT((dw - 0.3 * Eigen::Vector3d::UnitZ()).norm(), 1e-12) << "moved " << dw.transpose();

  // the lock as the state file shows it while G runs: local, world, free
  xdo("key g");
  ed.wait_for([](const json& s) { return s.value("modal", 0) == 1; }, 10s, "G");
  const std::pair<int, bool> expect[] = {{2, true}, {2, false}, {-1, false}};
  for (const auto& [axis, local] : expect) {
    xdo("key z");
    ed.wait_for([&, axis = axis, local = local](const json& s) {
      return s.value("modal_axis", -9) == axis && s.value("modal_axis_local", !local) == local;
    }, 10s, "Z pressed again");
  }
  xdo("key Escape");
  const json s2 = ed.wait_for([](const json& s) { return s.value("modal", 1) == 0; }, 10s, "cancelled");
  EXPECT_EQ(vec(s2["control"]["points"]), before);
}
}  // namespace
