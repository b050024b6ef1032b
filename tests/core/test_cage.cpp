// Cage validation: each defect is found, counted and named; inward cages are
// reoriented; mesh vertices outside are counted by winding number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "test_util.hpp"

namespace cd {
namespace {

Control box() { return make_box_cage(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1), 2); }

bool has_line(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (l.find(part) != std::string::npos) return true;
  return false;
}

TEST(Cage, BoxAndEllipsoidCagesAreValidAndOutward) {
  for (const Control& c : {box(), test::enclosing_cage(test::test_mesh("cow").V)}) {
    const CageReport r = check_cage(c.points, c.faces, "c.obj");
    EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_GT(signed_volume(c.points, c.faces), 0);
  }
  const Control e = test::enclosing_cage(test::test_mesh("cow").V);
  EXPECT_EQ(e.num_points(), 130);
  EXPECT_EQ(e.num_faces(), 256);
}

TEST(Cage, HolesAreBoundaryEdges) {
  Control c = box();
  MatrixX3i F = c.faces.topRows(c.num_faces() - 1);
  const CageReport r = check_cage(c.points, F, "holey.obj");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_TRUE(has_line(r.errors, "holey.obj: the cage has 3 boundary edges"));
}

TEST(Cage, NonManifoldEdgesAndVertices) {
  Control c = box();
  // A fin: an extra triangle on an existing edge, to a new point.
  MatrixX3d V(c.num_points() + 1, 3);
  V << c.points, Eigen::RowVector3d(0.5, 0.5, 3.0);
  MatrixX3i F(c.num_faces() + 2, 3);
  F << c.faces, c.faces(0, 0), c.faces(0, 1), c.num_points(), c.faces(0, 1), c.faces(0, 0),
      c.num_points();
  const CageReport r = check_cage(V, F, "fin.obj");
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_FALSE(r.ok());
  // Two boxes sharing a single corner vertex: a non-manifold vertex.
  const Control b = box();
  const int n = b.num_points();
  MatrixX3d V2(2 * n - 1, 3);
  int corner = -1;
  for (int i = 0; i < n; ++i)
    if (b.points.row(i).isApprox(Eigen::RowVector3d(1, 1, 1))) corner = i;
  ASSERT_GE(corner, 0);
  V2.topRows(n) = b.points;
  // The second box is the first translated by (1,1,1), its (0,0,0) corner
  // welded to the first box's (1,1,1) corner.
  std::vector<int> map(n);
  int zero = -1;
  for (int i = 0; i < n; ++i)
    if (b.points.row(i).isZero()) zero = i;
  for (int i = 0, k = n; i < n; ++i) {
    if (i == zero) map[i] = corner;
    else {
      map[i] = k;
      V2.row(k++) = b.points.row(i) + Eigen::RowVector3d(1, 1, 1);
    }
  }
  MatrixX3i F2(2 * b.num_faces(), 3);
  F2.topRows(b.num_faces()) = b.faces;
  for (int f = 0; f < b.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) F2(b.num_faces() + f, k) = map[b.faces(f, k)];
  const CageReport r2 = check_cage(V2, F2, "bowtie.obj");
  EXPECT_EQ(r2.non_manifold_vertices, 1);
  EXPECT_EQ(r2.boundary_edges, 0);
  EXPECT_FALSE(r2.ok());
}

TEST(Cage, InconsistentAndInwardOrientation) {
  Control c = box();
  MatrixX3i F = c.faces;
  std::swap(F(0, 1), F(0, 2));
  const CageReport r = check_cage(c.points, F, "flip.obj");
  EXPECT_EQ(r.inconsistent_edges, 3);
  EXPECT_FALSE(r.ok());
  // All flipped: valid, inward, reoriented by make_cage with a warning.
  Mesh m = make_mesh(c.points, c.faces);
  m.F.col(1).swap(m.F.col(2));
  m.path = "inward.obj";
  const CageReport ri = check_cage(m.V, m.F, "inward.obj");
  EXPECT_TRUE(ri.ok());
  EXPECT_TRUE(ri.inward);
  std::vector<std::string> warnings;
  const Control fixed = make_cage(m, &warnings);
  EXPECT_GT(signed_volume(fixed.points, fixed.faces), 0.99);
  EXPECT_TRUE(has_line(warnings, "inward"));
}

// A mesh built in code with only V and F set (no source layout) is a cage of
// its triangles, whatever its layout says: this used to compare matrices of
// different sizes.
TEST(Cage, AMeshWithOnlyVerticesAndTrianglesIsACageOfThem) {
  const Control c = box();
  Mesh m;
  m.V = c.points;
  m.F = c.faces;
  const Control made = make_cage(m);
  EXPECT_EQ(made.faces, c.faces);
  EXPECT_EQ(made.num_quads(), 0);
  EXPECT_NEAR(signed_volume(made.points, made.faces), signed_volume(c.points, c.faces), 1e-12);
}

TEST(Cage, DegenerateTrianglesAndDuplicateVertices) {
  Control c = box();
  MatrixX3d V = c.points;
  // Collapse a vertex onto its neighbour: zero-area faces and a duplicate.
  const int a = c.faces(0, 0), b = c.faces(0, 1);
  V.row(a) = V.row(b);
  const CageReport r = check_cage(V, c.faces, "squash.obj");
  EXPECT_GE(r.degenerate_triangles, 2);
  EXPECT_EQ(r.duplicate_vertices, 1);
  EXPECT_FALSE(r.ok());
}

TEST(Cage, CountsMeshVerticesOutside) {
  const Mesh& mesh = test::test_mesh("cow");
  const Control big = test::enclosing_cage(mesh.V);
  EXPECT_EQ(check_cage(big.points, big.faces, "big.obj", &mesh).outside_vertices, 0);
  // A box over the lower half of the mesh's bounding box leaves the upper part out.
  const Box bb = bounding_box(mesh.V);
  Eigen::Vector3d mx = bb.max;
  mx.y() = bb.center().y();
  const Control half = make_box_cage(bb.min - Eigen::Vector3d::Constant(0.01), mx, 2);
  int above = 0;
  for (int i = 0; i < mesh.num_vertices(); ++i) above += mesh.V(i, 1) > mx.y();
  const CageReport r = check_cage(half.points, half.faces, "half.obj", &mesh);
  EXPECT_EQ(r.outside_vertices, above);
  EXPECT_GT(above, 0);
  EXPECT_TRUE(has_line(r.warnings, "outside the cage"));
}

// load_cage given the mesh reports the vertices outside once, in the same
// list as the cage's own findings (here: an inward cage, flipped), counted
// against the box by coordinates; without the mesh it reports only the cage.
TEST(Cage, LoadCageWithTheMeshWarnsOnceAboutTheVerticesOutside) {
  const auto dir = std::filesystem::temp_directory_path() / "cagedeform_test_cage_load";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "reversed.obj").string();
  const Control b = make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), 2);
  {
    std::ofstream out(path);
    for (int r = 0; r < b.num_points(); ++r) out << "v " << b.points(r, 0) << ' ' << b.points(r, 1) << ' ' << b.points(r, 2) << '\n';
    for (int f = 0; f < b.num_faces(); ++f)  // reversed: the cage points inward
      out << "f " << b.faces(f, 0) + 1 << ' ' << b.faces(f, 2) + 1 << ' ' << b.faces(f, 1) + 1 << '\n';
  }
  Mesh mesh;
  mesh.V = test::random_points(500, Eigen::Vector3d::Constant(-1.6), Eigen::Vector3d::Constant(1.6), 3);
  int outside = 0;
  for (int v = 0; v < mesh.V.rows(); ++v) outside += mesh.V.row(v).cwiseAbs().maxCoeff() > 1.0;
  ASSERT_GT(outside, 0);
  ASSERT_LT(outside, 500);

  std::vector<std::string> warnings;
  const Control c = load_cage(path, &warnings, &mesh);
  EXPECT_GT(signed_volume(c.points, c.faces), 0);
  int outside_lines = 0, inward_lines = 0;
  for (const auto& w : warnings) {
    outside_lines += w.find("outside") != std::string::npos;
    inward_lines += w.find("faces point inward") != std::string::npos;
  }
  EXPECT_EQ(outside_lines, 1) << ::testing::PrintToString(warnings);
  EXPECT_EQ(inward_lines, 1);
  EXPECT_TRUE(has_line(warnings, std::to_string(outside) + " of 500 mesh vertices lie outside"))
      << ::testing::PrintToString(warnings);

  warnings.clear();
  load_cage(path, &warnings);
  EXPECT_FALSE(has_line(warnings, "outside"));
  EXPECT_TRUE(has_line(warnings, "inward"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cd
