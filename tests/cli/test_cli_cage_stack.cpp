// Command-line tests of several cages: `cagedeform deform` with
// --parent-cage / --local-cage, and `cagedeform session` on a session with
// levels and local cages; the real binary, its files compared with the
// in-process stack and with affine maps computed here.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "cli/cli_util.hpp"
#include "core/cage.hpp"
#include "core/cage_stack.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "core/session.hpp"

namespace {

namespace fs = std::filesystem;

class CliCageStack : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cd_cli_stack_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    mesh_path_ = std::string(CAGEDEFORM_TEST_DATA) + "/cow.off";
    mesh_ = cd::read_mesh(mesh_path_);
    box_ = cd::bounding_box(mesh_.V);
    coarse_ = cd::make_ellipsoid_cage(mesh_.V, 8, 5, 0.3);
    fine_ = cd::make_ellipsoid_cage(mesh_.V, 14, 8, 0.05);
    // A local box over the front third of the cow (in x).
    Eigen::Vector3d lo = box_.min.array() - 0.02 * box_.diagonal(), hi = box_.max.array() + 0.02 * box_.diagonal();
    lo[0] = box_.max[0] - 0.35 * box_.extent()[0];
    local_lo_ = lo;
    local_hi_ = hi;
    local_ = cd::make_box_cage(lo, hi, 2);
    cd::write_points_obj(path("coarse.obj"), coarse_.points, &coarse_.faces);
    cd::write_points_obj(path("fine.obj"), fine_.points, &fine_.faces);
    cd::write_polygons_obj(path("local.obj"), local_.points, local_.polygons);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  cd::test::RunResult run(const std::string& args) const { return cd::test::run_cli(args, dir_.string()); }

  fs::path dir_;
  std::string mesh_path_;
  cd::Mesh mesh_;
  cd::Box box_;
  cd::Control coarse_, fine_, local_;
  Eigen::Vector3d local_lo_, local_hi_;
};

TEST_F(CliCageStack, ParentCageMovesTheFineCageAndTheMeshFollows) {
  const double diag = box_.diagonal();
  // An affine coarse pose: the mesh is that map (computed here), the fine cage at rest.
  Eigen::Matrix3d A;
  A << 1.1, 0.2, 0.0, -0.1, 0.9, 0.1, 0.05, 0.0, 1.2;
  const Eigen::Vector3d t(0.1, -0.2, 0.05);
  cd::MatrixX3d posed = coarse_.points;
  for (int i = 0; i < posed.rows(); ++i) posed.row(i) = (A * coarse_.points.row(i).transpose() + t).transpose();
  cd::write_points_obj(path("coarse_posed.obj"), posed, &coarse_.faces);
  const std::string out = path("out.obj");
  auto r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --parent-cage " +
               path("coarse.obj") + " --parent-pose " + path("coarse_posed.obj") + " -o " + out + " --stats");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"levels\":2"), std::string::npos) << r.out;
  const cd::Mesh written = cd::read_mesh(out);
  double worst = 0;
  for (int i = 0; i < mesh_.num_vertices(); ++i)
    worst = std::max(worst, (written.V.row(i).transpose() - (A * mesh_.V.row(i).transpose() + t)).norm());
  EXPECT_LT(worst, 1e-5 * diag);

  // A nonlinear coarse pose and a fine pose: the file equals the in-process stack.
  posed = coarse_.points;
  posed.row(2) += Eigen::RowVector3d(0.1, 0.2, -0.1) * diag;
  cd::MatrixX3d fine_posed = fine_.points;
  fine_posed.row(7) += Eigen::RowVector3d(0.0, 0.05, 0.02) * diag;
  cd::write_points_obj(path("coarse_posed.obj"), posed, &coarse_.faces);
  cd::write_points_obj(path("fine_posed.obj"), fine_posed, &fine_.faces);
  r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --pose " + path("fine_posed.obj") +
          " --parent-cage " + path("coarse.obj") + " --parent-pose " + path("coarse_posed.obj") + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  cd::CageStack stack;
  cd::StackCage c;
  c.name = "coarse";
  c.method = cd::find_deformer("mvc");
  c.rest = cd::load_cage(path("coarse.obj"));
  c.posed = posed;
  stack.levels.push_back({c});
  c.name = "fine";
  c.rest = cd::load_cage(path("fine.obj"));
  c.posed = fine_posed;
  stack.levels.push_back({c});
  cd::Progress progress;
  cd::MatrixX3d P;
  cd::stack_deform(cd::bind_stack(stack, mesh_, progress), stack, P);
  EXPECT_LT((cd::read_mesh(out).V - P).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT((P - mesh_.V).rowwise().norm().maxCoeff(), 1e-3 * diag);
}

