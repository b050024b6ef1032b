#pragma once
// Project files ("sessions"): everything needed to reproduce an edit, as JSON
// (nlohmann-json), plus the autosave/recovery copy.
//
// Format (version kSessionFormatVersion = 2), all paths relative to the
// session file's folder, '/'-separated:
//   { "format": "cagedeform-session", "format_version": 1,
//     "mesh":    { "path": "bunny.obj" },
//     "control": { "path": "bunny_cage.obj", "kind": "cage" | "lattice" | "none",
//                  "rest": [[x,y,z], ...], "posed": [[x,y,z], ...] },
//     "method":  { "name": "mvc", "options": { "grid": 64, "basis": "bernstein",
//                  "prune_threshold": 1e-5, "threads": 0 } },
//     "vector_field": { "strokes": [ { "tool": {kind, center, r_inner, r_outer, axis, pivot?},
//                                      "steps": [ {"move": [x,y,z], "angle": a}, ... ] } ] },
//     "keyframes": { "interpolation": "linear", "keys": [ {"frame": 1, "points": [[...]]} ] },
//     "camera":  { ...opaque, written and read by the editor... },
//     -- several cages (version 2, core/cage_stack.hpp; absent: one cage) --
//     "control": { ..., "falloff": 0, "rest_edited": false },
//     "levels": [ [ CAGE, ... ], ... ],   coarser levels above "control", coarsest first
//     "local_cages": [ CAGE, ... ] }      cages beside "control" at its level
//   CAGE = { "path", "kind": "cage" | "lattice", "method": "mvc", "options": {...},
//            "falloff": 0.1, "rest": [[x,y,z], ...], "posed": [[x,y,z], ...],
//            "rest_edited": false }
// Every "posed" is the cage's own pose on its rest shape (rest + its own
// edit); the points drawn are that plus the coarser levels' displacement. With
// "rest_edited" the saved rest points replace the file's (a rest cage edited
// in the editor); otherwise they must match the file.
// Version 1 is version 2 without these fields.
// Version 0 (before the format had a version) is read through a migration:
//   { "mesh": "m.obj", "cage": "c.obj", "method": "mvc", "grid": 64, "basis": "bernstein",
//     "pose": [[x,y,z], ...] }
// A file with a format_version above this build's is refused with InvalidInput.
//
// Replay (what `cagedeform session S.json -o OUT.obj` and the editor's export
// compute, so both give the same vertices):
//   P = deform(bind(mesh, rest control, options), posed points)   (float, as the editor)
//   then every vector-field stroke in order: cd::apply_strokes(P as double, strokes).
// A session without control ("kind": "none") starts from the mesh's rest positions.
// With levels or local cages: P = cd::stack_deform(cd::bind_stack(...)) in
// double, then the strokes.
//
// Usage (editor):
//   cd::Session s = cd::load_session(path);          // Open...
//   ... s.posed_points = posed.points; s.camera = camera_to_json(); ...
//   cd::save_session(path, s);                       // Save (atomic)
//   cd::Autosaver autosave(path);                     // once per document
//   autosave.mark_changed();                          // on every edit
//   autosave.tick(s_now, std::chrono::steady_clock::now());   // every frame; writes every 30 s
//   autosave.mark_saved();                            // after Save: removes the recovery copy
//   // at start-up:
//   for (auto& r : cd::find_recoveries()) offer "Restore r.source (autosaved r.saved_at)?"
//     -> cd::load_session(r.path)  or  cd::discard_recovery(r.path)
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/deformer.hpp"
#include "core/keyframes.hpp"
#include "core/methods/vector_field.hpp"

