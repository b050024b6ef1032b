#pragma once
// Helpers shared by the subcommands: loading inputs with one-sentence errors,
// parsing "x,y,z", the --stats JSON line, timing.
#include <Eigen/Core>
#include <chrono>
#include <string>

#include "core/control.hpp"
#include "core/deformer.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace cd::app {

// Parses "x,y,z" into a vector; throws InvalidInput naming the option.
Eigen::Vector3d parse_vec3(const std::string& text, const std::string& option);

// Loads the rest control for the method: a lattice OBJ for FFD, a cage
// otherwise (validated; warnings printed to stderr).
Control load_control_for(const Deformer& method, const std::string& path);

// Reads a pose file: an OBJ (or any mesh format) with the same number of
// points as rest, in the same order. Throws InvalidInput naming the file.
Control load_pose(const std::string& path, const Control& rest);

// Throws IOError before any work when path's folder does not exist or is
// not writable, or path is a folder, device, FIFO or socket, so a long bind
// never ends in a failed write. Empty: no-op.
void check_output_folder(const std::string& path);

// Median of the time of `repeats` calls to f, in milliseconds.
double median_ms(int repeats, const std::function<void()>& f);

// While alive, Ctrl+C (SIGINT) and SIGTERM cancel `progress` instead of
// killing the process, so a long bind stops at its next check and the
// command exits 130 ("cancelled") without writing anything. A signal that
// was ignored when the process started stays ignored. Not nestable.
class InterruptCancels {
 public:
  explicit InterruptCancels(Progress& progress);
  ~InterruptCancels();
  InterruptCancels(const InterruptCancels&) = delete;
  InterruptCancels& operator=(const InterruptCancels&) = delete;
};

// For a bind that will take long (today: harmonic on a fine grid), one
// sentence for stderr saying what it will take and that Ctrl+C cancels;
// empty otherwise.
std::string long_bind_note(const Deformer& method, const Mesh& mesh, const Control& rest,
                           const BindOptions& options);

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace cd::app
