#pragma once
// What the user edits, without GL, GLFW or ImGui: the mesh, the controls
// (cage, FFD lattice, coarse cage, local cages) with their poses, the vector-field strokes,
// the keyframes, the method and its parameters, and a revision that every
// change bumps. Views (the mesh drawn, the state file, unsaved-change
// detection) compare revisions instead of keeping their own flags.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/control.hpp"
#include "core/keyframes.hpp"
#include "core/mesh.hpp"
#include "core/methods/vector_field.hpp"
#include "core/session.hpp"
#include "editor/control_state.hpp"
#include "editor/history.hpp"

namespace cd::editor {

enum class Mode { Ffd, Mvc, Harmonic, Green, VectorField, Qmvc, Wachspress, Biharmonic, BiharmonicExact, Qgc };
struct ModeInfo {
  Mode mode;
  const char* method;  // registry name
  const char* label;
  const char* key;     // shortcut shown in the panel
};
const std::vector<ModeInfo>& modes();
const ModeInfo& mode_info(Mode m);

// Cage edges to draw: every edge of a polygon cage; of a triangle cage every
// edge but the diagonals of flat quads (edges whose two triangles are coplanar
// at rest), so a quad cage reads as quads.
std::vector<std::pair<int, int>> cage_edges(const Control& cage);

// A local cage beside the fine cage at its level (core/cage_stack.hpp): its
// state (rest; the points as drawn = rest + the coarse level's displacement
// of its rest points + its own edit; edges; selection; version, which names it
// in the history's Which::Local edits), what a session saves of it, and the
// coarse level's displacement now in state.posed (#C by 3).
struct LocalCage {
  ControlState state;
  SessionCage meta;  // path, kind, method, bind options, falloff, rest_edited
  MatrixX3d applied;
};

// The document. Its fields are public so the editor's code reads them as
// plain data; they are written through the setters below, each of which bumps
// the revision exactly once per change and never when nothing changed.
struct Document {
  std::shared_ptr<const Mesh> mesh;
  std::string mesh_name;
  ControlState cage, lattice;
  ControlState parent;  // the coarse cage above `cage`; invalid: one level
  std::vector<LocalCage> locals;  // beside `cage`, in the order they blend
  // Vector-field strokes, applied in order on top of the control's
  // deformation (or the rest mesh) as a session replays them.
  std::vector<VfStroke> vf_strokes;
  KeyframeTrack track;
  // the method and its parameters
  Mode mode = Mode::Mvc;
  int grid = 64;                   // harmonic grid cells along the longest side
  int lattice_dims[3] = {4, 4, 4};
  int basis = 0;                   // 0 bernstein, 1 bspline
  float lattice_padding = 0.05f;

  std::uint64_t revision() const { return revision_; }
  // Bumps with the revision on the changes the deformed mesh is computed
  // from (the mesh, the controls and their poses, the strokes, the method),
  // not on keys or bind parameters (those reach the mesh through a pose or a
  // new binding).
  std::uint64_t shape_serial() const { return shape_serial_; }

  // Cage, Lattice or Parent; any other Which is a programming error (Cage).
  ControlState& control(Which w) { return w == Which::Lattice ? lattice : w == Which::Parent ? parent : cage; }
  const ControlState& control(Which w) const {
    return w == Which::Lattice ? lattice : w == Which::Parent ? parent : cage;
  }

  // A new mesh: the controls, local cages and strokes of the old one go
  // (control versions restart, local versions do not);
  // the method, parameters and keyframes stay.
  void set_mesh(std::shared_ptr<const Mesh> m, std::string name);
  // Control w becomes rest, posed at rest, nothing selected, its version
  // bumped. edges: the segments drawn (cage_edges or lattice_edges).
  // keep_pose: the posed points and the selection stay when rest has as many
  // points as the control had (a rest-shape edit, a refitted lattice).
  void set_control(Which w, std::shared_ptr<const Control> rest, std::vector<std::pair<int, int>> edges,
                   std::string source, bool keep_pose = false);
  // Control w removed (invalid); its version still bumps, so a binding keyed
  // on the old one never fits again.
  void remove_control(Which w);
  // Control w's posed points (#C by 3, the control's size). False, and no
  // change, when they are equal to the current ones or have the wrong size.
  bool set_pose(Which w, const MatrixX3d& posed);
  // The same for c, one of this document's controls or local cages.
  bool set_points(ControlState& c, const MatrixX3d& posed);

  // A local cage of rest, at meta.posed_points when they have its size (a
  // session's) or at rest, nothing selected, under a version no local cage of
  // this document had before. Its index.
  int add_local(std::shared_ptr<const Control> rest, SessionCage meta);
  void remove_local(int i);  // no change when i is out of range
  void clear_locals();       // no change when there are none
  // Local cage i's falloff (a fraction of its size, > 0); false, and no
  // change, when it already is f or i is out of range.
  bool set_local_falloff(int i, double f);
  // Local cage i follows the coarse level, whose displacement of its rest
  // points (less its own edit) is now from_coarse (#C by 3): the points as
  // drawn move by from_coarse − applied, and applied becomes from_coarse.
  // Returns that move (#C by 3; all zero, and no change, when nothing moved).
  MatrixX3d follow_coarse(int i, const MatrixX3d& from_coarse);
  // The local cage of that version; nullptr when it is gone.
  LocalCage* local(std::uint64_t version);
  // A pose edit of w from its current points to `posed` (set_pose), as the
  // Edit History keeps; nullopt when nothing changed.
  std::optional<Edit> pose_edit(Which w, const MatrixX3d& posed, std::string label);
  void set_strokes(std::vector<VfStroke> strokes);
  void add_stroke(VfStroke s);  // after the others
  void set_track(KeyframeTrack t);
  // The track's interpolation; false, and no change, when it already is i.
  bool set_interpolation(Interpolation i);
  bool set_mode(Mode m);
  bool set_grid(int cells);
  bool set_basis(int b);
  bool set_lattice_dims(const std::array<int, 3>& dims);
  bool set_lattice_padding(float padding);
  // Applies e's before (undo) or after (redo) side: Cage, Lattice, Parent and
  // Local set the pose, Keys the track, Mesh the strokes. False, and no change, when
  // the edit no longer fits (another control version, other sizes, another
  // kind of edit).
  bool apply(const Edit& e, bool redo);

 private:
  void touch() {  // a change the deformed mesh depends on
    ++revision_;
    ++shape_serial_;
  }
  void touch_settings() { ++revision_; }  // a change the deformed mesh does not depend on
  // Bumps the revision (and with shape, the shape serial); true.
  bool bumped(bool shape) {
    shape ? touch() : touch_settings();
    return true;
  }
  std::uint64_t revision_ = 0, shape_serial_ = 0;
  std::uint64_t local_serial_ = 0;  // the last version given to a local cage
};

}  // namespace cd::editor
