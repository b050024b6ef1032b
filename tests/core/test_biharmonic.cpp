// Biharmonic coordinates (Thiery, Michel, Chen 2024): the closed forms and
// the cage matrix against the plain reference of biharmonic_reference.hpp,
// the deformation's exactness (rest pose, rigid motions, affine maps with
// exact normals), interpolation near cage vertices, smoothness near faces
// and under a bend compared with MVC, and the continuation outside.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "core/cage.hpp"
#include "core/deformer.hpp"
#include "core/methods/biharmonic.hpp"
#include "core/methods/biharmonic_kernel.hpp"
#include "core/methods/mvc.hpp"
#include "core/biharmonic_reference.hpp"
#include "test_util.hpp"

namespace {

using cd::MatrixX3d;
using cd::MatrixX3i;
using cd::MatrixXdR;
using V3 = Eigen::Vector3d;

// A small convex cage around cow (34 vertices, 64 triangles) and a
// non-convex one: the same with every other ring pulled in.
cd::Control small_cage(bool wavy) {
  cd::Control c = cd::make_ellipsoid_cage(cd::test::test_mesh("cow").V, 8, 5, 0.05);
  if (wavy) {
    const V3 mid = cd::bounding_box(c.points).center();
    for (int v = 1; v + 1 < c.num_points(); ++v)
      if (((v - 1) / 8) % 2 == 1) {
        V3 p = c.points.row(v);
        p.head<2>() = mid.head<2>() + 0.8 * (p.head<2>() - mid.head<2>());
        c.points.row(v) = p.transpose();
      }
  }
  return c;
}

// Points to test: cow's vertices (inside), and points 1e-3, 1e-6 and 1e-9 of
// the diagonal inside every face, over its interior.
MatrixX3d probe_points(const cd::Control& cage, int n_mesh) {
  const MatrixX3d& V = cd::test::test_mesh("cow").V;
  const double diag = cd::bounding_box(cage.points).diagonal();
  std::vector<V3> pts;
  for (int i = 0; i < n_mesh; ++i) pts.push_back(V.row((i * 7919) % V.rows()));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.05, 0.9);
  for (int t = 0; t < cage.num_faces(); ++t) {
    const V3 a = cage.points.row(cage.faces(t, 0)), b = cage.points.row(cage.faces(t, 1)),
             c = cage.points.row(cage.faces(t, 2));
    const V3 n = (b - a).cross(c - a).normalized();
    for (double depth : {1e-3, 1e-6, 1e-9}) {
      double s = u(rng), r = u(rng) * (1 - s);
      pts.push_back(a + s * (b - a) + r * (c - a) - depth * diag * n);
    }
  }
  MatrixX3d X(static_cast<int>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) X.row(static_cast<int>(i)) = pts[i].transpose();
  return X;
}

TEST(Biharmonic, ClosedFormsEqualThePlainReference) {
  for (bool wavy : {false, true}) {
    const cd::Control cage = small_cage(wavy);
    const int nc = cage.num_points(), nt = cage.num_faces();
    const cd::bh::CageTerms T = cd::bh::make_cage_terms(cage.points, cage.faces);
    cd::bh::Scratch s;
    s.resize(nc, nt);
    const MatrixX3d X = probe_points(cage, 200);
    std::vector<double> hphi(nc), hpsi(nt), bphi(nc), bpsi(nt);
    double err[4] = {0, 0, 0, 0};
    for (int i = 0; i < X.rows(); ++i) {
      const V3 eta = X.row(i);
      cd::bh::point_terms(eta.data(), cage.points, T, s, -1, hphi.data(), hpsi.data(), bphi.data(), bpsi.data());
      Eigen::VectorXd a, b, c, d;
      cd::test::bhref::coords(eta, cage.points, cage.faces, -1, a, b, c, d);
      for (int v = 0; v < nc; ++v) {
        err[0] = std::max(err[0], std::abs(hphi[v] - a[v]) / (1.0 + std::abs(a[v])));
        err[2] = std::max(err[2], std::abs(bphi[v] - c[v]) / (1.0 + std::abs(c[v])));
      }
      for (int t = 0; t < nt; ++t) {
        err[1] = std::max(err[1], std::abs(hpsi[t] - b[t]) / (1.0 + std::abs(b[t])));
        err[3] = std::max(err[3], std::abs(bpsi[t] - d[t]) / (1.0 + std::abs(d[t])));
      }
    }
    // Samples on the cage, with the on-triangle limits.
    for (int t = 0; t < nt; t += 5) {
      const V3 eta = (0.2 * V3(cage.points.row(cage.faces(t, 0))) + 0.5 * V3(cage.points.row(cage.faces(t, 1))) +
                      0.3 * V3(cage.points.row(cage.faces(t, 2))));
      cd::bh::point_terms(eta.data(), cage.points, T, s, t, hphi.data(), hpsi.data(), bphi.data(), bpsi.data());
      Eigen::VectorXd a, b, c, d;
      cd::test::bhref::coords(eta, cage.points, cage.faces, t, a, b, c, d);
      for (int v = 0; v < nc; ++v) {
        err[0] = std::max(err[0], std::abs(hphi[v] - a[v]) / (1.0 + std::abs(a[v])));
        err[2] = std::max(err[2], std::abs(bphi[v] - c[v]) / (1.0 + std::abs(c[v])));
      }
      for (int j = 0; j < nt; ++j) {
        err[1] = std::max(err[1], std::abs(hpsi[j] - b[j]) / (1.0 + std::abs(b[j])));
        err[3] = std::max(err[3], std::abs(bpsi[j] - d[j]) / (1.0 + std::abs(d[j])));
      }
    }
    EXPECT_LT(err[0], 1e-9) << "h_phi, wavy " << wavy;
    EXPECT_LT(err[1], 1e-9) << "h_psi, wavy " << wavy;
    EXPECT_LT(err[2], 1e-9) << "bh_phi, wavy " << wavy;
    EXPECT_LT(err[3], 1e-9) << "bh_psi, wavy " << wavy;
  }
}

