// Command-line tests of `cagedeform vfield --implicit`: a sphere moved by a
// tool whose rigid core holds it comes out as the moved sphere; armadillo's
// level set keeps its volume; the --stats line agrees with the file (volume
// by the test's own divergence-theorem sum); bad input is refused in one
// sentence with no file left behind.
#ifdef CAGEDEFORM_HAVE_LEVELSET
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "cli/cli_util.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"

namespace {

namespace fs = std::filesystem;

class CliVfieldImplicit : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cd_cli_vfimplicit_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    unsetenv("CAGEDEFORM_MEMORY_LIMIT");
  }
  cd::test::RunResult run(const std::string& args) const {
    return cd::test::run_cli("vfield --implicit " + args, dir_.string());
  }
  static double number(const std::string& json, const std::string& key) {
    const std::regex re("\"" + key + "\":(-?[0-9.eE+-]+)");
    std::smatch m;
    if (!std::regex_search(json, m, re)) return std::nan("");
    return std::stod(m[1]);
  }
  fs::path dir_;
};

double own_volume(const cd::MatrixX3d& V, const cd::MatrixX3i& F) {
  double v = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    v += Eigen::Vector3d(V.row(F(f, 0))).dot(Eigen::Vector3d(V.row(F(f, 1))).cross(Eigen::Vector3d(V.row(F(f, 2)))));
  return v / 6.0;
}

TEST_F(CliVfieldImplicit, SphereInTheRigidCoreComesOutMoved) {
  const fs::path out = dir_ / "s.obj";
  const double h = 0.04;
  const auto r = run("--sphere 1,2,3,1 --voxel 0.04 --center 1,2,3 --r-inner 1.3 --r-outer 2.2 "
                     "--move 0.6,0,-0.3 --steps 3 --stats -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const cd::Mesh m = cd::read_mesh(out.string());
  ASSERT_GT(m.num_faces(), 1000);
  const Eigen::Vector3d c(1.6, 2.0, 2.7);
  const double worst = ((m.V.rowwise() - c.transpose()).rowwise().norm().array() - 1.0).abs().maxCoeff();
  EXPECT_LT(worst, h);
  const double before = number(r.out, "volume_before"), after = number(r.out, "volume_after");
  EXPECT_NEAR(after, own_volume(m.V, m.F), 1e-5 * after);
  EXPECT_NEAR(before, 4.0 / 3.0 * M_PI, 0.01 * before);
  EXPECT_NEAR(after, before, 0.01 * before);
  EXPECT_GT(number(r.out, "voxels_after"), 1000);
  EXPECT_GT(number(r.out, "voxels_touched"), 1000);
  EXPECT_NEAR(number(r.out, "voxel"), h, 1e-6 * h);  // OpenVDB keeps the sphere's voxel size in float
  EXPECT_TRUE(std::isfinite(number(r.out, "stroke_s")));
}

TEST_F(CliVfieldImplicit, ArmadilloKeepsItsVolume) {
  const std::string mesh = std::string(CAGEDEFORM_TEST_DATA) + "/armadillo.off";
  const cd::Mesh in = cd::read_mesh(mesh);
  const double diag = cd::bounding_box(in.V).diagonal();
  Eigen::Index top;
  in.V.col(1).maxCoeff(&top);
  const Eigen::Vector3d c = in.V.row(top).transpose();
  const double r2 = 0.1 * diag;
  std::ostringstream s;
  s.precision(17);
  s << "--mesh " << mesh << " --voxel " << diag / 128.0 << " --center " << c.x() << "," << c.y() << ","
    << c.z() << " --r-inner " << 0.5 * r2 << " --r-outer " << r2 << " --move 0," << r2 << ",0";
  const fs::path out = dir_ / "a.obj";
  const auto r = run(s.str() + " --stats -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const cd::Mesh m = cd::read_mesh(out.string());
  // The surface reached where the rigid core took the top vertex.
  EXPECT_GT(m.V.col(1).maxCoeff(), c.y() + 0.9 * r2);
  const double v = own_volume(m.V, m.F);
  EXPECT_NEAR(v, number(r.out, "volume_after"), 1e-5 * v);
  EXPECT_NEAR(v, cd::signed_volume(in.V, in.F), 0.02 * v);  // voxelisation at diag/128 and the stroke
  EXPECT_NEAR(number(r.out, "volume_drift"), 0.0, 0.01);
}

TEST_F(CliVfieldImplicit, OpenMeshIsVoxelisedWithAWarning) {
  // An octahedron with one face missing.
  const fs::path in = dir_ / "open.obj";
  std::ofstream(in) << "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
                       "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\n";
  const fs::path out = dir_ / "o.obj";
  const auto r = run("--mesh " + in.string() + " --voxel 0.05 --center 0,0,1 --r-inner 0.2 --r-outer 0.5 "
                     "--move 0,0,0.1 -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("3 boundary edges"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("open.obj"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(CliVfieldImplicit, BadInputFailsWithOneSentenceAndNoFile) {
  const std::string tool = " --center 0,0,0 --r-inner 0.5 --r-outer 1 --move 0.1,0,0 ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sphere radius", "--sphere 0,0,0,-1" + tool},
      {"sphere text", "--sphere 0,0,0" + tool},
      {"sphere NaN", "--sphere 0,0,nan,1" + tool},
      {"zero voxel", "--sphere 0,0,0,1 --voxel 0" + tool},
      {"negative voxel", "--sphere 0,0,0,1 --voxel -0.1" + tool},
      {"mesh and sphere", "--mesh x.obj --sphere 0,0,0,1" + tool},
      {"no surface", tool},
      {"memory", "--sphere 0,0,0,1 --voxel 0.0001" + tool},
  };
  setenv("CAGEDEFORM_MEMORY_LIMIT", "200M", 1);
  for (const auto& [name, args] : cases) {
    const fs::path out = dir_ / "bad.obj";
    const auto r = run(args + " -o " + out.string());
    EXPECT_NE(r.code, 0) << name;
    EXPECT_FALSE(fs::exists(out)) << name;
    EXPECT_FALSE(r.err.empty()) << name;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
    if (std::string(name) == "memory") {
      EXPECT_NE(r.err.find("--voxel"), std::string::npos) << r.err;
    }
  }
  const auto r = cd::test::run_cli("vfield --sphere 0,0,0,1 --mesh a.obj" + tool + "-o " + (dir_ / "x.obj").string(),
                                   dir_.string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--implicit"), std::string::npos) << r.err;
}

}  // namespace
#endif  // CAGEDEFORM_HAVE_LEVELSET
