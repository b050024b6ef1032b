// Tests of the vector-field deformation (von Funck et al. 2006): the field is
// divergence-free, rigid inside r1, zero beyond r2 and continuous across both;
// strokes keep armadillo's volume and keep an icosphere free of
// self-intersections; replays are deterministic.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "core/methods/vector_field.hpp"
#include "test_util.hpp"

namespace {

using cd::MatrixX3d;
using cd::MatrixX3i;
using cd::VfStep;
using cd::VfTool;
using cd::VfToolKind;
using Eigen::Vector3d;

// ------------------------------------------------------------------ helpers

using cd::test::make_icosphere;

// Number of pairs of triangles sharing no vertex that intersect. A uniform
// grid over the triangles' boxes; each pair is tested in one cell only (the
// cell holding the lower corner of the two boxes' overlap).
int count_self_intersections(const MatrixX3d& V, const MatrixX3i& F) {
  const int nf = static_cast<int>(F.rows());
  std::vector<Eigen::AlignedBox3d> box(nf);
  double mean_extent = 0.0;
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) box[f].extend(Vector3d(V.row(F(f, k))));
    mean_extent += box[f].sizes().maxCoeff();
  }
  const double cell = std::max(2.0 * mean_extent / std::max(nf, 1), 1e-12);
  const Vector3d origin = cd::bounding_box(V).min;
  auto cell_of = [&](const Vector3d& p) {
    return Eigen::Array3i(((p - origin) / cell).array().floor().cast<int>());
  };
  std::map<std::array<int, 3>, std::vector<int>> buckets;
  for (int f = 0; f < nf; ++f) {
    const Eigen::Array3i lo = cell_of(box[f].min()), hi = cell_of(box[f].max());
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) buckets[{x, y, z}].push_back(f);
  }
  int count = 0;
  for (const auto& [c, list] : buckets) {
    for (size_t i = 0; i < list.size(); ++i) {
      for (size_t j = i + 1; j < list.size(); ++j) {
        const int f = list[i], g = list[j];
        if (!box[f].intersects(box[g])) continue;
        const Eigen::Array3i owner = cell_of(box[f].min().cwiseMax(box[g].min()));
        if (owner.x() != c[0] || owner.y() != c[1] || owner.z() != c[2]) continue;
        bool shared = false;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) shared |= F(f, a) == F(g, b);
        if (shared) continue;
        const std::array<Vector3d, 3> A = {V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                           V.row(F(f, 2)).transpose()};
        const std::array<Vector3d, 3> B = {V.row(F(g, 0)).transpose(), V.row(F(g, 1)).transpose(),
                                           V.row(F(g, 2)).transpose()};
        if (cd::test::triangles_intersect(A.data(), B.data())) ++count;
      }
    }
  }
  return count;
}

// Central-difference divergence of the tool's field at p with spacing h.
double fd_divergence(const VfTool& tool, const VfStep& step, const Vector3d& p, double h) {
  double div = 0.0;
  for (int k = 0; k < 3; ++k) {
    Vector3d e = Vector3d::Zero();
    e[k] = h;
    div += (cd::vf_velocity(tool, step, p + e)[k] - cd::vf_velocity(tool, step, p - e)[k]) / (2 * h);
  }
  return div;
}

// Uniform random point in the ball (c, r).
Vector3d random_in_ball(std::mt19937& rng, const Vector3d& c, double r) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    const Vector3d p(u(rng), u(rng), u(rng));
    if (p.squaredNorm() <= 1.0) return c + r * p;
  }
}

std::string armadillo_path() { return std::string(CAGEDEFORM_TEST_DATA) + "/armadillo.off"; }

struct ToolCase {
  const char* name;
  VfTool tool;
  VfStep step;
};

std::vector<ToolCase> tool_cases() {
  std::vector<ToolCase> cases;
  VfTool t;
  t.center = Vector3d(0.3, -0.2, 0.5);
  t.r_inner = 0.4;
  t.r_outer = 1.0;
  cases.push_back({"translate", t, VfStep::translate(Vector3d(0.3, -0.1, 0.2))});
  t.kind = VfToolKind::Rotate;
  t.axis = Vector3d(1.0, 2.0, -0.5);
  cases.push_back({"rotate", t, VfStep::rotate(0.7)});
  t.pivot = Vector3d(-1.0, 0.5, 2.0);
  cases.push_back({"rotate-pivot", t, VfStep::rotate(-0.4)});
  VfTool tw = t;
  tw.kind = VfToolKind::Twist;
  tw.pivot = Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  tw.r_inner = 0.0;  // the paper's "painting" setting: no rigid core
  cases.push_back({"twist", tw, VfStep::rotate(1.2)});
  return cases;
}

