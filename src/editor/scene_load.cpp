#include "editor/scene_load.hpp"

#include <filesystem>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"
#include "editor/draw_order.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

LoadedScene load_scene(const SceneFiles& files, Progress& progress) {
  LoadedScene out;
  std::shared_ptr<const Mesh> mesh = files.mesh;
  if (!files.mesh_path.empty()) {
    progress.set_stage("reading " + fs::path(files.mesh_path).filename().string());
    progress.set(0.05);
    out.mesh = std::make_shared<Mesh>(read_mesh(files.mesh_path));
    mesh = out.mesh;
    progress.check();
    progress.set(0.6);
    out.draw_order = triangles_in_draw_order(out.mesh->F, out.mesh->V);  // 0.18 s for a million triangles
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
      out.control = std::make_shared<Control>(load_cage(files.control_path, &out.warnings, mesh.get()));
    }
    out.control_source = files.control_path;
  }
  progress.set(1.0);
  return out;
}

}  // namespace cd::editor
