// The frame loop (Dear ImGui's GLFW + OpenGL3 example: poll, new frame, UI,
// update, render scene, render UI, swap), window setup, viewport input,
// shortcuts, screenshots and the test hooks.
#include "editor/editor.hpp"

#include <imgui.h>
#include <imgui_internal.h>  // GetTopMostPopupModal
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <stb_image_write.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>
#include <utility>

#include "core/io/atomic_file.hpp"
#include "core/resources.hpp"
#include "editor/app.hpp"
#include "editor/frame_look.hpp"
#include "editor/gl.hpp"
#include "editor/scene_resolution.hpp"

namespace cd::editor {
namespace fs = std::filesystem;

namespace {

App* app_of(GLFWwindow* w) { return static_cast<App*>(glfwGetWindowUserPointer(w)); }

void key_callback(GLFWwindow* w, int key, int scancode, int action, int mods) {
  App* a = app_of(w);
  // Dear ImGui 1.86 has no input queue: a press and a release in the same
  // poll would never be seen as down. Such releases wait for the next frame.
  if (a && action == GLFW_RELEASE && a->pressed_this_frame(key)) {
    a->defer_release(key, scancode, mods);
    return;
  }
  ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
  if (a) a->on_key(key, action, mods);
}
void drop_callback(GLFWwindow* w, int count, const char** paths) {
  if (App* a = app_of(w)) a->on_drop(count, paths);
}
void refresh_callback(GLFWwindow* w) {
  if (App* a = app_of(w)) a->on_refresh();
}
void glfw_error(int code, const char* text) { std::cerr << "GLFW error " << code << ": " << text << "\n"; }


}  // namespace

// The UI thread's heap grows in 64 MiB steps, never shrinks, and serves
// blocks up to 64 MiB itself, so a frame (the renderer's per-frame buffers,
// the state snapshot) rarely calls brk or mmap. Either takes the process's
// memory-map lock for writing, and a bind thread, which runs at idle priority,
// can hold that lock for reading across the tens of milliseconds it waits
// for a core: a frame that asks for it then waits as long.
static void keep_the_ui_heap() {
#ifdef M_TOP_PAD
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
#endif
}

int run(const LaunchOptions& options) {
  keep_the_ui_heap();
  App app(options);
  return app.run();
}

void App::on_key(int key, int action, int mods) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT) {
    keys_.push_back({key, mods});
    pressed_keys_.push_back(key);
  }
}

bool App::pressed_this_frame(int key) const {
  return std::find(pressed_keys_.begin(), pressed_keys_.end(), key) != pressed_keys_.end();
}

void App::defer_release(int key, int scancode, int mods) { deferred_releases_.push_back({key, scancode, mods}); }

void App::on_drop(int count, const char** paths) {
  for (int i = 0; i < count; ++i) drops_.emplace_back(paths[i]);
}

bool App::init_window(std::string& err) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    err = "cannot open a window: GLFW could not initialise (is there a display? set DISPLAY or run under xvfb-run).";
    return false;
  }
  task_done_hook().store(&glfwPostEmptyEvent);  // a finished bind or load wakes the sleeping loop
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  // the window is single-sampled: the scene is drawn offscreen (with MSAA
  // on a GPU) and blitted, so an unchanged scene costs only a copy
  glfwWindowHint(GLFW_SAMPLES, 0);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  const bool shot = !options_.screenshot_path.empty();
  int w = shot ? 1280 : config_.window_width, h = shot ? 800 : config_.window_height;
  // A remembered or default size larger than the screen would hide the
  // status bar: keep the window inside the primary monitor's work area.
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor(); monitor && !shot) {
    int mx = 0, my = 0, mw = 0, mh = 0;
    glfwGetMonitorWorkarea(monitor, &mx, &my, &mw, &mh);
    if (mw > 0 && mh > 0) {
      w = std::min(w, mw);
      h = std::min(h, mh);
    }
  }
  if (shot) glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  window_ = glfwCreateWindow(w, h, "cagedeform", nullptr, nullptr);
  if (!window_) {
    err = "cannot create an OpenGL 3.3 core window; the driver does not offer one.";
    task_done_hook().store(nullptr);
    glfwTerminate();
    return false;
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  glfwSetWindowUserPointer(window_, this);
  return true;
}

