// `cagedeform session`: replay a saved session headless (core/session), and
// export its keyframes as numbered OBJ files (core/keyframes).
#include <charconv>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_common.hpp"
#include "app/commands.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/keyframes.hpp"
#include "core/session.hpp"

namespace cd::app {
namespace {

struct SessionArgs {
  std::string session, out, frames;
  bool stats = false;
};

// "1-24" or "7" -> [first, last], frames within +-kMaxFrameNumber.
std::pair<int, int> parse_frames(const std::string& text) {
  const auto refuse = [&] {
    throw InvalidInput("--frames expects FIRST-LAST with FIRST <= LAST, both from " +
                       std::to_string(-kMaxFrameNumber) + " to " + std::to_string(kMaxFrameNumber) +
                       " (e.g. 1-24), but got " + quote_excerpt(text) + ".");
  };
  const auto number = [&](const std::string& t) {
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size() || v < -kMaxFrameNumber ||
        v > kMaxFrameNumber)
      refuse();
    return static_cast<int>(v);
  };
  const std::size_t dash = text.find('-', 1);
  if (dash == std::string::npos) {
    const int f = number(text);
    return {f, f};
  }
  const int first = number(text.substr(0, dash)), last = number(text.substr(dash + 1));
  if (first > last) refuse();
  return {first, last};
}

int run_session(const SessionArgs& a) {
  check_output_folder(a.out);
  std::pair<int, int> range{0, 0};
  if (!a.frames.empty()) range = parse_frames(a.frames);
  const Session s = load_session(a.session);
  if (!a.frames.empty() && s.has_stack())
    throw InvalidInput(a.session + " has several cages; keyframe export drives one cage, so drop --frames.");
  if (!a.frames.empty() && s.keyframes.empty())
    throw InvalidInput(a.session + " has no keyframes; set keys in the editor or drop --frames.");
  Progress progress;
  const auto t0 = std::chrono::steady_clock::now();
  ReplayResult r = [&] {
    const InterruptCancels interrupt(progress);
    return replay_session(s, progress);
  }();
  nlohmann::json stats;
  if (a.frames.empty()) {
    write_obj(a.out, r.mesh, r.P);
    stats["written"] = 1;
  } else {
    if (s.control_kind == "none")
      throw InvalidInput(a.session + " has keyframes but no cage or lattice to pose.");
    const Deformer* d = find_deformer(s.method);
    const auto files = export_frame_sequence(r.mesh, *d, r.binding, r.rest, s.keyframes,
                                             range.first, range.second, a.out, progress, &s.strokes);
    stats["written"] = files.size();
    stats["first_file"] = files.front();
    stats["last_file"] = files.back();
  }
  if (a.stats) {
    stats["vertices"] = r.mesh.num_vertices();
    stats["control_points"] = r.rest.num_points();
    stats["levels"] = s.levels.size() + 1;
    stats["local_cages"] = s.local_cages.size();
    stats["method"] = s.method;
    stats["strokes"] = s.strokes.size();
    stats["keys"] = s.keyframes.keys().size();
    stats["session_version"] = s.loaded_version;
    stats["seconds"] = seconds_since(t0);
    std::cout << stats.dump() << std::endl;
  }
  return 0;
}

const CommandRegistrar registrar("session", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<SessionArgs>();
  CLI::App* sub = app.add_subcommand(
      "session",
      "Replay a saved session headless: load, bind, deform with the posed points, apply the "
      "vector-field strokes, write OBJ (or, with --frames, one OBJ per keyframed frame)");
  sub->add_option("session", args->session, "Session file (.json) saved by the editor")->required();
  sub->add_option("-o,--output", args->out,
                  "Deformed mesh OBJ; with --frames a pattern whose last run of # is the "
                  "zero-padded frame (out_####.obj), else _0001 is added before .obj")
      ->required();
  sub->add_option("--frames", args->frames,
                  "Export the keyframe animation for frames FIRST-LAST (e.g. 1-24)");
  sub->add_flag("--stats", args->stats, "Print one JSON line about the replay");
  return [args] { return run_session(*args); };
});

}  // namespace
}  // namespace cd::app