// ------------------------------------------------------------------ the field

TEST(VectorField, DivergenceIsZeroInsideOuterRadius) {
  std::mt19937 rng(7);
  for (const ToolCase& tc : tool_cases()) {
    const double band = tc.tool.r_outer - tc.tool.r_inner;
    const double h = 1e-5 * tc.tool.r_outer;
    // Scale of the field's derivatives: the largest |u| seen over band.
    std::vector<Vector3d> pts;
    for (int i = 0; i < 4000; ++i) pts.push_back(random_in_ball(rng, tc.tool.center, tc.tool.r_outer));
    // Many more in the blend shell, where div = 0 only holds through the cancellation.
    std::uniform_real_distribution<double> shell(tc.tool.r_inner, tc.tool.r_outer);
    for (int i = 0; i < 4000; ++i) {
      Vector3d dir = random_in_ball(rng, Vector3d::Zero(), 1.0).normalized();
      pts.push_back(tc.tool.center + shell(rng) * dir);
    }
    double umax = 0.0, max_partial = 0.0;
    for (const Vector3d& p : pts) {
      umax = std::max(umax, cd::vf_velocity(tc.tool, tc.step, p).norm());
      const Vector3d e(h, 0, 0);
      max_partial = std::max(max_partial, std::abs(cd::vf_velocity(tc.tool, tc.step, p + e)[0] -
                                                   cd::vf_velocity(tc.tool, tc.step, p - e)[0]) /
                                              (2 * h));
    }
    const double scale = umax / band;
    ASSERT_GT(umax, 0.0) << tc.name;
    // The test means something: single partials are of the order of the scale.
    EXPECT_GT(max_partial, 0.05 * scale) << tc.name;
    double worst = 0.0;
    for (const Vector3d& p : pts) worst = std::max(worst, std::abs(fd_divergence(tc.tool, tc.step, p, h)));
    EXPECT_LT(worst, 1e-6 * scale) << tc.name << ": |div u| up to " << worst << ", scale " << scale;
  }
}

// The analytic field is the cross product of the potentials' gradients:
// checked against gradients of vf_potentials by central differences.
TEST(VectorField, FieldIsCrossProductOfPotentialGradients) {
  std::mt19937 rng(5);
  for (const ToolCase& tc : tool_cases()) {
    const double h = 1e-6 * tc.tool.r_outer;
    double umax = 0.0, worst = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const Vector3d p = random_in_ball(rng, tc.tool.center, tc.tool.r_outer);
      Vector3d ga, gb;
      for (int k = 0; k < 3; ++k) {
        Vector3d e = Vector3d::Zero();
        e[k] = h;
        const Eigen::Vector2d d =
            (cd::vf_potentials(tc.tool, tc.step, p + e) - cd::vf_potentials(tc.tool, tc.step, p - e)) / (2 * h);
        ga[k] = d[0];
        gb[k] = d[1];
      }
      const Vector3d u = cd::vf_velocity(tc.tool, tc.step, p);
      umax = std::max(umax, u.norm());
      worst = std::max(worst, (ga.cross(gb) - u).norm());
    }
    EXPECT_LT(worst, 1e-6 * umax) << tc.name;
  }
}

TEST(VectorField, RigidInsideInnerRadiusAndZeroBeyondOuter) {
  std::mt19937 rng(11);
  for (const ToolCase& tc : tool_cases()) {
    const VfTool& t = tc.tool;
    const Vector3d a = t.axis.normalized();
    for (int i = 0; i < 500; ++i) {
      const Vector3d p = random_in_ball(rng, t.center, 0.999 * t.r_inner);
      const Vector3d u = cd::vf_velocity(t, tc.step, p);
      Vector3d expect;
      if (t.kind == VfToolKind::Translate)
        expect = tc.step.move;
      else if (t.kind == VfToolKind::Rotate)
        expect = tc.step.angle * a.cross(p - t.pivot_point());
      else
        expect = tc.step.angle / t.r_outer * a.dot(p - t.center) * a.cross(p - t.center);
      EXPECT_LT((u - expect).norm(), 1e-12 * (1.0 + expect.norm())) << tc.name;
    }
    for (int i = 0; i < 500; ++i) {
      const Vector3d dir = random_in_ball(rng, Vector3d::Zero(), 1.0).normalized();
      const Vector3d p = t.center + t.r_outer * (1.0 + 2.0 * (i + 1) / 500.0) * dir;
      EXPECT_EQ(cd::vf_velocity(t, tc.step, p), Vector3d::Zero()) << tc.name;
    }
  }
}