void App::init_imgui() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  const bool shot = !options_.screenshot_path.empty();
  const std::string dir = config_dir();
  if (shot || dir.empty()) {
    io.IniFilename = nullptr;  // a screenshot has the default layout
  } else {
    ini_path_ = dir + "/imgui.ini";
    io.IniFilename = ini_path_.c_str();
  }
  float xs = 1, ys = 1;
  glfwGetWindowContentScale(window_, &xs, &ys);
  ui_.ui_scale = std::clamp(std::max(xs, ys), 1.0f, 4.0f);
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 4.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.WindowBorderSize = 0.0f;
  style.FramePadding = ImVec2(6, 4);
  style.ItemSpacing = ImVec2(8, 6);
  // opaque windows and popups: a window behind a dialog must not show through it
  style.Colors[ImGuiCol_WindowBg] = ImVec4(0.11f, 0.115f, 0.125f, 1.0f);
  style.Colors[ImGuiCol_PopupBg].w = 1.0f;
  style.Colors[ImGuiCol_MenuBarBg] = ImVec4(0.09f, 0.095f, 0.10f, 1.0f);
  style.Colors[ImGuiCol_Header] = ImVec4(0.26f, 0.42f, 0.62f, 0.55f);
  style.ScaleAllSizes(ui_.ui_scale);
  const char* fonts[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                         "/usr/share/fonts/truetype/noto/NotoSans-Regular.ttf"};
  bool loaded = false;
  for (const char* f : fonts) {
    std::error_code ec;
    if (fs::exists(f, ec) && io.Fonts->AddFontFromFileTTF(f, 15.0f * ui_.ui_scale)) {
      loaded = true;
      break;
    }
  }
  if (!loaded) {
    ImFontConfig cfg;
    cfg.SizePixels = 13.0f * ui_.ui_scale;
    io.Fonts->AddFontDefault(&cfg);
  }
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  glfwSetKeyCallback(window_, key_callback);
  glfwSetDropCallback(window_, drop_callback);
  glfwSetWindowRefreshCallback(window_, refresh_callback);
}

