// The panels that are free functions (panels.hpp).
#include "editor/panels.hpp"

#include <imgui.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/deformer.hpp"
#include "editor/colormap.hpp"
#include "editor/ui_state.hpp"

namespace cd::editor {

void note_item_centre(UiState& ui, const char* name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ui.item_centres[name] = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
}

bool labelled_button(UiState& ui, const char* label, float width) {
  const bool pressed = ImGui::Button(label, ImVec2(width * ui.ui_scale, 0));
  note_item_centre(ui, label);
  return pressed;
}

void help_marker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

void draw_method_selector(const Document& doc, const UiState& ui, const Actions& act) {
  ImGui::TextDisabled("METHOD");
  for (const auto& m : modes()) {
    const bool available = m.mode == Mode::VectorField || find_deformer(m.method) != nullptr;
    ImGui::BeginDisabled(!available);
    if (ImGui::RadioButton(m.label, doc.mode == m.mode)) act.set_mode(m.mode);
    ImGui::EndDisabled();
    ImGui::SameLine(ImGui::GetContentRegionAvail().x - 10.0f * ui.ui_scale);
    ImGui::TextDisabled("%s", m.key);
    if (!available && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("not available in this build yet");
  }
  ImGui::Spacing();
}

void draw_method_panel(Document& doc, UiState& ui, const Actions& act) {
  if (doc.mode == Mode::Ffd) {
    ImGui::TextDisabled("LATTICE");
    int dims[3] = {doc.lattice_dims[0], doc.lattice_dims[1], doc.lattice_dims[2]};
    ImGui::SetNextItemWidth(-1);
    ImGui::SliderInt3("##dims", dims, 1, 12, "%d cells");
    if (ImGui::IsItemDeactivatedAfterEdit() || (!ImGui::IsItemActive() && (dims[0] != doc.lattice_dims[0] ||
                                                                           dims[1] != doc.lattice_dims[1] ||
                                                                           dims[2] != doc.lattice_dims[2]))) {
      doc.set_lattice_dims({dims[0], dims[1], dims[2]});
      act.remake_lattice();
    } else {
      doc.set_lattice_dims({dims[0], dims[1], dims[2]});
    }
    const char* bases[] = {"Bernstein (Sederberg-Parry)", "Cubic B-spline"};
    ImGui::SetNextItemWidth(-1);
    int basis = doc.basis;
    if (ImGui::Combo("##basis", &basis, bases, 2)) {
      doc.set_basis(basis);
      act.rebind();
    }
    ImGui::SetNextItemWidth(-70);
    float padding = doc.lattice_padding;
    if (ImGui::SliderFloat("padding", &padding, 0.0f, 0.3f, "%.2f")) doc.set_lattice_padding(padding);
    if (ImGui::IsItemDeactivatedAfterEdit()) act.remake_lattice();
  } else if (doc.mode == Mode::Harmonic) {
    ImGui::TextDisabled("HARMONIC");
    ImGui::SetNextItemWidth(-70);
    int grid = doc.grid;
    if (ImGui::SliderInt("grid", &grid, 16, 256, "%d cells")) doc.set_grid(grid);
    // asked of the slider itself, before the help marker becomes the last item
    if (ImGui::IsItemDeactivatedAfterEdit()) act.rebind();
    const ImVec2 g0 = ImGui::GetItemRectMin(), g1 = ImGui::GetItemRectMax();
    ui.grid_field[0] = 0.5f * (g0.x + g1.x);
    ui.grid_field[1] = 0.5f * (g0.y + g1.y);
    help_marker("Cells on the longest side of the cage's box. 64 is quick; 128 and more are smooth but slow.");
  } else if (doc.mode == Mode::Mvc || doc.mode == Mode::Green) {
    ImGui::TextDisabled(doc.mode == Mode::Mvc ? "MEAN VALUE COORDINATES" : "GREEN COORDINATES");
    ImGui::TextWrapped(doc.mode == Mode::Mvc ? "Closed-form weights; smooth, may be negative in concave parts."
                                             : "Vertex and face-normal weights; near-conformal, keeps details.");
  } else if (doc.mode == Mode::Qmvc) {
    ImGui::TextDisabled("QUAD MEAN VALUE COORDINATES");
    ImGui::TextWrapped("Bilinear on each quad as drawn: no diagonal is chosen for you.");
  } else if (doc.mode == Mode::Qgc) {
    ImGui::TextDisabled("QUAD GREEN COORDINATES");
    ImGui::TextWrapped("Green coordinates on each quad as drawn (bilinear, four normal weights per quad): "
                       "near-conformal, no diagonal chosen for you.");
  } else if (doc.mode == Mode::Wachspress) {
    ImGui::TextDisabled("WACHSPRESS COORDINATES");
    ImGui::TextWrapped("Rational, positive weights for convex cages (trilinear on a box); only the "
                       "cage's corners move the mesh.");
  } else if (doc.mode == Mode::Biharmonic || doc.mode == Mode::BiharmonicExact) {
    ImGui::TextDisabled("BIHARMONIC COORDINATES");
    ImGui::TextWrapped(doc.mode == Mode::Biharmonic
                           ? "Vertex and face-normal weights with smooth bends (closed form, 2024); rigid motions exact."
                           : "Biharmonic, with normals moved by the cage's affine fit: affine maps exact.");
  }
  if (doc.mode != Mode::VectorField && !doc.vf_strokes.empty()) {
    const int n = int(doc.vf_strokes.size());
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.8f, 0.4f, 1.0f));
    ImGui::TextWrapped("%d vector-field stroke%s on top of this deformation (hidden while you drag the gizmo "
                       "or play; edit %s in mode 5).",
                       n, n == 1 ? " applies" : "s apply", n == 1 ? "it" : "them");
    ImGui::PopStyleColor();
  }
}