TEST(VectorField, FieldAndDisplacementAreContinuousAcrossBothRadii) {
  for (const ToolCase& tc : tool_cases()) {
    const VfTool& t = tc.tool;
    // A direction behind the translation, so that points just outside r2 stay
    // outside the moving ball for the whole step.
    // (For a rotation about an outside pivot, opposite to the centre's velocity.)
    Vector3d dir = Vector3d(1, 1, 0.3).normalized();
    if (t.kind == VfToolKind::Translate) dir = -tc.step.move.normalized();
    if (t.kind == VfToolKind::Rotate && t.has_pivot())
      dir = -std::copysign(1.0, tc.step.angle) * t.axis.normalized().cross(t.center - t.pivot).normalized();
    const double band = t.r_outer - t.r_inner;
    for (double radius : {t.r_inner, t.r_outer}) {
      if (radius == 0.0) continue;
      double prev_jump = 0.0;
      for (double eps : {1e-3, 1e-5, 1e-7}) {
        const Vector3d pin = t.center + (radius - eps * band) * dir;
        const Vector3d pout = t.center + (radius + eps * band) * dir;
        const Vector3d ujump = cd::vf_velocity(t, tc.step, pout) - cd::vf_velocity(t, tc.step, pin);
        const double uscale = cd::vf_velocity(t, tc.step, t.center + 0.5 * (t.r_inner + t.r_outer) * dir).norm() +
                              cd::vf_velocity(t, tc.step, t.center + 0.5 * t.r_inner * dir).norm();
        EXPECT_LT(ujump.norm(), 20.0 * eps * uscale) << tc.name << " r=" << radius << " eps=" << eps;

        // Displacement of one step.
        MatrixX3d P(2, 3);
        P.row(0) = pin.transpose();
        P.row(1) = pout.transpose();
        const MatrixX3d P0 = P;
        VfTool tool = t;
        cd::apply_stroke_step(P, tool, tc.step);
        const MatrixX3d D = P - P0;
        const double jump = (D.row(1) - D.row(0)).norm();
        EXPECT_LT(jump, 20.0 * eps * (uscale + 1e-300)) << tc.name << " r=" << radius << " eps=" << eps;
        if (eps < 1e-3) {
          EXPECT_LT(jump, prev_jump + 1e-15) << tc.name << ": jump must shrink with eps";
        }
        prev_jump = jump;
        if (radius == t.r_outer) {
          EXPECT_EQ(D.row(1).norm(), 0.0) << tc.name << ": outside r2 moved";
        }
      }
    }
  }
}

TEST(VectorField, SubstepsKeepEachMoveSmallAgainstTheBand) {
  for (const ToolCase& tc : tool_cases()) {
    cd::VfOptions options;
    const int n = cd::vf_substeps(tc.tool, tc.step, options);
    ASSERT_GE(n, 1);
    double umax = 0.0;
    std::mt19937 rng(3);
    for (int i = 0; i < 20000; ++i)
      umax = std::max(umax, cd::vf_velocity(tc.tool, tc.step, random_in_ball(rng, tc.tool.center, tc.tool.r_outer)).norm());
    EXPECT_LE(umax / n, options.step_fraction * (tc.tool.r_outer - tc.tool.r_inner) * (1 + 1e-12)) << tc.name;
  }
  VfTool t;
  EXPECT_EQ(cd::vf_substeps(t, VfStep::translate(Vector3d::Zero())), 0);
}

