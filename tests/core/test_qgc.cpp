// Quad Green coordinates (Thiery, Boubekeur 2022): Green's identity for the
// point (checked with corner normals computed here), similarity reproduction
// on a real mesh in a bent quad cage and next to quad planes, independence of
// how quads are numbered, convergence of the quadrature, angle preservation
// against QMVC, equality with triangle Green coordinates on triangle cages,
// outside points, the deformer seam and cancelling.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include "core/cage.hpp"
#include "core/deformer.hpp"
#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/methods/green.hpp"
#include "core/methods/qgc.hpp"
#include "core/methods/qmvc.hpp"
#include "quad_cages.hpp"
#include "test_util.hpp"

namespace {

using cd::MatrixX3d;
using cd::MatrixX4i;
using cd::MatrixXdR;

cd::QuadGreenCoordinates qgc(const MatrixX3d& X, const cd::Control& c, const cd::QgcOptions& o = {}) {
  cd::Progress progress;
  return cd::quad_green_coordinates(X, c.points, cd::cage_polygons(c), progress, o);
}

// The L of three unit cubes with its corner (2, 1, 1) moved, so three quads
// are twisted, and its corner (0, 2, 0) moved so that a fourth is.
cd::Control bent_l_cage() {
  cd::Control c = cd::test::cube_union_cage({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  for (int i = 0; i < c.points.rows(); ++i) {
    if (c.points.row(i).isApprox(Eigen::RowVector3d(2, 1, 1))) c.points.row(i) << 2.2, 1.15, 1.35;
    if (c.points.row(i).isApprox(Eigen::RowVector3d(0, 2, 0))) c.points.row(i) << -0.1, 2.2, -0.2;
  }
  c.faces = cd::triangulate_polygons(c.polygons);
  return c;
}

// n points drawn in each of the L's three cubes, kept margin inside.
MatrixX3d inside_l(int n, unsigned seed, double margin) {
  const Eigen::Vector3d cube[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  MatrixX3d X(3 * n, 3);
  for (int k = 0; k < 3; ++k)
    X.middleRows(k * n, n) = cd::test::random_points(
        n, cube[k] + Eigen::Vector3d::Constant(margin), cube[k] + Eigen::Vector3d::Constant(1 - margin),
        seed + 7 * k);
  return X;
}

// Points 1e-9 inside the cage from the surfaces of its quads (along the
// patch normal at random (u, v)), on twisted and planar quads alike.
MatrixX3d next_to_quads(const cd::Control& c, int per_quad, double offset, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  MatrixX3d X(c.polygons.rows() * per_quad, 3);
  int row = 0;
  for (int p = 0; p < c.polygons.rows(); ++p)
    for (int i = 0; i < per_quad; ++i) {
      Eigen::Vector3d q[4];
      for (int k = 0; k < 4; ++k) q[k] = c.points.row(c.polygons(p, k)).transpose();
      const double s = u(rng), t = u(rng);
      const Eigen::Vector3d P = (1 - s) * (1 - t) * q[0] + s * (1 - t) * q[1] + s * t * q[2] + (1 - s) * t * q[3];
      const Eigen::Vector3d Ps = (1 - t) * (q[1] - q[0]) + t * (q[2] - q[3]);
      const Eigen::Vector3d Pt = (1 - s) * (q[3] - q[0]) + s * (q[2] - q[1]);
      X.row(row++) = (P - offset * Ps.cross(Pt).normalized()).transpose();
    }
  return X;
}

// sum phi_i c_i + sum psi N for every row, with the test's own normals: unit
// normals of triangles, (c_{k+1} - c_k) x (c_{k-1} - c_k) at quad corners.
MatrixX3d represented(const cd::QuadGreenCoordinates& gc, const MatrixX3d& CV, const MatrixX4i& P) {
  std::vector<Eigen::Vector3d> N;
  for (int p = 0; p < P.rows(); ++p) {
    const int m = P(p, 3) >= 0 ? 4 : 3;
    for (int k = 0; k < (m == 4 ? 4 : 1); ++k) {
      const Eigen::Vector3d a = CV.row(P(p, k)), b = CV.row(P(p, (k + 1) % m)), d = CV.row(P(p, (k + m - 1) % m));
      const Eigen::Vector3d n = (b - a).cross(d - a);
      N.push_back(m == 4 ? n : n.normalized());
    }
  }
  MatrixX3d R = gc.phi * CV;
  for (int i = 0; i < R.rows(); ++i)
    for (size_t j = 0; j < N.size(); ++j) R.row(i) += gc.psi(i, j) * N[j].transpose();
  return R;
}

struct Similarity {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  double s = 1.6;
  Eigen::RowVector3d t{0.7, -3.0, 2.0};
  MatrixX3d apply(const MatrixX3d& X) const { return ((X * R.transpose()) * s).rowwise() + t; }
};

TEST(Qgc, RepresentsThePointInsideIncludingNextToTwistedQuads) {
  const cd::Control c = bent_l_cage();
  MatrixX3d X(300 + 6 * c.polygons.rows(), 3);
  X << inside_l(100, 3, 0.02), next_to_quads(c, 6, 1e-9, 5);
  const cd::QuadGreenCoordinates gc = qgc(X, c);
  for (int i = 0; i < X.rows(); ++i) ASSERT_FALSE(gc.outside[i]) << "point " << i;
  const double size = cd::bounding_box(c.points).diagonal();
  const double residual = (represented(gc, c.points, c.polygons) - X).rowwise().norm().maxCoeff();
  std::cout << "QGC identity residual " << residual / size << " of the cage's size\n";
  EXPECT_LT(residual, 1e-9 * size);
  EXPECT_LT((gc.phi.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-9);
}

TEST(Qgc, SimilarityReproducedOnARealMeshInABentQuadCage) {
  const cd::Mesh& mesh = cd::test::test_mesh("armadillo");
  const cd::Box box = cd::bounding_box(mesh.V);
  const double diag = box.diagonal();
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.05 * diag);
  cd::Control c = cd::make_box_cage(box.min - pad, box.max + pad, 3);
  // Push every cage vertex outward by a random 0..6 % of the diagonal: the
  // quads bend and still enclose the mesh.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 0.06 * diag);
  const Eigen::RowVector3d centre = (0.5 * (box.min + box.max)).transpose();
  for (int i = 0; i < c.points.rows(); ++i)
    c.points.row(i) += u(rng) * (c.points.row(i) - centre).normalized();
  c.faces = cd::triangulate_polygons(c.polygons);
  const cd::QuadGreenCoordinates gc = qgc(mesh.V, c);
  int outside = 0;
  for (char o : gc.outside) outside += o;
  EXPECT_EQ(outside, 0);
  const Similarity f;
  EXPECT_EQ((cd::qgc_deform(gc, mesh.V, c.points, c.points, c.polygons) - mesh.V).cwiseAbs().maxCoeff(), 0.0);
  const MatrixX3d P = cd::qgc_deform(gc, mesh.V, c.points, f.apply(c.points), c.polygons);
  const double err = (P - f.apply(mesh.V)).rowwise().norm().maxCoeff();
  std::cout << "armadillo, similarity by QGC in double: " << err / (diag * f.s) << " of the posed diagonal\n";
  EXPECT_LT(err, 1e-6 * diag * f.s);

  // Through the seam (weights stored in float): the rest pose is exact.
  const cd::Deformer* d = cd::find_deformer("qgc");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->handles_quads());
  cd::Progress progress;
  const cd::Binding b = d->bind(mesh, c, {}, progress);
  EXPECT_EQ(b.psi.cols(), 4 * c.polygons.rows());
  EXPECT_TRUE(b.quad_note.empty());
  MatrixX3d rest;
  d->deform(b, c, rest);
  EXPECT_EQ((rest - mesh.V).cwiseAbs().maxCoeff(), 0.0);
  cd::Control posed = c;
  posed.points = f.apply(c.points);
  MatrixX3d Pf;
  d->deform(b, posed, Pf);
  const double errf = (Pf - f.apply(mesh.V)).rowwise().norm().maxCoeff();
  std::cout << "through the seam (float weights): " << errf / (diag * f.s) << "\n";
  EXPECT_LT(errf, 1e-6 * diag * f.s);
}

TEST(Qgc, SimilarityReproducedWithin1e9OfQuadPlanes) {
  // The plain L (planar quads) and the bent one: points 1e-9 inside and
  // 1e-9 outside each quad, exactly on them, at the cage's vertices and at
  // the midpoints of the quads' edges.
  for (const cd::Control& c : {cd::test::cube_union_cage({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), bent_l_cage()}) {
    const int nq = static_cast<int>(c.polygons.rows());
    MatrixX3d X(3 * 4 * nq + c.points.rows() + 4 * nq, 3);
    MatrixX3d mid(4 * nq, 3);
    for (int p = 0; p < nq; ++p)
      for (int k = 0; k < 4; ++k)
        mid.row(4 * p + k) = 0.5 * (c.points.row(c.polygons(p, k)) + c.points.row(c.polygons(p, (k + 1) % 4)));
    X << next_to_quads(c, 4, 1e-9, 9), next_to_quads(c, 4, -1e-9, 10), next_to_quads(c, 4, 0.0, 11), c.points,
        mid;
    const cd::QuadGreenCoordinates gc = qgc(X, c);
    const Similarity f;
    const double diag = cd::bounding_box(c.points).diagonal();
    const MatrixX3d P = cd::qgc_deform(gc, X, c.points, f.apply(c.points), c.polygons);
    EXPECT_LT((P - f.apply(X)).rowwise().norm().maxCoeff(), 1e-6 * diag);
    EXPECT_TRUE(gc.phi.allFinite() && gc.psi.allFinite());
  }
}

TEST(Qgc, RenumberingQuadCornersChangesNothing) {
  const cd::Control c = bent_l_cage();
  const cd::Control r = cd::test::relabelled(c);
  MatrixX3d X(180 + 2 * c.polygons.rows(), 3);
  X << inside_l(60, 23, 0.01), next_to_quads(c, 2, 1e-7, 3);
  const cd::QuadGreenCoordinates a = qgc(X, c), b = qgc(X, r);
  EXPECT_LT((a.phi - b.phi).cwiseAbs().maxCoeff(), 1e-9);
  // Corner k of a relabelled quad is corner k + 1 of the original.
  double worst = 0.0;
  for (int p = 0; p < c.polygons.rows(); ++p)
    for (int k = 0; k < 4; ++k)
      worst = std::max(worst, (a.psi.col(4 * p + (k + 1) % 4) - b.psi.col(4 * p + k)).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-9);
  // Triangle Green coordinates on the fan split see the other diagonal.
  cd::Progress progress;
  const cd::GreenCoordinates g = cd::green_coordinates(X, c.points, c.faces, progress);
  const cd::GreenCoordinates gr = cd::green_coordinates(X, r.points, r.faces, progress);
  EXPECT_GT((g.phi - gr.phi).cwiseAbs().maxCoeff(), 1e-3) << "the split should matter to Green";
}

TEST(Qgc, RefiningTheQuadratureChangesLessThanTheStatedError) {
  // qgc.hpp: a finer rule, a larger ratio and a deeper tree change the
  // weights by less than 1e-7, next to twisted quads too.
  const cd::Control c = bent_l_cage();
  MatrixX3d X(150 + 6 * c.polygons.rows(), 3);
  X << inside_l(50, 31, 0.01), next_to_quads(c, 2, 1e-3, 4), next_to_quads(c, 2, 1e-6, 5),
      next_to_quads(c, 2, 1e-9, 6);
  const cd::QuadGreenCoordinates base = qgc(X, c);
  cd::QgcOptions finer;
  finer.gauss = 12;
  finer.max_depth = 16;
  finer.ratio = 3.0;
  const cd::QuadGreenCoordinates fine = qgc(X, c, finer);
  const double dphi = (base.phi - fine.phi).cwiseAbs().maxCoeff();
  const double dpsi = (base.psi - fine.psi).cwiseAbs().maxCoeff();
  EXPECT_LT(dphi, 1e-7);
  EXPECT_LT(dpsi, 1e-7);
  // And the coarsest rule is measurably worse: the test can see a change.
  cd::QgcOptions coarse;
  coarse.gauss = 2;
  const double dcoarse = (qgc(X, c, coarse).phi - fine.phi).cwiseAbs().maxCoeff();
  EXPECT_GT(dcoarse, 10 * dphi);
  std::cout << "QGC weights change by " << dphi << " (phi), " << dpsi << " (psi) when refined; "
            << dcoarse << " with 2 x 2 points\n";
}

// Mean over the triangles of F of the largest change of one of their angles
// (each angle as atan2(|e1 x e2|, e1 . e2)).
double worst_angle_change_mean(const MatrixX3d& A, const MatrixX3d& B, const cd::MatrixX3i& F) {
  double total = 0.0;
  for (int t = 0; t < F.rows(); ++t) {
    double worst = 0.0;
    for (int k = 0; k < 3; ++k) {
      const int i = F(t, k), j = F(t, (k + 1) % 3), l = F(t, (k + 2) % 3);
      const Eigen::Vector3d a1 = A.row(j) - A.row(i), a2 = A.row(l) - A.row(i);
      const Eigen::Vector3d b1 = B.row(j) - B.row(i), b2 = B.row(l) - B.row(i);
      const double ta = std::atan2(a1.cross(a2).norm(), a1.dot(a2));
      const double tb = std::atan2(b1.cross(b2).norm(), b1.dot(b2));
      worst = std::max(worst, std::abs(ta - tb));
    }
    total += worst;
  }
  return total / F.rows();
}

TEST(Qgc, KeepsAnglesBetterThanQmvcUnderAStretchOfTheCage) {
  const cd::Mesh& mesh = cd::test::test_mesh("cow");
  const cd::Box box = cd::bounding_box(mesh.V);
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.05 * box.diagonal());
  const cd::Control c = cd::make_box_cage(box.min - pad, box.max + pad, 3);
  const cd::QuadGreenCoordinates gc = qgc(mesh.V, c);
  cd::Progress progress;
  const MatrixXdR W = cd::quad_mean_value_coordinates(mesh.V, c.points, c.polygons, progress);
  const Eigen::RowVector3d centre = (0.5 * (box.min + box.max)).transpose();
  for (const Eigen::Vector3d& stretch : {Eigen::Vector3d(2.0, 1, 1), Eigen::Vector3d(1.6, 0.7, 1.3)}) {
    const MatrixX3d posed = ((c.points.rowwise() - centre) * stretch.asDiagonal()).rowwise() + centre;
    const MatrixX3d Pg = cd::qgc_deform(gc, mesh.V, c.points, posed, c.polygons);
    const MatrixX3d Pq = W * posed;
    const double dg = worst_angle_change_mean(mesh.V, Pg, mesh.F);
    const double dq = worst_angle_change_mean(mesh.V, Pq, mesh.F);
    std::cout << "stretch " << stretch.transpose() << ": mean worst angle change QGC " << dg << ", QMVC "
              << dq << " rad\n";
    EXPECT_LT(dg, 0.8 * dq) << "stretch " << stretch.transpose();
  }
}

TEST(Qgc, EqualsTriangleGreenOnATriangleCage) {
  const cd::Mesh& mesh = cd::test::test_mesh("bunny00");
  const cd::Control c = cd::test::enclosing_cage(mesh.V, 12, 7);
  ASSERT_EQ(c.num_quads(), 0);
  // The mesh, and points outside the cage (the continuous extension).
  const cd::Box box = cd::bounding_box(c.points);
  const int n = mesh.num_vertices() / 4;
  MatrixX3d X(n + 50, 3);
  X << mesh.V.topRows(n), cd::test::random_points(50, box.max, box.max + (box.max - box.min), 5);
  cd::Progress progress;
  const cd::GreenCoordinates g = cd::green_coordinates(X, c.points, c.faces, progress);
  const cd::QuadGreenCoordinates q = qgc(X, c);
  EXPECT_LT((g.phi - q.phi).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((g.psi - q.psi).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(g.outside, q.outside);
  EXPECT_GT(std::count(q.outside.begin(), q.outside.end(), char(1)), 40);
}

TEST(Qgc, OutsidePointsAreFlaggedAndFollowSimilarities) {
  const cd::Control c = bent_l_cage();
  // Beyond the bent quads, and in the L's notch (outside, concave side).
  MatrixX3d X(60, 3);
  X << cd::test::random_points(30, Eigen::Vector3d(2.3, 0.2, 0.2), Eigen::Vector3d(3.0, 0.9, 0.9), 1),
      cd::test::random_points(30, Eigen::Vector3d(1.1, 1.2, 0.1), Eigen::Vector3d(1.9, 1.9, 0.9), 2);
  const cd::QuadGreenCoordinates gc = qgc(X, c);
  for (int i = 0; i < X.rows(); ++i) EXPECT_TRUE(gc.outside[i]) << "point " << i;
  const double diag = cd::bounding_box(c.points).diagonal();
  EXPECT_LT((represented(gc, c.points, c.polygons) - X).rowwise().norm().maxCoeff(), 1e-9 * diag);
  const Similarity f;
  const MatrixX3d P = cd::qgc_deform(gc, X, c.points, f.apply(c.points), c.polygons);
  EXPECT_LT((P - f.apply(X)).rowwise().norm().maxCoeff(), 1e-6 * diag);
}

TEST(Qgc, ACancelledBindThrows) {
  const cd::Control c = bent_l_cage();
  cd::Progress progress;
  progress.cancel();
  EXPECT_THROW(cd::quad_green_coordinates(inside_l(500, 1, 0.1), c.points, c.polygons, progress),
               cd::Cancelled);
}

}  // namespace

// Through the deformer seam on a cage of triangles only: the qgc method's
// posed mesh is the quadrature path's (quad_green_coordinates with the
// quadrature path's displacement in double, qgc_deform) and triangle Green's.
TEST(Qgc, TriangleCageThroughTheSeamEqualsTheQuadraturePath) {
  const cd::Mesh& full = cd::test::test_mesh("bunny00");
  cd::Mesh mesh;
  mesh.V = full.V.topRows(full.num_vertices() / 8);
  const cd::Control rest = cd::test::enclosing_cage(full.V, 12, 7);
  ASSERT_EQ(rest.num_quads(), 0);
  cd::Control posed = rest;
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 0.05 * cd::bounding_box(rest.points).diagonal());
  for (int i = 0; i < posed.num_points(); ++i)
    for (int a = 0; a < 3; ++a) posed.points(i, a) += jitter(rng);
  cd::Progress progress;
  const cd::Deformer* q = cd::find_deformer("qgc");
  const cd::Deformer* g = cd::find_deformer("green");
  const cd::Binding bq = q->bind(mesh, rest, {}, progress);
  const cd::Binding bg = g->bind(mesh, rest, {}, progress);
  EXPECT_EQ(bq.method, "qgc");
  MatrixX3d Pq, Pg;
  q->deform(bq, posed, Pq);
  g->deform(bg, posed, Pg);
  const MatrixX3d Pexact =
      cd::qgc_deform(qgc(mesh.V, rest), mesh.V, rest.points, posed.points, cd::cage_polygons(rest));
  const double diag = cd::bounding_box(mesh.V).diagonal();
  EXPECT_LT((Pq - Pg).cwiseAbs().maxCoeff(), 1e-12 * diag);
  EXPECT_LT((Pq - Pexact).rowwise().norm().maxCoeff(), 1e-5 * diag);
}
