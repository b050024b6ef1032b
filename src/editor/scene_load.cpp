#include "editor/scene_load.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

bool is_lattice_file(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (int i = 0; i < 5 && std::getline(in, line); ++i)
    if (line.rfind("# cagedeform lattice", 0) == 0) return true;
  return false;
}

namespace {

void add_once(std::vector<std::string>& to, const std::string& w) {
  if (std::find(to.begin(), to.end(), w) == to.end()) to.push_back(w);
}

}  // namespace

LoadedScene load_scene(const SceneFiles& files, Progress& progress) {
  LoadedScene out;
  std::shared_ptr<const Mesh> mesh = files.mesh;
  if (!files.mesh_path.empty()) {
    progress.set_stage("reading " + fs::path(files.mesh_path).filename().string());
    progress.set(0.05);
    out.mesh = std::make_shared<Mesh>(read_mesh(files.mesh_path));
    mesh = out.mesh;
    progress.check();
    progress.set(0.7);
  }
  if (!files.control_path.empty()) {
    const std::string name = fs::path(files.control_path).filename().string();
    progress.set_stage("checking " + name);
    const bool lattice = files.kind == ControlKind::Lattice ||
                         (files.kind == ControlKind::FromFile && is_lattice_file(files.control_path));
    if (lattice) {
      out.control = std::make_shared<Control>(load_lattice(files.control_path));
      out.control_is_lattice = true;
    } else {
      std::vector<std::string> warnings;
      out.control = std::make_shared<Control>(load_cage(files.control_path, &warnings));
      for (const auto& w : warnings) add_once(out.warnings, w);
      const CageReport r = check_cage(out.control->points, out.control->faces, name, mesh.get());
      for (const auto& w : r.warnings) add_once(out.warnings, w);  // with the mesh: the outside count
    }
    out.control_source = files.control_path;
  }
  progress.set(1.0);
  return out;
}

}  // namespace cd::editor