TEST(VectorField, RejectsUnusableTools) {
  VfTool t;
  t.r_inner = 1.0;
  t.r_outer = 1.0;
  EXPECT_THROW(cd::validate_vf_tool(t), cd::InvalidInput);
  t.r_inner = -0.1;
  EXPECT_THROW(cd::validate_vf_tool(t), cd::InvalidInput);
  t.r_inner = 0.5;
  t.center.x() = std::nan("");
  EXPECT_THROW(cd::validate_vf_tool(t), cd::InvalidInput);
  t.center.x() = 0.0;
  t.kind = VfToolKind::Rotate;
  t.axis.setZero();
  EXPECT_THROW(cd::validate_vf_tool(t), cd::InvalidInput);
  t.axis = Vector3d::UnitY();
  EXPECT_NO_THROW(cd::validate_vf_tool(t));
  MatrixX3d V = MatrixX3d::Zero(3, 3);
  const MatrixX3d V0 = V;
  EXPECT_THROW(cd::apply_stroke_step(V, t, VfStep::rotate(std::nan(""))), cd::InvalidInput);
  EXPECT_EQ(V, V0);
  EXPECT_THROW(cd::parse_vf_tool_kind("scale"), cd::InvalidInput);
  EXPECT_EQ(cd::parse_vf_tool_kind("bend"), VfToolKind::Rotate);
}

TEST(VectorField, RingAngleIsSignedAboutTheAxis) {
  VfTool t;
  t.kind = VfToolKind::Rotate;
  t.center = Vector3d(1.0, 2.0, 3.0);
  t.axis = Vector3d(0.0, 0.0, 2.0);
  const Vector3d c = t.center;
  EXPECT_NEAR(cd::vf_ring_angle(t, c + Vector3d(1, 0, 0.5), c + Vector3d(0, 1, -0.3)), M_PI / 2, 1e-12);
  EXPECT_NEAR(cd::vf_ring_angle(t, c + Vector3d(0, 1, 0), c + Vector3d(1, 0, 0)), -M_PI / 2, 1e-12);
  EXPECT_EQ(cd::vf_ring_angle(t, c + Vector3d(0, 0, 1), c + Vector3d(1, 0, 0)), 0.0);
  // Dragging the ring by that angle rotates the inner region by it.
  MatrixX3d P(1, 3);
  P.row(0) = (c + Vector3d(0.2, 0.0, 0.0)).transpose();
  const double angle = cd::vf_ring_angle(t, c + Vector3d(1, 0, 0), c + Vector3d(1, 1, 0));
  VfTool tool = t;
  cd::apply_stroke_step(P, tool, VfStep::rotate(angle));
  EXPECT_LT((Vector3d(P.row(0).transpose()) - (c + 0.2 * Vector3d(1, 1, 0).normalized())).norm(), 1e-9);
}

// ------------------------------------------------------------------ strokes

class ArmadilloStroke : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new cd::Mesh(cd::read_mesh(armadillo_path()));
  }
  static void TearDownTestSuite() {
    delete mesh_;
    mesh_ = nullptr;
  }
  // The tool on the surface: the vertex with the largest y+x (a raised
  // hand, whatever the model's pose, a thin part where volume is at stake).
  static VfTool tool_on_surface(double r_outer_fraction, double r_inner_ratio) {
    const cd::Box box = cd::bounding_box(mesh_->V);
    VfTool t;
    Eigen::Index best;
    (mesh_->V.col(0) + mesh_->V.col(1)).maxCoeff(&best);
    // Halfway from that tip to the box centre: inside the body near the surface.
    t.center = mesh_->V.row(best).transpose();
    t.center = t.center + 0.15 * (box.center() - t.center);
    t.r_outer = r_outer_fraction * box.diagonal();
    t.r_inner = r_inner_ratio * t.r_outer;
    return t;
  }
  static cd::Mesh* mesh_;
};
cd::Mesh* ArmadilloStroke::mesh_ = nullptr;