TEST(Biharmonic, CageMatrixAndDeformationEqualThePlainReference) {
  for (bool wavy : {false, true}) {
    const cd::Control cage = small_cage(wavy);
    const int nc = cage.num_points(), nt = cage.num_faces();
    cd::Progress p;
    const Eigen::MatrixXd X = cd::biharmonic_cage_matrix(cage.points, cage.faces, p);
    const Eigen::MatrixXd Xr = cd::test::bhref::cage_matrix(cage.points, cage.faces);
    // The deformation of probe points under a random pose, the paper's way
    // (absolute positions, posed unit normals) against ours (displacements).
    const MatrixX3d P = probe_points(cage, 300);
    const double diag = cd::bounding_box(cage.points).diagonal();
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-0.1 * diag, 0.1 * diag);
    MatrixX3d posed = cage.points;
    for (int i = 0; i < nc; ++i)
      for (int a = 0; a < 3; ++a) posed(i, a) += u(rng);
    const MatrixX3d N1 = cd::unit_face_normals(posed, cage.faces);
    const cd::BiharmonicCoordinates bc = cd::biharmonic_coordinates(P, cage.points, cage.faces, p);
    const MatrixX3d mine = P + bc.alpha * (posed - cage.points) + bc.beta * (N1 - cd::unit_face_normals(cage.points, cage.faces));
    double err = 0.0, rms = 0.0;
    for (int i = 0; i < P.rows(); ++i) {
      Eigen::VectorXd a, b, c, d;
      cd::test::bhref::coords(P.row(i), cage.points, cage.faces, -1, a, b, c, d);
      Eigen::RowVectorXd bh(nc + nt);
      bh << c.transpose(), d.transpose();
      const Eigen::RowVectorXd w = (Eigen::RowVectorXd(nc + nt) << a.transpose(), b.transpose()).finished() + bh * Xr;
      const Eigen::RowVector3d ref = w.head(nc) * posed + w.tail(nt) * N1;
      err = std::max(err, (ref - mine.row(i)).norm());
      rms += (ref - mine.row(i)).squaredNorm();
    }
    rms = std::sqrt(rms / P.rows());
    EXPECT_LT(err, 1e-7 * diag) << "wavy " << wavy;
    EXPECT_LT(rms, 1e-8 * diag) << "wavy " << wavy;
    EXPECT_LT((X - Xr).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + Xr.cwiseAbs().maxCoeff())) << "wavy " << wavy;
  }
}


// Deforms X through the registry's method (biharmonic, biharmonic_exact or
// mvc) bound to cage, for the posed points.
MatrixX3d deform(const std::string& method, const MatrixX3d& X, const cd::Control& cage,
                 const MatrixX3d& posed) {
  const cd::Deformer* d = cd::find_deformer(method);
  cd::Mesh m;
  m.V = X;
  cd::Progress p;
  const cd::Binding b = d->bind(m, cage, {}, p);
  cd::Control q = cage;
  q.points = posed;
  MatrixX3d P;
  d->deform(b, q, P);
  return P;
}

