#include "editor/bind_service.hpp"

#include <omp.h>

#include "core/weight_storage.hpp"

namespace cd::editor {

namespace {

// b, shared as const; when the last reference to it goes (the binding a
// later bind replaced, no longer drawn or replayed anywhere), its weight
// matrices go to the weight storage, so the next bind of the same size
// writes into memory already mapped.
std::shared_ptr<const Binding> recycled_when_released(std::shared_ptr<Binding> b) {
  Binding* raw = b.get();
  return std::shared_ptr<const Binding>(raw, [owner = std::move(b)](const Binding*) mutable {
    if (owner && owner.use_count() == 1) give_back_weights(std::move(*owner));
    owner.reset();
  });
}

}  // namespace

void BindService::start(const Deformer* d, std::shared_ptr<const Mesh> mesh, std::shared_ptr<const Control> rest,
                        const BindOptions& opt, BindKey key) {
  asked_ = key;
  method_ = d->name();
  error_.clear();
  task_.cancel();
  queued_ = [d, mesh = std::move(mesh), rest = std::move(rest), opt](Progress& p) {
    omp_set_num_threads(opt.threads);  // this thread's parallel regions only
    return d->bind(*mesh, *rest, opt, p);
  };
}

void BindService::launch() {
  if (!queued_) return;
  task_.start(std::move(queued_));
  queued_ = nullptr;
}

std::optional<TaskResult<Binding>> BindService::poll() {
  auto r = task_.poll();
  if (!r) return r;
  if (r->value) {
    binding_ = recycled_when_released(r->value);
    ++serial_;
    ++completed_;
    key_ = asked_;
    seconds_ = r->seconds;
    waited_ = r->waited;
  } else {
    error_ = r->error;
  }
  return r;
}

void BindService::adopt(std::shared_ptr<const Binding> b, Which which, std::uint64_t version) {
  binding_ = std::move(b);
  ++serial_;
  key_.which = which;
  key_.version = version;
}

void BindService::forget() {
  binding_ = nullptr;
  ++serial_;
  key_ = BindKey{};
  seconds_ = waited_ = 0.0;
}

bool BindService::fits(const ControlState& c, Which which, int num_vertices) const {
  return binding_ && c.valid() && key_.which == which && key_.version == c.version &&
         binding_->num_controls == c.size() && binding_->num_vertices == num_vertices;
}

}  // namespace cd::editor