// Volume is exact for the continuous flow; what a triangle mesh measures also
// carries the error of sampling the deformed surface with the original
// triangles, which grows with the stretch in the blend shell (r2 − r1 small
// against the motion) and falls with the edge length (next test). With the
// paper's r_i = 0 setting the shell is the whole ball and 2·r2 strokes stay
// under 0.1% on armadillo's own 26k vertices, pulled out along the normal or
// dragged along the surface, wherever the tool is put.
TEST_F(ArmadilloStroke, TranslationOfTwiceTheOuterRadiusKeepsVolume) {
  const cd::Box box = cd::bounding_box(mesh_->V);
  const MatrixX3d N = cd::vertex_normals(mesh_->V, mesh_->F);
  const double v0 = cd::test::enclosed_volume(mesh_->V, mesh_->F);
  double worst = 0.0;
  for (int s = 0; s < 8; ++s) {
    const int vi = static_cast<int>((static_cast<long>(s) * 7919 + 123) % mesh_->num_vertices());
    VfTool t;
    t.center = mesh_->V.row(vi).transpose();
    t.r_outer = 0.1 * box.diagonal();
    t.r_inner = 0.0;
    const Vector3d n = N.row(vi).transpose();
    for (const Vector3d& dir : {n, Vector3d(n.cross(Vector3d(0.3, 1.0, 0.2)).normalized())}) {
      const Vector3d d = 2.0 * t.r_outer * dir;
      MatrixX3d V = mesh_->V;
      const cd::VfStepResult r = cd::apply_stroke(V, cd::make_uniform_stroke(t, VfStep::translate(d), 20));
      const double drift = cd::volume_drift(v0, cd::test::enclosed_volume(V, mesh_->F));
      worst = std::max(worst, std::abs(drift));
      EXPECT_LE(std::abs(drift), 1e-3) << "vertex " << vi;
      // Not a trivial stroke: the vertex under the centre rode along by d.
      EXPECT_LT((Vector3d(V.row(vi).transpose()) - t.center - d).norm(), 1e-6 * t.r_outer);
      EXPECT_GT(r.moved, 100);
    }
  }
  std::printf("[ vfield ] armadillo translate 2 r2 (r2 = 0.1 diag, r1 = 0), 16 strokes: worst |drift| %.3e\n", worst);
}

// With a rigid core (r1 = r2/2) a 2·r2 pull stretches the shell's triangles
// several times over; the drift is then the surface sampling error and halves
// (at least) when the edges are halved by midpoint subdivision.
TEST_F(ArmadilloStroke, VolumeDriftOfARigidCorePullFallsWithEdgeLength) {
  MatrixX3d V = mesh_->V;
  MatrixX3i F = mesh_->F;
  const VfTool t = tool_on_surface(0.08, 0.5);
  const Vector3d d = 2.0 * t.r_outer * Vector3d(1.0, 0.3, 0.2).normalized();
  double drift[2];
  for (int level = 0; level < 2; ++level) {
    const double v0 = cd::test::enclosed_volume(V, F);
    MatrixX3d W = V;
    cd::apply_stroke(W, cd::make_uniform_stroke(t, VfStep::translate(d), 30));
    drift[level] = std::abs(cd::volume_drift(v0, cd::test::enclosed_volume(W, F)));
    // Subdivide: each triangle into four, new vertices at edge midpoints.
    std::map<std::pair<int, int>, int> mid;
    std::vector<Vector3d> P(V.rows());
    for (int i = 0; i < V.rows(); ++i) P[i] = V.row(i).transpose();
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      P.push_back(0.5 * (P[a] + P[b]));
      mid.emplace(key, static_cast<int>(P.size()) - 1);
      return static_cast<int>(P.size()) - 1;
    };
    MatrixX3i G(4 * F.rows(), 3);
    for (int f = 0; f < F.rows(); ++f) {
      const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      G.row(4 * f) << a, ab, ca;
      G.row(4 * f + 1) << b, bc, ab;
      G.row(4 * f + 2) << c, ca, bc;
      G.row(4 * f + 3) << ab, bc, ca;
    }
    V.resize(static_cast<int>(P.size()), 3);
    for (int i = 0; i < V.rows(); ++i) V.row(i) = P[i].transpose();
    F = G;
  }
  std::printf("[ vfield ] armadillo rigid-core pull 2 r2: |drift| %.3e at 26k vertices, %.3e at 104k\n", drift[0],
              drift[1]);
  EXPECT_LT(drift[1], 0.5 * drift[0]);
  EXPECT_LT(drift[1], 2e-3);
}

