// The popups (src/editor/popups.hpp), the cage buttons (panels.hpp), the
// selection section (selection_panel.hpp) and the levels section
// (levels_panel.hpp) as free functions over the UI state, drawn by a Dear
// ImGui context with no window, no GL and no App: the mouse and keys are fed
// to ImGui's input the way the GLFW backend would. Checks what each popup
// opens on, that a choice runs its action exactly once and after the popup
// closed, that Escape dismisses without running any, that the rotate and
// scale fields apply R S with R = Rz Ry Rx, checked against rotations worked
// out by hand, and show what they apply, that each level row and button
// asks for its own level, and that the replace question and the recovery
// offer answer once, with their keys.
#include <imgui.h>
#include <imgui_internal.h>  // GetTopMostPopupModal

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/cage.hpp"
#include "editor/levels_panel.hpp"
#include "editor/panels.hpp"
#include "editor/popups.hpp"
#include "editor/selection_panel.hpp"
#include "headless_imgui.hpp"
#include "editor/vf_panel.hpp"
#include "editor/ui_state.hpp"

namespace {

using cd::editor::PopupActions;
using cd::editor::UiState;
using cd::editor_test::Headless;
using cd::editor_test::kEnter;
using cd::editor_test::kEscape;
using cd::editor_test::kPadEnter;

// draw() inside a fixed window where the side panel sits, 330 x 780 pixels.
std::function<void()> in_side_window(std::function<void()> draw) {
  return [draw = std::move(draw)] {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(330, 780));
    ImGui::Begin("##side");
    draw();
    ImGui::End();
  };
}

// Counts each action's calls, the paths given, and whether a modal was open
// when it ran.
struct Recorder {
  std::map<std::string, int> calls;
  std::vector<std::string> paths;
  bool ran_inside_a_modal = false;
  std::function<void()> count(const char* name) {
    return [this, name] {
      ++calls[name];
      ran_inside_a_modal |= ImGui::GetTopMostPopupModal() != nullptr;
    };
  }
  std::function<void(const std::string&)> count_path(const char* name) {
    return [this, name](const std::string& p) {
      ++calls[name];
      paths.push_back(p);
      ran_inside_a_modal |= ImGui::GetTopMostPopupModal() != nullptr;
    };
  }
  PopupActions actions() {
    return {count("lattice"), count("box"), count("make"), count("browse"),
            count_path("mesh"), count_path("cage"), count_path("pose")};
  }
  int total() const {
    int n = 0;
    for (const auto& [name, c] : calls) n += c;
    return n;
  }
};

TEST(Panels, NoCageOffersEveryWayAndEscapeTakesNone) {
  Headless im;
  UiState ui;
  Recorder rec;
  const PopupActions act = rec.actions();
  const auto draw = [&] { cd::editor::draw_popups(ui, false, act); };
  EXPECT_EQ(im.frame(draw), "");  // nothing asked
  ui.prompt_no_cage = true;
  EXPECT_EQ(im.frame(draw), "No cage");
  EXPECT_FALSE(ui.prompt_no_cage);  // asked once
  EXPECT_EQ(im.frame(draw), "No cage");
  for (const char* b : {"FFD lattice around the mesh", "Enclosing box cage (MVC)", "Make cage (automatic, then MVC)",
                        "Open a cage file...", "Close"})
    EXPECT_EQ(ui.item_centres.count(b), 1u) << b;
  EXPECT_EQ(im.key(kEscape, draw), "");
  EXPECT_EQ(rec.total(), 0);
  EXPECT_EQ(im.frame(draw), "");  // and it does not come back by itself
}

TEST(Panels, NoCageWaitsForTheErrorAndTheFileBrowser) {
  Headless im;
  UiState ui;
  Recorder rec;
  const PopupActions act = rec.actions();
  bool browser = true;
  const auto draw = [&] { cd::editor::draw_popups(ui, browser, act); };
  ui.prompt_no_cage = true;
  EXPECT_EQ(im.frame(draw), "");
  EXPECT_TRUE(ui.prompt_no_cage);  // still to ask
  browser = false;
  ui.error_pending = true;
  ui.error_message = "mesh.obj: line 3: a face refers to vertex 9 of 4.";
  EXPECT_EQ(im.frame(draw), "Error");
  EXPECT_TRUE(ui.prompt_no_cage);
  EXPECT_EQ(im.key(kEnter, draw), "No cage");  // OK by Enter, then the question
  EXPECT_FALSE(ui.error_pending);
  EXPECT_EQ(rec.total(), 0);
}

