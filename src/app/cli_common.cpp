#include "app/cli_common.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "core/cage.hpp"
#include "core/errors.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/mesh_io.hpp"
#include "core/lattice.hpp"
#include "core/memory_budget.hpp"
#include "core/methods/harmonic.hpp"

namespace cd::app {

Eigen::Vector3d parse_vec3(const std::string& text, const std::string& option) {
  Eigen::Vector3d v;
  std::string s = text;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  std::string extra;
  if (!(in >> v[0] >> v[1] >> v[2]) || (in >> extra) || !v.allFinite())
    throw InvalidInput(option + " expects three finite numbers as x,y,z but got " + quote_excerpt(text) + ".");
  return v;
}

Control load_control_for(const Deformer& method, const std::string& path) {
  if (method.needs_lattice()) return load_lattice(path);
  std::vector<std::string> warnings;
  Control c = load_cage(path, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return c;
}

Control load_pose(const std::string& path, const Control& rest) {
  ReadOptions opt;
  opt.require_faces = false;
  const Mesh pose = read_mesh(path, opt);
  if (pose.num_vertices() != rest.num_points())
    throw InvalidInput(path + " has " + std::to_string(pose.num_vertices()) +
                       " points but the rest control has " + std::to_string(rest.num_points()) +
                       "; a pose is the rest cage or lattice with its points moved, in the same order.");
  Control posed = rest;
  posed.points = pose.V;
  return posed;
}

void check_output_folder(const std::string& path) { check_output_path(path); }

double median_ms(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(seconds_since(t0) * 1e3);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

namespace {

Progress* g_interrupted = nullptr;
struct sigaction g_old_int, g_old_term;

// Async-signal-safe: Progress::cancel is a lock-free atomic store.
extern "C" void cancel_on_signal(int) {
  if (g_interrupted) g_interrupted->cancel();
}

}  // namespace

InterruptCancels::InterruptCancels(Progress& progress) {
  g_interrupted = &progress;
  struct sigaction sa {};
  sa.sa_handler = cancel_on_signal;
  sigemptyset(&sa.sa_mask);
  // A signal the parent set to be ignored (SIGINT of a background job, nohup)
  // stays ignored.
  sigaction(SIGINT, nullptr, &g_old_int);
  sigaction(SIGTERM, nullptr, &g_old_term);
  if (g_old_int.sa_handler != SIG_IGN) sigaction(SIGINT, &sa, nullptr);
  if (g_old_term.sa_handler != SIG_IGN) sigaction(SIGTERM, &sa, nullptr);
}

InterruptCancels::~InterruptCancels() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_interrupted = nullptr;
}

std::string long_bind_note(const Deformer& method, const Mesh& mesh, const Control& rest,
                           const BindOptions& options) {
  if (method.name() != "harmonic" || rest.num_points() == 0) return "";
  HarmonicOptions ho;
  ho.grid = options.grid;
  const HarmonicPlan plan = harmonic_plan(rest.points, mesh.num_vertices(), ho);
  const double cells = double(plan.dims[0]) * plan.dims[1] * plan.dims[2];
  // About 2e5 cells a second for setup and solve on this project's quiet
  // 2-core machine (--grid 256 on a small cage: 76 s); more when it is busy.
  const double seconds = cells / 2e5;
  if (seconds < 10 && plan.bytes < 1e9) return "";
  const std::string when = "about " + std::to_string(static_cast<int>(std::ceil(seconds / 10) * 10)) +
                           " s on 2 quiet cores";
  return "harmonic at --grid " + std::to_string(options.grid) + " solves on " +
         std::to_string(plan.dims[0]) + "x" + std::to_string(plan.dims[1]) + "x" +
         std::to_string(plan.dims[2]) + " cells and needs up to " + bytes_text(plan.bytes) +
         " of memory (" + when + "); Ctrl+C cancels, a smaller --grid is faster.";
}

}  // namespace cd::app
