// The editor's document (src/editor/document.hpp) without GL: every kind of
// change bumps the revision exactly once (and the shape serial once when the
// deformed mesh depends on it) and a setter given the current value
// changes nothing; edits kept by History and applied back restore the points,
// strokes and keys they name (compared with copies the test keeps itself);
// stale edits change nothing; the drawn cage edges are the box's own edges.
// document.hpp is included first: none of GL, GLFW or Dear ImGui may come in
// with it, and this target links none of them.
#include "editor/document.hpp"

#include "no_gl_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/cage.hpp"
#include "model_fixtures.hpp"
#include "core/lattice.hpp"

namespace {

using cd::Control;
using cd::MatrixX3d;
using cd::editor::Document;
using cd::editor::Edit;
using cd::editor::History;
using cd::editor::Mode;
using cd::editor::Which;

using cd::editor_test::box;
using cd::editor_test::moved;

std::shared_ptr<const cd::Mesh> mesh() {
  auto m = std::make_shared<cd::Mesh>();
  m->V = MatrixX3d::Random(20, 3) * 0.5;
  m->F = cd::MatrixX3i::Zero(0, 3);
  return m;
}

cd::VfStroke stroke(double x) {
  cd::VfStroke s;
  s.start.center = Eigen::Vector3d(x, 0, 0);
  return s;
}

// A document with a mesh, a box cage, a lattice and a coarse cage.
Document full_document() {
  Document d;
  d.set_mesh(mesh(), "random.obj");
  d.set_control(Which::Cage, box(2), cd::editor::cage_edges(*box(2)), "box");
  const cd::LatticeSpec spec = cd::fit_lattice(d.mesh->V, {3, 3, 3}, 0.05);
  d.set_control(Which::Lattice, std::make_shared<Control>(cd::make_lattice(spec)), cd::lattice_edges(spec), "lattice");
  d.set_control(Which::Parent, box(1), cd::editor::cage_edges(*box(1)), "coarse");
  return d;
}

TEST(Document, EachKindOfChangeBumpsTheRevisionOnce) {
  Document d = full_document();
  const std::vector<std::pair<std::string, std::function<bool(Document&)>>> changes = {
      {"mesh", [](Document& d) { d.set_mesh(mesh(), "other.obj"); return true; }},
      {"cage", [](Document& d) { d.set_control(Which::Cage, box(3), {}, "box 3"); return true; }},
      {"pose", [](Document& d) { return d.set_pose(Which::Cage, moved(d.cage.posed, 0.25)); }},
      {"parent pose", [](Document& d) { return d.set_pose(Which::Parent, moved(d.parent.posed, 0.5)); }},
      {"strokes", [](Document& d) { d.set_strokes({stroke(0.1), stroke(0.2)}); return true; }},
      {"stroke", [](Document& d) { d.add_stroke(stroke(0.3)); return d.vf_strokes.size() == 1; }},
      {"coarse cage removed", [](Document& d) {
         const std::uint64_t v = d.parent.version;
         d.remove_control(Which::Parent);
         return !d.parent.valid() && d.parent.version == v + 1;
       }},
      {"interpolation", [](Document& d) { return d.set_interpolation(cd::Interpolation::CatmullRom); }},
      {"keys", [](Document& d) {
         cd::KeyframeTrack t;
         t.set_key(3, d.cage.posed);
         d.set_track(t);
         return true;
       }},
      {"mode", [](Document& d) { return d.set_mode(Mode::Harmonic); }},
      {"grid", [](Document& d) { return d.set_grid(96); }},
      {"basis", [](Document& d) { return d.set_basis(1); }},
      {"lattice dims", [](Document& d) { return d.set_lattice_dims({5, 4, 3}); }},
      {"padding", [](Document& d) { return d.set_lattice_padding(0.2f); }},
  };
  // what the deformed mesh does not depend on leaves the shape serial alone
  const std::vector<std::string> settings = {"keys", "interpolation", "grid", "basis", "lattice dims", "padding"};
  for (const auto& [name, change] : changes) {
    Document e = full_document();
    const std::uint64_t r = e.revision(), s = e.shape_serial();
    EXPECT_TRUE(change(e)) << name;
    EXPECT_EQ(e.revision(), r + 1) << name;
    const bool setting = std::find(settings.begin(), settings.end(), name) != settings.end();
    EXPECT_EQ(e.shape_serial(), setting ? s : s + 1) << name;
  }
  // a full document took one bump per setter call (mesh, three controls)
  EXPECT_EQ(d.revision(), 4u);
}

TEST(Document, SettingTheCurrentValueChangesNothing) {
  Document d = full_document();
  const std::uint64_t r = d.revision();
  EXPECT_FALSE(d.set_pose(Which::Cage, d.cage.posed));
  EXPECT_FALSE(d.set_pose(Which::Lattice, MatrixX3d::Zero(d.lattice.size() + 1, 3)));  // wrong size
  EXPECT_FALSE(d.set_mode(d.mode));
  EXPECT_FALSE(d.set_grid(d.grid));
  EXPECT_FALSE(d.set_basis(d.basis));
  EXPECT_FALSE(d.set_lattice_dims({d.lattice_dims[0], d.lattice_dims[1], d.lattice_dims[2]}));
  EXPECT_FALSE(d.set_lattice_padding(d.lattice_padding));
  EXPECT_FALSE(d.pose_edit(Which::Cage, d.cage.posed, "nothing").has_value());
  EXPECT_FALSE(d.set_interpolation(d.track.interpolation()));
  cd::editor::ControlState local;  // a local cage kept beside the document
  local.rest = box(1);
  local.posed = local.rest->points;
  EXPECT_FALSE(d.set_points(local, local.posed));
  EXPECT_EQ(d.revision(), r);
  EXPECT_EQ(d.lattice.size(), 4 * 4 * 4);  // 3 cells a side: 4 points a side
}

TEST(Document, UndoAndRedoThroughHistoryRestoreWhatTheEditsNamed) {
  Document d = full_document();
  const MatrixX3d rest = d.cage.rest->points;
  const MatrixX3d p1 = moved(rest, 0.3), p2 = moved(rest, -0.7);
  History h;
  for (const MatrixX3d* p : {&p1, &p2}) {
    auto e = d.pose_edit(Which::Cage, *p, "move");
    ASSERT_TRUE(e.has_value());
    h.push(std::move(*e));
  }
  // a keys edit and a strokes edit on top
  cd::KeyframeTrack none = d.track, one;
  one.set_key(7, p2);
  d.set_track(one);
  h.push(Edit{Which::Keys, 0, {}, {}, "key", nullptr, nullptr, std::make_shared<cd::KeyframeTrack>(none),
              std::make_shared<cd::KeyframeTrack>(one)});
  const std::vector<cd::VfStroke> strokes = {stroke(0.4)};
  d.set_strokes(strokes);
  h.push(Edit{Which::Mesh, 0, d.mesh->V, d.mesh->V, "stroke", std::make_shared<std::vector<cd::VfStroke>>(),
              std::make_shared<std::vector<cd::VfStroke>>(strokes), nullptr, nullptr});
  ASSERT_EQ(d.cage.posed, p2);

  auto undo = [&] {
    auto e = h.take_undo();
    ASSERT_TRUE(e.has_value());
    const std::uint64_t r = d.revision();
    ASSERT_TRUE(d.apply(*e, false));
    EXPECT_EQ(d.revision(), r + 1);
    h.undone(std::move(*e));
  };
  undo();
  EXPECT_TRUE(d.vf_strokes.empty());
  undo();
  EXPECT_TRUE(d.track.empty());
  undo();
  EXPECT_EQ(d.cage.posed, p1);
  undo();
  EXPECT_EQ(d.cage.posed, rest);
  EXPECT_FALSE(h.can_undo());

  for (int i = 0; i < 4; ++i) {
    auto e = h.take_redo();
    ASSERT_TRUE(e.has_value());
    ASSERT_TRUE(d.apply(*e, true));
    h.redone(std::move(*e));
  }
  EXPECT_EQ(d.cage.posed, p2);
  ASSERT_EQ(d.track.keys().size(), 1u);
  EXPECT_EQ(d.track.keys()[0].frame, 7);
  ASSERT_EQ(d.vf_strokes.size(), 1u);
  EXPECT_EQ(d.vf_strokes[0].start.center.x(), 0.4);
}

TEST(Document, PosesOfLocalCagesAndKeptPosesAreChangesOfTheShape) {
  Document d = full_document();
  cd::editor::ControlState local;  // a local cage kept beside the document
  local.rest = box(1);
  local.posed = local.rest->points;
  const std::uint64_t r = d.revision(), s = d.shape_serial();
  const MatrixX3d p = moved(local.posed, 0.1);
  EXPECT_TRUE(d.set_points(local, p));
  EXPECT_EQ(local.posed, p);
  EXPECT_FALSE(d.set_points(local, MatrixX3d::Zero(local.size() + 1, 3)));  // wrong size
  EXPECT_EQ(d.revision(), r + 1);
  EXPECT_EQ(d.shape_serial(), s + 1);

  // a new rest shape of as many points keeps the pose and the selection
  // when asked to, else it starts at rest with nothing selected
  const MatrixX3d posed = moved(d.cage.posed, 0.2);
  ASSERT_TRUE(d.set_pose(Which::Cage, posed));
  d.cage.selected[3] = 1;
  auto rest = std::make_shared<Control>(*d.cage.rest);
  rest->points = moved(rest->points, -0.05);
  const std::uint64_t v = d.cage.version, r2 = d.revision();
  d.set_control(Which::Cage, rest, d.cage.edges, d.cage.source, true);
  EXPECT_EQ(d.cage.posed, posed);
  EXPECT_EQ(d.cage.selected[3], 1);
  EXPECT_EQ(d.cage.rest, rest);
  EXPECT_EQ(d.cage.version, v + 1);
  EXPECT_EQ(d.revision(), r2 + 1);
  d.set_control(Which::Cage, box(3), {}, "box 3", true);  // other points: the pose cannot stay
  EXPECT_EQ(d.cage.posed, box(3)->points);
  EXPECT_EQ(d.cage.num_selected(), 0);
}

// Local cages are the document's: adding, removing, a new falloff and
// following the coarse level each bump the revision and the shape serial
// once; a version is never given twice, so an edit of a removed local cage
// does not apply to the one added after it; a session's own pose is kept;
// a new mesh drops them.
TEST(Document, LocalCagesAreTheDocumentsAndTheirEditsFollowTheirVersion) {
  Document d = full_document();
  cd::SessionCage meta;
  meta.path = "hand.obj";
  meta.falloff = 0.1;
  std::uint64_t r = d.revision(), s = d.shape_serial();
  const int a = d.add_local(box(1), meta);
  EXPECT_EQ(a, 0);
  EXPECT_EQ(d.revision(), r + 1);
  EXPECT_EQ(d.shape_serial(), s + 1);
  EXPECT_EQ(d.locals[0].state.posed, box(1)->points);  // at rest
  EXPECT_EQ(d.locals[0].state.num_selected(), 0);
  EXPECT_EQ(d.locals[0].state.edges.size(), 12u);  // a box of 1 cell: its 12 edges, no diagonals
  EXPECT_EQ(d.locals[0].applied, MatrixX3d::Zero(8, 3));
  cd::SessionCage saved = meta;
  saved.posed_points = moved(box(1)->points, 0.3);
  const int b = d.add_local(box(1), saved);
  EXPECT_EQ(b, 1);
  EXPECT_EQ(d.locals[1].state.posed, saved.posed_points);  // the session's own pose
  const std::uint64_t va = d.locals[0].state.version, vb = d.locals[1].state.version;
  EXPECT_NE(va, vb);

  // an edit of the first, kept while the second moves on
  const MatrixX3d before = d.locals[0].state.posed, after = moved(before, 0.5);
  ASSERT_TRUE(d.set_points(d.locals[0].state, after));
  const Edit e{Which::Local, va, before, after, "move", nullptr, nullptr, nullptr, nullptr};
  EXPECT_TRUE(d.apply(e, false));
  EXPECT_EQ(d.locals[0].state.posed, before);
  EXPECT_TRUE(d.apply(e, true));
  EXPECT_EQ(d.locals[0].state.posed, after);

  r = d.revision();
  s = d.shape_serial();
  EXPECT_FALSE(d.set_local_falloff(0, 0.1));  // the falloff it has
  EXPECT_FALSE(d.set_local_falloff(5, 0.3));  // no such cage
  EXPECT_EQ(d.revision(), r);
  EXPECT_TRUE(d.set_local_falloff(0, 0.25));
  EXPECT_EQ(d.locals[0].meta.falloff, 0.25);
  EXPECT_EQ(d.revision(), r + 1);
  EXPECT_EQ(d.shape_serial(), s + 1);

  // following the coarse level moves the drawn points by the change of what it put there
  const MatrixX3d coarse = MatrixX3d::Constant(8, 3, 0.01);
  const MatrixX3d drawn = d.locals[1].state.posed;
  r = d.revision();
  const MatrixX3d delta = d.follow_coarse(1, coarse);
  EXPECT_EQ(delta, coarse);
  EXPECT_EQ(d.locals[1].state.posed, drawn + coarse);
  EXPECT_EQ(d.locals[1].applied, coarse);
  EXPECT_EQ(d.revision(), r + 1);
  EXPECT_EQ(d.follow_coarse(1, coarse), MatrixX3d::Zero(8, 3));  // nothing new
  EXPECT_EQ(d.revision(), r + 1);

  // removed: its edits no longer apply, not even to a cage added after it
  r = d.revision();
  d.remove_local(0);
  d.remove_local(7);  // no such cage: no change
  EXPECT_EQ(d.revision(), r + 1);
  ASSERT_EQ(d.locals.size(), 1u);
  EXPECT_EQ(d.locals[0].state.version, vb);
  d.add_local(box(1), meta);
  EXPECT_NE(d.locals[1].state.version, va);
  EXPECT_NE(d.locals[1].state.version, vb);
  const MatrixX3d kept = d.locals[1].state.posed;
  r = d.revision();
  EXPECT_FALSE(d.apply(e, false));
  EXPECT_EQ(d.locals[1].state.posed, kept);
  EXPECT_EQ(d.revision(), r);
  EXPECT_EQ(d.local(va), nullptr);
  EXPECT_EQ(d.local(vb), &d.locals[0]);

  d.clear_locals();
  EXPECT_TRUE(d.locals.empty());
  EXPECT_EQ(d.revision(), r + 1);
  d.clear_locals();
  EXPECT_EQ(d.revision(), r + 1);
  d.add_local(box(1), meta);
  d.set_mesh(mesh(), "other.obj");
  EXPECT_TRUE(d.locals.empty());
}

TEST(Document, EditsOfAReplacedControlDoNotApply) {
  Document d = full_document();
  auto e = d.pose_edit(Which::Lattice, moved(d.lattice.posed, 1.0), "move");
  ASSERT_TRUE(e.has_value());
  const cd::LatticeSpec spec = cd::fit_lattice(d.mesh->V, {3, 3, 3}, 0.1);
  d.set_control(Which::Lattice, std::make_shared<Control>(cd::make_lattice(spec)), cd::lattice_edges(spec), "new");
  const MatrixX3d now = d.lattice.posed;
  const std::uint64_t r = d.revision();
  EXPECT_FALSE(d.apply(*e, false));
  EXPECT_FALSE(d.apply(*e, true));
  EXPECT_EQ(d.revision(), r);
  EXPECT_EQ(d.lattice.posed, now);
  EXPECT_EQ(d.lattice.posed, d.lattice.rest->points);
}

TEST(Document, NewMeshDropsItsControlsAndStrokesNotTheMethod) {
  Document d = full_document();
  d.set_strokes({stroke(0.1)});
  d.set_mode(Mode::Green);
  d.set_grid(40);
  d.set_mesh(mesh(), "next.obj");
  EXPECT_FALSE(d.cage.valid());
  EXPECT_FALSE(d.lattice.valid());
  EXPECT_TRUE(d.vf_strokes.empty());
  EXPECT_EQ(d.mesh_name, "next.obj");
  EXPECT_EQ(d.mode, Mode::Green);
  EXPECT_EQ(d.grid, 40);
}

// Every drawn edge of a box cage is an edge of the box's face grid: its
// endpoints differ in exactly one coordinate, by the grid's spacing 2/n.
void expect_box_grid_edges(const Control& c, int n, std::size_t count) {
  const auto edges = cd::editor::cage_edges(c);
  EXPECT_EQ(edges.size(), count);
  for (const auto& [a, b] : edges) {
    const Eigen::Vector3d d = (c.points.row(a) - c.points.row(b)).cwiseAbs();
    int differing = 0;
    for (int k = 0; k < 3; ++k)
      if (d[k] > 1e-12) {
        ++differing;
        EXPECT_NEAR(d[k], 2.0 / n, 1e-12);
      }
    EXPECT_EQ(differing, 1) << a << "-" << b;
  }
}

TEST(Document, CageEdgesAreTheBoxEdgesWithoutDiagonals) {
  // quads kept as polygons: 12 box edges of 2 segments, 6 faces with 2 inner lines of 2
  expect_box_grid_edges(*box(2), 2, 12 * 2 + 6 * 2 * 2);
  // a cube of triangles only (a cage built in code): the flat diagonals go
  Control tri;
  tri.points.resize(8, 3);
  for (int i = 0; i < 8; ++i) tri.points.row(i) << (i & 1 ? 1 : -1), (i & 2 ? 1 : -1), (i & 4 ? 1 : -1);
  tri.faces.resize(12, 3);
  tri.faces << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7,
      5;
  ASSERT_EQ(tri.num_quads(), 0);
  expect_box_grid_edges(tri, 1, 12);
}

}  // namespace
