#pragma once
// The editor's bind service: the binding in use, what it was computed for, and
// the background job computing the next one. No GL, no ImGui. A running bind
// leaves the binding in use untouched until poll() installs its result.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/deformer.hpp"
#include "core/mesh.hpp"
#include "editor/control_state.hpp"
#include "editor/history.hpp"  // Which
#include "editor/task.hpp"

namespace cd::editor {

// What a binding was (or is being) computed for: the control as `which`, that
// control's version, and for harmonic the grid (0 for other methods).
struct BindKey {
  Which which = Which::Cage;
  std::uint64_t version = 0;
  int grid = 0;
};

class BindService {
 public:
  // Cancels the running bind (if any) and queues d->bind(*mesh, *rest, opt)
  // for key, with opt.threads OpenMP threads; launch() starts it on the
  // worker. d, mesh and rest must not be null; mesh and rest are shared with
  // the worker. A queued bind counts as running.
  void start(const Deformer* d, std::shared_ptr<const Mesh> mesh, std::shared_ptr<const Control> rest,
             const BindOptions& opt, BindKey key);
  // Starts the queued bind, if any. The editor calls it once its frame is on
  // the screen: on a software rasteriser the frame that asked for the bind
  // (a new mesh's first, with its uploads) would otherwise share the cores
  // with the bind and slow both.
  void launch();
  void cancel() {
    queued_ = nullptr;
    task_.cancel();
  }
  // Once the running bind is done (exactly once per bind): on success its
  // binding becomes the one in use, for the key start() was given, with its
  // time; on failure the error is kept (last_error()). Nullopt meanwhile and
  // when the bind was cancelled.
  std::optional<TaskResult<Binding>> poll();
  // Uses b (computed elsewhere) for the control `which` at version; the grid
  // and the bind time stay as they were.
  void adopt(std::shared_ptr<const Binding> b, Which which, std::uint64_t version);
  // No binding in use any more (a new mesh); a running bind goes on.
  void forget();

  // Whether the binding in use was computed for control c as `which` and for
  // a mesh of num_vertices vertices (the counts match, the version is c's).
  bool fits(const ControlState& c, Which which, int num_vertices) const;

  const std::shared_ptr<const Binding>& binding() const { return binding_; }  // null: none yet
  const BindKey& key() const { return key_; }         // what binding() was computed for
  int grid() const { return key_.grid; }              // harmonic: binding()'s grid; 0: another method
  double seconds() const { return seconds_; }         // how long binding()'s bind took
  double waited() const { return waited_; }           // from its end until poll() took it
  int completed() const { return completed_; }        // binds that succeeded so far
  // Bumps whenever binding() is replaced (even by a binding at the same address).
  std::uint64_t serial() const { return serial_; }
  const std::string& method() const { return method_; }  // the method last started
  const std::string& last_error() const { return error_; }  // the last bind's failure; empty: none since start

  bool running() const { return queued_ || task_.running(); }
  double fraction() const { return task_.fraction(); }
  std::string stage() const { return task_.stage(); }
  double elapsed() const { return task_.elapsed(); }
  int retiring() const { return task_.retiring(); }

 private:
  Task<Binding> task_;
  Task<Binding>::Function queued_;  // started by launch()
  BindKey asked_;  // what the running job was started for
  std::string method_, error_;
  std::shared_ptr<const Binding> binding_;
  BindKey key_;
  double seconds_ = 0.0, waited_ = 0.0;
  int completed_ = 0;
  std::uint64_t serial_ = 0;
};

}  // namespace cd::editor