TEST(Panels, ANoCageChoiceRunsOnceAfterThePopupClosed) {
  for (const auto& [label, action] : std::vector<std::pair<std::string, std::string>>{
           {"FFD lattice around the mesh", "lattice"},
           {"Enclosing box cage (MVC)", "box"},
           {"Make cage (automatic, then MVC)", "make"},
           {"Open a cage file...", "browse"}}) {
    Headless im;
    UiState ui;
    Recorder rec;
    const PopupActions act = rec.actions();
    const auto draw = [&] { cd::editor::draw_popups(ui, false, act); };
    ui.prompt_no_cage = true;
    im.frame(draw);
    im.frame(draw);  // laid out: the auto-resized window is placed on its second frame
    ASSERT_EQ(ui.item_centres.count(label), 1u) << label;
    EXPECT_EQ(im.click(ui.item_centres[label], draw), "") << label;
    EXPECT_EQ(rec.calls[action], 1) << label;
    EXPECT_EQ(rec.total(), 1) << label;
    EXPECT_FALSE(rec.ran_inside_a_modal) << label;
  }
}

TEST(Panels, ADroppedFileOpensAsTheButtonSaysOrNotAtAllOnEscape) {
  Headless im;
  UiState ui;
  Recorder rec;
  const PopupActions act = rec.actions();
  const auto draw = [&] { cd::editor::draw_popups(ui, false, act); };
  ui.dropped_path = "/data/scans/arm posed.obj";
  EXPECT_EQ(im.frame(draw), "Open dropped file");
  EXPECT_EQ(im.key(kEscape, draw), "");
  EXPECT_TRUE(ui.dropped_path.empty());
  EXPECT_EQ(rec.total(), 0);

  for (const auto& [label, action] : std::vector<std::pair<std::string, std::string>>{
           {"Mesh", "mesh"}, {"Cage / lattice", "cage"}, {"Pose", "pose"}}) {
    ui.dropped_path = "/data/scans/arm posed.obj";
    im.frame(draw);
    im.frame(draw);
    ASSERT_EQ(ui.item_centres.count(label), 1u) << label;
    EXPECT_EQ(im.click(ui.item_centres[label], draw), "") << label;
    EXPECT_EQ(rec.calls[action], 1) << label;
    EXPECT_TRUE(ui.dropped_path.empty()) << label;
  }
  EXPECT_EQ(rec.total(), 3);
  EXPECT_EQ(rec.paths, std::vector<std::string>(3, "/data/scans/arm posed.obj"));
  EXPECT_FALSE(rec.ran_inside_a_modal);
}

TEST(Panels, TheErrorStaysUntilOkEnterOrEscape) {
  for (int way = 0; way < 4; ++way) {
    Headless im;
    UiState ui;
    Recorder rec;
    const PopupActions act = rec.actions();
    const auto draw = [&] { cd::editor::draw_popups(ui, false, act); };
    ui.error_pending = true;
    ui.error_message = "cage.obj: the cage is not closed (edge 3-7 has one face). Close it or use a lattice.";
    for (int i = 0; i < 5; ++i) EXPECT_EQ(im.frame(draw), "Error");
    EXPECT_TRUE(ui.error_pending);
    std::string after;
    if (way == 0) after = im.click(ui.item_centres["OK"], draw);
    if (way == 1) after = im.key(kEnter, draw);
    if (way == 2) after = im.key(kPadEnter, draw);
    if (way == 3) after = im.key(kEscape, draw);
    EXPECT_EQ(after, "") << way;
    EXPECT_FALSE(ui.error_pending) << way;
    EXPECT_EQ(rec.total(), 0);
  }
}

// linear * p, for the hand-made cases.
glm::dvec3 times(const cd::editor::GizmoTransform& T, glm::dvec3 p) { return T.linear * p; }

void expect_near(glm::dvec3 a, glm::dvec3 b, const char* what) {
  EXPECT_LT(glm::length(a - b), 1e-6) << what << ": (" << a.x << ", " << a.y << ", " << a.z << ") against (" << b.x
                                      << ", " << b.y << ", " << b.z << ")";
}

