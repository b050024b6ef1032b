// Automatic cage: the four properties (closed/2-manifold/outward, no
// self-intersections, encloses every mesh vertex and triangle, tight) on real
// meshes, checked by code independent of the generator: cd::check_cage for
// the topology, cd::winding_number for enclosure, and this file's own
// triangle-triangle test (Möller-Trumbore segment casts) for intersections.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <thread>

#include "core/autocage.hpp"
#include "core/cage.hpp"
#include "core/geometry.hpp"
#include "test_util.hpp"

namespace {

using cd::MatrixX3d;
using cd::MatrixX3i;
using Vec3 = Eigen::Vector3d;

void corners(const MatrixX3d& V, const MatrixX3i& F, int f, Vec3 out[3]) {
  for (int k = 0; k < 3; ++k) out[k] = V.row(F(f, k)).transpose();
}

bool boxes_overlap(const Vec3 A[3], const Vec3 B[3]) {
  for (int d = 0; d < 3; ++d) {
    const double amin = std::min({A[0][d], A[1][d], A[2][d]}), amax = std::max({A[0][d], A[1][d], A[2][d]});
    const double bmin = std::min({B[0][d], B[1][d], B[2][d]}), bmax = std::max({B[0][d], B[1][d], B[2][d]});
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

// Pairs (cage face, mesh face) that intersect.
int mesh_cage_crossings(const MatrixX3d& CV, const MatrixX3i& CF, const MatrixX3d& MV,
                        const MatrixX3i& MF) {
  int count = 0;
#pragma omp parallel for reduction(+ : count) schedule(dynamic, 8)
  for (int c = 0; c < int(CF.rows()); ++c) {
    Vec3 A[3];
    corners(CV, CF, c, A);
    for (int f = 0; f < int(MF.rows()); ++f) {
      Vec3 B[3];
      corners(MV, MF, f, B);
      if (boxes_overlap(A, B) && cd::test::triangles_intersect(A, B)) ++count;
    }
  }
  return count;
}

// Pairs of cage faces that intersect other than along their shared edge or
// vertex: faces sharing a vertex are tested with the edges opposite to it.
int self_intersections(const MatrixX3d& V, const MatrixX3i& F) {
  int count = 0;
  for (int a = 0; a < F.rows(); ++a)
    for (int b = a + 1; b < F.rows(); ++b) {
      Vec3 A[3], B[3];
      corners(V, F, a, A);
      corners(V, F, b, B);
      if (!boxes_overlap(A, B)) continue;
      int shared = 0, sa = 0, sb = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (F(a, i) == F(b, j)) ++shared, sa = i, sb = j;
      if (shared >= 2) continue;
      bool hit = false;
      if (shared == 1) {
        hit = cd::test::segment_hits_triangle(A[(sa + 1) % 3], A[(sa + 2) % 3], B[0], B[1], B[2]) ||
              cd::test::segment_hits_triangle(B[(sb + 1) % 3], B[(sb + 2) % 3], A[0], A[1], A[2]);
      } else {
        hit = cd::test::triangles_intersect(A, B);
      }
      if (hit) ++count;
    }
  return count;
}

int vertices_not_inside(const MatrixX3d& CV, const MatrixX3i& CF, const MatrixX3d& MV) {
  int outside = 0;
#pragma omp parallel for reduction(+ : outside)
  for (int i = 0; i < int(MV.rows()); ++i)
    if (std::abs(cd::winding_number(CV, CF, MV.row(i).transpose()) - 1.0) > 1e-3) ++outside;
  return outside;
}

// Signed volume of each connected component of (V, F): all positive when
// every shell is outward (no inverted inner shell around a void).
std::vector<double> component_volumes(const MatrixX3d& V, const MatrixX3i& F) {
  std::vector<int> parent(V.rows());
  for (int i = 0; i < int(V.rows()); ++i) parent[i] = i;
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[find(F(f, k))] = find(F(f, 0));
  std::map<int, double> vol;
  for (int f = 0; f < F.rows(); ++f) {
    const Vec3 a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    vol[find(F(f, 0))] += a.dot(b.cross(c)) / 6.0;
  }
  std::vector<double> out;
  for (const auto& [root, v] : vol) out.push_back(v);
  return out;
}

TEST(AutoCageChecker, DetectsCrossingAndSeparateTriangles) {
  // The checker itself must not be vacuous.
  const Vec3 A[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const Vec3 crossing[3] = {{0.2, 0.2, -1}, {0.2, 0.2, 1}, {2, 2, 0.5}};
  const Vec3 apart[3] = {{0.2, 0.2, 0.1}, {0.6, 0.2, 0.1}, {0.2, 0.6, 0.1}};
  EXPECT_TRUE(cd::test::triangles_intersect(A, crossing));
  EXPECT_FALSE(cd::test::triangles_intersect(A, apart));
}

class AutoCageOnRealMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(AutoCageOnRealMesh, ClosedManifoldOutwardEnclosingTightAndSelfIntersectionFree) {
  const cd::Mesh& mesh = cd::test::test_mesh(GetParam());
  cd::AutoCageOptions options;
  options.target_vertices = 200;
  cd::Progress progress;
  const cd::AutoCage cage = cd::make_auto_cage(mesh, options, progress);

  // Budget: at most 1.2 N vertices (the generator promises at most N).
  EXPECT_LE(cage.V.rows(), 200);
  EXPECT_GE(cage.V.rows(), 8);
  EXPECT_DOUBLE_EQ(progress.fraction(), 1.0);

  // Closed, 2-manifold, consistently and outward oriented (the lead's checker).
  const cd::CageReport report = cd::check_cage(cage.V, cage.F, "auto cage", &mesh);
  EXPECT_TRUE(report.ok()) << (report.errors.empty() ? "" : report.errors.front());
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.non_manifold_edges, 0);
  EXPECT_EQ(report.non_manifold_vertices, 0);
  EXPECT_EQ(report.inconsistent_edges, 0);
  EXPECT_FALSE(report.inward);
  EXPECT_EQ(report.degenerate_triangles, 0);
  EXPECT_GT(cd::signed_volume(cage.V, cage.F), 0.0);
  for (double v : component_volumes(cage.V, cage.F)) EXPECT_GT(v, 0.0) << "an inverted shell";

  // Encloses every vertex (winding number 1) and every triangle (no mesh
  // triangle meets the cage surface, so each lies inside with its vertices).
  EXPECT_EQ(vertices_not_inside(cage.V, cage.F, mesh.V), 0);
  EXPECT_EQ(mesh_cage_crossings(cage.V, cage.F, mesh.V, mesh.F), 0);

  // No self-intersections.
  EXPECT_EQ(self_intersections(cage.V, cage.F), 0);

  // Tight: at most twice the mesh volume (convex hulls are 2.4x to 3.8x).
  const double ratio = cd::signed_volume(cage.V, cage.F) / std::abs(cd::signed_volume(mesh.V, mesh.F));
  EXPECT_LE(ratio, 2.0);
  EXPECT_GT(ratio, 1.0);
  EXPECT_NEAR(cage.cage_volume / cage.mesh_volume, ratio, 1e-9);

  // The same checks fail on a cage shrunk towards its centre: they can fail.
  MatrixX3d shrunk = cage.V;
  const Eigen::RowVector3d c = cage.V.colwise().mean();
  shrunk = ((shrunk.rowwise() - c) * 0.85).rowwise() + c;
  EXPECT_GT(vertices_not_inside(shrunk, cage.F, mesh.V) + mesh_cage_crossings(shrunk, cage.F, mesh.V, mesh.F), 0);
}

INSTANTIATE_TEST_SUITE_P(RealMeshes, AutoCageOnRealMesh,
                         ::testing::Values("cow", "camel", "elephant"),
                         [](const auto& info) { return info.param; });

TEST(AutoCage, SmallerBudgetGivesFewerVertices) {
  const cd::Mesh& mesh = cd::test::test_mesh("cow");
  cd::AutoCageOptions options;
  options.target_vertices = 60;
  cd::Progress progress;
  const cd::AutoCage cage = cd::make_auto_cage(mesh, options, progress);
  EXPECT_LE(cage.V.rows(), 60);
  EXPECT_TRUE(cd::check_cage(cage.V, cage.F, "auto cage").ok());
  EXPECT_EQ(vertices_not_inside(cage.V, cage.F, mesh.V), 0);
  EXPECT_EQ(self_intersections(cage.V, cage.F), 0);
}

TEST(AutoCage, CancelThrowsCancelled) {
  const cd::Mesh& mesh = cd::test::test_mesh("cow");
  cd::Progress progress;
  progress.cancel();
  EXPECT_THROW(cd::make_auto_cage(mesh, {}, progress), cd::Cancelled);
}

TEST(AutoCage, CancelFromAnotherThreadStopsTheRun) {
  // The editor's worker: the UI thread cancels while the cage is being built.
  const cd::Mesh& mesh = cd::test::test_mesh("camel");
  cd::Progress progress;
  std::thread ui([&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (progress.fraction() < 0.05 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    progress.cancel();
  });
  EXPECT_THROW(cd::make_auto_cage(mesh, {}, progress), cd::Cancelled);
  ui.join();
  EXPECT_LT(progress.fraction(), 1.0);
}

TEST(AutoCage, RejectsBadInput) {
  cd::Progress progress;
  cd::Mesh empty;
  EXPECT_THROW(cd::make_auto_cage(empty, {}, progress), cd::InvalidInput);
  cd::AutoCageOptions options;
  options.target_vertices = 4;
  EXPECT_THROW(cd::make_auto_cage(cd::test::test_mesh("cow"), options, progress), cd::InvalidInput);
}

}  // namespace
