// Vector-field mode (von Funck et al. 2006, core/methods/vector_field.hpp):
// place the tool on the surface with a click (ray-mesh hit), drag to move it;
// the mesh flows along a divergence-free field every frame while dragging.
// Each drag is recorded as a VfStroke; the strokes apply, in order, on top of
// the deformation by the control of the mode the user came from (the session's
// replay: deform(posed), then the strokes), so a saved session and the
// command line reproduce what the editor shows and exports.
// Two translucent spheres show the rigid inner region and the support; their
// radii change by dragging their outlines, with Shift+wheel (outer) and
// Alt+wheel (inner), or in the panel. The panel reads out the volume drift.
#include <imgui.h>

#include <Eigen/Geometry>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "editor/app.hpp"
#include "editor/vf_panel.hpp"

namespace cd::editor {

namespace {
Eigen::Vector3d to_eigen(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
glm::dvec3 to_glm(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

void App::vf_enter() {
  if (!doc_.mesh) return;
  if (scene_.vf_positions.rows() != doc_.mesh->num_vertices()) {
    const double diag = bounding_box(doc_.mesh->V).diagonal();
    vf_.tool.r_inner = 0.06 * diag;
    vf_.tool.r_outer = 0.16 * diag;
    vf_.placed = false;
  }
  vf_update_base();
  overlay_dirty_ = true;
}

MatrixX3d App::vf_replay(const std::vector<VfStroke>& strokes) const {
  MatrixX3d P = scene_.vf_base;
  apply_strokes(P, strokes);
  return P;
}

void App::vf_set_strokes(std::vector<VfStroke> strokes, const MatrixX3d* positions) {
  doc_.set_strokes(std::move(strokes));
  const int nv = doc_.mesh ? doc_.mesh->num_vertices() : 0;
  if (positions) {
    scene_.vf_positions = *positions;
  } else if (scene_.vf_base.rows() == nv && nv > 0) {
    scene_.vf_positions = vf_replay(doc_.vf_strokes);
  } else {  // no base yet: vf_update_base computes both when mode 5 is entered
    scene_.vf_positions = MatrixX3d();
    scene_.vf_base_key = {};
  }
  if (nv > 0 && scene_.vf_positions.rows() == nv) scene_.vf_volume = mesh_volume(scene_.vf_positions, doc_.mesh->F);
  ++scene_.vf_positions_serial;
  changed_ = true;
}

// The base is what the session's replay starts from: the under control's
// posed points through its binding (in double, as the session replay
// computes it), else the rest mesh. Recomputed (and the strokes replayed on it) only
// when the binding, the control or its pose changed since.
void App::vf_update_base() {
  if (!doc_.mesh) return;
  const ControlState& c = active();
  Scene::VfBaseKey key;
  key.mesh = doc_.mesh.get();
  const bool bound = binding_fits(c, active_which());
  // with local cages: the stack's deformation, as the session replays it
  const bool stacked = bound && stack_usable();
  if (bound) {
    key.binding = stacked ? static_cast<const void*>(lc_.binding.get()) : bind_.binding().get();
    key.version = c.version;
    key.posed = c.posed;
    if (stacked)
      for (const LocalCage& l : doc_.locals) {
        key.posed.conservativeResize(key.posed.rows() + l.state.size(), 3);
        key.posed.bottomRows(l.state.size()) = l.state.posed;
      }
  }
  if (key == scene_.vf_base_key && scene_.vf_base.rows() == doc_.mesh->num_vertices()) return;
  const double t0 = glfwGetTime();
  if (!(bound && (stacked ? deform_mesh(scene_.vf_base) : deform_bound(c, scene_.vf_base)))) {
    scene_.vf_base = doc_.mesh->V;
    if (c.valid() && c.posed != c.rest->points)
      notify("The control is posed but not bound, so the vector-field tool works on the undeformed mesh; "
             "bind it first (Ctrl+B in its mode) to edit on top of the pose.",
             true);
  }
  scene_.vf_base_key = std::move(key);
  ++scene_.vf_base_serial;
  scene_.vf_volume0 = mesh_volume(scene_.vf_base, doc_.mesh->F);
  vf_set_strokes(std::move(doc_.vf_strokes), nullptr);
  if (!doc_.vf_strokes.empty())
    notify("Applied " + std::to_string(doc_.vf_strokes.size()) + " vector-field stroke" +
           (doc_.vf_strokes.size() == 1 ? "" : "s") + " on top of the current deformation (" +
           std::to_string(int(std::lround((glfwGetTime() - t0) * 1000))) + " ms).");
}

bool App::pick_mesh(glm::dvec2 m, glm::dvec3& hit) const {
  if (!doc_.mesh) return false;
  const Ray r = camera_.ray(m.x, m.y, ui_.viewport);
  // the drawn positions are relative to the render origin: so is the ray
  const Eigen::Vector3d o = to_eigen(r.origin) - scene_.origin.o.transpose(), d = to_eigen(r.dir);
  const auto& F = doc_.mesh->F;
  const auto& P = mesh_view_.deformed();
  double best = std::numeric_limits<double>::infinity();
  for (int f = 0; f < F.rows(); ++f) {  // Moller-Trumbore
    const Eigen::Vector3d a = P.row(F(f, 0)).cast<double>(), b = P.row(F(f, 1)).cast<double>(),
                          c = P.row(F(f, 2)).cast<double>();
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-14) continue;
    const double inv = 1.0 / det;
    const Eigen::Vector3d t = o - a;
    const double u = t.dot(p) * inv;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = t.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0 || u + v > 1) continue;
    const double s = e2.dot(q) * inv;
    if (s > 0 && s < best) best = s;
  }
  if (!std::isfinite(best)) return false;
  hit = r.origin + best * r.dir;
  return true;
}

bool App::vf_handle_input() {
  ImGuiIO& io = ImGui::GetIO();
  const Viewport& vp = ui_.viewport;
  const glm::dvec2 m(io.MousePos.x, io.MousePos.y);
  VfTool& tool = vf_.tool;
  const glm::dvec3 c = to_glm(tool.center);
  glm::dvec3 cs(0.0);
  const bool on_screen = vf_.placed && camera_.project(c, vp, cs);
  const double px = camera_.pixel_size_at(c, vp);

  // a stroke or a radius drag in progress
  if (vf_.stroking) {
    if (!io.MouseDown[0]) {
      vf_.stroking = false;
      if (!vf_.stroke.steps.empty() && !vf_.level_set) {
        auto before = std::make_shared<const std::vector<VfStroke>>(doc_.vf_strokes);
        doc_.add_stroke(std::move(vf_.stroke));
        auto after = std::make_shared<const std::vector<VfStroke>>(doc_.vf_strokes);
        push_history({Which::Mesh, scene_.vf_base_serial, std::move(vf_.before), scene_.vf_positions,
                      "Vector-field stroke", std::move(before), std::move(after), nullptr, nullptr});
      }
      vf_.stroke = VfStroke{};
      vf_.before = MatrixX3d();
      changed_ = true;
      return true;
    }
    VfStep step;
    if (tool.kind == VfToolKind::Translate) {
      const Ray r = camera_.ray(m.x, m.y, vp);
      const glm::dvec3 n = camera_.forward();
      const double den = glm::dot(r.dir, n);
      if (std::abs(den) > 1e-9) {
        const glm::dvec3 p = r.origin + glm::dot(c - r.origin, n) / den * r.dir;
        step = VfStep::translate(to_eigen(p - c));
      }
    } else {
      // (the axis, towards the viewer, was set when the stroke began)
      const glm::dvec2 a = vf_.last_mouse - glm::dvec2(cs), b = m - glm::dvec2(cs);
      if (glm::length(a) > 3 && glm::length(b) > 3) {
        const double dphi = std::remainder(std::atan2(b.y, b.x) - std::atan2(a.y, a.x), 2 * M_PI);
        step = VfStep::rotate(-dphi);
      }
    }
    vf_.last_mouse = m;
    if ((step.move.squaredNorm() > 0 || step.angle != 0) && vf_.level_set) {
      act("Vector field", [&] {  // the tool moves now, the level set when the worker takes the steps
        validate_vf_step(step);
        const VfTool before = tool;
        tool = vf_tool_at(tool, step, 1.0);
        ls_.push_step(before, step);
        ++vf_.steps;
        overlay_dirty_ = true;
      });
    } else if (step.move.squaredNorm() > 0 || step.angle != 0) {
      act("Vector field", [&] {
        const double t0 = glfwGetTime();
        const VfStepResult res = apply_stroke_step(scene_.vf_positions, tool, step);
        vf_.stroke.steps.push_back(step);
        vf_.last_step_ms = (glfwGetTime() - t0) * 1000.0;
        ++vf_.steps;
        if (res.moved > 0) {
          scene_.vf_volume = mesh_volume(scene_.vf_positions, doc_.mesh->F);
          ++scene_.vf_positions_serial;
        }
        overlay_dirty_ = true;
      });
    }
    return true;
  }
  if (vf_.handle != VfUi::Handle::None) {
    if (!io.MouseDown[0]) {
      vf_.handle = VfUi::Handle::None;
      return true;
    }
    const double r = glm::length(m - glm::dvec2(cs)) * px;
    if (vf_.handle == VfUi::Handle::Inner) tool.r_inner = std::clamp(r, 0.0, tool.r_outer * 0.95);
    else tool.r_outer = std::max(r, tool.r_inner * 1.05 + 1e-9);
    overlay_dirty_ = true;
    return true;
  }
  if (io.WantCaptureMouse || !vp.contains(io.MousePos.x, io.MousePos.y)) return false;

  // hover: the outlines of the two spheres are handles
  vf_.hovered = VfUi::Handle::None;
  if (on_screen) {
    const double d = glm::length(m - glm::dvec2(cs));
    if (std::abs(d - tool.r_outer / px) < 6) vf_.hovered = VfUi::Handle::Outer;
    else if (std::abs(d - tool.r_inner / px) < 6) vf_.hovered = VfUi::Handle::Inner;
  }
  if (io.MouseWheel != 0 && (io.KeyShift || io.KeyAlt) && vf_.placed) {
    const double f = std::pow(1.1, io.MouseWheel);
    if (io.KeyShift) tool.r_outer = std::max(tool.r_outer * f, tool.r_inner * 1.05 + 1e-9);
    else tool.r_inner = std::min(tool.r_inner * f, tool.r_outer * 0.95);
    overlay_dirty_ = true;
    io.MouseWheel = 0;  // not a zoom
    return true;
  }
  if (ImGui::IsMouseClicked(0) && !io.KeyAlt) {
    if (vf_.hovered != VfUi::Handle::None) {
      vf_.handle = vf_.hovered;
      return true;
    }
    glm::dvec3 hit;
    const bool inside = on_screen && glm::length(m - glm::dvec2(cs)) < tool.r_inner / px;
    if (!inside) {
      if (!pick_mesh(m, hit)) return false;
      tool.center = to_eigen(hit);
      tool.pivot = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      vf_.placed = true;
      overlay_dirty_ = true;
      camera_.project(hit, vp, cs);
    }
    act("Vector field", [&] {
      if (tool.kind != VfToolKind::Translate) tool.axis = to_eigen(-camera_.forward());
      validate_vf_tool(tool);
      vf_update_base();  // normally a no-op: the control cannot change in this mode
      vf_.stroking = true;
      vf_.stroke = VfStroke{tool, {}};
      vf_.before = scene_.vf_positions;
      vf_.last_mouse = m;
      scene_.stroke_volume0 = scene_.vf_volume;
    });
    return true;
  }
  return false;
}

void App::vf_update_overlay() {
  if (!overlay_dirty_) return;
  overlay_dirty_ = false;
  ++upload_count_;
  std::vector<float> xyz, rgba;
  if (doc_.mode == Mode::VectorField && vf_.placed) {
    const int nu = 32, nv = 16;
    auto sphere = [&](double radius, const float col[4]) {
      auto p = [&](int i, int j) -> Eigen::Vector3d {
        const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
        return vf_.tool.center + radius * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      };
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
          const Eigen::Vector3d q[6] = {p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j), p(i + 1, j + 1), p(i, j + 1)};
          for (const auto& v : q) {
            scene_.origin.push(xyz, v.x(), v.y(), v.z());
            rgba.insert(rgba.end(), col, col + 4);
          }
        }
    };
    const float inner[4] = {1.0f, 0.62f, 0.15f, 0.20f}, outer[4] = {0.35f, 0.65f, 1.0f, 0.08f};
    sphere(vf_.tool.r_outer, outer);
    sphere(vf_.tool.r_inner, inner);
  }
  renderer_->set_overlay_triangles(xyz, rgba);
}