TEST(Panels, TheFieldsApplyRzRyRxAfterTheScale) {
  UiState ui;
  ui.rotate_deg[2] = 90.0f;
  ui.scale[0] = 2.0f;
  const cd::editor::GizmoTransform A = cd::editor::fields_transform(ui);
  expect_near(times(A, {1, 0, 0}), {0, 2, 0}, "x scaled by 2, then turned 90 degrees about z");
  expect_near(times(A, {0, 1, 0}), {-1, 0, 0}, "y turned about z");
  expect_near(A.translation, {0, 0, 0}, "no translation");
  ui.rotate_deg[0] = 90.0f;  // now Rz(90) Rx(90) diag(2, 1, 1)
  const cd::editor::GizmoTransform B = cd::editor::fields_transform(ui);
  expect_near(times(B, {0, 1, 0}), {0, 0, 1}, "y to z about x, then z stays");
  expect_near(times(B, {1, 0, 0}), {0, 2, 0}, "x stays about x, then to y about z");
  ui = UiState{};
  ui.rotate_deg[1] = 90.0f;
  expect_near(times(cd::editor::fields_transform(ui), {0, 0, 1}), {1, 0, 0}, "z to x about y");
}

TEST(Panels, TheFieldsShowTheTransformTheyApply) {
  int checked = 0;
  for (const float x : {-150.0f, -30.0f, 0.0f, 45.0f, 170.0f})
    for (const float y : {-80.0f, -10.0f, 0.0f, 60.0f})
      for (const float z : {-120.0f, 0.0f, 15.0f, 90.0f})
        for (const float s : {0.25f, 1.0f, 3.0f}) {
          UiState set;
          set.rotate_deg[0] = x, set.rotate_deg[1] = y, set.rotate_deg[2] = z;
          set.scale[0] = s, set.scale[1] = 1.5f, set.scale[2] = 1.0f / s;
          const cd::editor::GizmoTransform T = cd::editor::fields_transform(set);
          UiState shown;
          cd::editor::show_in_fields(shown, T);
          for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(shown.rotate_deg[k], set.rotate_deg[k], 1e-3) << x << " " << y << " " << z;
            EXPECT_NEAR(shown.scale[k], set.scale[k], 1e-5) << x << " " << y << " " << z;
          }
          const cd::editor::GizmoTransform again = cd::editor::fields_transform(shown);
          for (int c = 0; c < 3; ++c) expect_near(again.linear[c], T.linear[c], "the shown fields applied");
          ++checked;
        }
  EXPECT_EQ(checked, 5 * 4 * 4 * 3);
}

TEST(Panels, ApplyRotateScaleAsksOnceForTheFieldsTransform) {
  Headless im;
  UiState ui;
  cd::editor::ControlState c;
  c.rest = std::make_shared<cd::Control>(cd::make_box_cage(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1), 1));
  c.posed = c.rest->points;
  c.selected.assign(c.size(), 0);
  cd::editor::GizmoMode mode = cd::editor::GizmoMode::Translate;
  std::vector<cd::editor::GizmoTransform> asked;
  int moves = 0;
  cd::editor::SelectionActions act;
  act.move_centre = [&](const glm::dvec3&) { ++moves; };
  act.move_done = [&] { ++moves; };
  act.rotate_scale = [&](const cd::editor::GizmoTransform& T) { asked.push_back(T); };
  const auto draw = in_side_window([&] { cd::editor::draw_selection_section(c, ui, mode, {}, act); });
  im.frame(draw);
  EXPECT_EQ(ui.item_centres.count("Apply rotate + scale"), 0u);  // nothing selected: no fields
  c.selected[3] = 1;
  ui.rotate_deg[2] = 90.0f;
  ui.scale[0] = 2.0f;
  im.frame(draw);
  ASSERT_EQ(ui.item_centres.count("Apply rotate + scale"), 1u);
  im.click(ui.item_centres["Apply rotate + scale"], draw);
  ASSERT_EQ(asked.size(), 1u);
  expect_near(times(asked[0], {1, 0, 0}), {0, 2, 0}, "the fields' transform");
  EXPECT_EQ(moves, 0);
  EXPECT_EQ(mode, cd::editor::GizmoMode::Translate);
}

