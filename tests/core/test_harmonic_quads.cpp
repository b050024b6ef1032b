// Harmonic coordinates on quad cages: the boundary values are bilinear on
// each quad, not linear on the triangles of a split.
//
// Checked with the test's own closed forms: on a box the trilinear weights
// are harmonic (a product of functions linear in one coordinate each) and
// bilinear on its faces, and the grid's stencil is exact for functions linear
// along each axis, so a solve with bilinear boundary values must give the
// trilinear weights at interior points; linear values on a diagonal split do
// not. On an L-shaped quad cage, splitting each quad along the other
// diagonal must not change the weights.
#include <gtest/gtest.h>

#include "core/methods/harmonic.hpp"
#include "core/progress.hpp"
#include "quad_cages.hpp"
#include "test_util.hpp"

namespace {

using cd::MatrixX3d;
using V3 = Eigen::Vector3d;

Eigen::MatrixXd raw_weights(const MatrixX3d& X, const cd::Control& cage, bool as_quads, int grid) {
  cd::HarmonicOptions o;
  o.grid = grid;
  o.keep_raw = true;
  o.tolerance = 1e-7;
  o.max_iterations = 400;
  if (as_quads) o.polygons = cage.polygons;
  cd::Progress p;
  return cd::harmonic_coordinates(X, cage.points, cage.faces, o, p).raw.cast<double>();
}

// The trilinear weight of each corner of the cage box [lo, hi] at x; the
// corners are the cage's vertices, in the cage's order.
Eigen::MatrixXd trilinear(const MatrixX3d& X, const MatrixX3d& corners, const V3& lo, const V3& hi) {
  Eigen::MatrixXd W(X.rows(), corners.rows());
  for (int r = 0; r < X.rows(); ++r) {
    const V3 t = (X.row(r).transpose() - lo).cwiseQuotient(hi - lo);
    for (int v = 0; v < corners.rows(); ++v) {
      double w = 1;
      for (int a = 0; a < 3; ++a) w *= corners(v, a) > 0.5 * (lo[a] + hi[a]) ? t[a] : 1 - t[a];
      W(r, v) = w;
    }
  }
  return W;
}

TEST(HarmonicQuads, BoxWithBilinearBoundaryValuesIsTrilinear) {
  const V3 lo(-1.0, 2.0, 0.5), hi(1.0, 3.0, 2.0);
  cd::Control box = cd::test::cube_union_cage({{0, 0, 0}});
  for (int v = 0; v < box.points.rows(); ++v)
    box.points.row(v) = (lo + box.points.row(v).transpose().cwiseProduct(hi - lo)).transpose();
  ASSERT_EQ(box.num_quads(), 6);
  // Interior points at least four cells (grid 32) from every face.
  const V3 margin = 0.2 * (hi - lo);
  const MatrixX3d X = cd::test::random_points(300, lo + margin, hi - margin, 5);
  const Eigen::MatrixXd expect = trilinear(X, box.points, lo, hi);
  const double quads = (raw_weights(X, box, true, 32) - expect).cwiseAbs().maxCoeff();
  const double tris = (raw_weights(X, box, false, 32) - expect).cwiseAbs().maxCoeff();
  RecordProperty("quad_error", std::to_string(quads));
  RecordProperty("triangle_error", std::to_string(tris));
  EXPECT_LT(quads, 1e-5) << "bilinear boundary values should give the trilinear weights";
  EXPECT_GT(tris, 10 * quads) << "linear values on the split should differ (the test can tell)";
}

TEST(HarmonicQuads, WeightsDoNotDependOnTheDiagonalOfTheSplit) {
  // The L-shaped cage: three unit cubes, 14 quads (concave).
  const cd::Control l = cd::test::cube_union_cage({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const cd::Control other = cd::test::relabelled(l);
  ASSERT_NE(l.faces, other.faces);
  MatrixX3d X = cd::test::random_points(600, V3(0.05, 0.05, 0.05), V3(1.95, 1.95, 0.95), 11);
  int n = 0;
  for (int r = 0; r < X.rows(); ++r)
    if (X(r, 0) < 1 || X(r, 1) < 1) X.row(n++) = X.row(r);
  X.conservativeResize(n, 3);
  const double quads = (raw_weights(X, l, true, 32) - raw_weights(X, other, true, 32)).cwiseAbs().maxCoeff();
  const double tris = (raw_weights(X, l, false, 32) - raw_weights(X, other, false, 32)).cwiseAbs().maxCoeff();
  RecordProperty("quad_change", std::to_string(quads));
  RecordProperty("triangle_change", std::to_string(tris));
  EXPECT_LT(quads, 1e-5);
  EXPECT_GT(tris, 1e-3) << "the triangle boundary values should change with the split";
}

}  // namespace
