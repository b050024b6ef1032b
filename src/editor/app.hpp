#pragma once
// The editor application: the document (document.hpp), what is drawn from it
// (Scene, MeshView), the UI state (one struct, in the polyscope style), the
// undo history, the workers, and the frame loop pieces.
// Everything here runs on the UI thread except the Task functions.
#include "editor/gl.hpp"  // before GLFW
#include <GLFW/glfw3.h>

#include <array>
#include <cstdio>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/control.hpp"
#include "core/deformer.hpp"
#include "core/mesh.hpp"
#include "core/methods/vector_field.hpp"
#include "core/autocage.hpp"
#include "core/keyframes.hpp"
#include "core/selection_tools.hpp"
#include "core/session.hpp"
#include "editor/bind_service.hpp"
#include "editor/camera.hpp"
#include "editor/config.hpp"
#include "editor/control_state.hpp"
#include "editor/control_uploads.hpp"
#include "editor/deform_step.hpp"
#include "editor/document.hpp"
#include "editor/editor.hpp"
#include "editor/file_browser.hpp"
#include "editor/gizmo.hpp"
#include "editor/history.hpp"
#include "editor/mesh_view.hpp"
#include "editor/modal_transform.hpp"
#include "editor/pose_edit.hpp"
#include "editor/level_set_worker.hpp"
#include "editor/levels.hpp"
#include "editor/local_cages.hpp"
#include "editor/outside_view.hpp"
#include "editor/pivot.hpp"
#include "editor/render_origin.hpp"
#include "editor/renderer.hpp"
#include "editor/scene_load.hpp"
#include "editor/state_snapshot.hpp"
#include "editor/task.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {

// What is drawn and derived from the document (the deformed mesh, its
// normals, the vector-field base and positions); the document is Document.
struct Scene {
  RenderOrigin origin;          // what the drawing is relative to (the rest mesh's box centre)
  // vf_positions = Document::vf_strokes applied in order to vf_base, the
  // deformation by the control under them (or the rest mesh).
  MatrixX3d vf_base;          // #V by 3; empty until the mode is first used
  std::uint64_t vf_base_serial = 0;  // bumps whenever vf_base is recomputed
  struct VfBaseKey {
    const void* binding = nullptr;  // null: the rest mesh
    std::uint64_t version = 0;
    MatrixX3d posed;
    const void* mesh = nullptr;
    bool operator==(const VfBaseKey& o) const {  // (Eigen's == needs equal sizes)
      return binding == o.binding && version == o.version && mesh == o.mesh && posed.rows() == o.posed.rows() &&
             (posed.rows() == 0 || posed == o.posed);
    }
  } vf_base_key;
  MatrixX3d vf_positions;     // #V by 3; empty until the mode is first used
  std::uint64_t vf_positions_serial = 0;  // bumps whenever vf_positions change
  double vf_volume0 = 0.0;    // volume when vector-field editing began
  double vf_volume = 0.0;     // volume now
  double stroke_volume0 = 0.0;
};

// The vector-field tool as the user sets it up.
struct VfUi {
  VfTool tool;
  bool placed = false;
  bool stroking = false;
  enum class Handle { None, Inner, Outer } handle = Handle::None, hovered = Handle::None;
  glm::dvec2 last_mouse{0.0};
  MatrixX3d before;
  VfStroke stroke;  // the stroke being recorded (start tool, steps so far)
  int steps = 0;
  double last_step_ms = 0.0;
  bool level_set = false;            // "Volume (level set)": strokes move a level set instead
  int ls_voxels_per_diagonal = 128;  // its voxel size (the command line's default is 256)
};

struct KeyEvent {
  int key, mods;
};

class App {
 public:
  explicit App(LaunchOptions options);
  ~App();
  int run();

  // GLFW callbacks forward here.
  void on_key(int key, int action, int mods);
  void on_drop(int count, const char** paths);
  void on_refresh() { presented_look_ = 0; }  // the window's contents were lost: draw the next frame
  bool pressed_this_frame(int key) const;
  void defer_release(int key, int scancode, int mods);