TEST(Panels, MakeCageWaitsForAMeshAndForTheCageBeingMade) {
  Headless im;
  UiState ui;
  cd::editor::WorkflowUi wf;
  cd::editor::Document doc;
  cd::editor::CageProgress making;
  std::map<std::string, int> calls;
  const cd::editor::CageActions act{[&] { ++calls["box"]; }, [&] { ++calls["browse"]; }, [&] { ++calls["make"]; },
                                    [&] { ++calls["cancel"]; }};
  const auto draw = in_side_window([&] { cd::editor::draw_cage_buttons(doc, ui, wf, making, act); });
  im.frame(draw);
  ASSERT_EQ(ui.item_centres.count("Make cage"), 1u);
  EXPECT_EQ(ui.centre("Make cage"), ui.item_centres["Make cage"]);  // the state file's "auto_cage.button"
  im.click(ui.item_centres["Make cage"], draw);
  EXPECT_EQ(calls["make"], 0);  // no mesh: disabled
  auto mesh = std::make_shared<cd::Mesh>();
  mesh->V = cd::MatrixX3d::Random(8, 3);
  doc.set_mesh(mesh, "m.obj");
  im.click(ui.item_centres["Make cage"], draw);
  EXPECT_EQ(calls["make"], 1);
  making = {true, 0.4, "voxelising", 1.5};
  im.frame(draw);
  ASSERT_EQ(ui.item_centres.count("Cancel##cage"), 1u);
  im.click(ui.item_centres["Make cage"], draw);
  EXPECT_EQ(calls["make"], 1);  // one is being made: disabled
  im.click(ui.item_centres["Cancel##cage"], draw);
  EXPECT_EQ(calls["cancel"], 1);
  im.click(ui.item_centres["Open cage..."], draw);
  EXPECT_EQ(calls["browse"], 1);
  EXPECT_EQ(calls["box"], 0);
  doc.set_mode(cd::editor::Mode::Ffd);  // the lattice mode has no cage buttons
  ui.item_centres.clear();
  im.frame(draw);
  EXPECT_TRUE(ui.item_centres.empty());
}

}  // namespace

// The levels section: each row and button asks for its own action once, the
// falloff slider and Remove appear only for the edited local cage, the rest
// toggle goes while the coarse cage is edited, and nothing is drawn in FFD.
TEST(Panels, LevelsSectionAsksForTheLevelItShows) {
  Headless im;
  UiState ui;
  cd::editor::Document doc;
  const auto box = [](double h) {
    return std::make_shared<cd::Control>(cd::make_box_cage(Eigen::Vector3d(-h, -h, -h), Eigen::Vector3d(h, h, h), 1));
  };
  doc.set_control(cd::editor::Which::Cage, box(1), {}, "fine.obj");
  Recorder rec;
  std::vector<int> asked;  // edit_local(i): i; remove_local(i): 100 + i
  cd::editor::LevelsActions act;
  act.add_coarse = rec.count("add_coarse");
  act.remove_coarse = rec.count("remove_coarse");
  act.edit_coarse = rec.count("edit_coarse");
  act.edit_fine = rec.count("edit_fine");
  act.edit_local = [&](int i) { asked.push_back(i); };
  act.remove_local = [&](int i) { asked.push_back(100 + i); };
  act.set_falloff = [&](int, double) { ++rec.calls["falloff"]; };
  act.add_local = rec.count("add_local");
  act.toggle_rest = rec.count("toggle_rest");
  act.apply_pose_as_rest = rec.count("apply_rest");
  cd::editor::LevelsFacts facts;
  const auto draw = in_side_window([&] { cd::editor::draw_levels_section(doc, ui, facts, act); });
  const auto click = [&](const std::string& name) {
    ui.item_centres.clear();
    im.frame(draw);
    if (ui.item_centres.count(name) == 0) return false;
    im.click(ui.item_centres[name], draw);
    return true;
  };
  const auto shown = [&](const std::string& name) {
    ui.item_centres.clear();
    im.frame(draw);
    return ui.item_centres.count(name) == 1;
  };
  using cd::editor::level_row_name;

  // one level, no local cage
  EXPECT_FALSE(shown(level_row_name(0)));
  EXPECT_FALSE(shown("Coarse"));
  const std::pair<const char*, const char*> buttons[] = {{"Add local cage...", "add_local"},
                                                         {"Add coarse cage...", "add_coarse"},
                                                         {"Edit rest shape", "toggle_rest"},
                                                         {"Apply pose as rest", "apply_rest"}};
  for (const auto& [button, action] : buttons) {
    ASSERT_TRUE(click(button)) << button;
    EXPECT_EQ(rec.calls[action], 1) << button;
  }
  EXPECT_EQ(rec.total(), 4);

  // two local cages: a row for the fine cage and one for each
  cd::SessionCage meta;
  meta.path = "hand.obj";
  doc.add_local(box(0.3), meta);
  doc.add_local(box(0.2), meta);
  for (int r = 0; r < 3; ++r) EXPECT_TRUE(shown(level_row_name(r))) << r;
  EXPECT_FALSE(shown(level_row_name(3)));
  EXPECT_FALSE(shown("Remove##local"));  // no local cage edited
  ASSERT_TRUE(click(level_row_name(2)));
  ASSERT_TRUE(click(level_row_name(0)));
  EXPECT_EQ(asked, std::vector<int>{1});
  EXPECT_EQ(rec.calls["edit_fine"], 1);
  facts.local_active = 1;
  ASSERT_TRUE(click("Remove##local"));
  EXPECT_EQ(asked, (std::vector<int>{1, 101}));
  facts.local_active = -1;

  // two levels: Coarse and Fine, Remove coarse cage; no rest toggle while the coarse cage is edited
  doc.set_control(cd::editor::Which::Parent, box(2), {}, "coarse.obj");
  EXPECT_FALSE(shown("Add coarse cage..."));
  ASSERT_TRUE(click("Coarse"));
  EXPECT_EQ(rec.calls["edit_coarse"], 1);
  facts.parent_editing = true;
  EXPECT_FALSE(shown("Edit rest shape"));
  EXPECT_FALSE(shown("Apply pose as rest"));
  ASSERT_TRUE(click("Fine"));
  ASSERT_TRUE(click("Remove coarse cage"));
  EXPECT_EQ(rec.calls["edit_fine"], 2);
  EXPECT_EQ(rec.calls["remove_coarse"], 1);
  EXPECT_EQ(rec.calls["falloff"], 0);
  EXPECT_FALSE(rec.ran_inside_a_modal);

  for (const cd::editor::Mode m : {cd::editor::Mode::Ffd, cd::editor::Mode::VectorField}) {
    doc.mode = m;
    ui.item_centres.clear();
    im.frame(draw);
    EXPECT_TRUE(ui.item_centres.empty());  // no levels in FFD or the vector field
  }
}

