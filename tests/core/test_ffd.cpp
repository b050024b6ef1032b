// FFD lattices (Sederberg & Parry 1986): Bernstein and uniform cubic B-spline
// bases behind the deformer seam, and the lattice OBJ format.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/deformer.hpp"
#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/lattice.hpp"
#include "core/methods/ffd.hpp"
#include "test_util.hpp"

namespace {

using cd::MatrixX3d;

// Random points in a box (the seed this file's tests were written with).
MatrixX3d random_points(int n, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                        unsigned seed = 7) {
  return cd::test::random_points(n, lo, hi, seed);
}

cd::Mesh point_mesh(const MatrixX3d& X) {
  cd::Mesh m;
  m.V = X;
  return m;
}

// Deformed positions of mesh for the posed lattice points, through the seam.
MatrixX3d ffd_deform(const cd::Mesh& mesh, const cd::Control& rest, const MatrixX3d& posed,
                     const std::string& basis, cd::Binding* out_binding = nullptr) {
  const cd::Deformer* d = cd::find_deformer("ffd");
  EXPECT_NE(d, nullptr);
  cd::BindOptions o;
  o.basis = basis;
  cd::Progress progress;
  cd::Binding b = d->bind(mesh, rest, o, progress);
  cd::Control pose = rest;
  pose.points = posed;
  cd::MatrixX3f P;
  d->deform(b, pose, P);
  if (out_binding) *out_binding = b;
  return P.cast<double>();
}

class FfdBases : public ::testing::TestWithParam<std::string> {};

TEST_P(FfdBases, RestLatticeIsIdentity) {
  const MatrixX3d X = random_points(2000, Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d(2, 1, 2.5));
  const cd::LatticeSpec spec = cd::fit_lattice(X, {4, 3, 5});
  const cd::Control rest = cd::make_lattice(spec);
  const MatrixX3d P = ffd_deform(point_mesh(X), rest, rest.points, GetParam());
  const double diag = spec.extent.norm();
  EXPECT_LT((P - X).rowwise().norm().maxCoeff(), 1e-6 * diag);
}

TEST_P(FfdBases, AffineMapOfLatticeIsReproduced) {
  const MatrixX3d X = random_points(2000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 1));
  const cd::LatticeSpec spec = cd::fit_lattice(X, {3, 5, 4}, 0.1);
  const cd::Control rest = cd::make_lattice(spec);
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, 0.0, 0.8, 0.4, 0.2, -0.5, 1.5;
  const Eigen::RowVector3d t(0.5, -2.0, 3.0);
  const MatrixX3d posed = (rest.points * A.transpose()).rowwise() + t;
  const MatrixX3d expected = (X * A.transpose()).rowwise() + t;
  const MatrixX3d P = ffd_deform(point_mesh(X), rest, posed, GetParam());
  EXPECT_LT((P - expected).rowwise().norm().maxCoeff(), 1e-5 * spec.extent.norm());
}

