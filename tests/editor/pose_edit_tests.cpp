// PoseEdit (src/editor/pose_edit.hpp) without GL: a held pose change ends as
// exactly one edit naming the control it began on, with the points the test
// kept itself before and after; unchanged, cancelled and stale edits push
// nothing, and a stale one never writes into the control that replaced it.
#include "editor/pose_edit.hpp"

#include "no_gl_guard.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "core/cage.hpp"
#include "model_fixtures.hpp"

namespace {

using cd::Control;
using cd::MatrixX3d;
using cd::editor::Document;
using cd::editor::History;
using cd::editor::PoseEdit;
using cd::editor::Which;

using cd::editor_test::box;
using cd::editor_test::moved;

Document with_cage() {
  Document d;
  auto m = std::make_shared<cd::Mesh>();
  m->V = MatrixX3d::Random(10, 3) * 0.5;
  d.set_mesh(m, "m.obj");
  d.set_control(Which::Cage, box(2), cd::editor::cage_edges(*box(2)), "box");
  return d;
}

TEST(PoseEdit, ACommittedEditIsOneEditFromTheFirstPointsToTheLast) {
  Document d = with_cage();
  History h;
  const MatrixX3d start = d.cage.posed;
  PoseEdit e;
  e.begin(d, Which::Cage);
  ASSERT_TRUE(e.active());
  EXPECT_EQ(e.before(), start);
  EXPECT_TRUE(e.preview(d, moved(start, 0.1)));
  EXPECT_TRUE(e.preview(d, moved(start, 0.2)));
  EXPECT_FALSE(e.preview(d, moved(start, 0.2)));                  // the same points
  EXPECT_FALSE(e.preview(d, MatrixX3d::Zero(start.rows() + 1, 3)));  // the wrong size
  EXPECT_EQ(d.cage.posed, moved(start, 0.2));
  EXPECT_TRUE(e.commit(d, h, "Move"));
  EXPECT_FALSE(e.active());
  ASSERT_EQ(h.undo_size(), 1u);
  const cd::editor::Edit& pushed = *h.undo_back();
  EXPECT_EQ(pushed.which, Which::Cage);
  EXPECT_EQ(pushed.version, d.cage.version);
  EXPECT_EQ(pushed.before, start);
  EXPECT_EQ(pushed.after, moved(start, 0.2));
  EXPECT_EQ(pushed.label, "Move");
  ASSERT_TRUE(d.apply(pushed, false));  // undone through the document
  EXPECT_EQ(d.cage.posed, start);
}

TEST(PoseEdit, UnchangedAndCancelledEditsPushNothing) {
  Document d = with_cage();
  History h;
  const MatrixX3d start = d.cage.posed;
  PoseEdit e;
  e.begin(d, Which::Cage);
  EXPECT_FALSE(e.commit(d, h, "Move"));  // nothing moved
  e.begin(d, Which::Cage);
  e.preview(d, moved(start, 0.3));
  e.preview(d, start);  // moved back by hand
  EXPECT_FALSE(e.commit(d, h, "Move"));
  e.begin(d, Which::Cage);
  e.preview(d, moved(start, 0.3));
  e.cancel(d);
  EXPECT_FALSE(e.active());
  EXPECT_EQ(d.cage.posed, start);
  EXPECT_EQ(h.undo_size(), 0u);
  PoseEdit none;  // no control to hold
  none.begin(Document{}, Which::Lattice);
  EXPECT_FALSE(none.active());
  EXPECT_FALSE(none.commit(d, h, "Move"));
  EXPECT_EQ(h.undo_size(), 0u);
}

TEST(PoseEdit, AStaleEditNeverWritesIntoTheControlThatReplacedIt) {
  Document d = with_cage();
  History h;
  PoseEdit e;
  e.begin(d, Which::Cage);
  e.preview(d, moved(d.cage.posed, 0.1));
  d.set_control(Which::Cage, box(2), cd::editor::cage_edges(*box(2)), "another box");  // same size, new version
  const MatrixX3d fresh = d.cage.posed;
  EXPECT_EQ(e.target(d), nullptr);
  EXPECT_FALSE(e.preview(d, moved(fresh, 0.5)));
  e.cancel(d);
  EXPECT_EQ(d.cage.posed, fresh);
  e.begin(d, Which::Cage);
  e.preview(d, moved(fresh, 0.1));
  d.remove_control(Which::Cage);
  EXPECT_FALSE(e.commit(d, h, "Move"));
  EXPECT_EQ(h.undo_size(), 0u);
}

// A new rest shape that keeps the pose (a drag in rest mode) gives the cage
// a new version; followed, the edit goes on and ends under the new version.
TEST(PoseEdit, ARestShapeEditThatKeepsThePoseIsFollowed) {
  Document d = with_cage();
  History h;
  const MatrixX3d start = d.cage.posed;
  PoseEdit e;
  e.begin(d, Which::Cage);
  e.preview(d, moved(start, 0.1));
  const std::uint64_t old = d.cage.version;
  auto rest = std::make_shared<Control>(*d.cage.rest);
  rest->points = moved(rest->points, 0.1);
  d.set_control(Which::Cage, rest, d.cage.edges, d.cage.source, true);
  EXPECT_EQ(e.target(d), nullptr);  // not followed: stale
  e.follow_version(Which::Lattice, old, d.cage.version);  // another control: no change
  EXPECT_EQ(e.target(d), nullptr);
  e.follow_version(Which::Cage, old, d.cage.version);
  EXPECT_EQ(e.target(d), &d.cage);
  EXPECT_TRUE(e.preview(d, moved(start, 0.2)));
  ASSERT_TRUE(e.commit(d, h, "Move"));
  EXPECT_EQ(h.undo_back()->version, d.cage.version);
  EXPECT_EQ(h.undo_back()->before, start);
  EXPECT_EQ(h.undo_back()->after, moved(start, 0.2));
}

TEST(PoseEdit, ALocalCageIsHeldByItsVersion) {
  Document d = with_cage();
  History h;
  cd::SessionCage meta;
  meta.path = "a.obj";
  d.add_local(box(1), meta);
  d.add_local(box(1), meta);
  const std::uint64_t second = d.locals[1].state.version;
  const MatrixX3d start = d.locals[1].state.posed;
  PoseEdit e;
  e.begin(d, Which::Local, second);
  ASSERT_TRUE(e.active());
  EXPECT_TRUE(e.preview(d, moved(start, 0.4)));
  EXPECT_EQ(d.locals[0].state.posed, box(1)->points);  // the other local cage stays
  d.remove_local(0);  // the held cage moves to index 0 and stays held
  EXPECT_EQ(e.target(d), &d.locals[0].state);
  ASSERT_TRUE(e.commit(d, h, "Move"));
  EXPECT_EQ(h.undo_back()->which, Which::Local);
  EXPECT_EQ(h.undo_back()->version, second);
  EXPECT_EQ(h.undo_back()->before, start);
  e.begin(d, Which::Local, second);
  e.preview(d, moved(start, 0.9));
  d.remove_local(0);
  EXPECT_FALSE(e.commit(d, h, "Move"));
  EXPECT_EQ(h.undo_size(), 1u);
}

}  // namespace
