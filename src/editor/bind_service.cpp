#include "editor/bind_service.hpp"

#include <omp.h>

namespace cd::editor {

void BindService::start(const Deformer* d, std::shared_ptr<const Mesh> mesh, std::shared_ptr<const Control> rest,
                        const BindOptions& opt, BindKey key) {
  asked_ = key;
  method_ = d->name();
  error_.clear();
  task_.start([d, mesh = std::move(mesh), rest = std::move(rest), opt](Progress& p) {
    omp_set_num_threads(opt.threads);  // this thread's parallel regions only
    return d->bind(*mesh, *rest, opt, p);
  });
}

std::optional<TaskResult<Binding>> BindService::poll() {
  auto r = task_.poll();
  if (!r) return r;
  if (r->value) {
    binding_ = std::shared_ptr<const Binding>(r->value);
    key_ = asked_;
    seconds_ = r->seconds;
  } else {
    error_ = r->error;
  }
  return r;
}

void BindService::adopt(std::shared_ptr<const Binding> b, Which which, std::uint64_t version) {
  binding_ = std::move(b);
  key_.which = which;
  key_.version = version;
}

void BindService::forget() {
  binding_ = nullptr;
  key_ = BindKey{};
  seconds_ = 0.0;
}

bool BindService::fits(const ControlState& c, Which which, int num_vertices) const {
  return binding_ && c.valid() && key_.which == which && key_.version == c.version &&
         binding_->num_controls == c.size() && binding_->num_vertices == num_vertices;
}

}  // namespace cd::editor
