// Soft selection falloff and mirror pairs: profiles, weighted transforms,
// automatic pairs on a symmetric cage (involution, reflection, on-plane
// points), unpaired points reported, and mirrored edits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <numbers>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/selection_tools.hpp"

namespace {

using cd::MatrixX3d;

TEST(SoftSelection, FalloffProfiles) {
  for (cd::Falloff f : {cd::Falloff::Smooth, cd::Falloff::Cosine, cd::Falloff::Linear}) {
    EXPECT_DOUBLE_EQ(cd::falloff_weight(0.0, 2.0, f), 1.0);
    EXPECT_DOUBLE_EQ(cd::falloff_weight(2.0, 2.0, f), 0.0);
    EXPECT_DOUBLE_EQ(cd::falloff_weight(3.0, 2.0, f), 0.0);
    double prev = 1.0;
    for (double d = 0.05; d < 2.0; d += 0.05) {
      const double w = cd::falloff_weight(d, 2.0, f);
      EXPECT_LT(w, prev);
      EXPECT_GT(w, 0.0);
      prev = w;
    }
    EXPECT_EQ(cd::parse_falloff(cd::falloff_name(f)), f);
  }
  EXPECT_DOUBLE_EQ(cd::falloff_weight(1.0, 2.0, cd::Falloff::Smooth), 0.5625);  // (1 - 1/4)^2
  EXPECT_NEAR(cd::falloff_weight(1.0, 2.0, cd::Falloff::Cosine), 0.5, 1e-15);
  // Smooth is flat at the rim (C1 join with 0): slope ~0 just inside r.
  EXPECT_LT(cd::falloff_weight(1.999, 2.0, cd::Falloff::Smooth), 1e-5);
  EXPECT_THROW(cd::parse_falloff("gauss"), cd::InvalidInput);
}

TEST(SoftSelection, WeightsUseDistanceToNearestSelected) {
  MatrixX3d P(5, 3);
  P << 0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 10, 0, 0;
  const Eigen::VectorXd w = cd::soft_selection_weights(P, {0, 4}, 2.0, cd::Falloff::Linear);
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_DOUBLE_EQ(w[4], 1.0);
  EXPECT_DOUBLE_EQ(w[1], 0.5);
  EXPECT_DOUBLE_EQ(w[2], 0.0);
  EXPECT_DOUBLE_EQ(w[3], 0.0);
  const Eigen::VectorXd hard = cd::soft_selection_weights(P, {1}, 0.0);
  EXPECT_EQ(hard.sum(), 1.0);
  EXPECT_EQ(hard[1], 1.0);
  EXPECT_THROW(cd::soft_selection_weights(P, {7}, 1.0), cd::InvalidInput);
  EXPECT_THROW(cd::soft_selection_weights(P, {0}, -1.0), cd::InvalidInput);
}

TEST(SoftSelection, WeightedTransformMovesByWeightShare) {
  MatrixX3d start(3, 3);
  start << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  Eigen::VectorXd w(3);
  w << 1.0, 0.5, 0.0;
  Eigen::Affine3d delta = Eigen::Affine3d::Identity();
  delta.translate(Eigen::Vector3d(0, 0, 2));
  delta.rotate(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  MatrixX3d out;
  cd::apply_weighted_transform(out, start, w, delta);
  EXPECT_TRUE(out.row(0).isApprox((delta * Eigen::Vector3d(1, 0, 0)).transpose()));
  EXPECT_TRUE(out.row(1).isApprox(
      (0.5 * (Eigen::Vector3d(0, 1, 0) + delta * Eigen::Vector3d(0, 1, 0))).transpose()));
  EXPECT_TRUE(out.row(2).isApprox(start.row(2)));
}

TEST(Mirror, PairsOnSymmetricBoxCage) {
  const cd::Control cage =
      cd::make_box_cage(Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(3, 2, 1), 3);
  for (int axis = 0; axis < 3; ++axis) {
    const double plane = cd::mirror_plane_center(cage.points, axis);
    const cd::MirrorMap map = cd::find_mirror_pairs(cage.points, axis, plane, 1e-6);
    EXPECT_TRUE(map.complete()) << map.report();
    int on_plane = 0;
    for (int i = 0; i < cage.num_points(); ++i) {
      const int j = map.partner[i];
      ASSERT_GE(j, 0);
      EXPECT_EQ(map.partner[j], i);  // an involution
      EXPECT_LT((cd::reflect(cage.points.row(i).transpose(), axis, plane) -
                 cage.points.row(j).transpose()).norm(), 1e-9);
      if (j == i) {
        ++on_plane;
        EXPECT_NEAR(cage.points(i, axis), plane, 1e-9);
      }
    }
    EXPECT_EQ(on_plane, map.on_plane);
  }
}

TEST(Mirror, ReportsPointsWithoutPartner) {
  MatrixX3d P(5, 3);
  P << -1, 0, 0,   //
      1, 0, 0,     // partner of 0
      0, 5, 0,     // on the plane
      -2, 1, 0,    // partner missing (3 would pair with (2, 1, 0))
      2.5, 1, 0;   // too far from 3's reflection
  const cd::MirrorMap map = cd::find_mirror_pairs(P, 0, 0.0, 0.1);
  EXPECT_EQ(map.partner[0], 1);
  EXPECT_EQ(map.partner[1], 0);
  EXPECT_EQ(map.partner[2], 2);
  EXPECT_EQ(map.partner[3], -1);
  EXPECT_EQ(map.partner[4], -1);
  EXPECT_EQ(map.unpaired, (std::vector<int>{3, 4}));
  EXPECT_FALSE(map.complete());
  EXPECT_NE(map.report().find("2 of 5"), std::string::npos) << map.report();
  EXPECT_THROW(cd::find_mirror_pairs(P, 3, 0.0, 0.1), cd::InvalidInput);
  EXPECT_THROW(cd::find_mirror_pairs(P, 0, 0.0, 0.0), cd::InvalidInput);
}

TEST(Mirror, EditIsMirroredAndOnPlanePointsStayOnPlane) {
  const cd::Control cage = cd::make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), 2);
  const cd::MirrorMap map = cd::find_mirror_pairs(cage.points, 0, 0.0, 1e-6);
  ASSERT_TRUE(map.complete());
  int off = -1, on = -1;
  for (int i = 0; i < cage.num_points(); ++i) {
    if (map.partner[i] == i && on < 0) on = i;
    if (map.partner[i] != i && off < 0) off = i;
  }
  ASSERT_GE(off, 0);
  ASSERT_GE(on, 0);
  MatrixX3d P = cage.points;
  P.row(off) += Eigen::RowVector3d(0.3, 0.2, -0.1);
  P.row(on) += Eigen::RowVector3d(0.4, 0.1, 0.0);
  cd::mirror_edit(P, map, {off, on});
  const int j = map.partner[off];
  EXPECT_NEAR(P(j, 0), -P(off, 0), 1e-12);
  EXPECT_NEAR(P(j, 1), P(off, 1), 1e-12);
  EXPECT_NEAR(P(j, 2), P(off, 2), 1e-12);
  EXPECT_NEAR(P(on, 0), 0.0, 1e-12);
  EXPECT_NEAR(P(on, 1), cage.points(on, 1) + 0.1, 1e-12);
  // Untouched points stay.
  int same = 0;
  for (int i = 0; i < P.rows(); ++i)
    if (i != off && i != j && i != on && P.row(i) == cage.points.row(i)) ++same;
  EXPECT_EQ(same, P.rows() - 3);
  MatrixX3d wrong = MatrixX3d::Zero(3, 3);
  EXPECT_THROW(cd::mirror_edit(wrong, map, {0}), cd::InvalidInput);
}

}  // namespace

