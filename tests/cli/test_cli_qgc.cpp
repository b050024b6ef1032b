// The real binary with quad Green coordinates: `deform --method qgc` on a
// bent quad cage around the cow writes the mesh, keeps the quads (no split
// note), reports its stats and reproduces a similarity of the cage; a saved
// session with the method replays to the same similarity.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/cli_util.hpp"
#include "core/session.hpp"
#include "test_util.hpp"

namespace cd {
namespace {

namespace fs = std::filesystem;

// A quad box OBJ with corners P (8 by 3, the cube's corner order below).
std::string box_obj(const MatrixX3d& P) {
  std::ostringstream o;
  o.precision(17);
  for (int i = 0; i < 8; ++i) o << "v " << P(i, 0) << ' ' << P(i, 1) << ' ' << P(i, 2) << "\n";
  o << "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  return o.str();
}

// The cow's box, 5 % of its diagonal larger, with its top corner (row 6)
// pulled out so three quads bend.
MatrixX3d bent_box(const Mesh& cow) {
  const Box box = bounding_box(cow.V);
  const double diag = box.diagonal();
  const Eigen::Vector3d lo = box.min.array() - 0.05 * diag, hi = box.max.array() + 0.05 * diag;
  MatrixX3d P(8, 3);
  P << lo.x(), lo.y(), lo.z(), hi.x(), lo.y(), lo.z(), hi.x(), hi.y(), lo.z(), lo.x(), hi.y(), lo.z(),
      lo.x(), lo.y(), hi.z(), hi.x(), lo.y(), hi.z(), hi.x(), hi.y(), hi.z(), lo.x(), hi.y(), hi.z();
  P.row(6) += 0.2 * diag * Eigen::RowVector3d(1, 0.5, 1).normalized();
  return P;
}

TEST(CliQgc, ASessionWithTheMethodReplaysASimilarity) {
  const std::string dir = test::temp_dir("cli-qgc-session");
  const Mesh& cow = test::test_mesh("cow");
  const double diag = bounding_box(cow.V).diagonal();
  const MatrixX3d P = bent_box(cow);
  std::ofstream(dir + "/cage.obj") << box_obj(P);
  const Eigen::Matrix3d R = 0.7 * Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Session s;
  s.mesh_path = test::data_path("cow.off");
  s.control_path = dir + "/cage.obj";
  s.method = "qgc";
  s.posed_points = P * R.transpose();
  save_session(dir + "/s.json", s);
  const auto r = test::run_cli("session " + dir + "/s.json -o " + dir + "/out.obj", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Mesh res = read_mesh(dir + "/out.obj");
  ASSERT_EQ(res.num_vertices(), cow.num_vertices());
  EXPECT_LT((res.V - cow.V * R.transpose()).rowwise().norm().maxCoeff(), 1e-4 * diag);
  fs::remove_all(dir);
}

TEST(CliQgc, DeformWritesTheMeshAndReproducesASimilarity) {
  const std::string dir = test::temp_dir("cli-qgc");
  const Mesh& cow = test::test_mesh("cow");
  const double diag = bounding_box(cow.V).diagonal();
  const MatrixX3d P = bent_box(cow);
  std::ofstream(dir + "/cage.obj") << box_obj(P);
  const Eigen::Matrix3d R = 1.3 * Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(0.4 * diag, -0.1 * diag, 0.0);
  std::ofstream(dir + "/pose.obj") << box_obj((P * R.transpose()).rowwise() + t);
  const std::string out = dir + "/out.obj";
  const auto r = test::run_cli("deform --mesh " + test::data_path("cow.off") + " --cage " + dir +
                                   "/cage.obj --pose " + dir + "/pose.obj --method qgc -o " + out + " --stats",
                               dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "qgc");
  EXPECT_EQ(j["quads"], 6);
  EXPECT_EQ(j["polygons"], 6);
  // vertex-polygon pairs per second: the 6 quads as drawn, not their 12 triangles
  EXPECT_NEAR(j["polygon_pairs_per_s"].get<double>(),
              double(cow.num_vertices()) * 6 / j["bind_s"].get<double>(),
              1e-6 * j["polygon_pairs_per_s"].get<double>());
  EXPECT_NEAR(j["pairs_per_s"].get<double>(), 2 * j["polygon_pairs_per_s"].get<double>(),
              1e-6 * j["pairs_per_s"].get<double>());
  EXPECT_EQ(j["vertices"], cow.num_vertices());
  EXPECT_EQ(r.err.find("split along its diagonal"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(out));
  const Mesh res = read_mesh(out);
  ASSERT_EQ(res.num_vertices(), cow.num_vertices());
  const MatrixX3d expected = (cow.V * R.transpose()).rowwise() + t;
  EXPECT_LT((res.V - expected).rowwise().norm().maxCoeff(), 1e-4 * diag);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cd
