// The frame loop (Dear ImGui's GLFW + OpenGL3 example: poll, new frame, UI,
// update, render scene, render UI, swap), window setup, viewport input,
// shortcuts, screenshots and the test hooks.
#include "editor/editor.hpp"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <stb_image_write.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "core/resources.hpp"
#include "editor/app.hpp"
#include "editor/gl.hpp"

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
void glfw_error(int code, const char* text) { std::cerr << "GLFW error " << code << ": " << text << "\n"; }


}  // namespace

int run(const LaunchOptions& options) {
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
  style.Colors[ImGuiCol_WindowBg] = ImVec4(0.11f, 0.115f, 0.125f, 0.97f);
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
}

int App::run() {
  config_ = load_config();
  if (!options_.method.empty()) {
    bool found = false;
    for (const auto& m : modes())
      if (options_.method == m.method || (options_.method == "vector_field" && m.mode == Mode::VectorField)) {
        ui_.mode = m.mode;
        found = true;
      }
    if (!found) {
      std::cerr << "error: unknown method '" << options_.method << "'; use ffd, mvc, harmonic, green, wachspress or vfield.\n";
      return 2;
    }
  }
  if (options_.grid > 0) ui_.grid = options_.grid;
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
    else std::fprintf(frame_log_, "# frame interval_ms work_ms bind_running load_running cancelled_binds_still_running\n");
  }

  // the scene: the given files, else the bundled default scene
  std::string mesh = options_.mesh_path, cage = options_.cage_path;
  if (mesh.empty()) {
    mesh = asset_path("default_mesh.obj");
    if (cage.empty()) cage = asset_path("default_cage.obj");
    if (mesh.empty())
      error("the default scene is missing: there is no default_mesh.obj in " + describe_tried(find_asset_dir()) +
            "; reinstall cagedeform, or open a mesh with File > Open mesh.");
  }
  is_default_scene_ = options_.mesh_path.empty();
  if (!mesh.empty() && fs::path(mesh).extension() == ".json") act("Open", [&] { open_session(mesh, false); });
  else if (!mesh.empty()) act("Open", [&] { open_files(mesh, cage); });
  is_default_scene_ = false;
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
  glfwTerminate();
  return exit_code_;
}

