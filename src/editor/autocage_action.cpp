// "Make cage": an automatic enclosing cage (core/autocage.hpp) built on a
// worker thread with a progress bar and Cancel, then used as the cage (as
// "Box cage" does) and bound.
#include <imgui.h>

#include <cstdint>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "editor/app.hpp"

namespace cd::editor {

void App::make_auto_cage_action() {
  if (!doc_.mesh) throw InvalidInput("open a mesh first; the automatic cage is built around it.");
  AutoCageOptions opt;
  opt.target_vertices = std::max(8, wf_.auto_cage_vertices);
  auto mesh = doc_.mesh;
  auto_cage_task_.start([mesh, opt](Progress& p) { return make_auto_cage(*mesh, opt, p); },
                        reinterpret_cast<std::uintptr_t>(mesh.get()));
}

void App::poll_auto_cage() {
  auto r = auto_cage_task_.poll();
  if (!r) return;
  if (!r->value) {
    error(r->error);
    return;
  }
  if (!doc_.mesh || reinterpret_cast<std::uintptr_t>(doc_.mesh.get()) != r->tag) return;  // another mesh now
  act("Make cage", [&] {
    const AutoCage& a = *r->value;
    set_cage(std::make_shared<Control>(make_cage(make_mesh(a.V, a.F))),
             "automatic cage (" + std::to_string(a.V.rows()) + " vertices)");
    if (doc_.mode == Mode::Ffd || doc_.mode == Mode::VectorField) set_mode(Mode::Mvc);  // binds
    else if (ui_.auto_bind) request_bind();
    char text[160];
    std::snprintf(text, sizeof text, "Automatic cage: %d vertices, %.2fx the mesh volume, %.1f s.", int(a.V.rows()),
                  a.mesh_volume > 0 ? a.cage_volume / a.mesh_volume : 0.0, r->seconds);
    notify(text);
  });
}

}  // namespace cd::editor