// The question before unsaved work is replaced: it waits for the error and
// the file browser, offers "Save and open" only with a session file, and
// each answer (Escape: Cancel) comes back once, with the popup closed.
TEST(Popups, ReplaceQuestionAnswersOnceAndOffersSaveOnlyWithAFile) {
  using cd::editor::ReplaceChoice;
  Headless im;
  UiState ui;
  cd::editor::ReplaceQuestion q;
  q.document = "this untitled document";
  q.next = "bunny.obj";
  std::vector<ReplaceChoice> answers;
  bool browser = true, waiting = true;  // waiting: the caller has something to install, as App does
  const auto draw = [&] {
    if (!waiting) return;
    const ReplaceChoice c = cd::editor::draw_replace_prompt(ui, browser, q);
    if (c != ReplaceChoice::None) answers.push_back(c);
    waiting = c == ReplaceChoice::None;
  };
  EXPECT_EQ(im.frame(draw), "");  // the file browser is on screen
  browser = false;
  ui.error_pending = true;
  EXPECT_EQ(im.frame(draw), "");  // the error comes first
  ui.error_pending = false;
  im.frame(draw);
  EXPECT_EQ(im.frame(draw), "Unsaved changes");
  EXPECT_EQ(ui.item_centres.count("Save and open"), 0u);  // no file to save to
  EXPECT_EQ(im.key(kEscape, draw), "");
  EXPECT_EQ(answers, std::vector<ReplaceChoice>{ReplaceChoice::Cancel});

  q.can_save = true;
  waiting = true;
  im.frame(draw);
  EXPECT_EQ(im.frame(draw), "Unsaved changes");
  ASSERT_EQ(ui.item_centres.count("Save and open"), 1u);
  EXPECT_EQ(im.click(ui.item_centres["Save and open"], draw), "");
  EXPECT_EQ(answers.back(), ReplaceChoice::SaveAndOpen);
  waiting = true;
  im.frame(draw);
  EXPECT_EQ(im.click(ui.item_centres["Discard and open"], draw), "");
  waiting = true;
  im.frame(draw);
  EXPECT_EQ(im.click(ui.item_centres["Cancel##replace"], draw), "");
  EXPECT_EQ(answers, (std::vector<ReplaceChoice>{ReplaceChoice::Cancel, ReplaceChoice::SaveAndOpen,
                                                  ReplaceChoice::DiscardAndOpen, ReplaceChoice::Cancel}));
}

