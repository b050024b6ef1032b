// The `cagedeform` binary: the editor when no subcommand is given, otherwise
// one of the headless commands registered by the cmd_*.cpp files.
#include <CLI/CLI.hpp>
#include <iostream>
#include <new>

#include "app/commands.hpp"
#include "core/build_info.hpp"
#include "core/errors.hpp"
#ifdef CAGEDEFORM_HAVE_EDITOR
#include "editor/editor.hpp"
#endif

namespace cd::app {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

namespace {

// A message for the terminal: control characters (a CR, an escape sequence
// from a file name) shown as '?'; everything else, UTF-8 included, kept.
std::string printable(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return text;
}

// One sentence of ours for a command-line error that CLI11 found.
std::string parse_error_sentence(const CLI::ParseError& e) {
  const std::string what = e.what();
  const std::string conv = "Could not convert: ";
  if (what.rfind(conv, 0) == 0) {
    const std::size_t eq = what.find(" = ", conv.size());
    if (eq != std::string::npos)
      return what.substr(conv.size(), eq - conv.size()) + " expects a number but got '" +
             excerpt(what.substr(eq + 3), 40) + "'; see cagedeform --help for the options.";
  }
  std::string s = excerpt(what, 200);
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  return s + "; see cagedeform --help for the options.";
}

}  // namespace
}  // namespace cd::app

int main(int argc, char** argv) {
  CLI::App app{
      "cagedeform: deform triangle meshes with cages (mean value, harmonic, Green coordinates),\n"
      "FFD lattices and volume-preserving vector fields. Without a subcommand it opens the\n"
      "editor on MESH [CAGE], or on the bundled default scene."};
  app.set_version_flag("--version", std::string("cagedeform ") + CAGEDEFORM_VERSION + " (SIMD: " + cd::simd_level() + ")");
  std::string mesh_path, cage_path, screenshot_path, frame_log_path;
  app.add_option("mesh", mesh_path, "Mesh (.obj .off .ply .stl) or saved session (.json) to open in the editor");
  app.add_option("cage", cage_path, "Cage (.obj ...) or FFD lattice OBJ to open with it");
  app.add_option("--screenshot", screenshot_path,
                 "Open the scene, bind, render one 1280x800 frame to this PNG and exit");
  app.add_option("--frame-log", frame_log_path, "Write one line per frame with its time in ms to this file");
  std::string editor_method, state_path;
  int editor_grid = 0;
  app.add_option("--method", editor_method, "Editor: initial method (ffd, mvc, harmonic, green, vfield, qmvc, qgc, wachspress, biharmonic, biharmonic_exact)");
  app.add_option("--grid", editor_grid, "Editor: harmonic grid resolution (default 64)");
  app.add_option("--state-file", state_path, "Editor test hook: write a JSON snapshot after each change")
      ->group("");
  app.require_subcommand(0, 1);

  std::vector<std::pair<CLI::App*, std::function<int()>>> runs;
  for (auto& entry : cd::app::command_registry()) {
    std::function<int()> run = entry.setup(app);
    CLI::App* sub = app.get_subcommand(entry.name);
    runs.emplace_back(sub, std::move(run));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "error: " << cd::app::parse_error_sentence(e) << "\n";
    return e.get_exit_code();
  }
  try {
    for (auto& [sub, run] : runs)
      if (sub && sub->parsed()) return run();
#ifdef CAGEDEFORM_HAVE_EDITOR
    cd::editor::LaunchOptions launch;
    launch.mesh_path = mesh_path;
    launch.cage_path = cage_path;
    launch.screenshot_path = screenshot_path;
    launch.frame_log_path = frame_log_path;
    launch.method = editor_method;
    launch.grid = editor_grid;
    launch.state_path = state_path;
    return cd::editor::run(launch);
#else
    std::cerr << "error: this build has no editor (GLFW, OpenGL or Dear ImGui was not found); "
                 "run scripts/setup.sh or use a subcommand, see --help.\n";
    return 2;
#endif
  } catch (const cd::Cancelled&) {
    std::cerr << "error: cancelled; nothing was written.\n";
    return 130;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory; use smaller inputs or a smaller --grid (see the README's "
                 "resource limits).\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << cd::app::printable(e.what()) << "\n";
    return 1;
  }
}