namespace cd {

inline constexpr int kSessionFormatVersion = 2;
// Limits on what a session file may hold: its size, the nesting of its arrays
// and objects, and the frame numbers of its keys (and of --frames).
inline constexpr std::uintmax_t kMaxSessionBytes = 64'000'000;
inline constexpr int kMaxSessionDepth = 64;
inline constexpr int kMaxFrameNumber = 1'000'000;

// A cage of a parent level or a local cage (see the format above).
struct SessionCage {
  std::string path;  // as in memory (absolute or relative to the working folder)
  std::string kind = "cage";  // "cage" or "lattice"
  std::string method = "mvc";
  BindOptions bind_options;
  double falloff = 0.0;   // 0: global; > 0: local (cd::StackCage::falloff)
  MatrixX3d rest_points;  // #C by 3 as bound; empty: the file's
  MatrixX3d posed_points; // #C by 3, its own pose; empty: the rest
  bool rest_edited = false;
};

struct Session {
  std::string mesh_path;     // as given in memory (absolute or relative to the working folder)
  std::string control_path;  // cage OBJ or lattice OBJ; empty: no control (vector field only)
  std::string control_kind = "cage";  // "cage", "lattice" or "none"
  std::string method = "mvc";         // a name in cd::all_deformers()
  BindOptions bind_options;
  MatrixX3d rest_points;   // #C by 3 as loaded; may be empty (then taken from the file)
  MatrixX3d posed_points;  // #C by 3; empty: the rest pose
  std::vector<VfStroke> strokes;  // applied after the cage deformation, in order
  KeyframeTrack keyframes;
  nlohmann::json camera = nlohmann::json::object();  // opaque, the editor's
  int loaded_version = kSessionFormatVersion;        // the version the file had (after load)
  // Several cages: the control above is the finest level's first cage.
  double control_falloff = 0.0;  // its blend width (0: global)
  bool rest_edited = false;      // rest_points replace the control file's
  std::vector<std::vector<SessionCage>> levels;  // coarser levels, coarsest first
  std::vector<SessionCage> local_cages;          // beside the control
  bool has_stack() const { return !levels.empty() || !local_cages.empty() || control_falloff > 0 || rest_edited; }
};

// JSON of s with paths made relative to the folder of session_path (absolute
// paths when absolute_paths, as the recovery copy wants).
nlohmann::json session_to_json(const Session& s, const std::string& session_path,
                               bool absolute_paths = false);
// Parses (and migrates) JSON; relative paths are resolved against the folder
// of session_path. Throws InvalidInput naming session_path for a newer
// version, a missing field or a wrong type.
Session session_from_json(const nlohmann::json& j, const std::string& session_path);

// Writes s to path atomically (cd::write_file_atomically), pretty-printed.
void save_session(const std::string& path, const Session& s);
// Reads path: IOError when unreadable or not a regular file, InvalidInput for
// bad JSON (with its line and column), a file above kMaxSessionBytes, nesting
// deeper than kMaxSessionDepth, or bad content (naming the field).
Session load_session(const std::string& path);
// load_session on text already read (path names the file in messages and
// anchors its relative paths).
Session parse_session(const std::string& path, const std::string& text);

struct ReplayResult {
  Mesh mesh;      // the mesh as read (keeps its OBJ layout for write_obj)
  MatrixX3d P;    // #V by 3 deformed positions
  Control rest;   // the rest control (empty points for "none")
  Binding binding;
};
// Loads the inputs, binds and deforms as described above. Throws
// InvalidInput/IOError (unknown method, #posed != #rest, a cage that changed
// since the session was saved), or Cancelled.
ReplayResult replay_session(const Session& s, Progress& progress);

// ------------------------------------------------------------ autosave/recovery

// The folder of recovery copies: $XDG_STATE_HOME/cagedeform/recovery, else
// ~/.local/state/cagedeform/recovery ($CAGEDEFORM_STATE_DIR overrides both,
// for tests). Created on first write.
std::string recovery_dir();
// The recovery file for a document (session_path empty: an unsaved one):
// recovery_dir()/<file stem>-<hash of the absolute path>.recovery.json.
std::string recovery_path(const std::string& session_path);
// Writes the recovery copy of s atomically (absolute paths, plus the source
// session path and the time). Returns its path.
std::string write_recovery(const Session& s, const std::string& session_path);

struct RecoveryInfo {
  std::string path;      // the recovery file
  std::string source;    // the session it belongs to; empty for an unsaved document
  std::string saved_at;  // ISO 8601 UTC
};
// Recovery copies left by a previous run (sorted newest first). A copy older
// than its source session file (saved after the autosave) is not offered.
std::vector<RecoveryInfo> find_recoveries();
// Deletes a recovery copy (no error when it is already gone).
void discard_recovery(const std::string& path);

// The editor's autosave clock: tick() writes a recovery copy when there are
// unsaved changes and interval_seconds passed since the last write (or the
// first change); mark_saved() removes the copy.
class Autosaver {
 public:
  explicit Autosaver(std::string session_path, double interval_seconds = 30.0)
      : session_path_(std::move(session_path)), interval_(interval_seconds) {}
  void set_session_path(std::string p) { session_path_ = std::move(p); }
  void mark_changed(std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now());
  void mark_saved();
  bool dirty() const { return dirty_; }
  // Returns true when it wrote the recovery copy of s.
  bool tick(const Session& s, std::chrono::steady_clock::time_point now);
  // Seconds from now until tick() would write (0: it would now); infinity
  // while nothing is unsaved. A loop that sleeps can wake just then.
  double seconds_until_due(std::chrono::steady_clock::time_point now) const;
  const std::string& last_written() const { return last_path_; }

 private:
  std::string session_path_;
  double interval_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point since_{};
  std::string last_path_;
};

}  // namespace cd