void draw_shortcuts(UiState& ui) {
  if (!ui.show_help) return;
  const ImGuiViewport* mv = ImGui::GetMainViewport();
  const ImVec2 centre(mv->Size.x * 0.5f, mv->Size.y * 0.5f);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::Begin("Shortcuts", &ui.show_help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
  const char* rows[][2] = {
      {"Click / Shift / Ctrl-click", "select / add / toggle a point"},
      {"Drag on empty space", "box select (Shift adds, Ctrl toggles)"},
      {"A / Alt+A", "select all / none"},
      {"W / E / T", "move / rotate / scale gizmo (Ctrl snaps)"},
      {"G / R / S, then X/Y/Z, a number", "move / rotate / scale (Blender): axis lock, typed value; Enter, Esc"},
      {"Numpad 1 / 3 / 7 (Ctrl: opposite), 5", "front / right / top view (orthographic), perspective on/off"},
      {"MMB / Alt+LMB", "orbit"},
      {"Shift+MMB / Alt+MMB", "pan"},
      {"Wheel / Ctrl+MMB / Alt+RMB", "zoom"},
      {"F / Home", "frame selection / frame all"},
      {"Ctrl+Z, Ctrl+Shift+Z / Ctrl+Y", "undo, redo"},
      {"Ctrl+O / Ctrl+Shift+O", "open session or mesh / cage"},
      {"Ctrl+S / Ctrl+Shift+S", "save session / save session as"},
      {"Ctrl+E / Ctrl+Shift+E", "export OBJ, export weights"},
      {"K / Alt+K", "set / delete the key at this frame"},
      {"Space, Left / Right", "play / pause, step a frame (Shift: start / end)"},
      {"O", "soft selection on / off"},
      {"Ctrl+B, Esc", "bind, cancel the bind or the drag"},
      {"1-6", "FFD, MVC, harmonic, Green, vector field, quad MVC"},
      {"Z / V", "wireframe / weight view"},
      {"F12", "screenshot"},
      {"F1", "this window on / off"},
  };
  if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_RowBg)) {
    for (auto& r : rows) {
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r[0]);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r[1]);
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void draw_cage_buttons(const Document& doc, UiState& ui, WorkflowUi& wf, const CageProgress& making,
                       const CageActions& act) {
  if (doc.mode == Mode::Ffd || doc.mode == Mode::VectorField) return;
  if (labelled_button(ui, "Box cage")) act.box_cage();
  ImGui::SameLine();
  if (labelled_button(ui, "Open cage...")) act.browse_cage();
  ImGui::SameLine();
  ImGui::BeginDisabled(!doc.mesh || making.running);
  if (labelled_button(ui, "Make cage")) act.make_cage();
  ImGui::EndDisabled();
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("An automatic cage of at most %d vertices enclosing the mesh.", wf.auto_cage_vertices);
  ImGui::SetNextItemWidth(-110.0f * ui.ui_scale);
  ImGui::SliderInt("cage vertices", &wf.auto_cage_vertices, 8, 1000);
  if (making.running) {
    char label[128];
    std::snprintf(label, sizeof label, "%s %.0f%%  %.1fs", making.stage.empty() ? "cage" : making.stage.c_str(),
                  making.fraction * 100.0, making.elapsed);
    ImGui::ProgressBar(static_cast<float>(making.fraction), ImVec2(-80.0f * ui.ui_scale, 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel##cage", ImVec2(-1, 0))) act.cancel_make();
    note_item_centre(ui, "Cancel##cage");
  }
}

void draw_bind_section(const Document& doc, UiState& ui, const BindService& bind, const BindFacts& facts,
                       const std::function<void()>& bind_now, const std::function<void()>& cancel) {
  if (doc.mode != Mode::VectorField) {
    ImGui::TextDisabled("BIND");
    if (ImGui::Button("Bind", ImVec2(80.0f * ui.ui_scale, 0))) bind_now();
    ImGui::SameLine();
    ImGui::Checkbox("auto-bind", &ui.auto_bind);
    help_marker("Bind again whenever the method, its parameters or the cage change.");
    if (bind.running() && bind.elapsed() >= kBindProgressDelay) {
      // the stage on its own wrapped line: a centred bar label loses both ends
      const std::string st = bind.stage();
      ImGui::TextWrapped("%s", st.empty() ? bind.method().c_str() : st.c_str());
      char label[64];
      std::snprintf(label, sizeof label, "%.0f%%  %.1fs", bind.fraction() * 100.0, bind.elapsed());
      ImGui::ProgressBar(static_cast<float>(bind.fraction()), ImVec2(-80.0f * ui.ui_scale, 0), label);
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(-1, 0))) cancel();
      if (bind.binding()) ImGui::TextDisabled("the previous binding stays in use meanwhile");
    } else if (facts.usable) {
      const Binding& b = *bind.binding();
      ImGui::Text("Bound: %s, %.2f s", b.method.c_str(), bind.seconds());
      if (!b.outside_note.empty() || !b.quad_note.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.8f, 0.4f, 1));
        if (!b.outside_note.empty()) ImGui::TextWrapped("%s", b.outside_note.c_str());
        if (!b.quad_note.empty()) ImGui::TextWrapped("%s", b.quad_note.c_str());
        ImGui::PopStyleColor();
      }
    } else if (!bind.last_error().empty()) {
      ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "Bind failed");
    } else {
      ImGui::TextDisabled("not bound");
    }
  }
  if (facts.loading) {
    const float sweep = static_cast<float>(std::fmod(facts.now, 1.0));
    ImGui::ProgressBar(facts.load_fraction > 0.0 ? float(facts.load_fraction) : sweep, ImVec2(-1, 0),
                       (facts.load_label + "...").c_str());
  }
  ImGui::Spacing();
}