// shape_mirror_pairs scales its tolerance with the shape: a box cage with a
// pair of inner points pairs alike in millimetres, metres and kilometres, at
// the origin and 1e4 from it; moving one inner point by 0.5e-4 of the
// diagonal (computed here from the corners) keeps the pair, by 3e-4 breaks it.
TEST(Mirror, ShapePairsAlikeInAnyUnitAndFarFromTheOrigin) {
  const cd::Control cage = cd::make_box_cage(Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(3, 2, 1), 3);
  const int n = cage.num_points();
  for (const double scale : {1e-3, 1.0, 1e3}) {
    for (const double offset : {0.0, 1e4}) {
      for (int axis = 0; axis < 3; ++axis) {
        const double diagonal = scale * std::sqrt(3.0 * 16.0);  // the box is 4 by 4 by 4
        const double plane = offset + scale * (axis == 0 ? 1.0 : axis == 1 ? 0.0 : -1.0);
        Eigen::RowVector3d q = Eigen::RowVector3d::Constant(offset) + scale * Eigen::RowVector3d(0.7, 0.3, -0.8);
        Eigen::RowVector3d mate = q;
        mate(axis) = 2.0 * plane - q(axis);
        MatrixX3d P(n + 2, 3);
        P.topRows(n) = (cage.points * scale).array() + offset;
        P.row(n) = q;
        P.row(n + 1) = mate;
        const cd::MirrorMap map = cd::shape_mirror_pairs(P, axis);
        ASSERT_TRUE(map.complete()) << map.report() << " scale " << scale << " offset " << offset;
        EXPECT_EQ(map.partner[n], n + 1);
        EXPECT_NEAR(map.plane, plane, 1e-9 * std::max(1.0, offset));
        const int across = (axis + 1) % 3;  // along the plane: the box and its mid-plane stay
        for (const auto& [moved_by, paired] : {std::pair{0.5e-4, true}, std::pair{3e-4, false}}) {
          MatrixX3d Q = P;
          Q(n + 1, across) += moved_by * diagonal;
          const cd::MirrorMap m = cd::shape_mirror_pairs(Q, axis);
          EXPECT_EQ(m.partner[n] == n + 1, paired) << "scale " << scale << " offset " << offset << " by " << moved_by;
          EXPECT_EQ(m.unpaired.size(), paired ? 0u : 2u);
        }
      }
    }
  }
  EXPECT_THROW(cd::shape_mirror_pairs(cage.points, -1), cd::InvalidInput);
}