void App::frame() {
  const bool busy = binder_.running() || loader_.running() || layer_task_.running() || ls_task_.running() || ui_.drag != UiState::Drag::None ||
                    glfwGetTime() - last_activity_ < 1.0 || !options_.screenshot_path.empty() ||
                    !ui_.toasts.empty();
  // releases held back last frame go to ImGui now, before new events
  std::vector<DeferredRelease> releases = std::move(deferred_releases_);
  deferred_releases_.clear();
  pressed_keys_.clear();
  for (const auto& r : releases) {
    ImGui_ImplGlfw_KeyCallback(window_, r.key, r.scancode, GLFW_RELEASE, r.mods);
  }
  if (busy || !releases.empty()) glfwPollEvents();
  else glfwWaitEventsTimeout(0.25);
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
    else if (!scene_.mesh) act("Open", [&] { open_files(d[0], ""); });
    else ui_.dropped_path = d[0];
  }

  poll_tasks();
  workflow_frame();
  draw_ui();
  handle_shortcuts();
  handle_viewport_input();
  update_deformation();

  // gizmo and box selection go under the panels
  if (has_editable_control() && active().num_selected() > 0 && ui_.drag != UiState::Drag::Box) {
    const glm::dvec3 c = ui_.drag == UiState::Drag::Gizmo ? ui_.gizmo_centre : selection_centre();
    gizmo_.draw(ImGui::GetBackgroundDrawList(), camera_, ui_.viewport, c, ui_.hovered);
  }
  if (ui_.mode == Mode::VectorField) vf_draw_handles();
  if (ui_.drag == UiState::Drag::Box) {
    ImDrawList* dl = ImGui::GetBackgroundDrawList();
    const ImVec2 a(float(ui_.drag_start.x), float(ui_.drag_start.y)), b = io.MousePos;
    dl->AddRectFilled(a, b, IM_COL32(120, 170, 255, 40));
    dl->AddRect(a, b, IM_COL32(150, 190, 255, 220), 0, 0, 1.0f);
  }

  ImGui::Render();
  upload();
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(window_, &fbw, &fbh);
  glViewport(0, 0, fbw, fbh);
  glClearColor(0.10f, 0.105f, 0.115f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  render_scene();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  // screenshot mode: once the scene is loaded and bound, a few frames for the
  // layout to settle, then save and quit
  if (frames_after_ready_ >= 0) {
    const bool ready = !loader_.running() && !binder_.running() && !pending_session_ && !pending_vf_entry_ &&
                       (scene_.mesh || ui_.error_pending);
    if (ready && ++frames_after_ready_ >= 4) {
      if (!scene_.mesh) exit_code_ = 1;
      capture(options_.screenshot_path);
      quit_ = true;
    }
  }
  if (!pending_capture_.empty()) {
    const std::string p = pending_capture_;
    pending_capture_.clear();
    act("Screenshot", [&] {
      capture(p);
      notify("Saved " + p);
    });
  }
  if (browser_.visible() != ui_.browser_was_visible) {
    ui_.browser_was_visible = browser_.visible();
    state_dirty_ = true;
  }
  if (!options_.state_path.empty() && state_dirty_) {
    state_dirty_ = false;
    write_state_file();
  }
  glfwSwapBuffers(window_);
  const double work = (glfwGetTime() - t_start) * 1000.0;
  ui_.work_ms = 0.9 * ui_.work_ms + 0.1 * work;
  ui_.frame_ms = interval;
  ui_.fps = 0.9 * ui_.fps + 0.1 * (interval > 0 ? 1000.0 / interval : 0.0);
  if (frame_log_) {
    std::fprintf(frame_log_, "%ld %.3f %.3f %d %d %d\n", frame_index_, interval, work, binder_.running() ? 1 : 0,
                 loader_.running() ? 1 : 0, binder_.retiring());
    std::fflush(frame_log_);
  }
  ++frame_index_;
  // at most ~60 frames a second when the driver does not wait for vsync
  const double spent = glfwGetTime() - t_start;
  if (busy && spent < 1.0 / 60.0 && options_.screenshot_path.empty())
    std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / 60.0 - spent));
}

void App::render_scene() {
  const Viewport& vp = ui_.viewport;
  int ww = 1, wh = 1, fbw = 1, fbh = 1;
  glfwGetWindowSize(window_, &ww, &wh);
  glfwGetFramebufferSize(window_, &fbw, &fbh);
  const float sx = float(fbw) / std::max(ww, 1), sy = float(fbh) / std::max(wh, 1);
  const int x = int(vp.x * sx), y = int(fbh - (vp.y + vp.h) * sy), w = int(vp.w * sx), h = int(vp.h * sy);
  const glm::mat4 VP(camera_.view_projection(vp));
  const glm::mat4 V(camera_.view());
  DrawSettings s;
  s.show_mesh = ui_.show_mesh && scene_.mesh != nullptr && !ls_shown();  // the level set replaces it
  s.flat = ui_.flat;
  s.wireframe = ui_.wireframe;
  s.use_colors = ui_.weight_view && binding_usable();
  s.show_control = ui_.show_control && has_editable_control();
  s.show_control_faces = ui_.show_control_faces && ui_.mode != Mode::Ffd;
  s.point_size = 9.0f * ui_.ui_scale * sx;
  // On a software rasteriser, while the view is being dragged, the scene is
  // drawn at half resolution and stretched; full resolution once it stops.
  const bool navigating = ui_.drag == UiState::Drag::Orbit || ui_.drag == UiState::Drag::Pan ||
                          ui_.drag == UiState::Drag::Dolly || ImGui::GetIO().MouseWheel != 0;
  const int div = (renderer_->software() && navigating && binder_.running()) ? 2 : 1;
  const int rw = std::max(1, w / div), rh = std::max(1, h / div);
  s.point_size /= float(div);
  // redraw the scene only when something it shows changed
  SceneKey key;
  std::copy(&VP[0][0], &VP[0][0] + 16, key.vp.begin());
  key.rect = {rw, rh};
  key.flags = (s.show_mesh ? 1 : 0) | (s.flat ? 2 : 0) | (s.wireframe ? 4 : 0) | (s.use_colors ? 8 : 0) |
              (s.show_control ? 16 : 0) | (s.show_control_faces ? 32 : 0);
  key.uploads = upload_count_;
  if (renderer_->software() && !ui_.half_res_warmed && s.show_mesh) {
    // Draw and stretch one half-resolution frame with the first scene, so
    // llvmpipe compiles that path now (about 60 ms) rather than in the first
    // frame of an orbit during a bind; the full frame below overwrites it.
    ui_.half_res_warmed = true;
    renderer_->draw(VP, V, w, h, std::max(1, w / 2), std::max(1, h / 2), s);
    renderer_->present(x, y, w, h);
    last_scene_key_ = SceneKey{};
  }
  if (!(key == last_scene_key_)) {
    renderer_->draw(VP, V, w, h, rw, rh, s);
    last_scene_key_ = key;
  }
  renderer_->present(x, y, w, h);
}

