// Tests of the level sets advected by the vector-field tools: a sphere
// inside the rigid core moves rigidly; translations and bends of armadillo
// keep the enclosed volume (measured here by a divergence-theorem sum over
// the extracted triangles, not by the code under test) and converge with the
// voxel size; a stroke that stretches the mesh path to slivers leaves the
// re-extracted surface well shaped; bad input is refused in one sentence.
#ifdef CAGEDEFORM_HAVE_LEVELSET
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/levelset/level_set.hpp"
#include "core/methods/vector_field.hpp"
#include "test_util.hpp"

namespace {

using cd::LevelSet;
using cd::MatrixX3d;
using cd::MatrixX3i;
using cd::VfStep;
using cd::VfTool;
using cd::VfToolKind;
using Eigen::Vector3d;

// Enclosed volume by the divergence theorem: Σ over triangles of
// a·(b × c) / 6 (outward faces give a positive volume).
double own_volume(const MatrixX3d& V, const MatrixX3i& F) {
  double v = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

// Smallest interior angle (degrees) over the triangles, by atan2 of |cross| and dot.
double min_angle_deg(const MatrixX3d& V, const MatrixX3i& F) {
  double m = 180.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vector3d p = V.row(F(f, k)), q = V.row(F(f, (k + 1) % 3)), r = V.row(F(f, (k + 2) % 3));
      const Vector3d a = q - p, b = r - p;
      m = std::min(m, std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI);
    }
  return m;
}

double extracted_volume(const LevelSet& ls) {
  MatrixX3d V;
  MatrixX3i F;
  ls.extract(V, F);
  return own_volume(V, F);
}

// ------------------------------------------------------------------ rigid motion

TEST(LevelSet, SphereInsideTheRigidCoreMovesRigidly) {
  const double h = 0.01, radius = 0.3;
  LevelSet ls = LevelSet::sphere(Vector3d(0.1, -0.2, 0.05), radius, h);
  VfTool tool;
  tool.kind = VfToolKind::Translate;
  tool.center = Vector3d(0.1, -0.2, 0.05);
  tool.r_inner = 0.42;  // the sphere and its narrow band lie inside r1
  tool.r_outer = 0.9;
  const Vector3d d(0.25, 0.1, -0.15);
  cd::VfStroke stroke = cd::make_uniform_stroke(tool, VfStep::translate(d), 5);
  const cd::LevelSetAdvectResult r = ls.advect(stroke);
  EXPECT_GT(r.cfl_steps, 5);
  MatrixX3d V;
  MatrixX3i F;
  ls.extract(V, F);
  ASSERT_GT(F.rows(), 1000);
  const Vector3d c = tool.center + d;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    worst = std::max(worst, std::abs((V.row(i).transpose() - c).norm() - radius));
  std::printf("[ levelset ] rigid sphere: %d CFL steps, max | |x - c| - r | = %.3g voxels\n",
              r.cfl_steps, worst / h);
  EXPECT_LT(worst, h);
  // The distance field itself moved: zero on the moved sphere, in six directions.
  for (int k = 0; k < 3; ++k)
    for (const double sgn : {-1.0, 1.0})
      EXPECT_NEAR(ls.value(c + sgn * radius * Vector3d::Unit(k)), 0.0, 0.5 * h) << k << " " << sgn;
}

TEST(LevelSet, LocalAdvectionMatchesWholeGridAdvection) {
  // A bend of a torus by a tool that covers part of it: the local sub-grid
  // and the whole grid give the same distance field.
  const double h = 0.02;
  LevelSet a = LevelSet::torus(Vector3d::Zero(), Vector3d::UnitZ(), 0.8, 0.25, h);
  LevelSet b = a;
  VfTool tool;
  tool.kind = VfToolKind::Rotate;
  tool.center = Vector3d(0.8, 0.0, 0.0);
  tool.r_inner = 0.2;
  tool.r_outer = 0.5;
  tool.axis = Vector3d::UnitY();
  const VfStep step = VfStep::rotate(0.6);
  VfTool ta = tool, tb = tool;
  a.advect(ta, step, nullptr, true);
  b.advect(tb, step, nullptr, false);
  EXPECT_EQ((ta.center - tb.center).norm(), 0.0);
  double worst = 0.0;
  MatrixX3d V;
  MatrixX3i F;
  b.extract(V, F);
  for (Eigen::Index i = 0; i < V.rows(); ++i) worst = std::max(worst, std::abs(a.value(V.row(i))));
  std::printf("[ levelset ] local vs whole grid: max |phi_local| on the whole-grid surface %.3g voxels\n",
              worst / h);
  EXPECT_LT(worst, 0.05 * h);
  EXPECT_NEAR(extracted_volume(a), extracted_volume(b), 1e-3 * extracted_volume(b));
}

// ------------------------------------------------------------------ volume

struct VolumeCase {
  const char* name;
  double voxel_fraction;  // voxel = diagonal · this
};

// Armadillo: a translation by 2·r2 through the right arm and a 45° bend of
// it. Returns the relative volume changes {translate, bend}.
std::array<double, 2> armadillo_volume_changes(double voxel) {
  const cd::Mesh& m = cd::test::test_mesh("armadillo");
  const cd::Box box = cd::bounding_box(m.V);
  const double diag = box.diagonal();
  std::array<double, 2> out{};
  const LevelSet rest = LevelSet::from_mesh(m.V, m.F, voxel);
  const double v0 = extracted_volume(rest);
  for (int which = 0; which < 2; ++which) {
    LevelSet ls = rest;
    VfTool tool;
    // The topmost vertex (armadillo's ear), the tool moving sideways through the head.
    Eigen::Index top = 0;
    m.V.col(1).maxCoeff(&top);
    tool.center = m.V.row(top).transpose();
    tool.r_outer = 0.1 * diag;
    tool.r_inner = 0.05 * diag;
    VfStep total;
    if (which == 0) {
      tool.kind = VfToolKind::Translate;
      total = VfStep::translate(Vector3d(0.0, 2.0 * tool.r_outer, 0.0));
    } else {
      tool.kind = VfToolKind::Rotate;
      tool.axis = Vector3d::UnitZ();
      tool.pivot = tool.center - Vector3d(0.5 * tool.r_outer, 0.0, 0.0);
      total = VfStep::rotate(M_PI / 4.0);
    }
    const cd::VfStroke stroke = cd::make_uniform_stroke(tool, total, 4);
    const cd::LevelSetAdvectResult r = ls.advect(stroke);
    // The tool's centre (a surface vertex, where the voxelised surface has
    // the value g0) lies in the rigid core: the value went where the core's
    // rigid motion takes the centre. The centre is armadillo's ear tip, a
    // feature a few voxels wide that the upwind scheme's dissipation rounds
    // by up to 1.3 voxels over the 128 CFL sub-steps of the translation
    // (a smooth sphere moves to 0.03 voxel, the test above).
    const double g0 = rest.value(tool.center);
    Vector3d moved = tool.center + total.move;
    if (which == 1)
      moved = tool.pivot + Eigen::AngleAxisd(total.angle, tool.axis) * (tool.center - tool.pivot);
    EXPECT_NEAR(ls.value(moved), g0, 1.5 * voxel) << which;
    EXPECT_GT(std::abs(ls.value(tool.center)), 2.0 * voxel) << which;
    const double v1 = extracted_volume(ls);
    out[which] = (v1 - v0) / v0;
    std::printf("[ levelset ] armadillo %s at diag/%.0f: %lld voxels, %d CFL steps, volume %+.3f %%\n",
                which == 0 ? "translate 2 r2" : "bend 45 deg", diag / voxel,
                static_cast<long long>(ls.active_voxels()), r.cfl_steps, 100.0 * out[which]);
  }
  return out;
}

TEST(LevelSet, ArmadilloStrokesKeepVolumeAndConverge) {
  const cd::Mesh& m = cd::test::test_mesh("armadillo");
  const double diag = cd::bounding_box(m.V).diagonal();
  const auto coarse = armadillo_volume_changes(diag / 256.0);
  const auto fine = armadillo_volume_changes(diag / 512.0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(std::abs(coarse[k]), 0.01) << k;
    EXPECT_LT(std::abs(fine[k]), std::abs(coarse[k])) << k;
  }
}

// ------------------------------------------------------------------ slivers

TEST(LevelSet, LongStrokeStaysWellShapedWhereTheMeshTearsToSlivers) {
  MatrixX3d V;
  MatrixX3i F;
  cd::test::make_icosphere(4, V, F);
  VfTool tool;
  tool.kind = VfToolKind::Translate;
  tool.center = Vector3d(1.0, 0.0, 0.0);  // on the surface
  tool.r_inner = 0.25;
  tool.r_outer = 0.5;
  const cd::VfStroke stroke =
      cd::make_uniform_stroke(tool, VfStep::translate(Vector3d(2.5, 0.0, 0.0)), 30);

  MatrixX3d Vm = V;
  cd::apply_stroke(Vm, stroke);
  const double mesh_min = min_angle_deg(Vm, F);
  EXPECT_LT(mesh_min, 1.0);

  const double h = 2.0 / 96.0;
  LevelSet ls = LevelSet::from_mesh(V, F, h);
  const double v0 = extracted_volume(ls);
  ls.advect(stroke);
  MatrixX3d Vs;
  MatrixX3i Fs;
  ls.extract(Vs, Fs);
  const double v1 = own_volume(Vs, Fs);
  const double ls_min = min_angle_deg(Vs, Fs);
  std::printf("[ levelset ] long stroke: mesh min angle %.3f deg, level set min angle %.2f deg, "
              "volume %+.3f %%\n", mesh_min, ls_min, 100.0 * (v1 - v0) / v0);
  EXPECT_GT(ls_min, 10.0);
  EXPECT_NEAR(v1, v0, 0.01 * v0);
}

// ------------------------------------------------------------------ shapes

TEST(LevelSet, AnalyticShapesEncloseTheirClosedFormVolumes) {
  const double h = 0.01;
  const double R = 0.5, r = 0.2;
  const LevelSet torus = LevelSet::torus(Vector3d(1, 2, 3), Vector3d(1, 1, 0), R, r, h);
  EXPECT_NEAR(extracted_volume(torus), 2.0 * M_PI * M_PI * R * r * r, 0.01 * 2.0 * M_PI * M_PI * R * r * r);
  // One metaball alone: (1 − t)³ = s at t = 1 − s^(1/3), radius R·sqrt(t).
  const double s = 0.3, Rb = 0.6;
  const double rb = Rb * std::sqrt(1.0 - std::cbrt(s));
  const LevelSet ball = LevelSet::metaballs({{Vector3d(-1, 0, 0), Rb}}, s, h);
  EXPECT_NEAR(extracted_volume(ball), 4.0 / 3.0 * M_PI * rb * rb * rb, 0.01 * 4.0 / 3.0 * M_PI * rb * rb * rb);
  EXPECT_NEAR(ball.value(Vector3d(-1, 0, 0) + Vector3d(rb, 0, 0)), 0.0, 0.5 * h);
  EXPECT_NEAR(ball.value(Vector3d(-1, 0, 0) - Vector3d(0, 0, rb)), 0.0, 0.5 * h);
  // Two overlapping balls enclose more than either, less than the sum.
  const LevelSet two = LevelSet::metaballs({{Vector3d(0, 0, 0), Rb}, {Vector3d(0.5, 0, 0), Rb}}, s, h);
  const double v2 = extracted_volume(two), v1 = extracted_volume(ball);
  EXPECT_GT(v2, v1);
  EXPECT_LT(v2, 3.0 * v1);
}

// ------------------------------------------------------------------ bad input

TEST(LevelSet, OpenMeshWarnsOrIsRefused) {
  MatrixX3d V;
  MatrixX3i F;
  cd::test::make_icosphere(3, V, F);
  MatrixX3i open = F.topRows(F.rows() - 1);
  EXPECT_THROW(LevelSet::from_mesh(V, open, 0.05), cd::InvalidInput);
  std::vector<std::string> warnings;
  const LevelSet ls = LevelSet::from_mesh(V, open, 0.05, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("3 boundary edges"), std::string::npos) << warnings[0];
  EXPECT_FALSE(ls.empty());
  warnings.clear();
  LevelSet::from_mesh(V, F, 0.05, &warnings);
  EXPECT_TRUE(warnings.empty());
}

TEST(LevelSet, VoxelSizeOverTheMemoryBudgetIsRefusedBeforeAllocating) {
  MatrixX3d V;
  MatrixX3i F;
  cd::test::make_icosphere(2, V, F);
  // 1e-5 on a unit sphere: ~10^12 band voxels, far beyond any budget; an
  // attempt to allocate would take the machine down rather than throw.
  try {
    LevelSet::from_mesh(V, F, 1e-5);
    FAIL() << "no error";
  } catch (const cd::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("--voxel"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LevelSet::sphere(Vector3d::Zero(), 1.0, 1e-5), cd::SolverError);
  EXPECT_THROW(LevelSet::torus(Vector3d::Zero(), Vector3d::UnitZ(), 1.0, 0.5, 1e-5), cd::SolverError);
  EXPECT_THROW(LevelSet::from_mesh(V, F, 0.0), cd::InvalidInput);
  EXPECT_THROW(LevelSet::from_mesh(V, F, std::nan("")), cd::InvalidInput);
}

}  // namespace
#endif  // CAGEDEFORM_HAVE_LEVELSET