TEST_P(FfdBases, WeightsArePartitionOfUnityAndReproducePosition) {
  const MatrixX3d X = random_points(500, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 3);
  const cd::LatticeSpec spec = cd::fit_lattice(X, {5, 2, 3});
  const cd::Control rest = cd::make_lattice(spec);
  const auto W = cd::ffd_weights(X, spec, cd::parse_ffd_basis(GetParam()));
  const Eigen::VectorXd sums = W * Eigen::VectorXd::Ones(spec.num_points());
  EXPECT_LT((sums.array() - 1.0).abs().maxCoeff(), 1e-12);
  const MatrixX3d P = W * rest.points;
  EXPECT_LT((P - X).rowwise().norm().maxCoeff(), 1e-12 * spec.extent.norm() + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Ffd, FfdBases, ::testing::Values("bernstein", "bspline"));

TEST(Ffd, BernsteinWeightsAreNonNegativeAndDense) {
  const MatrixX3d X = random_points(300, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const cd::LatticeSpec spec = cd::fit_lattice(X, {3, 3, 3});
  const auto W = cd::ffd_weights(X, spec, cd::FfdBasis::Bernstein);
  for (int r = 0; r < W.rows(); ++r) {
    EXPECT_EQ(W.row(r).nonZeros(), spec.num_points());
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(W, r); it; ++it)
      EXPECT_GE(it.value(), 0.0);
  }
}

TEST(Ffd, BSplineHasAtMost64WeightsStoredPerAxis) {
  const MatrixX3d X = random_points(1000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const cd::LatticeSpec spec = cd::fit_lattice(X, {8, 8, 8});
  cd::Binding b;
  const cd::Control rest = cd::make_lattice(spec);
  ffd_deform(point_mesh(X), rest, rest.points, "bspline", &b);
  EXPECT_EQ(b.dense.size(), 0);
  ASSERT_FALSE(b.separable.empty());
  EXPECT_EQ(b.separable.stride(), 12);  // 4 weights per axis: 12 floats a row, not 64 pairs
  const cd::MatrixXdR W = b.weights();
  for (int r = 0; r < W.rows(); ++r) EXPECT_LE((W.row(r).array() != 0.0).count(), 64);
}

// The stored binding, expanded, is the weight matrix assembled point by point
// from the 1-D bases (ffd_weights), zero rows outside included; the per-frame
// product equals that matrix times the displacement, formed here in double;
// and the weight view's sums over a selection are its column sums.
TEST_P(FfdBases, StoredWeightsAreTheAssembledMatrixAndDeformIsItsProduct) {
  // Points inside and up to 20% beyond a non-cubic lattice, so rows at the
  // borders (folded B-spline weights) and outside rows both occur.
  const MatrixX3d X = random_points(3000, Eigen::Vector3d(-0.2, -0.2, -0.2), Eigen::Vector3d(1.2, 1.2, 1.2));
  const MatrixX3d inner = random_points(200, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 11);
  cd::LatticeSpec spec = cd::fit_lattice(inner, {5, 3, 6});
  const cd::Control rest = cd::make_lattice(spec);
  std::vector<char> outside;
  const auto ref = cd::ffd_weights(X, spec, GetParam() == "bspline" ? cd::FfdBasis::BSpline : cd::FfdBasis::Bernstein, &outside);
  ASSERT_GT(std::count(outside.begin(), outside.end(), 1), 100);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  MatrixX3d posed = rest.points;
  for (int i = 0; i < posed.rows(); ++i)
    for (int a = 0; a < 3; ++a) posed(i, a) += u(rng);
  cd::Binding b;
  const MatrixX3d P = ffd_deform(point_mesh(X), rest, posed, GetParam(), &b);
  const cd::MatrixXdR W = b.weights();
  const Eigen::MatrixXd R = Eigen::MatrixXd(ref);
  EXPECT_LT((W - R).cwiseAbs().maxCoeff(), 1e-6);
  const MatrixX3d expect = X + R * (posed - rest.points);
  EXPECT_LT((P - expect).cwiseAbs().maxCoeff(), 1e-5);
  const std::vector<int> sel = {0, 7, static_cast<int>(posed.rows()) - 1};
  const std::vector<float> sums = b.weight_sums(sel);
  ASSERT_EQ(sums.size(), size_t(X.rows()));
  for (int v = 0; v < X.rows(); ++v) EXPECT_NEAR(sums[v], R(v, 0) + R(v, 7) + R(v, sel[2]), 1e-6);
}

// Moving one B-spline control point moves exactly the vertices inside its
// support: |x - x_a| < 2 cells on every axis.
TEST(Ffd, BSplineControlPointMovesOnlyItsSupport) {
  const MatrixX3d X = random_points(20000, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  const cd::LatticeSpec spec = cd::fit_lattice(X, {8, 8, 8}, 0.0);
  const cd::Control rest = cd::make_lattice(spec);
  const int a = 4, bj = 3, c = 5;
  MatrixX3d posed = rest.points;
  posed.row(spec.index(a, bj, c)) += Eigen::RowVector3d(0.3, -0.2, 0.1);
  const MatrixX3d P = ffd_deform(point_mesh(X), rest, posed, "bspline");
  int inside = 0, moved_inside = 0;
  for (int v = 0; v < X.rows(); ++v) {
    const Eigen::Vector3d cell =
        (X.row(v).transpose() - spec.origin).cwiseQuotient(spec.extent).cwiseProduct(
            Eigen::Vector3d(spec.dims[0], spec.dims[1], spec.dims[2]));
    const Eigen::Vector3d dist = (cell - Eigen::Vector3d(a, bj, c)).cwiseAbs();
    const double moved = (P.row(v) - X.row(v)).norm();
    if (dist.maxCoeff() >= 2.0) {
      EXPECT_LT(moved, 1e-6) << "vertex " << v << " outside the support moved";
    } else if (dist.maxCoeff() < 1.5) {  // weight >= B(1.5)^3 ~ 1e-5
      ++inside;
      if (moved > 1e-7) ++moved_inside;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_EQ(moved_inside, inside);
}

TEST(Ffd, VerticesOutsideTheLatticeStayAndAreCounted) {
  MatrixX3d X = random_points(100, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  cd::LatticeSpec spec = cd::fit_lattice(X, {2, 2, 2});
  MatrixX3d Y(X.rows() + 2, 3);
  Y << X, Eigen::RowVector3d(5, 5, 5), Eigen::RowVector3d(-3, 0.5, 0.5);
  const cd::Control rest = cd::make_lattice(spec);
  const MatrixX3d posed = (rest.points * 2.0).rowwise() + Eigen::RowVector3d(1, 0, 0);
  for (const std::string basis : {"bernstein", "bspline"}) {
    cd::Binding b;
    const MatrixX3d P = ffd_deform(point_mesh(Y), rest, posed, basis, &b);
    EXPECT_EQ(b.outside, 2);
    EXPECT_LT((P.row(100) - Y.row(100)).norm(), 1e-6);
    EXPECT_LT((P.row(101) - Y.row(101)).norm(), 1e-6);
    EXPECT_LT((P.row(0) - (2.0 * Y.row(0) + Eigen::RowVector3d(1, 0, 0))).norm(), 1e-5);
  }
}

TEST(Ffd, BadInputIsRejected) {
  const MatrixX3d X = random_points(10, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  EXPECT_THROW(cd::fit_lattice(X, {0, 4, 4}), cd::InvalidInput);
  EXPECT_THROW(cd::fit_lattice(X, {4, 33, 4}), cd::InvalidInput);
  EXPECT_THROW(cd::parse_ffd_basis("nurbs"), cd::InvalidInput);
  // A cage is not a lattice.
  cd::Control cage;
  cage.points = X;
  cd::Progress p;
  EXPECT_THROW(cd::find_deformer("ffd")->bind(point_mesh(X), cage, {}, p), cd::InvalidInput);
}

TEST(Ffd, LatticeObjRoundTripsAndNonGridIsRejected) {
  const auto dir = std::filesystem::temp_directory_path() / "cagedeform_test_ffd";
  std::filesystem::create_directories(dir);
  const MatrixX3d X = random_points(10, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  const cd::LatticeSpec spec = cd::fit_lattice(X, {2, 3, 4});
  const cd::Control rest = cd::make_lattice(spec);
  const std::string path = (dir / "l.obj").string();
  cd::write_lattice_obj(path, spec, rest.points);
  const cd::Control back = cd::load_lattice(path);
  ASSERT_TRUE(back.is_lattice());
  EXPECT_EQ(back.lattice->dims, spec.dims);
  EXPECT_LT((back.points - rest.points).norm(), 1e-12);
  EXPECT_EQ(cd::lattice_edges(spec).size(), size_t(2 * 4 * 5 + 3 * 3 * 5 + 3 * 4 * 4));

  // Without the header the grid is inferred from the points.
  {
    std::ofstream out(dir / "noheader.obj");
    for (int r = 0; r < rest.num_points(); ++r)
      out << "v " << rest.points(r, 0) << ' ' << rest.points(r, 1) << ' ' << rest.points(r, 2)
          << '\n';
  }
  const cd::Control inferred = cd::load_lattice((dir / "noheader.obj").string());
  EXPECT_EQ(inferred.lattice->dims, spec.dims);
  // Shuffled points are not a grid.
  {
    std::ofstream out(dir / "notgrid.obj");
    for (int r = rest.num_points() - 1; r >= 0; --r)
      out << "v " << rest.points(r, 0) + 0.01 * r << ' ' << rest.points(r, 1) << ' '
          << rest.points(r, 2) << '\n';
  }
  EXPECT_THROW(cd::load_lattice((dir / "notgrid.obj").string()), cd::InvalidInput);

  // The header marks a lattice file within its first five lines; a cage,
  // a header further down or a missing file does not.
  EXPECT_TRUE(cd::is_lattice_file(path));
  EXPECT_FALSE(cd::is_lattice_file((dir / "noheader.obj").string()));
  EXPECT_FALSE(cd::is_lattice_file((dir / "missing.obj").string()));
  std::string header;
  {
    std::ifstream in(path);
    std::getline(in, header);
  }
  ASSERT_EQ(header.rfind("# cagedeform lattice dims 2 3 4", 0), 0u) << header;
  for (int comments : {4, 5}) {
    const std::string p = (dir / ("late" + std::to_string(comments) + ".obj")).string();
    std::ofstream out(p);
    for (int i = 0; i < comments; ++i) out << "# written by hand\n";
    out << header << "\nv 0 0 0\n";
    out.close();
    EXPECT_EQ(cd::is_lattice_file(p), comments < 5) << comments << " comment lines first";
  }
  std::filesystem::remove_all(dir);
}

// The 1-D bases against their closed forms, computed here: Bernstein
// C(d,i) t^i (1-t)^(d-i); the uniform cubic B-spline of point i, B(t d - i),
// by the Cox-de Boor recursion on the integer knots i-2 .. i+2, with the
// phantom points -1 and d+1 placed by linear extrapolation (P_-1 = 2 P_0 - P_1).
double binomial(int n, int k) {
  double r = 1.0;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}
// Uniform knots knot0, knot0 + 1, ... (the knots run past the lattice to the
// phantom points, so half-open spans cover t = 1 too).
double cox_de_boor(double x, double knot0, int degree) {
  if (degree == 0) return x >= knot0 && x < knot0 + 1 ? 1.0 : 0.0;
  return (x - knot0) / degree * cox_de_boor(x, knot0, degree - 1) +
         (knot0 + degree + 1 - x) / degree * cox_de_boor(x, knot0 + 1, degree - 1);
}
std::vector<double> bspline_closed_form(int d, double t) {
  const double x = t * d;
  std::vector<double> w(d + 1, 0.0);
  for (int i = -1; i <= d + 1; ++i) {
    const double b = cox_de_boor(x, i - 2.0, 3);
    if (i < 0) {
      w[0] += 2 * b, w[1] -= b;
    } else if (i > d) {
      w[d] += 2 * b, w[d - 1] -= b;
    } else {
      w[i] += b;
    }
  }
  return w;
}

TEST(Ffd, BasesEqualTheirClosedForms) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int d : {1, 2, 3, 4, 7}) {
    for (int trial = 0; trial < 50; ++trial) {
      const double t = trial == 0 ? 0.0 : trial == 1 ? 1.0 : u(rng);
      int idx[40];
      double w[40];
      const int n = cd::ffd_basis_1d(cd::FfdBasis::Bernstein, d, t, idx, w);
      ASSERT_EQ(n, d + 1);
      for (int q = 0; q < n; ++q)
        EXPECT_NEAR(w[q], binomial(d, idx[q]) * std::pow(t, idx[q]) * std::pow(1 - t, d - idx[q]), 1e-13)
            << "bernstein d=" << d << " t=" << t;
      if (d < 3) continue;  // the cubic B-spline needs three cells
      const std::vector<double> ref = bspline_closed_form(d, t);
      std::vector<double> got(d + 1, 0.0);
      const int m = cd::ffd_basis_1d(cd::FfdBasis::BSpline, d, t, idx, w);
      for (int q = 0; q < m; ++q) got[idx[q]] += w[q];
      for (int i = 0; i <= d; ++i) EXPECT_NEAR(got[i], ref[i], 1e-12) << "bspline d=" << d << " t=" << t << " i=" << i;
    }
  }
}

}  // namespace
