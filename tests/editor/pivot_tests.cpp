// The gizmo's centre and axes (src/editor/pivot.hpp) on hand-made cases: a
// unit box cage with its top face selected has z = +z, tilted by a rotation
// it turns with it; a box 1e4 from the origin gives the same axes; a lattice,
// nothing selected, and normals that cancel give the world axes; the median
// point, the bounding-box centre and the 3D cursor are worked out by hand.
#include "editor/pivot.hpp"

#include "no_gl_guard.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>

#include "core/cage.hpp"
#include "core/lattice.hpp"

namespace {

using cd::editor::ControlState;
using cd::editor::pivot_point;
using cd::editor::selection_axes;
using cd::editor::selection_centre;

ControlState box_at(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  ControlState c;
  auto r = std::make_shared<cd::Control>(cd::make_box_cage(lo, hi, 1));
  c.posed = r->points;
  c.rest = r;
  c.selected.assign(c.posed.rows(), 0);
  return c;
}

// Selects the points with z above the box's middle: the top face.
void select_top(ControlState& c) {
  const double mid = 0.5 * (c.posed.col(2).minCoeff() + c.posed.col(2).maxCoeff());
  for (int i = 0; i < c.size(); ++i) c.selected[i] = c.posed(i, 2) > mid;
}

void expect_orthonormal(const glm::dmat3& A) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(glm::dot(A[a], A[b]), a == b ? 1.0 : 0.0, 1e-12);
  EXPECT_NEAR(glm::dot(glm::cross(A[0], A[1]), A[2]), 1.0, 1e-12);  // right-handed
}

TEST(Pivot, TheTopFaceOfABoxPointsUp) {
  ControlState c = box_at(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  select_top(c);
  ASSERT_EQ(c.num_selected(), 4);
  const glm::dmat3 A = selection_axes(c);
  expect_orthonormal(A);
  EXPECT_NEAR(A[2].z, 1.0, 1e-12);
}

TEST(Pivot, TheAxesTurnWithTheCageAndIgnoreWhereItIs) {
  ControlState c = box_at(Eigen::Vector3d(1e4 - 1, -1e4 - 2, 5e3 - 0.5), Eigen::Vector3d(1e4 + 1, -1e4 + 2, 5e3 + 0.5));
  select_top(c);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d centre = c.posed.colwise().mean();
  c.posed = ((c.posed.rowwise() - centre) * R.transpose()).rowwise() + centre;
  const glm::dmat3 A = selection_axes(c);
  expect_orthonormal(A);
  const Eigen::Vector3d up = R.col(2);  // the top face's normal, turned
  EXPECT_NEAR(A[2].x, up.x(), 1e-9);
  EXPECT_NEAR(A[2].y, up.y(), 1e-9);
  EXPECT_NEAR(A[2].z, up.z(), 1e-9);
}

TEST(Pivot, WorldAxesWhenThereIsNoNormal) {
  ControlState c = box_at(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(selection_axes(c), glm::dmat3(1.0)) << "nothing selected";
  c.selected.assign(c.size(), 1);  // every face: the normals of a closed box cancel
  EXPECT_EQ(selection_axes(c), glm::dmat3(1.0));
  EXPECT_EQ(selection_axes(ControlState{}), glm::dmat3(1.0)) << "no control";

  ControlState l;
  cd::LatticeSpec spec;
  auto r = std::make_shared<cd::Control>(cd::make_lattice(spec));
  l.posed = r->points;
  l.rest = r;
  l.selected.assign(l.posed.rows(), 1);
  EXPECT_EQ(selection_axes(l), glm::dmat3(1.0)) << "a lattice";
}

TEST(Pivot, MedianBoundingBoxAndCursor) {
  ControlState c = box_at(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  c.posed.row(0) << 0.0, 0.0, 0.0;
  c.posed.row(1) << 3.0, 0.0, 0.0;
  c.posed.row(2) << 0.0, 6.0, 0.0;
  c.selected.assign(c.size(), 0);
  c.selected[0] = c.selected[1] = c.selected[2] = 1;
  const glm::dvec3 median(1.0, 2.0, 0.0), box(1.5, 3.0, 0.0), cursor(7.0, -1.0, 2.5);
  EXPECT_EQ(selection_centre(c), median);
  EXPECT_EQ(pivot_point(c, 0, cursor), median);
  EXPECT_EQ(pivot_point(c, 1, cursor), box);
  EXPECT_EQ(pivot_point(c, 2, cursor), cursor);
  EXPECT_EQ(pivot_point(c, 2, std::nullopt), median) << "no cursor placed: the median point";
  c.selected.assign(c.size(), 0);
  EXPECT_EQ(pivot_point(c, 1, std::nullopt), glm::dvec3(0.0)) << "nothing selected";
}

}  // namespace