void App::capture(const std::string& path) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k)
        rgb[(static_cast<size_t>(y) * w + x) * 3 + k] = px[(static_cast<size_t>(h - 1 - y) * w + x) * 4 + k];
  // encode to memory, then write atomically
  std::vector<unsigned char> png;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(ctx);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
      },
      &png, w, h, 3, rgb.data(), w * 3);
  if (png.empty()) throw IOError("cannot encode the screenshot " + path + ".");
  write_file_atomically(
      path, [&](std::ostream& os) { os.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())); },
      true);
}

void App::write_state_file() {
  nlohmann::json j;
  int wx = 0, wy = 0, ww = 0, wh = 0;
  glfwGetWindowPos(window_, &wx, &wy);
  glfwGetWindowSize(window_, &ww, &wh);
  j["window_pos"] = {wx, wy};
  j["window_size"] = {ww, wh};
  const Viewport& vp = ui_.viewport;
  j["viewport"] = {vp.x, vp.y, vp.w, vp.h};
  const glm::dmat4 M = camera_.view_projection(vp);
  std::vector<double> m(glm::value_ptr(M), glm::value_ptr(M) + 16);
  j["view_projection"] = m;  // column-major
  j["mode"] = mode_info(ui_.mode).method;
  j["bound"] = binding_usable();
  j["binding_method"] = scene_.binding ? scene_.binding->method : "";
  j["bind_running"] = binder_.running();
  j["loading"] = loader_.running();
  j["undo_steps"] = undo_.size();
  j["redo_steps"] = redo_.size();
  j["error"] = ui_.error_pending ? ui_.error_message : "";
  j["gizmo_mode"] = int(gizmo_.mode);
  j["browser_open"] = browser_.visible();
  if (has_editable_control()) {
    const auto& c = active();
    std::vector<double> pts(c.posed.data(), c.posed.data() + c.posed.size());
    std::vector<double> rest(c.rest->points.data(), c.rest->points.data() + c.rest->points.size());
    std::vector<double> scr;
    for (int i = 0; i < c.size(); ++i) {
      glm::dvec3 s(0.0);
      camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s);
      scr.insert(scr.end(), {s.x, s.y, s.z});
    }
    std::vector<int> sel;
    for (int i = 0; i < c.size(); ++i)
      if (c.selected[i]) sel.push_back(i);
    j["control"] = {{"points", pts}, {"rest", rest}, {"screen", scr}, {"selected", sel}};
    if (!sel.empty()) {
      const glm::dvec3 cc = selection_centre();
      glm::dvec3 s(0.0);
      camera_.project(cc, vp, s);
      nlohmann::json g;
      g["centre"] = {s.x, s.y};
      for (int a = 0; a < 3; ++a) {
        const glm::dvec2 t = gizmo_.axis_tip(camera_, vp, cc, a);
        g["tips"].push_back({t.x, t.y});
      }
      j["gizmo"] = g;
    }
  }
  j["shader_dir"] = shader_dir_;
  if (scene_.mesh) {
    j["mesh_path"] = scene_.mesh->path;
    std::vector<float> d(scene_.deformed.data(), scene_.deformed.data() + scene_.deformed.size());
    j["deformed"] = d;
  }
  workflow_state(j);
  const std::string text = j.dump();
  try {
    write_file_atomically(options_.state_path, [&](std::ostream& os) { os << text; });
  } catch (const std::exception&) {
  }
}

// ------------------------------------------------------------------ input

