// The editor's scene loader (src/editor/scene_load.hpp) without GL: a cage
// that leaves mesh vertices out says how many (counted here against the box
// by coordinates), once; a lattice file is recognised from its header or
// read as a session names it; a cage alone is checked against the mesh given;
// the mesh comes with its triangles in draw order;
// Cancel and a missing file throw, naming the file.
#include "editor/scene_load.hpp"

#include "no_gl_guard.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"

namespace {

namespace fs = std::filesystem;
using cd::editor::ControlKind;
using cd::editor::load_scene;

fs::path workdir() {
  const fs::path d = fs::temp_directory_path() / ("cagedeform_scene_load_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// A grid of points over [-1.3, 1.3]^3 with triangles between consecutive
// triples (only the vertices matter to the loader's outside count).
cd::MatrixX3d grid_points(int n) {
  cd::MatrixX3d V(n * n * n, 3);
  int r = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) V.row(r++) << -1.3 + 2.6 * i / (n - 1), -1.3 + 2.6 * j / (n - 1), -1.3 + 2.6 * k / (n - 1);
  return V;
}

struct Files {
  fs::path dir = workdir();
  fs::path mesh = dir / "points.obj", cage = dir / "box.obj", lattice = dir / "lattice.obj";
  int outside = 0;  // mesh vertices outside the box cage [-1, 1]^3
  Files() {
    const cd::MatrixX3d V = grid_points(7);
    cd::MatrixX3i F(V.rows() / 3, 3);
    for (int t = 0; t < F.rows(); ++t) F.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
    cd::write_points_obj(mesh.string(), V, &F);
    for (int v = 0; v < V.rows(); ++v) outside += V.row(v).cwiseAbs().maxCoeff() > 1.0;
    const cd::Control box = cd::make_box_cage(Eigen::Vector3d::Constant(-1), Eigen::Vector3d::Constant(1), 2);
    cd::write_points_obj(cage.string(), box.points, &box.faces);
    const cd::LatticeSpec spec = cd::fit_lattice(V, {2, 3, 4});
    cd::write_lattice_obj(lattice.string(), spec, cd::make_lattice(spec).points);
  }
  ~Files() { fs::remove_all(dir); }
};

int count_containing(const std::vector<std::string>& lines, const std::string& what) {
  return int(std::count_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; }));
}

TEST(SceneLoad, ACageLeavingVerticesOutSaysHowManyOnce) {
  Files f;
  ASSERT_GT(f.outside, 0);
  cd::Progress p;
  const auto s = load_scene({f.mesh.string(), nullptr, f.cage.string(), ControlKind::FromFile}, p);
  ASSERT_TRUE(s.mesh && s.control);
  EXPECT_EQ(s.mesh->num_vertices(), 7 * 7 * 7);
  EXPECT_FALSE(s.control_is_lattice);
  EXPECT_EQ(s.control_source, f.cage.string());
  EXPECT_EQ(count_containing(s.warnings, "box.obj: " + std::to_string(f.outside) + " of 343 mesh vertices lie outside the cage"), 1);
  EXPECT_EQ(count_containing(s.warnings, "outside"), 1) << ::testing::PrintToString(s.warnings);
}

// The mesh comes with its triangles in draw order, sorted on the worker: the
// same triangles (each as a sorted triple of indices), none lost or added.
TEST(SceneLoad, TheMeshComesWithItsDrawOrder) {
  Files f;
  cd::Progress p;
  const auto s = load_scene({f.mesh.string(), nullptr, "", ControlKind::FromFile}, p);
  ASSERT_TRUE(s.mesh);
  ASSERT_EQ(s.draw_order.rows(), s.mesh->F.rows());
  auto triples = [](const cd::MatrixX3i& F) {
    std::vector<std::array<int, 3>> t;
    for (int r = 0; r < F.rows(); ++r) {
      std::array<int, 3> a{F(r, 0), F(r, 1), F(r, 2)};
      std::sort(a.begin(), a.end());
      t.push_back(a);
    }
    std::sort(t.begin(), t.end());
    return t;
  };
  EXPECT_EQ(triples(s.draw_order), triples(s.mesh->F));
}

TEST(SceneLoad, ACageAloneIsCheckedAgainstTheMeshGiven) {
  Files f;
  cd::Progress p;
  auto mesh = std::make_shared<const cd::Mesh>(cd::read_mesh(f.mesh.string()));
  const auto s = load_scene({"", mesh, f.cage.string(), ControlKind::FromFile}, p);
  EXPECT_FALSE(s.mesh);
  ASSERT_TRUE(s.control);
  EXPECT_EQ(count_containing(s.warnings, std::to_string(f.outside) + " of 343 mesh vertices lie outside"), 1);
}

TEST(SceneLoad, ALatticeIsKnownByItsHeaderOrAsTheSessionSays) {
  Files f;
  cd::Progress p;
  const auto sniffed = load_scene({f.mesh.string(), nullptr, f.lattice.string(), ControlKind::FromFile}, p);
  ASSERT_TRUE(sniffed.control);
  EXPECT_TRUE(sniffed.control_is_lattice);
  EXPECT_EQ(sniffed.control->points.rows(), 3 * 4 * 5);
  EXPECT_TRUE(sniffed.warnings.empty());
  const auto told = load_scene({f.mesh.string(), nullptr, f.lattice.string(), ControlKind::Lattice}, p);
  EXPECT_TRUE(told.control_is_lattice);
  EXPECT_EQ(told.control->points, sniffed.control->points);
  const auto mesh_only = load_scene({f.mesh.string(), nullptr, "", ControlKind::Cage}, p);
  EXPECT_TRUE(mesh_only.mesh);
  EXPECT_FALSE(mesh_only.control);
}

TEST(SceneLoad, CancelAndAMissingFileThrowNamingTheFile) {
  Files f;
  cd::Progress cancelled;
  cancelled.cancel();
  EXPECT_THROW(load_scene({f.mesh.string(), nullptr, f.cage.string(), ControlKind::FromFile}, cancelled), cd::Cancelled);
  cd::Progress p;
  try {
    load_scene({(f.dir / "nowhere.obj").string(), nullptr, "", ControlKind::FromFile}, p);
    FAIL() << "a missing mesh loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.obj"), std::string::npos) << e.what();
  }
}

}  // namespace