void draw_display_section(UiState& ui) {
  ImGui::TextDisabled("DISPLAY");
  if (ImGui::RadioButton("Smooth", !ui.flat)) ui.flat = false;
  ImGui::SameLine();
  if (ImGui::RadioButton("Flat", ui.flat)) ui.flat = true;
  ImGui::SameLine();
  ImGui::Checkbox("Wireframe", &ui.wireframe);
  ImGui::Checkbox("Weight view", &ui.weight_view);
  help_marker("Colours the mesh by the weight of the selected control points (summed): red positive, blue negative.");
  ImGui::SameLine();
  ImGui::Checkbox("Cage", &ui.show_control);
}

void draw_status_bar(const Document& doc, const UiState& ui, const StatusFacts& facts) {
  const ImGuiViewport* mv = ImGui::GetMainViewport();
  const float h = ImGui::GetFrameHeight() + 4.0f * ui.ui_scale;
  ImGui::SetNextWindowPos(ImVec2(0, mv->Size.y - h));
  ImGui::SetNextWindowSize(ImVec2(mv->Size.x, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8.0f * ui.ui_scale, 3.0f * ui.ui_scale));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (doc.mesh) {
    ImGui::Text("%s  %d vertices  %d triangles", doc.mesh_name.c_str(), doc.mesh->num_vertices(),
                doc.mesh->num_faces());
    ImGui::SameLine();
    if (facts.control_points >= 0)
      ImGui::Text("|  %s: %d points", doc.mode == Mode::Ffd ? "lattice" : "cage", facts.control_points);
    ImGui::SameLine();
    if (facts.outside > 0) {
      ImGui::TextColored(ImVec4(kMarkerColor.r, kMarkerColor.g, kMarkerColor.b, 1.0f), "|  %d outside the cage",
                         facts.outside);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Mesh vertices outside the rest %s, drawn as orange points (View menu). What the method\n"
                          "does with them is in the Bind section; fit the cage with Edit rest shape (Ctrl+R).",
                          doc.mode == Mode::Ffd ? "lattice" : "cage");
      ImGui::SameLine();
    }
    ImGui::Text("|  bind %.2f s  |  deform %.2f ms (normals %.2f)", facts.bind_seconds, ui.deform_ms,
                ui.normals_ms);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("The last deformation: the product W(C - C_rest) and the vertex normals.\n"
                        "The right end: where the last frame went (panels, deform, upload, scene, ImGui, swap).");
  } else {
    ImGui::TextDisabled("No mesh. File > Open mesh, or drop a file on the window.");
  }
  // where the last frame's time went: its largest part here, every part in
  // the tooltip (llvmpipe rasterises in the swap)
  const FrameTimes& t = ui.times;
  const std::pair<const char*, double> parts[] = {{"panels", t.ui_ms},   {"deform", t.deform_ms},
                                                  {"upload", t.upload_ms}, {"scene", t.scene_ms},
                                                  {"ImGui", t.imgui_ms},   {"swap", t.swap_ms}};
  const auto* top = &parts[0];
  for (const auto& p : parts)
    if (p.second > top->second) top = &p;
  char right[96];
  std::snprintf(right, sizeof right, "frame %.1f ms (%s %.1f)", ui.work_ms, top->first, top->second);
  ImGui::SameLine(mv->Size.x - ImGui::CalcTextSize(right).x - 12.0f * ui.ui_scale);
  ImGui::TextUnformatted(right);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The last frame, in ms: panels and input %.1f, deform %.1f, upload %.1f, scene draw %.1f,\n"
                      "ImGui draw %.1f, swap %.1f (the software rasteriser works there). Idle, the editor sleeps.",
                      t.ui_ms, t.deform_ms, t.upload_ms, t.scene_ms, t.imgui_ms, t.swap_ms);
  ImGui::End();
  ImGui::PopStyleVar();
}

}  // namespace cd::editor
