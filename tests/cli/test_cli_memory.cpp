// The memory budget (CAGEDEFORM_MEMORY_LIMIT, or ulimit -v) holds for every
// method's bind: a bind whose weights would not fit is refused before it
// allocates, in one sentence that names the size and what lowers it, with a
// non-zero exit and no output file; the same bind with room succeeds.
#include <gtest/gtest.h>

#include "cli/cli_util.hpp"
#include <chrono>
#include <fstream>

#include "core/geometry.hpp"
#include "test_util.hpp"

namespace cd {
namespace {

TEST(CliMemory, EveryMethodRefusesABindOverTheBudgetBeforeAllocating) {
  const std::string dir = test::temp_dir("cli_memory");
  const std::string mesh = test::data_path("cow.off");
  // A box around the cow, as quads (convex, so Wachspress takes it too).
  const Box box = bounding_box(test::test_mesh("cow").V);
  const Eigen::Vector3d lo = box.min - 0.1 * box.extent(), hi = box.max + 0.1 * box.extent();
  const std::string cage = dir + "/cage.obj";
  {
    std::ofstream f(cage);
    for (int c = 0; c < 8; ++c)
      f << "v " << ((c & 1) ? hi.x() : lo.x()) << ' ' << ((c & 2) ? hi.y() : lo.y()) << ' '
        << ((c & 4) ? hi.z() : lo.z()) << '\n';
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  for (const std::string method :
       {"mvc", "qmvc", "qgc", "wachspress", "green", "biharmonic", "biharmonic_exact", "harmonic"}) {
    SCOPED_TRACE(method);
    const std::string out = dir + "/" + method + ".obj";
    // The cow's 2,903 vertices x 8 cage points are 93 kB of float weights
    // alone; 20 kB cannot hold them.
    const std::string env = "CAGEDEFORM_MEMORY_LIMIT=20k ";
    const std::string cmd_out = dir + "/.o", cmd_err = dir + "/.e";
    const std::string cmd = env + CAGEDEFORM_BIN + std::string(" deform --mesh ") + mesh + " --cage " +
                            cage + " --method " + method + " -o " + out + " >" + cmd_out + " 2>" +
                            cmd_err + " </dev/null";
    const int status = std::system(cmd.c_str());
    const std::string err = test::slurp(cmd_err);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << err;
    EXPECT_NE(err.find(" about "), std::string::npos) << err;
    EXPECT_NE(err.find("but only 20 kB may be used"), std::string::npos) << err;
    EXPECT_NE(err.find("use a "), std::string::npos) << err;  // what to do
    EXPECT_FALSE(std::filesystem::exists(out));
    // With room, the same bind goes through.
    auto ok = test::run_cli("deform --mesh " + mesh + " --cage " + cage + " --method " + method +
                                " --grid 16 -o " + out,
                            dir);
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_TRUE(std::filesystem::exists(out));
  }
  std::filesystem::remove_all(dir);
}

// FFD keeps its weights per axis, so a fine Bernstein lattice binds in little
// memory; exporting the whole matrix is checked against the budget instead:
// refused in one sentence before any file is written, and written with room.
TEST(CliMemory, ExportingAWeightMatrixOverTheBudgetWritesNothing) {
  const std::string dir = test::temp_dir("cli_memory_export");
  const std::string mesh = test::data_path("cow.off"), lattice = dir + "/lattice.obj";
  auto made = test::run_cli("lattice --mesh " + mesh + " --dims 20x20x20 -o " + lattice, dir);
  ASSERT_EQ(made.code, 0) << made.err;
  // The cow's vertices x 9,261 lattice points: 215 MB in double, 108 MB in float.
  const int nv = test::test_mesh("cow").num_vertices();
  const std::string out = dir + "/out.obj", npy = dir + "/w.npy", err = dir + "/.e";
  const std::string cmd = "CAGEDEFORM_MEMORY_LIMIT=100M " + std::string(CAGEDEFORM_BIN) + " deform --mesh " +
                          mesh + " --cage " + lattice + " --method ffd --weights-out " + npy + " -o " + out +
                          " >/dev/null 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  const std::string text = test::slurp(err);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << text;
  EXPECT_NE(text.find("the weight matrix of " + std::to_string(nv) + " vertices and 9261 control points"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("but only 100 MB may be used"), std::string::npos) << text;
  EXPECT_NE(text.find("coarser lattice"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(npy));
  EXPECT_FALSE(std::filesystem::exists(out));
  // The same command with a 4x4x4 lattice writes both.
  made = test::run_cli("lattice --mesh " + mesh + " --dims 4x4x4 -o " + lattice, dir);
  ASSERT_EQ(made.code, 0) << made.err;
  auto ok = test::run_cli("deform --mesh " + mesh + " --cage " + lattice + " --method ffd --weights-out " + npy +
                              " -o " + out,
                          dir);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(npy));
  EXPECT_TRUE(std::filesystem::exists(out));
  std::filesystem::remove_all(dir);
}

// A bind that will take long says so before it starts (grid, memory, time,
// how to stop it), and Ctrl+C or SIGTERM stops it: exit 130, one sentence, no output.
TEST(CliMemory, AFineHarmonicGridIsAnnouncedAndASignalCancelsIt) {
  const std::string dir = test::temp_dir("cli_cancel");
  const std::string cage = dir + "/box.obj", mesh = dir + "/tri.obj", out = dir + "/out.obj";
  {
    std::ofstream f(cage);
    f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
         "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
    std::ofstream m(mesh);
    m << "v 0.5 0.5 0.5\nv 0.6 0.5 0.5\nv 0.5 0.6 0.5\nf 1 2 3\n";
  }
  const std::string err = dir + "/.e";
  // Stop it 3 s into the bind (SIGTERM: a background job ignores SIGINT; Ctrl+C in a
  // terminal takes the same path) (a 130^3 grid takes 10-30 s on 2 cores).
  const std::string cmd = "cd " + dir + " && { " + CAGEDEFORM_BIN + " deform --mesh " + mesh +
                          " --cage " + cage + " --method harmonic --grid 128 -o " + out + " 2>" +
                          err + " </dev/null & pid=$!; sleep 3; kill -TERM $pid; wait $pid; }";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(("bash -c '" + cmd + "'").c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string text = test::slurp(err);
  ASSERT_TRUE(WIFEXITED(status)) << text;
  EXPECT_EQ(WEXITSTATUS(status), 130) << text;
  EXPECT_NE(text.find("note: harmonic at --grid 128 solves on 130x130x130 cells"), std::string::npos) << text;
  EXPECT_NE(text.find("Ctrl+C cancels"), std::string::npos) << text;
  EXPECT_NE(text.find("error: cancelled; nothing was written."), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_LT(seconds, 60.0);  // a hang guard, not a speed figure
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cd