TEST_F(CliCageStack, LocalCageMovesOnlyItsPartAndSessionReplaysTheSameVertices) {
  const double diag = box_.diagonal();
  cd::MatrixX3d local_posed = local_.points;
  for (int i = 0; i < local_posed.rows(); ++i)
    if (local_posed(i, 0) > local_hi_[0] - 1e-9) local_posed(i, 1) += 0.1 * diag;  // lift the front face
  cd::write_polygons_obj(path("local_posed.obj"), local_posed, local_.polygons);
  const std::string out = path("out.obj");
  // The fine cage is local too (falloff > 0) and at rest: vertices outside
  // the local box stay exactly where they are.
  const auto r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --cage-falloff 0.05 --local-cage " +
                     path("local.obj") + " --local-pose " + path("local_posed.obj") + " --falloff 0.1 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const cd::Mesh written = cd::read_mesh(out);
  int outside = 0, moved = 0;
  for (int i = 0; i < mesh_.num_vertices(); ++i) {
    const Eigen::Vector3d p = mesh_.V.row(i).transpose();
    const bool in = (p.array() > local_lo_.array()).all() && (p.array() < local_hi_.array()).all();
    const double d = (written.V.row(i) - mesh_.V.row(i)).norm();
    if (!in) {
      ++outside;
      EXPECT_LT(d, 1e-12) << i;
    } else if (d > 1e-3 * diag) {
      ++moved;
    }
  }
  EXPECT_GT(outside, mesh_.num_vertices() / 3);
  EXPECT_GT(moved, 100);

  // The same stack as a session: `cagedeform session` writes the same vertices.
  cd::Session s;
  s.mesh_path = mesh_path_;
  s.control_path = path("fine.obj");
  s.method = "mvc";
  s.control_falloff = 0.05;
  cd::SessionCage lc;
  lc.path = path("local.obj");
  lc.falloff = 0.1;
  lc.posed_points = cd::load_cage(path("local.obj")).points;
  lc.posed_points = local_posed;
  s.local_cages.push_back(lc);
  cd::save_session(path("scene.json"), s);
  const auto rs = run("session " + path("scene.json") + " -o " + path("replay.obj") + " --stats");
  ASSERT_EQ(rs.code, 0) << rs.err;
  EXPECT_NE(rs.out.find("\"local_cages\":1"), std::string::npos) << rs.out;
  EXPECT_LT((cd::read_mesh(path("replay.obj")).V - written.V).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(CliCageStack, SessionWithLevelsReplaysLikeDeform) {
  const double diag = box_.diagonal();
  cd::MatrixX3d posed = coarse_.points;
  posed.row(1) += Eigen::RowVector3d(0.05, 0.1, 0.0) * diag;
  cd::write_points_obj(path("coarse_posed.obj"), posed, &coarse_.faces);
  const auto r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --parent-cage " +
                     path("coarse.obj") + " --parent-pose " + path("coarse_posed.obj") + " -o " + path("d.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  cd::Session s;
  s.mesh_path = mesh_path_;
  s.control_path = path("fine.obj");
  cd::SessionCage pc;
  pc.path = path("coarse.obj");
  pc.posed_points = posed;
  s.levels.push_back({pc});
  cd::save_session(path("scene.json"), s);
  // Loaded back, it keeps its level.
  const cd::Session back = cd::load_session(path("scene.json"));
  ASSERT_EQ(back.levels.size(), 1u);
  EXPECT_EQ((back.levels[0][0].posed_points - posed).cwiseAbs().maxCoeff(), 0.0);
  const auto rs = run("session " + path("scene.json") + " -o " + path("s.obj"));
  ASSERT_EQ(rs.code, 0) << rs.err;
  EXPECT_LT((cd::read_mesh(path("s.obj")).V - cd::read_mesh(path("d.obj")).V).cwiseAbs().maxCoeff(), 1e-12);
  // --frames drives one cage: refused with one sentence.
  const auto rf = run("session " + path("scene.json") + " -o " + path("f_####.obj") + " --frames 1-2");
  EXPECT_NE(rf.code, 0);
  EXPECT_NE(rf.err.find("several cages"), std::string::npos) << rf.err;
}

TEST_F(CliCageStack, BadStackArgumentsAreRefusedWithoutOutput) {
  const std::string out = path("out.obj");
  auto r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --parent-cage " + path("coarse.obj") +
               " --parent-pose " + path("coarse.obj") + " --parent-pose " + path("coarse.obj") + " -o " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--parent-pose"), std::string::npos) << r.err;
  r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --local-cage " + path("local.obj") +
          " --falloff 0 -o " + out);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--falloff"), std::string::npos) << r.err;
  r = run("deform --mesh " + mesh_path_ + " --cage " + path("fine.obj") + " --parent-cage " + path("coarse.obj") +
          " --parent-pose " + path("fine.obj") + " -o " + out);  // a pose of another cage
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("fine.obj"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
