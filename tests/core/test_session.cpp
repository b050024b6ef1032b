// Sessions: JSON round trip with relative paths (the project folder can move),
// migration of a hand-written version-0 file, refusal of a newer version,
// replay equal to the direct computation (bind, deform, strokes), atomic
// save, and the autosave/recovery cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/mesh_io.hpp"
#include "core/session.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using cd::MatrixX3d;
using nlohmann::json;

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cd::test::temp_dir("session");
    const cd::Mesh& cow = cd::test::test_mesh("cow");
    mesh_path_ = dir_ + "/cow.obj";
    cd::write_obj(mesh_path_, cow, cow.V);
    rest_ = cd::test::enclosing_cage(cow.V, 8, 5);
    cage_path_ = dir_ + "/cage.obj";
    cd::write_points_obj(cage_path_, rest_.points, &rest_.faces);
    rest_.points = cd::load_cage(cage_path_).points;  // exactly what the file holds
  }
  void TearDown() override { fs::remove_all(dir_); }

  cd::Session make_session() const {
    cd::Session s;
    s.mesh_path = mesh_path_;
    s.control_path = cage_path_;
    s.control_kind = "cage";
    s.method = "mvc";
    s.bind_options.grid = 48;
    s.rest_points = rest_.points;
    s.posed_points = rest_.points;
    s.posed_points.row(0) += Eigen::RowVector3d(0.05, 0.1, -0.02);
    s.posed_points.row(3) += Eigen::RowVector3d(-0.08, 0.0, 0.04);
    cd::VfStroke stroke;
    stroke.start.kind = cd::VfToolKind::Translate;
    stroke.start.center = cd::test::test_mesh("cow").V.row(0).transpose();
    stroke.start.r_inner = 0.05;
    stroke.start.r_outer = 0.15;
    stroke.steps.push_back(cd::VfStep::translate(Eigen::Vector3d(0.01, 0.02, 0.0)));
    stroke.steps.push_back(cd::VfStep::translate(Eigen::Vector3d(0.0, 0.02, 0.01)));
    s.strokes.push_back(stroke);
    s.keyframes.set_key(1, rest_.points);
    s.keyframes.set_key(12, s.posed_points);
    s.keyframes.set_interpolation(cd::Interpolation::CatmullRom);
    s.camera = {{"yaw", 0.5}, {"pitch", -0.2}, {"distance", 3.0}, {"target", {0, 0.1, 0}}};
    return s;
  }

  std::string dir_, mesh_path_, cage_path_;
  cd::Control rest_;
};

TEST_F(SessionTest, RoundTripKeepsEverythingAndStoresRelativePaths) {
  const cd::Session s = make_session();
  const std::string path = dir_ + "/scene.json";
  cd::save_session(path, s);
  const json j = json::parse(cd::read_file(path));
  EXPECT_EQ(j["format_version"], cd::kSessionFormatVersion);
  EXPECT_EQ(j["mesh"]["path"], "cow.obj");
  EXPECT_EQ(j["control"]["path"], "cage.obj");

  const cd::Session r = cd::load_session(path);
  EXPECT_EQ(fs::path(r.mesh_path), fs::path(mesh_path_).lexically_normal());
  EXPECT_EQ(fs::path(r.control_path), fs::path(cage_path_).lexically_normal());
  EXPECT_EQ(r.method, "mvc");
  EXPECT_EQ(r.bind_options.grid, 48);
  EXPECT_EQ(r.rest_points, s.rest_points);    // exact: shortest round-trip doubles
  EXPECT_EQ(r.posed_points, s.posed_points);
  ASSERT_EQ(r.strokes.size(), 1u);
  ASSERT_EQ(r.strokes[0].steps.size(), 2u);
  EXPECT_EQ(r.strokes[0].start.center, s.strokes[0].start.center);
  EXPECT_EQ(r.strokes[0].steps[1].move, s.strokes[0].steps[1].move);
  ASSERT_EQ(r.keyframes.keys().size(), 2u);
  EXPECT_EQ(r.keyframes.keys()[1].frame, 12);
  EXPECT_EQ(r.keyframes.keys()[1].points, s.posed_points);
  EXPECT_EQ(r.keyframes.interpolation(), cd::Interpolation::CatmullRom);
  EXPECT_EQ(r.camera, s.camera);
  EXPECT_EQ(r.loaded_version, cd::kSessionFormatVersion);
}