TEST(Biharmonic, RestExactRigidWithUnitNormalsAffineWithExactNormals) {
  const cd::Mesh& cow = cd::test::test_mesh("cow");
  const cd::Control cage = cd::make_ellipsoid_cage(cow.V, 12, 7, 0.05);
  const double diag = cd::bounding_box(cow.V).diagonal();
  EXPECT_EQ(deform("biharmonic", cow.V, cage, cage.points), cow.V);
  // A rigid motion: rotation about a random axis and a translation.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, V3(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const V3 tr(0.4 * diag, -0.2 * diag, 0.1 * diag);
  const MatrixX3d rigid = (cage.points * R.transpose()).rowwise() + tr.transpose();
  const MatrixX3d expect_rigid = (cow.V * R.transpose()).rowwise() + tr.transpose();
  for (const char* m : {"biharmonic", "biharmonic_exact"})
    EXPECT_LT((deform(m, cow.V, cage, rigid) - expect_rigid).rowwise().norm().maxCoeff(), 1e-6 * diag) << m;
  // An affine map: exact with exact normals; with unit normals it is not.
  const cd::test::Affine A = cd::test::random_affine(17, diag);
  const double exact = (deform("biharmonic_exact", cow.V, cage, A.apply(cage.points)) - A.apply(cow.V)).rowwise().norm().maxCoeff();
  const double unit = (deform("biharmonic", cow.V, cage, A.apply(cage.points)) - A.apply(cow.V)).rowwise().norm().maxCoeff();
  EXPECT_LT(exact, 1e-6 * diag);
  EXPECT_GT(unit, 1e-3 * diag);
}

// x rotated about the z axis through c by an angle growing linearly with z.
MatrixX3d twist(const MatrixX3d& P, const V3& c, double z0, double z1, double deg) {
  MatrixX3d Q = P;
  for (int i = 0; i < P.rows(); ++i) {
    const double a = deg * M_PI / 180.0 * (P(i, 2) - z0) / (z1 - z0);
    const double x = P(i, 0) - c.x(), y = P(i, 1) - c.y();
    Q(i, 0) = c.x() + std::cos(a) * x - std::sin(a) * y;
    Q(i, 1) = c.y() + std::sin(a) * x + std::cos(a) * y;
  }
  return Q;
}

// The paper's coordinates fit the cage (Dirichlet) in the least-squares sense
// with gamma_D = 1, at 64 samples per triangle and not at the vertices, so
// they do not interpolate the cage exactly (MVC does); what they promise is a
// closer fit than Green coordinates. Points 1e-6 of the diagonal inside every
// cage vertex under a 60 degree twist: measured 1.8% of the diagonal on
// average (Green 2.4%).
TEST(Biharmonic, FollowsTheCageVerticesCloserThanGreen) {
  const cd::Mesh& cow = cd::test::test_mesh("cow");
  const cd::Control cage = cd::make_ellipsoid_cage(cow.V, 12, 7, 0.05);
  const cd::Box box = cd::bounding_box(cage.points);
  const double diag = box.diagonal();
  const MatrixX3d X = cage.points - 1e-6 * diag * cd::vertex_normals(cage.points, cage.faces);
  const MatrixX3d posed = twist(cage.points, box.center(), box.min.z(), box.max.z(), 60.0);
  const double bh = (deform("biharmonic", X, cage, posed) - posed).rowwise().norm().mean();
  const double green = (deform("green", X, cage, posed) - posed).rowwise().norm().mean();
  const double mvc = (deform("mvc", X, cage, posed) - posed).rowwise().norm().mean();
  EXPECT_LT(bh, 0.85 * green);
  EXPECT_LT(bh, 0.03 * diag);
  EXPECT_LT(mvc, 1e-5 * diag);  // the interpolating reference
}


// A closed outward cage around the bar [0,1]^2 x [0,6]: square rings of
// four corners at z = 0, 1/3, ..., 6, quads between them and at both ends,
// each split in two.
cd::Control bar_cage(int segments) {
  cd::Control c;
  c.points.resize(4 * (segments + 1), 3);
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // counter-clockwise seen from +z
  for (int r = 0; r <= segments; ++r)
    for (int k = 0; k < 4; ++k) c.points.row(4 * r + k) << xy[k][0], xy[k][1], 6.0 * r / segments;
  std::vector<Eigen::Vector3i> F;
  for (int r = 0; r < segments; ++r)
    for (int k = 0; k < 4; ++k) {
      const int a = 4 * r + k, b = 4 * r + (k + 1) % 4, c2 = a + 4, d = b + 4;
      F.emplace_back(a, b, d);
      F.emplace_back(a, d, c2);
    }
  F.emplace_back(0, 2, 1);
  F.emplace_back(0, 3, 2);
  const int top = 4 * segments;
  F.emplace_back(top, top + 1, top + 2);
  F.emplace_back(top, top + 2, top + 3);
  c.faces.resize(static_cast<int>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) c.faces.row(static_cast<int>(i)) = F[i].transpose();
  return c;
}