 private:
  // setup
  bool init_window(std::string& error);
  void init_imgui();
  std::string asset_path(const std::string& name) const;

  // frame
  void frame();
  void poll_tasks();
  void draw_ui();
  void draw_menu();
  void draw_side_panel();
  void handle_viewport_input();
  // vector-field mode (vfield.cpp)
  void vf_enter();
  void vf_update_base();  // recomputes vf_base (and replays the strokes) when the control under them changed
  MatrixX3d vf_replay(const std::vector<VfStroke>& strokes) const;  // the strokes applied to vf_base
  void vf_set_strokes(std::vector<VfStroke> strokes, const MatrixX3d* positions);
  bool vf_handle_input();  // true when it used the mouse
  void vf_draw_panel();  // the section (vf_panel.hpp) wired to the app
  void vf_draw_handles();
  void vf_update_overlay();
  bool pick_mesh(glm::dvec2 mouse, glm::dvec3& hit) const;
  void handle_shortcuts();
  void update_deformation();
  void upload();
  // The scene as this frame would draw it: where in the framebuffer, with
  // which matrices and settings, at which resolution, and its key.
  struct SceneKey {
    std::array<float, 16> vp{};
    std::array<int, 2> rect{};
    int flags = -1;
    std::uint64_t uploads = 0;
    bool operator==(const SceneKey&) const = default;
  };
  struct ScenePlan {
    int x = 0, y = 0, w = 1, h = 1;  // the viewport in framebuffer pixels
    int divisor = 1, rw = 1, rh = 1;  // the resolution drawn: w, h divided (scene_resolution.hpp)
    glm::mat4 VP{1.0f}, V{1.0f};
    DrawSettings settings;
    SceneKey key;
  };
  ScenePlan plan_scene();  // picks the drag's divisor (ui_.edit_div), so once a frame
  void render_scene(const ScenePlan& plan);
  // The state snapshot: what the editor holds and where things are on
  // screen; the deformed mesh (world positions) only when with_mesh.
  nlohmann::json state_json(bool with_mesh) const;
  // Sets state_stale_ when the snapshot (without the mesh's
  // positions, which follow the deform count in it) differs from the one
  // last written: the file never lags what it shows.
  void note_state_changes();
  void write_state_file();

  // actions (each may throw; run through act())
  void act(const char* what, const std::function<void()>& f);
  void open_files(const std::string& mesh_path, const std::string& cage_path);
  void open_cage(const std::string& path);
  // A recent or dropped file: a session opens as one; otherwise a mesh when
  // none is open, else the user says mesh, cage or pose.
  void open_any(const std::string& path);
  // An OBJ of the control in use, moved (same vertex count): its points
  // become the pose, as one edit.
  void open_pose(const std::string& path);
  void install_loaded(LoadedScene& loaded);
  void set_cage(std::shared_ptr<const Control> cage, std::string source);
  void make_box_cage_action();
  void make_lattice(bool keep_pose);
  void set_mode(Mode m);
  void request_bind();
  void cancel_bind();
  void export_obj(const std::string& path);
  void export_posed_control(const std::string& path);  // the posed points with the rest faces, as drawn
  void export_weights(const std::string& path);
  void open_browser(FilePurpose purpose);
  void on_browser_chosen(FilePurpose purpose, const std::string& path);