TEST_F(SessionTest, MovedProjectFolderStillOpens) {
  cd::save_session(dir_ + "/scene.json", make_session());
  const std::string moved = dir_ + "-moved";
  fs::rename(dir_, moved);
  const cd::Session r = cd::load_session(moved + "/scene.json");
  EXPECT_EQ(fs::path(r.mesh_path), fs::path(moved + "/cow.obj").lexically_normal());
  cd::Progress progress;
  EXPECT_NO_THROW(cd::replay_session(r, progress));
  fs::rename(moved, dir_);
}

TEST_F(SessionTest, ReplayEqualsDirectBindDeformAndStrokes) {
  const cd::Session s = make_session();
  cd::save_session(dir_ + "/scene.json", s);
  cd::Progress progress;
  const cd::ReplayResult r = cd::replay_session(cd::load_session(dir_ + "/scene.json"), progress);

  // The same computation by hand, as the editor's export does it (double positions).
  const cd::Mesh mesh = cd::read_mesh(mesh_path_);
  const cd::Control rest = cd::load_cage(cage_path_);
  const cd::Deformer* mvc = cd::find_deformer("mvc");
  cd::Progress p2;
  const cd::Binding b = mvc->bind(mesh, rest, s.bind_options, p2);
  cd::Control posed = rest;
  posed.points = s.posed_points;
  MatrixX3d P;
  mvc->deform(b, posed, P);
  const MatrixX3d before_strokes = P;
  cd::apply_stroke(P, s.strokes[0]);
  ASSERT_EQ(r.P.rows(), P.rows());
  EXPECT_EQ(r.P, P);  // bit-identical
  // The stroke and the pose both did something.
  EXPECT_GT((P - before_strokes).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((before_strokes - mesh.V).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(SessionTest, VersionZeroFileIsMigrated) {
  // A hand-written session from before the format had a version.
  std::ofstream(dir_ + "/old.json") << R"({
    "mesh": "cow.obj",
    "cage": "cage.obj",
    "method": "mvc",
    "grid": 32,
    "pose": [)" << [&] {
    std::string p;
    for (int i = 0; i < rest_.num_points(); ++i) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g, %.17g]", i ? ", " : "",
                    rest_.points(i, 0) + (i == 2 ? 0.1 : 0.0), rest_.points(i, 1), rest_.points(i, 2));
      p += buf;
    }
    return p;
  }() << "]\n  }\n";
  const cd::Session s = cd::load_session(dir_ + "/old.json");
  EXPECT_EQ(s.loaded_version, 0);
  EXPECT_EQ(fs::path(s.mesh_path), fs::path(mesh_path_).lexically_normal());
  EXPECT_EQ(s.control_kind, "cage");
  EXPECT_EQ(s.bind_options.grid, 32);
  ASSERT_EQ(s.posed_points.rows(), rest_.num_points());
  EXPECT_NEAR(s.posed_points(2, 0), rest_.points(2, 0) + 0.1, 1e-12);
  EXPECT_EQ(s.rest_points.rows(), 0);  // v0 had none: taken from the cage file
  EXPECT_TRUE(s.strokes.empty());
  cd::Progress progress;
  const cd::ReplayResult r = cd::replay_session(s, progress);
  EXPECT_GT((r.P - r.mesh.V).cwiseAbs().maxCoeff(), 1e-4);
  // Saving writes the current version.
  cd::save_session(dir_ + "/upgraded.json", s);
  EXPECT_EQ(json::parse(cd::read_file(dir_ + "/upgraded.json"))["format_version"], cd::kSessionFormatVersion);
}