void App::handle_shortcuts() {
  std::vector<KeyEvent> keys = std::move(keys_);
  keys_.clear();
  ImGuiIO& io = ImGui::GetIO();
  if (browser_.visible()) return;
  for (const KeyEvent& k : keys) {
    if (workflow_shortcut(k)) continue;  // sessions, timeline, soft selection
    const bool ctrl = k.mods & GLFW_MOD_CONTROL, shift = k.mods & GLFW_MOD_SHIFT, alt = k.mods & GLFW_MOD_ALT;
    // application shortcuts work unless a text field has the keyboard
    if (ctrl) {
      if (io.WantTextInput) continue;
      switch (k.key) {
        case GLFW_KEY_Z: shift ? redo() : undo(); break;
        case GLFW_KEY_Y: redo(); break;
        case GLFW_KEY_E: open_browser(shift ? FilePurpose::ExportWeights : FilePurpose::ExportObj); break;
        // Ctrl+S and Ctrl+O (sessions) are taken by workflow_shortcut above.
        case GLFW_KEY_O: open_browser(FilePurpose::OpenCage); break;
        case GLFW_KEY_B: request_bind(); break;
        case GLFW_KEY_Q: quit_ = true; break;
        default: break;
      }
      continue;
    }
    if (io.WantCaptureKeyboard) continue;
    switch (k.key) {
      case GLFW_KEY_W: gizmo_.mode = GizmoMode::Translate; state_dirty_ = true; break;
      case GLFW_KEY_E: gizmo_.mode = GizmoMode::Rotate; state_dirty_ = true; break;
      case GLFW_KEY_R: gizmo_.mode = GizmoMode::Scale; state_dirty_ = true; break;
      case GLFW_KEY_F: frame_selection(false); break;
      case GLFW_KEY_HOME: frame_selection(true); break;
      case GLFW_KEY_A: select_all(!alt); break;
      case GLFW_KEY_Z: ui_.wireframe = !ui_.wireframe; break;
      case GLFW_KEY_V: ui_.weight_view = !ui_.weight_view; mesh_colors_dirty_ = true; break;
      case GLFW_KEY_F12: open_browser(FilePurpose::Screenshot); break;
      case GLFW_KEY_ESCAPE:
        if (ui_.drag == UiState::Drag::Gizmo) {
          active().posed = ui_.drag_before;
          control_positions_dirty_ = deform_dirty_ = true;
          gizmo_.end_drag();
          ui_.drag = UiState::Drag::None;
        } else if (binder_.running()) {
          cancel_bind();
        }
        break;
      case GLFW_KEY_1: case GLFW_KEY_2: case GLFW_KEY_3: case GLFW_KEY_4: case GLFW_KEY_5:
      case GLFW_KEY_6:
        set_mode(modes()[k.key - GLFW_KEY_1].mode);
        break;
      default: break;
    }
  }
}