// A bar 1 x 1 x 6 in a cage of 18 square rings (bar_cage), twisted by 90
// degrees about its axis. The exact twist takes the line x = y = 0.25 to a
// helix of constant curvature, so the curvature's variation along the
// deformed line is the method's error. MVC follows the piecewise-linear cage
// and bends the line in steps at the rings; biharmonic coordinates must vary
// at most 60% as much (measured: half). Both in double (the coordinates' own functions),
// curvature from second differences at step 0.05.
TEST(Biharmonic, TwistedBarBendsMoreSmoothlyThanMvc) {
  const cd::Control cage = bar_cage(18);
  ASSERT_GT(cd::test::enclosed_volume(cage.points, cage.faces), 0.0);
  const int n = 101;
  MatrixX3d X(n, 3);
  for (int i = 0; i < n; ++i) X.row(i) << 0.25, 0.25, 0.5 + 5.0 * i / (n - 1);
  const MatrixX3d posed = twist(cage.points, V3(0.5, 0.5, 0), 0.0, 6.0, 90.0);
  cd::Progress p;
  const cd::BiharmonicCoordinates bc = cd::biharmonic_coordinates(X, cage.points, cage.faces, p);
  const MatrixX3d dN = cd::unit_face_normals(posed, cage.faces) - cd::unit_face_normals(cage.points, cage.faces);
  const MatrixX3d Pb = X + bc.alpha * (posed - cage.points) + bc.beta * dN;
  const MatrixX3d Pm = cd::mean_value_coordinates(X, cage.points, cage.faces, p) * posed;
  auto variation = [&](const MatrixX3d& P) {
    double lo = 1e300, hi = -1e300;
    const double h = 5.0 / (n - 1);
    for (int i = 10; i + 10 < n; ++i) {  // z in [1, 5]: away from the bar's ends
      const double k = (P.row(i + 1) - 2.0 * P.row(i) + P.row(i - 1)).norm() / (h * h);
      lo = std::min(lo, k), hi = std::max(hi, k);
    }
    return hi - lo;
  };
  // Measured: 0.025 (biharmonic) and 0.050 (MVC) for a helix curvature of 0.024.
  const double vb = variation(Pb), vm = variation(Pm);
  EXPECT_LT(vb, 0.6 * vm);
  EXPECT_GT((Pb - X).rowwise().norm().maxCoeff(), 0.3);  // the bar did turn
}