  // editing
  ControlState& active();
  const ControlState& active() const;
  // the control edited (or, in vector-field mode, the one under the strokes)
  Which active_which() const {
    if (local_editing()) return Which::Local;
    if (parent_editing()) return Which::Parent;
    return bound_which();
  }
  // the control the mesh is bound to (the fine level)
  Which bound_which() const {
    const Mode m = doc_.mode == Mode::VectorField ? vf_under_ : doc_.mode;
    return m == Mode::Ffd ? Which::Lattice : Which::Cage;
  }
  ControlState& bound_control() { return bound_which() == Which::Lattice ? doc_.lattice : doc_.cage; }
  const ControlState& bound_control() const { return bound_which() == Which::Lattice ? doc_.lattice : doc_.cage; }
  Mode vf_under_ = Mode::Mvc;       // the mode whose deformation the strokes are applied to
  bool pending_vf_entry_ = false;   // a session opened in vector-field mode: enter it once bound
  ControlState& control(Which w) {
    return w == Which::Parent ? doc_.parent : w == Which::Cage ? doc_.cage : doc_.lattice;
  }
  bool has_editable_control() const;
  // what rotate and scale turn about: pivot_point of the active control for the pivot option
  glm::dvec3 pivot() const { return pivot_point(active(), ui_.pivot, ui_.placed_cursor()); }
  // the gizmo's orientation and pivot (gizmo_options.cpp)
  bool gizmo_shortcut(const KeyEvent& k);  // L: local/world axes; period: the next pivot
  bool place_cursor(glm::dvec2 mouse);     // the 3D cursor where the mouse ray hits the mesh
  void draw_cursor();
  void select_all(bool on);
  void selection_changed();
  // The pose edit in progress previews T (about centre) applied to base's
  // selected points, with the soft selection's weights and the mirror.
  void apply_transform(const MatrixX3d& base, const GizmoTransform& T, const glm::dvec3& centre);
  // Every change of a control's points goes through pose_edit_: begin on the
  // control being edited, previews, then commit as one edit (or cancel).
  void begin_pose_edit();
  void commit_pose_edit(std::string label);
  void cancel_pose_edit();
  // A one-step pose edit of the control being edited: its points become posed.
  void set_pose_as_edit(const MatrixX3d& posed, std::string label);
  void push_history(Edit e);  // history_.push, and the state file is rewritten
  void undo();
  void redo();
  void frame_selection(bool all);
  bool binding_usable() const;  // binding_fits(active()) outside vector-field mode
  // Whether the binding in use was computed for control c (as `which`) and the mesh.
  bool binding_fits(const ControlState& c, Which which) const;
  // The mesh through the binding in use with c's posed points (#V by 3,
  // float); false when its method is not in this build. Needs binding_fits(c).
  bool deform_bound(const ControlState& c, MatrixX3f& out) const;
  bool deform_bound(const ControlState& c, MatrixX3d& out) const;  // double, for export
  template <class Matrix>
  bool deform_bound_impl(const ControlState& c, Matrix& out) const;

  void notify(std::string text, bool warning = false);
  void error(std::string text);

  LaunchOptions options_;
  Config config_;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  Camera camera_;
  Gizmo gizmo_;
  FileBrowser browser_;
  Document doc_;  // what the user edits
  Scene scene_;   // what is derived from it
  MeshView mesh_view_;  // the mesh as drawn: positions, normals, colours, GPU buffers
  UiState ui_;
  VfUi vf_;
  bool overlay_dirty_ = false;
  // "Volume (level set)" (src/editor/vfield_levelset.cpp): the shown level
  // set, the worker advecting the next sub-stroke, the steps dragged since.
  LevelSetWorker ls_;
  void ls_set_enabled(bool on);
  void ls_poll();
  void ls_upload();
  bool ls_shown() const;
  History history_;
  BindService bind_;  // the binding in use (what it was computed for) and the bind job
  // The vector-field strokes replayed on top of a cage or lattice deformation
  // (modes 1-4), off the UI thread; tag = layer_gen_ when started.
  Task<MatrixX3d> layer_task_;
  std::uint64_t layer_gen_ = 0;
  bool deformed_layered_ = false;  // mesh_view_.deformed() includes the strokes
  // Blender's G/R/S (modal_input.cpp)
  bool modal_begin(int glfw_key);     // false when nothing is selected
  bool modal_key(const KeyEvent& k);  // true while a modal transform takes the keys
  void modal_update();                // each frame: follow the mouse, draw the header
  void modal_end(bool confirm);
  ModalTransform modal_;
  PoseEdit pose_edit_;
  bool modal_dirty_ = false;
  void start_layering();
  void poll_layering();
  Task<LoadedScene> loader_;
  std::string loader_label_;
  std::vector<KeyEvent> keys_;
  struct DeferredRelease {
    int key, scancode, mods;
  };
  std::vector<int> pressed_keys_;  // pressed since the last frame began
  std::vector<DeferredRelease> deferred_releases_;
  std::vector<std::string> drops_;

