#include "app/deform_stack.hpp"

#include <omp.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_common.hpp"
#include "core/cage_stack.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"

namespace cd::app {
namespace {

const Deformer* method_named(const std::string& name, const std::string& option) {
  const Deformer* d = find_deformer(name);
  if (!d) {
    std::string names;
    for (const Deformer* x : all_deformers()) names += (names.empty() ? "" : ", ") + std::string(x->name());
    throw InvalidInput(option + " names the unknown method '" + name + "'; choose one of " + names + ".");
  }
  return d;
}

StackCage load_stack_cage(const std::string& path, const std::string& pose, const Deformer* method,
                          const BindOptions& options, double falloff) {
  StackCage c;
  c.name = path;
  c.method = method;
  c.options = options;
  c.rest = load_control_for(*method, path);
  if (!pose.empty()) c.posed = load_pose(pose, c.rest).points;
  c.falloff = falloff;
  return c;
}

// The i-th of a repeated option, or def when fewer were given; more than
// the cages they belong to is an error.
std::string nth(const std::vector<std::string>& v, std::size_t i, const std::string& def) {
  return i < v.size() ? v[i] : def;
}

void check_counts(const std::vector<std::string>& given, std::size_t cages, const std::string& option,
                  const std::string& cage_option) {
  if (given.size() > cages)
    throw InvalidInput(option + " was given " + std::to_string(given.size()) + " times but " + cage_option +
                       " only " + std::to_string(cages) + "; give one per cage, in the same order.");
}

}  // namespace

void add_stack_options(CLI::App* sub, StackArgs& a) {
  sub->add_option("--parent-cage", a.parent_cages,
                  "A coarser cage that deforms --cage's vertices (repeat for more levels: the first is "
                  "--cage's parent, the next that parent's parent)");
  sub->add_option("--parent-pose", a.parent_poses, "The pose of each --parent-cage, in the same order");
  sub->add_option("--parent-method", a.parent_methods, "The method of each --parent-cage (default mvc)");
  sub->add_option("--local-cage", a.local_cages,
                  "A local cage over part of the mesh, beside --cage at its level (repeatable)");
  sub->add_option("--local-pose", a.local_poses, "The pose of each --local-cage, in the same order");
  sub->add_option("--local-method", a.local_methods, "The method of each --local-cage (default --method)");
  sub->add_option("--falloff", a.falloff,
                  "Local cages: the blend width as a fraction of the cage's box diagonal (> 0)")
      ->capture_default_str();
  sub->add_option("--cage-falloff", a.cage_falloff,
                  "--cage's own blend width; 0 (default): it governs every vertex, > 0: a local cage");
}

int run_deform_stack(const std::string& mesh_path, const std::string& cage, const std::string& pose,
                     const std::string& method, int grid, const std::string& basis, const StackArgs& a,
                     const std::string& out, bool stats) {
  check_counts(a.parent_poses, a.parent_cages.size(), "--parent-pose", "--parent-cage");
  check_counts(a.parent_methods, a.parent_cages.size(), "--parent-method", "--parent-cage");
  check_counts(a.local_poses, a.local_cages.size(), "--local-pose", "--local-cage");
  check_counts(a.local_methods, a.local_cages.size(), "--local-method", "--local-cage");
  if (!a.local_cages.empty() && !(a.falloff > 0))
    throw InvalidInput("--falloff must be above 0 for local cages (e.g. 0.1); a cage with falloff 0 governs every vertex.");
  if (a.cage_falloff < 0) throw InvalidInput("--cage-falloff must be 0 or more.");
  check_output_folder(out);
  BindOptions options;
  options.grid = grid;
  options.basis = basis;
  const auto t_read = std::chrono::steady_clock::now();
  const Mesh mesh = read_mesh(mesh_path);
  CageStack stack;
  for (std::size_t i = a.parent_cages.size(); i-- > 0;)
    stack.levels.push_back({load_stack_cage(a.parent_cages[i], nth(a.parent_poses, i, ""),
                                            method_named(nth(a.parent_methods, i, "mvc"), "--parent-method"),
                                            options, 0.0)});
  std::vector<StackCage> finest{
      load_stack_cage(cage, pose, method_named(method, "--method"), options, a.cage_falloff)};
  for (std::size_t i = 0; i < a.local_cages.size(); ++i)
    finest.push_back(load_stack_cage(a.local_cages[i], nth(a.local_poses, i, ""),
                                     method_named(nth(a.local_methods, i, method), "--local-method"), options,
                                     a.falloff));
  stack.levels.push_back(std::move(finest));
  const double read_s = seconds_since(t_read);

  Progress progress;
  const StackBinding b = bind_stack(stack, mesh, progress);
  for (const std::string& n : b.notes) std::cerr << "note: " << n << "\n";
  MatrixX3d D;
  const double deform_ms = median_ms(11, [&] { stack_displacement(b, stack, D); });
  MatrixX3d P;
  stack_deform(b, stack, P);
  if (!out.empty()) write_obj(out, mesh, P);
  if (stats) {
    nlohmann::json j;
    j["method"] = method;
    j["read_s"] = read_s;
    j["bind_s"] = b.bind_seconds;
    j["deform_ms"] = deform_ms;
    j["vertices"] = mesh.num_vertices();
    int points = 0;
    for (const auto& level : stack.levels)
      for (const StackCage& c : level) points += c.rest.num_points();
    j["control_points"] = points;
    j["levels"] = stack.num_levels();
    j["local_cages"] = a.local_cages.size();
    j["notes"] = b.notes;
    j["threads"] = omp_get_max_threads();
    std::cout << j.dump() << std::endl;
  }
  return 0;
}

}  // namespace cd::app