// The map is C^1 up to the cage's faces from inside: at points approaching a
// face's interior along its normal (1e-2, 1e-3, 1e-4 of the diagonal), the
// Jacobian (central differences, double precision) converges (each decade
// changes it at most a fifth of the decade before, as a C^1 map does, with
// changes O(depth)), and along a path 1e-4 of the diagonal inside a face it
// changes by at most 2% per step (1/30 of the way to a corner). (Near the
// cage's edges the map bends around them, over a length of the distance to
// the edge, as the cage does.)
TEST(Biharmonic, JacobianIsContinuousUpToTheFacesFromInside) {
  const cd::Mesh& cow = cd::test::test_mesh("cow");
  const cd::Control cage = cd::make_ellipsoid_cage(cow.V, 12, 7, 0.05);
  const cd::Box box = cd::bounding_box(cage.points);
  const double diag = box.diagonal();
  const MatrixX3d posed = twist(cage.points, box.center(), box.min.z(), box.max.z(), 60.0);
  const MatrixX3d dN = cd::unit_face_normals(posed, cage.faces) - cd::unit_face_normals(cage.points, cage.faces);
  cd::Progress p;
  // Jacobians at the points Y by central differences of step h.
  auto jacobians = [&](const std::vector<V3>& Y, double h) {
    MatrixX3d X(7 * static_cast<int>(Y.size()), 3);
    for (size_t i = 0; i < Y.size(); ++i) {
      X.row(7 * i) = Y[i].transpose();
      for (int a = 0; a < 3; ++a) {
        X.row(7 * i + 1 + 2 * a) = (Y[i] + h * V3::Unit(a)).transpose();
        X.row(7 * i + 2 + 2 * a) = (Y[i] - h * V3::Unit(a)).transpose();
      }
    }
    const cd::BiharmonicCoordinates bc = cd::biharmonic_coordinates(X, cage.points, cage.faces, p);
    const MatrixX3d P = X + bc.alpha * (posed - cage.points) + bc.beta * dN;
    std::vector<Eigen::Matrix3d> J(Y.size());
    for (size_t i = 0; i < Y.size(); ++i)
      for (int a = 0; a < 3; ++a) J[i].col(a) = (P.row(7 * i + 1 + 2 * a) - P.row(7 * i + 2 + 2 * a)).transpose() / (2 * h);
    return J;
  };
  // Two adjacent triangles on the side of the cage.
  const int t = cage.num_faces() / 2;
  const V3 a = cage.points.row(cage.faces(t, 0)), b = cage.points.row(cage.faces(t, 1)), c = cage.points.row(cage.faces(t, 2));
  const V3 n = (b - a).cross(c - a).normalized(), m = (a + b + c) / 3.0;
  std::vector<V3> Y;
  for (double depth : {1e-2, 1e-3, 1e-4}) Y.push_back(m - depth * diag * n);
  const auto J = jacobians(Y, 1e-6 * diag);
  const double d1 = (J[0] - J[1]).norm(), d2 = (J[1] - J[2]).norm();
  EXPECT_LT(d2, 0.2 * d1 + 1e-6) << d1 << " " << d2;
  // Along the face's interior, 1e-4 of the diagonal inside, over a third of
  // the way from its centroid to a corner each way.
  const V3 along = (b - m) / 30.0;
  std::vector<V3> path;
  for (int k = -10; k <= 10; ++k) path.push_back(m + static_cast<double>(k) * along - 1e-4 * diag * n);
  const auto Jp = jacobians(path, 1e-6 * diag);
  double worst = 0.0;
  for (size_t k = 1; k < Jp.size(); ++k) worst = std::max(worst, (Jp[k] - Jp[k - 1]).norm() / Jp[k].norm());
  EXPECT_LT(worst, 0.02);
}


// Outside: continuous across every face (1e-9 of the diagonal inside, on,
// outside) under a twist, and rigid motions reproduced far away.
TEST(Biharmonic, ContinuesAcrossTheCageAndFollowsRigidMotionsOutside) {
  const cd::Mesh& cow = cd::test::test_mesh("cow");
  const cd::Control cage = cd::make_ellipsoid_cage(cow.V, 8, 5, 0.05);
  const cd::Box box = cd::bounding_box(cage.points);
  const double diag = box.diagonal();
  MatrixX3d X(3 * cage.num_faces(), 3);
  for (int t = 0; t < cage.num_faces(); ++t) {
    const V3 a = cage.points.row(cage.faces(t, 0)), b = cage.points.row(cage.faces(t, 1)), c = cage.points.row(cage.faces(t, 2));
    const V3 m = (a + 0.7 * b + 1.3 * c) / 3.0, n = (b - a).cross(c - a).normalized();
    X.row(3 * t) = (m - 1e-9 * diag * n).transpose();
    X.row(3 * t + 1) = m.transpose();
    X.row(3 * t + 2) = (m + 1e-9 * diag * n).transpose();
  }
  const MatrixX3d posed = twist(cage.points, box.center(), box.min.z(), box.max.z(), 45.0);
  const MatrixX3d P = deform("biharmonic", X, cage, posed);
  double jump = 0.0;
  for (int t = 0; t < cage.num_faces(); ++t)
    jump = std::max({jump, (P.row(3 * t) - P.row(3 * t + 1)).norm(), (P.row(3 * t + 2) - P.row(3 * t + 1)).norm()});
  EXPECT_LT(jump, 1e-5 * diag);
  const MatrixX3d Y = cd::test::random_points(200, box.min - box.extent(), box.max + box.extent(), 3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, V3(1, 2, 3).normalized()).toRotationMatrix();
  const MatrixX3d rigid = (cage.points * R.transpose()).rowwise() + V3(0.3, 0.1, -0.2).transpose() * diag;
  const MatrixX3d expect = (Y * R.transpose()).rowwise() + V3(0.3, 0.1, -0.2).transpose() * diag;
  EXPECT_LT((deform("biharmonic", Y, cage, rigid) - expect).rowwise().norm().maxCoeff(), 1e-5 * diag);
}

}  // namespace