  ControlUploads control_uploads_;  // what the drawn control's buffers were sent from
  // Something changed that one more frame must show although no input came
  // (a result landed, a message came). Changes made by input need no mark:
  // input keeps frames coming.
  bool changed_ = true;
  // The state file (--state-file) lags what it shows: set by
  // note_state_changes, cleared when the file is written.
  bool state_stale_ = false;
  DeformStep deform_;  // when the deformed mesh is computed again (update_deformation)
  DeformKey deform_key() const;  // what it depends on now

  SceneKey last_scene_key_;  // what the offscreen scene was last drawn with
  std::uint64_t presented_look_ = 0;  // frame_look() of the panels last swapped to the screen
  std::uint64_t upload_count_ = 0;  // bumps whenever a GPU buffer changes

  // screenshot mode and frame log
  std::string pending_capture_;
  int frames_after_ready_ = -1;
  bool quit_ = false;
  int exit_code_ = 0;
  std::FILE* frame_log_ = nullptr;
  long frame_index_ = 0;
  double last_state_write_ = 0.0;
  std::vector<DrawnWindow> drawn_windows_;
  std::string state_print_, state_written_;  // the snapshot now and as last written (note_state_changes)
  double full_scene_ms_ = 0.0;  // the last full-resolution scene's draw and present
  int redraw_frames_ = 0;                       // frames still to draw after a change without input
  double last_activity_ = 0.0, last_frame_start_ = 0.0;
  std::string shader_dir_;
  std::string last_save_folder_;
  bool is_default_scene_ = false;
  std::string ini_path_;

  // ---- automatic cage, sessions, keyframes, soft selection and mirror
  // per-frame hooks
  void workflow_frame();                      // after poll_tasks: results, autosave, playback, title
  void workflow_draw();                       // in draw_ui: timeline, recovery prompt, falloff overlay
  bool workflow_shortcut(const KeyEvent& k);  // true when it handled the key
  bool workflow_browser(FilePurpose p);       // true when it opened the browser for p
  bool workflow_chosen(FilePurpose p, const std::string& path);  // true when it handled p
  void workflow_state(nlohmann::json& j) const;  // test hook: adds to the state snapshot
  void workflow_quit();                          // at exit: unsaved changes to the recovery copy
  // True when loaded would replace a mesh with unsaved changes: it waits for
  // the user's answer (Save / Discard / Cancel) and is installed after it.
  bool ask_before_replacing(const LoadedScene& loaded);
  void show_replace_question();  // the question while one waits, and its answer carried out
  std::optional<LoadedScene> pending_install_;
  bool replace_confirmed_ = false;
  // automatic cage (autocage_action.cpp)
  void make_auto_cage_action();
  void poll_auto_cage();
  // sessions, autosave, recovery (project.cpp)
  Session make_session(const std::string& session_path, bool recovery);
  void save_session_action(const std::string& path);
  void save_session_or_ask();  // Ctrl+S: to the session's file, or through the browser
  void open_session(const std::string& path, bool from_recovery);
  void apply_session(const Session& s);
  void poll_session();
  void offer_recovery();  // the autosaved copies, one at a time, and the answer carried out
  void update_title();
  // Seconds until the autosave may next write the recovery copy: when it is
  // due, and not within a second of the last look; infinity while nothing
  // is unsaved. The frame loop sleeps until then; workflow_frame looks at 0.
  double autosave_due_in() const;
  // timeline (timeline.cpp)
  void draw_timeline();
  void set_frame(double frame);
  void set_key_action();
  void push_track_edit(KeyframeTrack after, std::string label);  // the track becomes after, as an undoable edit
  void delete_key_action();
  void toggle_playback();
  void advance_playback();
  void export_sequence(const std::string& pattern);
  // soft selection and mirror (soft_select.cpp; the edit itself is apply_transform's)
  void toggle_soft_selection();  // O
  void report_mirror_pairs();    // once per control and axis, when points lack partners
  void draw_falloff();           // the radius and the weights of the points that follow

