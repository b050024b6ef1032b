// Which of the drawn control's GPU buffers the editor sends again
// (src/editor/control_uploads.hpp), driven by a real Document: a pose edit
// sends the positions alone, a selection the colours alone, a replaced or
// another control all three, no control a clear; a frame without changes and
// a setter given the current value send nothing.
#include "editor/control_uploads.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "core/cage.hpp"
#include "editor/document.hpp"

namespace {

using cd::editor::ControlUploads;
using cd::editor::Document;
using cd::editor::Which;

std::shared_ptr<const cd::Control> box(int n) {
  return std::make_shared<cd::Control>(cd::make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), n));
}

// "tpc": which of topology, positions, colours are sent ('-' for none)
std::string sent(ControlUploads& u, const cd::editor::ControlState* c, const Document& d) {
  const ControlUploads::Parts p = u.update(c, d.shape_serial());
  return std::string(p.topology ? "t" : "-") + (p.positions ? "p" : "-") + (p.colours ? "c" : "-");
}

TEST(ControlUploads, EachChangeSendsWhatItChanged) {
  auto mesh = std::make_shared<cd::Mesh>();
  mesh->V = cd::MatrixX3d::Random(10, 3) * 0.5;
  mesh->F = cd::MatrixX3i::Zero(0, 3);
  Document d;
  d.set_mesh(mesh, "points.obj");
  d.set_control(Which::Cage, box(2), cd::editor::cage_edges(*box(2)), "box");
  d.set_control(Which::Parent, box(1), cd::editor::cage_edges(*box(1)), "coarse");
  ControlUploads u;
  EXPECT_EQ(sent(u, &d.cage, d), "tpc");  // the first frame
  EXPECT_EQ(sent(u, &d.cage, d), "---");

  cd::MatrixX3d p = d.cage.posed;
  p(0, 0) += 0.3;
  ASSERT_TRUE(d.set_pose(Which::Cage, p));
  EXPECT_EQ(sent(u, &d.cage, d), "-p-");
  EXPECT_FALSE(d.set_pose(Which::Cage, p));
  EXPECT_FALSE(d.set_grid(d.grid));
  EXPECT_EQ(sent(u, &d.cage, d), "---");

  d.cage.selected[2] = 1;  // a selection is no document change
  EXPECT_EQ(sent(u, &d.cage, d), "--c");
  EXPECT_EQ(sent(u, &d.cage, d), "---");

  EXPECT_EQ(sent(u, &d.parent, d), "tpc");  // the coarse level is edited instead
  EXPECT_EQ(sent(u, &d.cage, d), "tpc");
  d.set_control(Which::Cage, box(3), cd::editor::cage_edges(*box(3)), "box 3");  // same address, replaced
  EXPECT_EQ(sent(u, &d.cage, d), "tpc");

  EXPECT_EQ(sent(u, nullptr, d), "t--");  // none drawn (vector-field mode): cleared once
  EXPECT_EQ(sent(u, nullptr, d), "---");
  d.remove_control(Which::Parent);
  EXPECT_EQ(sent(u, &d.parent, d), "---");  // an invalid control is none drawn too
  EXPECT_EQ(sent(u, &d.cage, d), "tpc");
}

}  // namespace