TEST_F(ArmadilloStroke, BendOf45DegreesKeepsVolume) {
  VfTool t = tool_on_surface(0.08, 0.5);
  t.kind = VfToolKind::Rotate;
  t.axis = Vector3d(0.2, -0.4, 1.0);
  MatrixX3d V = mesh_->V;
  const double v0 = cd::test::enclosed_volume(V, mesh_->F);
  const double angle = 45.0 * M_PI / 180.0;
  const cd::VfStepResult r = cd::apply_stroke(V, cd::make_uniform_stroke(t, VfStep::rotate(angle), 15));
  const double v1 = cd::test::enclosed_volume(V, mesh_->F);
  const double drift = cd::volume_drift(v0, v1);
  std::printf("[ vfield ] armadillo bend 45 deg: moved %d, substeps %d, volume %.9g -> %.9g, drift %.3e\n", r.moved,
              r.substeps, v0, v1, drift);
  EXPECT_LE(std::abs(drift), 1e-3);
  const Eigen::AngleAxisd rot(angle, t.axis.normalized());
  int inner = 0;
  for (int i = 0; i < V.rows(); ++i) {
    const Vector3d p0 = mesh_->V.row(i).transpose();
    if ((p0 - t.center).norm() < 0.99 * t.r_inner) {
      ++inner;
      const Vector3d expect = t.center + rot * (p0 - t.center);
      EXPECT_LT((Vector3d(V.row(i).transpose()) - expect).norm(), 1e-7 * t.r_outer);
    }
  }
  EXPECT_GT(inner, 10);
}

TEST_F(ArmadilloStroke, BendAboutAJointKeepsVolume) {
  // Rotation about an axis through a pivot outside the tool: the centre
  // swings around the pivot with the inner region.
  VfTool t = tool_on_surface(0.08, 0.5);
  t.kind = VfToolKind::Rotate;
  t.axis = Vector3d(0.0, 0.0, 1.0);
  t.pivot = t.center + Vector3d(-0.5 * t.r_outer, -0.5 * t.r_outer, 0.0);
  MatrixX3d V = mesh_->V;
  const double v0 = cd::test::enclosed_volume(V, mesh_->F);
  VfTool tool = t;
  for (int k = 0; k < 15; ++k) cd::apply_stroke_step(V, tool, VfStep::rotate(M_PI / 4 / 15));
  const Eigen::AngleAxisd rot(M_PI / 4, Vector3d::UnitZ());
  EXPECT_LT((tool.center - (t.pivot + rot * (t.center - t.pivot))).norm(), 1e-12 * t.r_outer);
  const double drift = cd::volume_drift(v0, cd::test::enclosed_volume(V, mesh_->F));
  std::printf("[ vfield ] armadillo bend 45 deg about a pivot: drift %.3e\n", drift);
  EXPECT_LE(std::abs(drift), 1e-3);
}

TEST_F(ArmadilloStroke, VerticesOutsideTheSweptOuterSphereDoNotMove) {
  const VfTool t = tool_on_surface(0.1, 0.4);
  const Vector3d d = 1.5 * t.r_outer * Vector3d(-0.3, 1.0, 0.1).normalized();
  MatrixX3d V = mesh_->V;
  VfTool tool = t;
  std::vector<int> moved;
  const cd::VfStepResult r = cd::apply_stroke_step(V, tool, VfStep::translate(d), {}, &moved);
  EXPECT_LT((tool.center - (t.center + d)).norm(), 1e-12);
  int changed = 0, far = 0;
  for (int i = 0; i < V.rows(); ++i) {
    const Vector3d p = mesh_->V.row(i).transpose();
    // Distance from p to the segment of tool centres.
    const double s = std::clamp((p - t.center).dot(d) / d.squaredNorm(), 0.0, 1.0);
    const double dist = (p - (t.center + s * d)).norm();
    const bool did = V.row(i) != mesh_->V.row(i);
    changed += did;
    if (dist >= t.r_outer) {
      ++far;
      EXPECT_FALSE(did) << "vertex " << i << " at distance " << dist << " moved";
    }
  }
  EXPECT_GT(far, V.rows() / 2);
  EXPECT_EQ(changed, r.moved);
  EXPECT_EQ(static_cast<int>(moved.size()), r.moved);
  EXPECT_TRUE(std::is_sorted(moved.begin(), moved.end()));
  EXPECT_GT(r.moved, 0);
}

TEST_F(ArmadilloStroke, ReplayIsDeterministicAcrossThreadCounts) {
  VfTool t = tool_on_surface(0.3, 0.3);  // large: most vertices, the threaded path
  cd::VfStroke stroke{t, {}};
  for (int k = 0; k < 5; ++k) stroke.steps.push_back(VfStep::translate(Vector3d(0.01 * k, 0.02, -0.01) * t.r_outer));
  MatrixX3d A = mesh_->V, B = mesh_->V, C = mesh_->V;
  cd::VfOptions one;
  one.threads = 1;
  cd::apply_stroke(A, stroke, one);
  cd::apply_stroke(B, stroke);
  VfTool tool = t;
  for (const VfStep& s : stroke.steps) cd::apply_stroke_step(C, tool, s);
  EXPECT_EQ(A, B);
  EXPECT_EQ(A, C);
  EXPECT_NE(A, mesh_->V);
}