  WorkflowUi wf_;
  Task<AutoCage> auto_cage_task_;
  Task<std::vector<std::string>> sequence_task_;
  std::optional<Autosaver> autosaver_;
  std::optional<Session> pending_session_;  // applied once its files are loaded
  const Mesh* pending_old_mesh_ = nullptr;
  std::string pending_session_path_;
  bool pending_from_recovery_ = false;
  std::uint64_t generated_control_key_ = 0;    // the generated control last written for a recovery
  std::string generated_control_path_;
  // what the document looked like last frame (unsaved-change detection)
  struct DocSnapshot {
    const Mesh* mesh = nullptr;
    std::uint64_t cage_version = 0, lattice_version = 0;
    MatrixX3d cage_posed, lattice_posed;
    Mode mode = Mode::Mvc;
    int grid = 0, basis = 0, keys = 0;
    std::size_t undo = 0, redo = 0;
    const void* undo_back = nullptr;
    std::uint64_t track_edits = 0;
    std::string locals;  // the local cages and their falloffs
  };
  DocSnapshot saved_;
  std::uint64_t track_edits_ = 0;
  DocSnapshot take_snapshot() const;

  // ---- the cage hierarchy (levels.cpp)
  LevelsUi lv_;
  bool parent_editing() const {
    return !local_editing() && lv_.parent_active && doc_.parent.valid() && doc_.mode != Mode::Ffd &&
           doc_.mode != Mode::VectorField;
  }
  void levels_frame();           // binds the coarse cage, moves the fine cage after coarse edits
  void draw_levels();            // the levels section (levels_panel.hpp) wired to the app
  bool levels_shortcut(const KeyEvent& k);  // Page Up / Page Down: coarser / finer level
  void levels_upload();          // the inactive level, faded
  void levels_state(nlohmann::json& j) const;
  void levels_to_session(Session& s) const;      // the coarse level, and the fine cage's own pose
  void levels_apply_session(const Session& s);   // after apply_session's control and pose
  void set_parent_cage(std::shared_ptr<const Control> cage, std::string source);
  void remove_parent_cage();
  void shift_fine_history(const MatrixX3d& delta);  // the fine cage's recorded poses follow the coarse one
  // rest-shape editing of the fine cage (rest_mode.cpp)
  void rest_mode_frame();        // drawn-point changes go into the rest shape; rebind and check on the worker
  bool rest_undo(Edit& e, bool redo);  // true when e was a rest edit (restored)
  void apply_pose_as_rest_action();
  void set_fine_rest(const MatrixX3d& points, std::shared_ptr<const Binding> binding);

  // ---- mesh vertices outside the rest control (outside_view.cpp)
  OutsideUi ov_;
  void outside_frame();       // finds them on a worker for each mesh and rest control
  void outside_upload();      // their deformed positions, as orange points
  int outside_count() const;  // -1: not known yet

  // ---- local cages (local_cages.cpp, local_cages_ui.cpp)
  LocalsUi lc_;
  bool local_editing() const {
    return lc_.active >= 0 && lc_.active < static_cast<int>(doc_.locals.size()) && doc_.cage.valid() &&
           doc_.mode != Mode::Ffd && doc_.mode != Mode::VectorField;
  }
  std::string stack_key() const;    // what the stack's binding depends on; empty: no local cage in use
  bool stack_usable() const;        // the stack's binding fits the scene now
  CageStack current_stack() const;  // the coarse cage; the fine cage and the local cages, posed as now
  // The mesh through the stack, else through the binding in use (#V by 3);
  // false when neither fits.
  bool deform_mesh(MatrixX3d& P) const;
  void locals_frame();       // binds the stack on a worker, moves local cages after coarse edits
  void locals_upload();      // the local cages not edited, in their colour
  void locals_state(nlohmann::json& j) const;
  void locals_to_session(Session& s) const;
  void locals_apply_session(const Session& s);
  void add_local_cage(const std::string& path);
  void remove_local_cage(int i);
  void set_local_active(int i);                   // -1: the fine or coarse cage
  void shift_local_history(const LocalCage& c, const MatrixX3d& delta);
};

}  // namespace cd::editor
