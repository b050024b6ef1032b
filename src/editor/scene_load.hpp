#pragma once
// Reading a scene's files on the loader's worker thread: the mesh, the
// control (a cage or an FFD lattice) and the warnings the user is shown. No GL.
#include <memory>
#include <string>
#include <vector>

#include "core/control.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace cd::editor {

// What a load produced, for the UI thread to install.
struct LoadedScene {
  std::shared_ptr<Mesh> mesh;  // null when only a control was loaded
  MatrixX3i draw_order;        // mesh's triangles in draw order (draw_order.hpp)
  std::shared_ptr<Control> control;
  std::string control_source;
  bool control_is_lattice = false;
  std::vector<std::string> warnings;  // each once, in the order found
};

// How the control file is to be read: from its first lines (an FFD lattice
// starts "# cagedeform lattice"), or as a session recorded it.
enum class ControlKind { FromFile, Cage, Lattice };

// What to load. mesh_path empty: only the control, checked against mesh
// (which must then be given). control_path empty: only the mesh.
struct SceneFiles {
  std::string mesh_path;
  std::shared_ptr<const Mesh> mesh;
  std::string control_path;
  ControlKind kind = ControlKind::FromFile;
};

// Reads the files, reporting progress and honouring Cancel between them. A
// cage is loaded with load_cage against the mesh: its warnings, the count of
// mesh vertices outside it among them. A control file is a lattice when the
// kind says so or, for FromFile, when is_lattice_file finds the header. Throws the core's one
// sentence (InvalidInput and friends) for a bad file, Cancelled on Cancel.
LoadedScene load_scene(const SceneFiles& files, Progress& progress);

}  // namespace cd::editor