void App::handle_viewport_input() {
  ImGuiIO& io = ImGui::GetIO();
  const Viewport& vp = ui_.viewport;
  const glm::dvec2 m(io.MousePos.x, io.MousePos.y);
  const bool in_vp = vp.contains(io.MousePos.x, io.MousePos.y);
  const bool editable = has_editable_control();
  auto& c = active();
  const bool gizmo_on = editable && c.num_selected() > 0;
  if (ui_.mode == Mode::VectorField && ui_.drag == UiState::Drag::None && vf_handle_input()) return;

  // continue a drag that started in the viewport, wherever the mouse is now
  if (ui_.drag != UiState::Drag::None) {
    const glm::dvec2 d = m - ui_.last_mouse;
    ui_.last_mouse = m;
    switch (ui_.drag) {
      case UiState::Drag::Orbit: camera_.orbit(d.x, d.y); state_dirty_ = true; break;
      case UiState::Drag::Pan: camera_.pan(d.x, d.y, vp); state_dirty_ = true; break;
      case UiState::Drag::Dolly: camera_.dolly((d.x - d.y) * 0.02); state_dirty_ = true; break;
      case UiState::Drag::Gizmo: {
        const GizmoTransform T = gizmo_.drag(camera_, vp, m, io.KeyCtrl);
        apply_transform(ui_.drag_before, T, ui_.gizmo_centre);
        break;
      }
      case UiState::Drag::Click:
        if (glm::length(m - ui_.drag_start) > 4.0) ui_.drag = UiState::Drag::Box;
        break;
      default: break;
    }
    if (ui_.mode == Mode::VectorField && ui_.drag == UiState::Drag::Box) ui_.drag = UiState::Drag::Click;
    const bool released = (ui_.drag == UiState::Drag::Gizmo || ui_.drag == UiState::Drag::Box ||
                           ui_.drag == UiState::Drag::Click)
                              ? !io.MouseDown[0]
                              : (!io.MouseDown[0] && !io.MouseDown[1] && !io.MouseDown[2]);
    if (released) {
      if (ui_.drag == UiState::Drag::Gizmo) {
        gizmo_.end_drag();
        const char* names[] = {"Move", "Rotate", "Scale"};
        push_edit(ui_.drag_before, names[int(gizmo_.mode)]);
        deform_dirty_ = true;  // once more without the drag: the strokes go back on top
      } else if (ui_.drag == UiState::Drag::Click || ui_.drag == UiState::Drag::Box) {
        // pick: nearest point within 10 px (closest to the eye on ties); box: all inside
        const bool shift = ui_.click_modifiers & 1, ctrl = ui_.click_modifiers & 2;
        if (editable) {
          std::vector<int> hits;
          if (ui_.drag == UiState::Drag::Click) {
            int best = -1;
            double best_d = 10.0 * ui_.ui_scale, best_z = 2.0;
            for (int i = 0; i < c.size(); ++i) {
              glm::dvec3 s;
              if (!camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s)) continue;
              const double dd = glm::length(glm::dvec2(s) - m);
              if (dd < best_d - 1.0 || (dd < best_d + 1.0 && s.z < best_z)) {
                best = i;
                best_d = std::min(dd, best_d);
                best_z = s.z;
              }
            }
            if (best >= 0) hits.push_back(best);
          } else {
            const glm::dvec2 lo = glm::min(ui_.drag_start, m), hi = glm::max(ui_.drag_start, m);
            for (int i = 0; i < c.size(); ++i) {
              glm::dvec3 s;
              if (!camera_.project(glm::dvec3(c.posed(i, 0), c.posed(i, 1), c.posed(i, 2)), vp, s)) continue;
              if (s.x >= lo.x && s.x <= hi.x && s.y >= lo.y && s.y <= hi.y && s.z > -1 && s.z < 1) hits.push_back(i);
            }
          }
          if (!shift && !ctrl) std::fill(c.selected.begin(), c.selected.end(), 0);
          for (int i : hits) c.selected[i] = ctrl ? !c.selected[i] : 1;
          selection_changed();
        }
      }
      ui_.drag = UiState::Drag::None;
    }
    return;
  }

  if (io.WantCaptureMouse || !in_vp) {
    ui_.hovered = GizmoPart::None;
    return;
  }
  ui_.hovered = gizmo_on ? gizmo_.hit(camera_, vp, selection_centre(), m) : GizmoPart::None;
  if (io.MouseWheel != 0) {
    camera_.dolly(io.MouseWheel);
    state_dirty_ = true;
  }
  auto start = [&](UiState::Drag d) {
    ui_.drag = d;
    ui_.drag_start = ui_.last_mouse = m;
  };
  if (ImGui::IsMouseClicked(0)) {
    if (io.KeyAlt) {
      start(UiState::Drag::Orbit);
    } else if (ui_.hovered != GizmoPart::None) {
      start(UiState::Drag::Gizmo);
      ui_.gizmo_centre = selection_centre();
      ui_.drag_before = c.posed;
      gizmo_.begin_drag(ui_.hovered, camera_, vp, ui_.gizmo_centre, m);
    } else {
      start(UiState::Drag::Click);
      ui_.click_modifiers = (io.KeyShift ? 1 : 0) | (io.KeyCtrl ? 2 : 0);
    }
  } else if (ImGui::IsMouseClicked(2)) {
    start(io.KeyAlt ? UiState::Drag::Pan
                    : io.KeyShift ? UiState::Drag::Pan : io.KeyCtrl ? UiState::Drag::Dolly : UiState::Drag::Orbit);
  } else if (ImGui::IsMouseClicked(1) && io.KeyAlt) {
    start(UiState::Drag::Dolly);
  }
}

}  // namespace cd::editor
