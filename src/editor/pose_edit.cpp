// PoseEdit (pose_edit.hpp): a pose change held from begin to commit or cancel.
#include "editor/pose_edit.hpp"

#include <utility>

namespace cd::editor {

namespace {

// The control of doc that (which, version) names; nullptr when there is none.
// Doc: Document or const Document.
template <class Doc>
auto find(Doc& doc, Which which, std::uint64_t version) -> decltype(&doc.cage) {
  if (which == Which::Local) {
    for (auto& c : doc.locals)
      if (c.state.version == version) return &c.state;
    return nullptr;
  }
  if (which != Which::Cage && which != Which::Lattice && which != Which::Parent) return nullptr;
  auto& c = doc.control(which);
  return c.valid() && c.version == version ? &c : nullptr;
}

}  // namespace

void PoseEdit::begin(const Document& doc, Which which, std::uint64_t local_version) {
  active_ = false;
  before_.resize(0, 3);
  const bool control = which == Which::Cage || which == Which::Lattice || which == Which::Parent;
  const std::uint64_t version = which == Which::Local ? local_version : control ? doc.control(which).version : 0;
  const ControlState* c = find(doc, which, version);
  if (!c) return;
  active_ = true;
  which_ = which;
  version_ = version;
  before_ = c->posed;
}

ControlState* PoseEdit::target(Document& doc) const {
  if (!active_) return nullptr;
  ControlState* c = find(doc, which_, version_);
  return c && c->size() == before_.rows() ? c : nullptr;
}

void PoseEdit::follow_version(Which which, std::uint64_t from, std::uint64_t to) {
  if (active_ && which_ == which && version_ == from) version_ = to;
}

bool PoseEdit::preview(Document& doc, const MatrixX3d& posed) {
  ControlState* c = target(doc);
  return c && doc.set_points(*c, posed);
}

bool PoseEdit::commit(Document& doc, History& history, std::string label) {
  ControlState* c = target(doc);
  active_ = false;
  MatrixX3d before = std::move(before_);
  before_.resize(0, 3);
  if (!c || c->posed == before) return false;
  history.push({which_, version_, std::move(before), c->posed, std::move(label), nullptr, nullptr, nullptr, nullptr});
  return true;
}

void PoseEdit::cancel(Document& doc) {
  if (ControlState* c = target(doc)) doc.set_points(*c, before_);
  active_ = false;
  before_.resize(0, 3);
}

}  // namespace cd::editor