// ------------------------------------------------------------------ self-intersections

TEST(VectorFieldIcosphere, IntersectionCounterFindsOverlaps) {
  MatrixX3d V;
  MatrixX3i F;
  make_icosphere(3, V, F);
  EXPECT_EQ(count_self_intersections(V, F), 0);
  // Two overlapping copies: their surfaces cross along a circle.
  MatrixX3d V2(2 * V.rows(), 3);
  V2 << V, V.rowwise() + Eigen::RowVector3d(0.7, 0.1, 0.0);
  MatrixX3i F2(2 * F.rows(), 3);
  F2 << F, F.array() + static_cast<int>(V.rows());
  EXPECT_GT(count_self_intersections(V2, F2), 20);
}

TEST(VectorFieldIcosphere, LongStrokesStayFreeOfSelfIntersections) {
  MatrixX3d V0;
  MatrixX3i F;
  make_icosphere(4, V0, F);  // 2562 vertices, 5120 triangles
  const double vol0 = cd::test::enclosed_volume(V0, F);
  struct Case {
    const char* name;
    Vector3d start, move;
  };
  // The continuous flow never self-intersects; the triangle mesh can fold
  // where its triangles get stretched to the size of the blend shell (with a
  // rigid core r1 > 0 and strokes longer than r2 on this 2562-vertex sphere,
  // which would need adaptive refinement). So: the paper's r_i = 0 setting,
  // dragged 2·r2 along the surface, and pushed straight through the sphere
  // and out of the other side (4.7·r2, the paper's figure 7).
  const std::vector<Case> cases = {{"along", Vector3d(1.0, 0.0, 0.0), Vector3d(0.0, 1.2, 0.0)},
                                   {"through", Vector3d(-1.4, 0.1, 0.0), Vector3d(2.8, 0.0, 0.0)}};
  for (const Case& c : cases) {
    VfTool t;
    t.center = c.start;
    t.r_inner = 0.0;
    t.r_outer = 0.6;
    MatrixX3d V = V0;
    const cd::VfStepResult r = cd::apply_stroke(V, cd::make_uniform_stroke(t, VfStep::translate(c.move), 60));
    const double drift = cd::volume_drift(vol0, cd::test::enclosed_volume(V, F));
    const double maxdisp = (V - V0).rowwise().norm().maxCoeff();
    std::printf("[ vfield ] icosphere %s stroke: moved %d, max displacement %.3f, drift %.3e\n", c.name, r.moved,
                maxdisp, drift);
    EXPECT_GT(maxdisp, 0.5) << c.name;
    EXPECT_EQ(count_self_intersections(V, F), 0) << c.name;
  }
  // A half-turn bend and a full-turn twist on the sphere too.
  for (VfToolKind kind : {VfToolKind::Rotate, VfToolKind::Twist}) {
    VfTool t;
    t.kind = kind;
    t.center = Vector3d(0.8, 0.0, 0.0);
    t.axis = Vector3d(0.0, 0.3, 1.0);
    t.r_inner = 0.0;
    t.r_outer = 0.7;
    MatrixX3d V = V0;
    const double angle = kind == VfToolKind::Rotate ? M_PI : 2.0 * M_PI;
    cd::apply_stroke(V, cd::make_uniform_stroke(t, VfStep::rotate(angle), 40));
    EXPECT_GT((V - V0).rowwise().norm().maxCoeff(), 0.05) << cd::vf_tool_kind_name(kind);
    EXPECT_EQ(count_self_intersections(V, F), 0) << cd::vf_tool_kind_name(kind);
  }
}

TEST(VectorFieldVolume, ReadoutMatchesSignedVolume) {
  MatrixX3d V;
  MatrixX3i F;
  make_icosphere(2, V, F);
  EXPECT_NEAR(cd::mesh_volume(V, F), cd::test::enclosed_volume(V, F), 1e-12 * std::abs(cd::test::enclosed_volume(V, F)));
  EXPECT_GT(cd::test::enclosed_volume(V, F), 0.0);
  EXPECT_NEAR(cd::volume_drift(2.0, 2.002), 0.001, 1e-15);
  EXPECT_EQ(cd::volume_drift(0.0, 1.0), 0.0);
}

}  // namespace