int App::run() {
  config_ = load_config();
  if (!options_.method.empty()) {
    bool found = false;
    for (const auto& m : modes())
      if (options_.method == m.method || (options_.method == "vector_field" && m.mode == Mode::VectorField)) {
        doc_.set_mode(m.mode);
        found = true;
      }
    if (!found) {
      std::cerr << "error: unknown method '" << options_.method << "'; use ffd, mvc, harmonic, green, qmvc, qgc, wachspress, biharmonic, biharmonic_exact or vfield.\n";
      return 2;
    }
  }
  if (options_.grid > 0) doc_.set_grid(options_.grid);
  // the scene: the given files, else the bundled default scene. Mesh and
  // cage files start loading on a worker now, beside the window's and the
  // GL context's creation; a session opens once the window is there.
  std::string mesh = options_.mesh_path, cage = options_.cage_path;
  if (mesh.empty()) {
    mesh = asset_path("default_mesh.obj");
    if (cage.empty()) cage = asset_path("default_cage.obj");
    if (mesh.empty())
      error("the default scene is missing: there is no default_mesh.obj in " + describe_tried(find_asset_dir()) +
            "; reinstall cagedeform, or open a mesh with File > Open mesh.");
  }
  const bool session = !mesh.empty() && fs::path(mesh).extension() == ".json";
  is_default_scene_ = options_.mesh_path.empty();
  if (!mesh.empty() && !session) act("Open", [&] { open_files(mesh, cage); });
  is_default_scene_ = false;
  std::string err;
  if (!init_window(err)) {
    std::cerr << "error: " << err << "\n";
    return 1;
  }
  init_imgui();
  const ResourceSearch shaders = find_shader_dir();
  shader_dir_ = shaders.found.string();
  renderer_ = std::make_unique<Renderer>();
  if (!renderer_->init(shader_dir_, err)) {
    if (shaders.found.empty())
      err = "cagedeform's shaders are missing: there is no mesh.vert in " + describe_tried(shaders) +
            "; reinstall cagedeform, or set CAGEDEFORM_SHADER_DIR to its shaders folder.";
    std::cerr << "error: " << err << "\n";
    error(err);
    if (!options_.screenshot_path.empty()) exit_code_ = 1;
  }
  if (!options_.frame_log_path.empty()) {
    frame_log_ = std::fopen(options_.frame_log_path.c_str(), "w");
    if (!frame_log_) std::cerr << "warning: cannot write the frame log " << options_.frame_log_path << ".\n";
    else std::fprintf(frame_log_, "# frame interval_ms work_ms bind_running load_running cancelled_binds_still_running wait_ms "
                         "ui_ms deform_ms upload_ms scene_ms imgui_ms swap_ms scene_div last_bind_s presented binds_done\n");
  }

  if (session) act("Open", [&] { open_session(mesh, false); });
  if (!options_.screenshot_path.empty()) frames_after_ready_ = 0;

  last_frame_start_ = glfwGetTime();
  while (!quit_) {
    if (glfwWindowShouldClose(window_)) {
      quit_ = true;
      break;
    }
    try {
      frame();
    } catch (const std::exception& e) {
      error(std::string("unexpected error: ") + e.what());
    }
  }
  workflow_quit();  // unsaved changes go to the recovery copy
  cancel_bind();
  loader_.cancel();
  if (options_.screenshot_path.empty()) {
    int w = 0, h = 0;
    glfwGetWindowSize(window_, &w, &h);
    if (w > 0 && h > 0) {
      config_.window_width = w;
      config_.window_height = h;
    }
    save_config(config_);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  renderer_.reset();  // GL objects go before the context
  glfwDestroyWindow(window_);
  task_done_hook().store(nullptr);
  glfwTerminate();
  return exit_code_;
}

void App::frame() {
  // Redraw only on change: while the user drags, plays or has just given
  // input, frames run back to back (at most ~60 a second); while a task runs
  // and nothing else moves, four a second refresh its progress bar; otherwise
  // the loop sleeps in glfwWaitEvents until an event or the next deadline
  // (a message that expires, the autosave check).
  const double now0 = glfwGetTime();
  const bool tasks = bind_.running() || loader_.running() || layer_task_.running() || auto_cage_task_.running() ||
                     sequence_task_.running() || ls_.running() || lv_.binder.running() || lv_.checker.running();
  // After input ImGui needs a few frames to settle (hover, popups): 0.3 s of
  // them, or 20 ms (the input's frame and one more) while a task runs, whose
  // worker gets the cores only between frames: on llvmpipe each frame of a
  // 26k-vertex mesh takes both cores for 10-25 ms.
  const double settle = tasks ? 0.02 : 0.3;
  const bool animating = ui_.drag != UiState::Drag::None || modal_.active() || wf_.playing || now0 - last_activity_ < settle ||
                         !options_.screenshot_path.empty() || !pending_capture_.empty() || redraw_frames_ > 0;
  if (redraw_frames_ > 0) --redraw_frames_;
  // releases held back last frame go to ImGui now, before new events
  std::vector<DeferredRelease> releases = std::move(deferred_releases_);
  deferred_releases_.clear();
  pressed_keys_.clear();
  for (const auto& r : releases) {
    ImGui_ImplGlfw_KeyCallback(window_, r.key, r.scancode, GLFW_RELEASE, r.mods);
  }
  double wait_ms = 0.0;
  if (animating || !releases.empty()) {
    glfwPollEvents();
  } else {
    double timeout = tasks ? 0.25 : 1e9;  // progress 4 times a second: each redraw takes the bind's cores
    for (const auto& t : ui_.toasts) timeout = std::min(timeout, std::max(0.0, t.until - now0) + 0.01);
    timeout = std::min(timeout, std::max(0.0, autosave_due_in()) + 0.01);  // the recovery copy falls due
    if (timeout < 1e9) glfwWaitEventsTimeout(timeout);
    else glfwWaitEvents();
    wait_ms = (glfwGetTime() - now0) * 1000.0;
  }
  const double t_start = glfwGetTime();
  const double interval = (t_start - last_frame_start_) * 1000.0;
  last_frame_start_ = t_start;

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
  ImGuiIO& io = ImGui::GetIO();
  bool any_down = false;
  for (bool d : io.MouseDown) any_down |= d;
  if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0 || io.MouseWheel != 0 || any_down || !keys_.empty() ||
      !drops_.empty())
    last_activity_ = t_start;

  // dropped files: two at once are mesh + cage; one is a mesh, or asks
  if (!drops_.empty()) {
    std::vector<std::string> d = std::move(drops_);
    drops_.clear();
    if (d.size() >= 2) act("Open", [&] { open_files(d[0], d[1]); });
    else open_any(d[0]);
  }

  poll_tasks();
  workflow_frame();
  const double t_ui = glfwGetTime();
  draw_ui();
  handle_shortcuts();
  handle_viewport_input();
  const double t_deform = glfwGetTime();
  const std::uint64_t deforms_before = deform_.count();
  update_deformation();
  const double t_after_deform = glfwGetTime();

  // gizmo and box selection go under the panels
  if (has_editable_control() && active().num_selected() > 0 && ui_.drag != UiState::Drag::Box) {
    const glm::dvec3 c = ui_.drag == UiState::Drag::Gizmo ? ui_.gizmo_centre : pivot();
    gizmo_.draw(ImGui::GetBackgroundDrawList(), camera_, ui_.viewport, c, ui_.hovered);
  }
  draw_cursor();
  if (doc_.mode == Mode::VectorField) vf_draw_handles();
  if (ui_.drag == UiState::Drag::Box) {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const ImVec2 a(float(ui_.drag_start.x), float(ui_.drag_start.y)), b = io.MousePos;
    dl->AddRectFilled(a, b, IM_COL32(120, 170, 255, 40));
    dl->AddRect(a, b, IM_COL32(150, 190, 255, 220), 0, 0, 1.0f);
  }

  ImGui::Render();
  if (!options_.state_path.empty()) {
    drawn_windows_ = drawn_windows();
    note_state_changes();
  }
  const std::uint64_t uploads_before = upload_count_;
  const bool stale_before = state_stale_;
  const double t_upload = glfwGetTime();
  upload();
  const double t_scene = glfwGetTime();
  // A frame that would show exactly what is on the screen (the same scene
  // and the same panels) is neither drawn nor swapped: on llvmpipe each
  // costs both cores for several milliseconds, and ImGui's settling frames
  // and a task's progress frames often change nothing.
  const ScenePlan plan = plan_scene();
  const std::uint64_t look = frame_look(ImGui::GetDrawData());
  const bool scene_changed = !(plan.key == last_scene_key_);
  const bool present = frames_after_ready_ >= 0 || !pending_capture_.empty() || scene_changed ||
                       look != presented_look_ || (renderer_->software() && !ui_.half_res_warmed);
  if (present) {
    int fbw = 0, fbh = 0;
    glfwGetFramebufferSize(window_, &fbw, &fbh);
    glViewport(0, 0, fbw, fbh);
    glClearColor(0.10f, 0.105f, 0.115f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    render_scene(plan);
  }
  const double t_imgui = glfwGetTime();
  if (present) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  const double t_rest = glfwGetTime();

  // screenshot mode: once the scene is loaded and bound, a few frames for the
  // layout to settle, then save and quit
  if (frames_after_ready_ >= 0) {
    const bool ready = !loader_.running() && !bind_.running() && !pending_session_ && !pending_vf_entry_ &&
                       !lv_.binder.running() && !lv_.checker.running() && !lc_.binder.running() &&
                       !ov_.task.running() &&
                       (doc_.mesh || ui_.error_pending);
    if (ready && ++frames_after_ready_ >= 4) {
      if (!doc_.mesh) exit_code_ = 1;
      capture_png(window_, options_.screenshot_path);
      quit_ = true;
    }
  }
  if (!pending_capture_.empty()) {
    const std::string p = pending_capture_;
    pending_capture_.clear();
    act("Screenshot", [&] {
      capture_png(window_, p);
      notify("Saved " + p);
    });
  }
  // the test hook's snapshot (the deformed mesh in JSON: milliseconds on a
  // big mesh) at most ten times a second while a drag runs
  const bool dragging = ui_.drag != UiState::Drag::None;
  if (!options_.state_path.empty() && state_stale_ && (!dragging || glfwGetTime() - last_state_write_ > 0.1)) {
    state_stale_ = false;
    last_state_write_ = glfwGetTime();
    write_state_file();
  }
  const double t_swap = glfwGetTime();
  if (present) {
    glfwSwapBuffers(window_);
    presented_look_ = look;
  }
  bind_.launch();  // a bind asked for in this frame starts now that the frame is drawn
  // where this frame's time went (the status bar): the panels and input, the
  // deformation (product and normals), the GPU upload, the scene's draw
  // calls, ImGui's, and the swap (where llvmpipe rasterises)
  FrameTimes ft;
  {
    const double t_end = glfwGetTime();
    ft.ui_ms = ((t_deform - t_ui) + (t_upload - t_after_deform)) * 1000.0;
    ft.upload_ms = (t_scene - t_upload) * 1000.0;
    ft.scene_ms = (t_imgui - t_scene) * 1000.0;
    ft.imgui_ms = (t_rest - t_imgui) * 1000.0;
    ft.swap_ms = (t_end - t_swap) * 1000.0;
    ft.deform_ms = (t_after_deform - t_deform) * 1000.0;
    ft.scene_div = plan.divisor;
  }
  // something changed without input (a result landed, a message came): one
  // more frame, so ImGui's layout settles before the loop sleeps
  if (upload_count_ != uploads_before || stale_before || std::exchange(changed_, false))
    redraw_frames_ = std::max(redraw_frames_, 1);
  const double work = (glfwGetTime() - t_start) * 1000.0;
  // the status bar's figures come from frames that did more than refresh the
  // panels, so that refreshing them changes nothing and the next such frame
  // need not be drawn
  if (deform_.count() != deforms_before || upload_count_ != uploads_before || scene_changed) {
    ui_.times = ft;
    ui_.work_ms = 0.9 * ui_.work_ms + 0.1 * work;
  }
  if (frame_log_) {
    const FrameTimes& t = ft;
    std::fprintf(frame_log_, "%ld %.3f %.3f %d %d %d %.3f %.2f %.2f %.2f %.2f %.2f %.2f %d %.4f %d %d\n", frame_index_,
                 interval, work, bind_.running() ? 1 : 0, loader_.running() ? 1 : 0, bind_.retiring(), wait_ms,
                 t.ui_ms, t.deform_ms, t.upload_ms, t.scene_ms, t.imgui_ms, t.swap_ms, t.scene_div, bind_.seconds(),
                 present ? 1 : 0, bind_.completed());
    std::fflush(frame_log_);
  }
  ++frame_index_;
  // at most ~60 frames a second when the driver does not wait for vsync
  const double spent = glfwGetTime() - t_start;
  if (animating && spent < 1.0 / 60.0 && options_.screenshot_path.empty())
    std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / 60.0 - spent));
}