void App::vf_draw_handles() {
  if (!vf_.placed) return;
  const Viewport& vp = ui_.viewport;
  const glm::dvec3 c = to_glm(vf_.tool.center);
  glm::dvec3 cs;
  if (!camera_.project(c, vp, cs)) return;
  const double px = camera_.pixel_size_at(c, vp);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 p(float(cs.x), float(cs.y));
  const bool ho = vf_.hovered == VfUi::Handle::Outer || vf_.handle == VfUi::Handle::Outer;
  const bool hi = vf_.hovered == VfUi::Handle::Inner || vf_.handle == VfUi::Handle::Inner;
  dl->AddCircle(p, float(vf_.tool.r_outer / px), ho ? IM_COL32(255, 214, 64, 255) : IM_COL32(120, 180, 255, 220), 96,
                ho ? 3.0f : 1.5f);
  dl->AddCircle(p, float(vf_.tool.r_inner / px), hi ? IM_COL32(255, 214, 64, 255) : IM_COL32(255, 160, 60, 230), 64,
                hi ? 3.0f : 1.5f);
  dl->AddCircleFilled(p, 3.0f, IM_COL32(255, 255, 255, 230));
}

void App::vf_draw_panel() {
  VfFacts f;
  f.mesh_diagonal = doc_.mesh ? bounding_box(doc_.mesh->V).diagonal() : 1.0;
  f.volume0 = scene_.vf_volume0;
  f.volume = scene_.vf_volume;
  f.stroke_volume0 = scene_.stroke_volume0;
  f.step_ms = vf_.last_step_ms;
  f.steps = vf_.steps;
  if (scene_.vf_base_key.binding) f.under = mode_info(vf_under_).label;
  f.level_set = vf_.level_set;
  f.ls_running = ls_.running();
  if (f.ls_running) {
    f.ls_fraction = ls_.fraction();
    f.ls_stage = ls_.stage();
  }
  if (const auto& view = ls_.view()) {
    f.ls_shown = true;
    f.ls_voxels = static_cast<long long>(view->grid.active_voxels());
    f.ls_triangles = static_cast<long long>(view->F.rows());
    f.ls_volume = view->volume;
    f.ls_volume0 = view->volume0;
    f.ls_steps = view->steps;
    f.ls_cfl_steps = view->cfl_steps;
    f.ls_seconds = ls_.last_seconds();
    f.ls_waiting = ls_.waiting_steps();
  }
  VfActions a;
  a.tool_resized = [this] { overlay_dirty_ = true; };
  a.remove_strokes = [this] {
    if (!doc_.mesh) return;
    push_history({Which::Mesh, scene_.vf_base_serial, scene_.vf_positions, scene_.vf_base, "Remove strokes",
                  std::make_shared<const std::vector<VfStroke>>(doc_.vf_strokes),
                  std::make_shared<const std::vector<VfStroke>>(), nullptr, nullptr});
    vf_set_strokes({}, &scene_.vf_base);
  };
  a.set_level_set = [this](bool on) { ls_set_enabled(on); };
  a.export_surface = [this] {
    const std::shared_ptr<const LevelSetView> view = ls_.view();
    if (!doc_.mesh || !view) return;
    const std::string path = (doc_.mesh->path.empty() ? std::string("levelset") : doc_.mesh->path) + ".levelset.obj";
    act("Export surface", [&] {
      write_obj(path, make_mesh(view->V, view->F), view->V);
      notify("Wrote the level-set surface to " + path + ".");
    });
  };
  draw_vf_section(doc_, ui_, vf_.tool, vf_.ls_voxels_per_diagonal, f, a);
}

}  // namespace cd::editor