// The offer to restore autosaved work: not over the error or the browser;
// Enter restores, Escape keeps the copy for later, Discard discards.
TEST(Popups, RecoveryOfferAnswersEnterRestoreEscapeLater) {
  using cd::editor::RecoveryChoice;
  Headless im;
  UiState ui;
  cd::RecoveryInfo r{"/tmp/x.recovery.json", "", "2026-12-12T07:30:05Z"};
  std::vector<RecoveryChoice> answers;
  bool browser = false;
  const auto draw = [&] {
    const RecoveryChoice c = cd::editor::draw_recovery_prompt(ui, browser, r);
    if (c != RecoveryChoice::None) answers.push_back(c);
  };
  ui.error_pending = true;
  EXPECT_EQ(im.frame(draw), "");
  ui.error_pending = false;
  browser = true;
  EXPECT_EQ(im.frame(draw), "");
  browser = false;
  im.frame(draw);
  EXPECT_EQ(im.frame(draw), "Restore unsaved work?");
  EXPECT_TRUE(answers.empty());
  EXPECT_EQ(im.key(kEnter, draw), "Restore unsaved work?");  // answered, then offered again (the caller keeps r)
  EXPECT_EQ(im.key(kEscape, draw), "Restore unsaved work?");
  ASSERT_EQ(ui.item_centres.count("Discard"), 1u);
  im.click(ui.item_centres["Discard"], draw);
  EXPECT_EQ(answers, (std::vector<RecoveryChoice>{RecoveryChoice::Restore, RecoveryChoice::Later,
                                                   RecoveryChoice::Discard}));
}

// The vector-field section: the kinds set the tool, the inner radius stays
// below 0.95 of the outer one and the outer above 1.05 of the inner one
// whatever the slider is dragged to, "Remove the strokes" waits for a stroke
// and the level-set toggle for a mesh.
TEST(Panels, VectorFieldSectionKeepsTheRadiiApartAndWaitsForStrokes) {
  Headless im;
  UiState ui;
  cd::editor::Document doc;
  cd::VfTool tool;
  tool.r_inner = 0.5;
  tool.r_outer = 2.0;
  int voxels = 128;
  cd::editor::VfFacts facts;
  facts.mesh_diagonal = 10.0;  // inner r: 0..5, outer r: 0.1..10
  int resized = 0, removed = 0;
  std::vector<bool> level_set;
  cd::editor::VfActions act;
  act.tool_resized = [&] { ++resized; };
  act.remove_strokes = [&] { ++removed; };
  act.set_level_set = [&](bool on) { level_set.push_back(on); };
  act.export_surface = [] {};
  const auto draw = in_side_window([&] { cd::editor::draw_vf_section(doc, ui, tool, voxels, facts, act); });
  im.frame(draw);
  im.click(ui.item_centres["Twist"], draw);
  EXPECT_EQ(tool.kind, cd::VfToolKind::Twist);
  im.click(ui.item_centres["Bend"], draw);
  EXPECT_EQ(tool.kind, cd::VfToolKind::Rotate);

  // the sliders' frames span the side window's content less 90 pixels for the label
  const float pad = ImGui::GetStyle().WindowPadding.x, left = pad + 3, right = 330 - pad - 90 - 3;
  // inner r pulled to its right end (about 5): held at 0.95 of the outer radius
  std::array<float, 2> p = {right, ui.item_centres["inner r"][1]};
  im.click(p, draw);
  EXPECT_DOUBLE_EQ(tool.r_inner, 0.95 * 2.0);
  // outer r pulled to its left end (about 0.1): held at 1.05 of the inner radius
  p = {left, ui.item_centres["outer r"][1]};
  im.click(p, draw);
  EXPECT_NEAR(tool.r_outer, 1.05 * 1.9, 1e-8);
  EXPECT_GT(tool.r_outer, tool.r_inner);
  EXPECT_GE(resized, 2);

  im.click(ui.item_centres["Remove the strokes"], draw);
  EXPECT_EQ(removed, 0);  // no stroke: disabled
  doc.vf_strokes.emplace_back();
  im.frame(draw);
  im.click(ui.item_centres["Remove the strokes"], draw);
  EXPECT_EQ(removed, 1);

  im.click(ui.item_centres["Volume (level set)"], draw);
  EXPECT_TRUE(level_set.empty());  // no mesh: disabled
  doc.set_mesh(std::make_shared<cd::Mesh>(), "m.obj");
  im.frame(draw);
  im.click(ui.item_centres["Volume (level set)"], draw);
  EXPECT_EQ(level_set, std::vector<bool>{true});
  EXPECT_EQ(voxels, 128);
}