App::ScenePlan App::plan_scene() {
  ScenePlan p;
  const Viewport& vp = ui_.viewport;
  int ww = 1, wh = 1, fbw = 1, fbh = 1;
  glfwGetWindowSize(window_, &ww, &wh);
  glfwGetFramebufferSize(window_, &fbw, &fbh);
  const float sx = float(fbw) / std::max(ww, 1), sy = float(fbh) / std::max(wh, 1);
  p.x = int(vp.x * sx);
  p.y = int(fbh - (vp.y + vp.h) * sy);
  p.w = int(vp.w * sx);
  p.h = int(vp.h * sy);
  // GPU positions are relative to the render origin O: the matrices are
  // view * translate(O), formed in double and rounded once
  p.VP = glm::mat4(camera_.view_projection(vp) * scene_.origin.shift());
  p.V = glm::mat4(camera_.view() * scene_.origin.shift());
  DrawSettings& s = p.settings;
  s.show_mesh = ui_.show_mesh && doc_.mesh != nullptr && !ls_shown();  // the level set replaces it
  s.flat = ui_.flat;
  s.wireframe = ui_.wireframe;
  s.use_colors = ui_.weight_view && binding_usable();
  s.show_control = ui_.show_control && has_editable_control();
  s.show_control_faces = ui_.show_control_faces && doc_.mode != Mode::Ffd;
  s.point_size = 9.0f * ui_.ui_scale * sx;
  // On a software rasteriser a view or edit drag may draw the scene at half
  // resolution (scene_resolution.hpp); full resolution once it stops.
  const bool navigating = ui_.drag == UiState::Drag::Orbit || ui_.drag == UiState::Drag::Pan ||
                          ui_.drag == UiState::Drag::Dolly || ImGui::GetIO().MouseWheel != 0;
  const bool editing = ui_.drag == UiState::Drag::Gizmo || modal_.active();
  const int div = scene_divisor(renderer_->software(), navigating, bind_.running(), editing, full_scene_ms_,
                                ui_.edit_div);
  p.divisor = div;
  p.rw = std::max(1, p.w / div);
  p.rh = std::max(1, p.h / div);
  s.point_size /= float(div);
  // the scene is drawn again only when something it shows changed
  SceneKey& key = p.key;
  std::copy(&p.VP[0][0], &p.VP[0][0] + 16, key.vp.begin());
  key.rect = {p.rw, p.rh};
  key.flags = (s.show_mesh ? 1 : 0) | (s.flat ? 2 : 0) | (s.wireframe ? 4 : 0) | (s.use_colors ? 8 : 0) |
              (s.show_control ? 16 : 0) | (s.show_control_faces ? 32 : 0);
  key.uploads = upload_count_;
  return p;
}

void App::render_scene(const ScenePlan& p) {
  const DrawSettings& s = p.settings;
  if (renderer_->software() && !ui_.half_res_warmed) {
    // Draw and stretch one half-resolution frame with the first scene, so
    // llvmpipe compiles that path now (about 60 ms) rather than in the first
    // frame of an orbit during a bind; the full frame below overwrites it.
    ui_.half_res_warmed = true;
    renderer_->draw(p.VP, p.V, p.w, p.h, std::max(1, p.w / 2), std::max(1, p.h / 2), s);
    renderer_->present(p.x, p.y, p.w, p.h);
    last_scene_key_ = SceneKey{};
  }
  const double t0 = glfwGetTime();
  const bool redraw = !(p.key == last_scene_key_);
  if (redraw) {
    renderer_->draw(p.VP, p.V, p.w, p.h, p.rw, p.rh, s);
    last_scene_key_ = p.key;
  }
  renderer_->present(p.x, p.y, p.w, p.h);  // llvmpipe rasterises here, when it reads the scene back
  if (redraw && p.divisor == 1) full_scene_ms_ = (glfwGetTime() - t0) * 1000.0;
}

}  // namespace cd::editor
