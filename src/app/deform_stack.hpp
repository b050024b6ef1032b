#pragma once
// `cagedeform deform` with several cages (core/cage_stack): parent levels
// above --cage and local cages beside it.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace cd::app {

struct StackArgs {
  std::vector<std::string> parent_cages, parent_poses, parent_methods;  // nearest parent first
  std::vector<std::string> local_cages, local_poses, local_methods;
  double falloff = 0.1;        // local cages' blend width (fraction of each cage's box diagonal)
  double cage_falloff = 0.0;   // --cage's own: 0 global
  bool any() const { return !parent_cages.empty() || !local_cages.empty() || cage_falloff > 0; }
};

// Adds --parent-cage, --parent-pose, --parent-method, --local-cage,
// --local-pose, --local-method, --falloff, --cage-falloff to sub.
void add_stack_options(CLI::App* sub, StackArgs& args);

// Binds and deforms mesh_path through the stack whose finest level holds
// --cage (cage, pose, method) and the local cages, and whose coarser levels
// are the parents; writes out (OBJ) and, with stats, one JSON line.
int run_deform_stack(const std::string& mesh_path, const std::string& cage, const std::string& pose,
                     const std::string& method, int grid, const std::string& basis, const StackArgs& a,
                     const std::string& out, bool stats);

}  // namespace cd::app