TEST_F(SessionTest, NewerVersionAndBadContentAreRefusedClearly) {
  json j = cd::session_to_json(make_session(), dir_ + "/s.json");
  j["format_version"] = cd::kSessionFormatVersion + 1;
  std::ofstream(dir_ + "/newer.json") << j.dump();
  try {
    cd::load_session(dir_ + "/newer.json");
    FAIL() << "a newer session was accepted";
  } catch (const cd::InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("newer.json"), std::string::npos) << m;
    EXPECT_NE(m.find("newer cagedeform"), std::string::npos) << m;
  }
  std::ofstream(dir_ + "/broken.json") << "{ \"mesh\": ";
  EXPECT_THROW(cd::load_session(dir_ + "/broken.json"), cd::InvalidInput);
  std::ofstream(dir_ + "/nomesh.json") << R"({"format_version": 1})";
  EXPECT_THROW(cd::load_session(dir_ + "/nomesh.json"), cd::InvalidInput);
  std::ofstream(dir_ + "/badpts.json") << R"({"format_version": 1, "mesh": {"path": "cow.obj"},
      "control": {"path": "cage.obj", "posed": [[1, 2]]}})";
  EXPECT_THROW(cd::load_session(dir_ + "/badpts.json"), cd::InvalidInput);
  EXPECT_THROW(cd::load_session(dir_ + "/missing.json"), cd::IOError);
  std::ofstream(dir_ + "/other.json") << R"({"format": "gltf", "mesh": {"path": "cow.obj"}})";
  EXPECT_THROW(cd::load_session(dir_ + "/other.json"), cd::InvalidInput);

  // A pose for another cage is refused at replay.
  cd::Session s = make_session();
  s.posed_points = MatrixX3d::Zero(3, 3);
  s.rest_points.resize(0, 3);
  cd::Progress progress;
  EXPECT_THROW(cd::replay_session(s, progress), cd::InvalidInput);
}

TEST_F(SessionTest, SaveIsAtomicAndFailsCleanly) {
  const std::string path = dir_ + "/nope/scene.json";
  EXPECT_THROW(cd::save_session(path, make_session()), cd::IOError);
  EXPECT_FALSE(fs::exists(path));
  // Overwriting keeps a complete file and no temporaries behind.
  cd::save_session(dir_ + "/scene.json", make_session());
  cd::save_session(dir_ + "/scene.json", make_session());
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) files += e.path().extension() == ".json";
  EXPECT_EQ(files, 1);
  EXPECT_NO_THROW(cd::load_session(dir_ + "/scene.json"));
}

