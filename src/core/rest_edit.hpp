#pragma once
// Editing a cage's rest shape (fitting the cage to the mesh before posing):
// moving rest points while the cage's own pose edit rides along, "Apply pose
// as rest", the live findings of `check` on the edited rest, and an undo
// stack of rest shapes whose bindings are kept so undo needs no rebind.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/cage_stack.hpp"

namespace cd {

// Moves rest points idx of cage to positions (#idx by 3). The cage's own
// edit (posed - rest) is kept, so a posed cage keeps its pose on the new
// rest. Throws InvalidInput for an index out of range or a row count that
// differs from idx.
void move_rest_points(StackCage& cage, const std::vector<int>& idx, const MatrixX3d& positions);

// "Apply pose as rest": drawn (#C by 3, the cage as drawn, e.g.
// cd::displayed_points) becomes the rest shape and the cage's own edit is
// cleared.
void apply_pose_as_rest(StackCage& cage, const MatrixX3d& drawn);

// What `cagedeform check` says of a rest cage that is edited live.
struct RestFindings {
  int outside_vertices = 0;     // mesh vertices with winding number < 1/2
  bool self_intersecting = false;
  std::string summary() const;  // one sentence, empty when there is nothing to say
};
// The findings of cage (a triangle cage; a lattice has none) for the mesh's
// rest vertices V (#V by 3).
RestFindings check_rest(const Control& cage, const MatrixX3d& V);

// Rest shapes with their bindings: push() after a rebind of an edited rest,
// undo() restores the previous shape and its binding (no rebind). Entries
// share the binding by pointer.
class RestHistory {
 public:
  struct Entry {
    MatrixX3d rest;  // #C by 3
    std::shared_ptr<const Binding> binding;
  };
  void push(MatrixX3d rest, std::shared_ptr<const Binding> binding);
  bool can_undo() const { return entries_.size() > 1; }
  // Drops the newest entry and returns the one before it. Needs can_undo().
  const Entry& undo();
  const Entry& current() const { return entries_.back(); }
  std::size_t size() const { return entries_.size(); }

 private:
  std::vector<Entry> entries_;
};

}  // namespace cd