TEST_F(SessionTest, AutosaveWritesRecoveryEvery30sAndIsOfferedOnNextStart) {
  const std::string state = dir_ + "/state";
  ::setenv("CAGEDEFORM_STATE_DIR", state.c_str(), 1);
  const std::string session_path = dir_ + "/scene.json";
  cd::Session s = make_session();
  cd::save_session(session_path, s);

  cd::Autosaver autosave(session_path, 30.0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(autosave.tick(s, t0 + std::chrono::seconds(60)));  // nothing changed
  EXPECT_TRUE(std::isinf(autosave.seconds_until_due(t0)));
  autosave.mark_changed(t0);
  s.posed_points.row(1) += Eigen::RowVector3d(0.0, 0.2, 0.0);
  EXPECT_DOUBLE_EQ(autosave.seconds_until_due(t0 + std::chrono::seconds(10)), 20.0);
  EXPECT_FALSE(autosave.tick(s, t0 + std::chrono::seconds(10)));
  EXPECT_DOUBLE_EQ(autosave.seconds_until_due(t0 + std::chrono::seconds(31)), 0.0);
  EXPECT_TRUE(autosave.tick(s, t0 + std::chrono::seconds(31)));
  EXPECT_DOUBLE_EQ(autosave.seconds_until_due(t0 + std::chrono::seconds(40)), 21.0);  // 30 s after the copy
  EXPECT_FALSE(autosave.tick(s, t0 + std::chrono::seconds(40)));  // next one 30 s later
  EXPECT_TRUE(autosave.tick(s, t0 + std::chrono::seconds(62)));
  const std::string rec = autosave.last_written();
  EXPECT_EQ(rec, cd::recovery_path(session_path));
  EXPECT_EQ(fs::path(rec).parent_path(), fs::path(state) / "recovery");
  ASSERT_TRUE(fs::exists(rec));

  // "Crash", next start: the copy is offered and restores the unsaved edit.
  const auto offers = cd::find_recoveries();
  ASSERT_EQ(offers.size(), 1u);
  EXPECT_EQ(offers[0].path, rec);
  EXPECT_EQ(fs::path(offers[0].source), fs::absolute(session_path).lexically_normal());
  EXPECT_FALSE(offers[0].saved_at.empty());
  const cd::Session restored = cd::load_session(offers[0].path);
  EXPECT_EQ(restored.posed_points, s.posed_points);
  EXPECT_EQ(fs::path(restored.mesh_path), fs::path(mesh_path_).lexically_normal());

  // Saving the document removes the copy.
  autosave.mark_saved();
  EXPECT_FALSE(fs::exists(rec));
  EXPECT_TRUE(cd::find_recoveries().empty());

  // A copy older than its session (saved after the autosave) is not offered.
  cd::write_recovery(s, session_path);
  fs::last_write_time(session_path, fs::last_write_time(cd::recovery_path(session_path)) +
                                        std::chrono::seconds(5));
  EXPECT_TRUE(cd::find_recoveries().empty());
  // An unsaved document has its own copy.
  const std::string untitled = cd::write_recovery(s, "");
  ASSERT_EQ(cd::find_recoveries().size(), 1u);
  EXPECT_TRUE(cd::find_recoveries()[0].source.empty());
  cd::discard_recovery(untitled);
  EXPECT_TRUE(cd::find_recoveries().empty());
  ::unsetenv("CAGEDEFORM_STATE_DIR");
}


TEST_F(SessionTest, HostileContentIsRefusedNamingTheField) {
  const std::string path = dir_ + "/h.json";
  auto message = [&](const std::string& text) -> std::string {
    try {
      cd::parse_session(path, text);
    } catch (const cd::InvalidInput& e) {
      return e.what();
    }
    return "accepted";
  };
  const std::string v1 = R"({"format_version": 1, "mesh": {"path": "cow.obj"}, )";
  const std::pair<std::string, std::string> cases[] = {
      {std::string(200000, '['), "more than 64 deep"},
      {R"({"format_version": 1, "mesh": {"path": 5}})", "\"mesh.path\" must be a string"},
      {v1 + R"("camera": {"z": 1e400}})", "too large for a double"},
      {R"({"format_version": 1, "mesh": {"path": "a\u0000b.obj"}})", "contains a control character"},
      {v1 + R"("method": {"options": {"grid": "big"}}})", "\"method.options.grid\" must be an integer"},
      {v1 + R"("method": {"options": {"grid": 99999999999}}})", "\"method.options.grid\" must be an integer"},
      {v1 + R"("keyframes": {"keys": [{"frame": 2147483647, "points": [[0, 0, 0]]}]}})",
       "\"keyframes.keys[0].frame\" must be an integer from -1000000 to 1000000"},
      {v1 + R"("vector_field": {"strokes": [{"tool": {"center": [0, 0, 0], "r_inner": "x", "r_outer": 1}}]}})",
       "\"vector_field.strokes[0].tool.r_inner\" must be a number"},
      {v1 + R"("control": [1, 2]})", "\"control\" must be a JSON object"},
      {R"({"format_version": 18446744073709551615, "mesh": {"path": "cow.obj"}})",
       "\"format_version\" must be an integer"},
      {R"({"format": ")" + std::string(1000, 'x') + "\"}", "is not a cagedeform session"},
      {"{\n  \"mesh\": ,\n}", "line 2, column 11"},
  };
  for (const auto& [text, expect] : cases) {
    const std::string m = message(text);
    SCOPED_TRACE(text.substr(0, 80));
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find(expect), std::string::npos) << m;
    EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
    EXPECT_LT(m.size(), 300u) << m;
  }
  // A version-0 file without "grid" or "basis" is read with the defaults.
  const cd::Session s = cd::parse_session(path, R"({"mesh": "cow.obj", "cage": "cage.obj"})");
  EXPECT_EQ(s.bind_options.grid, cd::BindOptions{}.grid);
  EXPECT_EQ(s.control_kind, "cage");
}

}  // namespace
