// `cagedeform deform`: bind a mesh to a cage or lattice, pose it, write the OBJ.
#include <omp.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_common.hpp"
#include "app/commands.hpp"
#include "app/deform_stack.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/io/npy.hpp"

namespace cd::app {
namespace {

struct DeformArgs {
  std::string mesh, cage, pose, method = "mvc", out, weights_out, basis = "bernstein";
  int grid = 64;
  bool stats = false;
  StackArgs stack;  // parent levels and local cages
};

int run_deform(const DeformArgs& a) {
  if (a.stack.any()) {
    if (!a.weights_out.empty())
      throw InvalidInput("--weights-out writes one cage's weights; drop it when giving --parent-cage or --local-cage.");
    return run_deform_stack(a.mesh, a.cage, a.pose, a.method, a.grid, a.basis, a.stack, a.out, a.stats);
  }
  const Deformer* method = find_deformer(a.method);
  if (!method) {
    std::string names;
    for (const Deformer* d : all_deformers()) names += (names.empty() ? "" : ", ") + std::string(d->name());
    throw InvalidInput("unknown method '" + a.method + "'; choose one of " + names + ".");
  }
  check_output_folder(a.out);
  check_output_folder(a.weights_out);
  const auto t_read = std::chrono::steady_clock::now();
  const Mesh mesh = read_mesh(a.mesh);
  const Control rest = load_control_for(*method, a.cage);
  const Control posed = a.pose.empty() ? rest : load_pose(a.pose, rest);
  const double read_s = seconds_since(t_read);

  BindOptions options;
  options.grid = a.grid;
  options.basis = a.basis;
  Progress progress;
  const std::string note = long_bind_note(*method, mesh, rest, options);
  if (!note.empty()) std::cerr << "note: " << note << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  const Binding binding = [&] {
    const InterruptCancels interrupt(progress);
    return method->bind(mesh, rest, options, progress);
  }();
  const double bind_total_s = seconds_since(t0);

  if (!binding.outside_note.empty()) std::cerr << "note: " << binding.outside_note << "\n";
  if (!binding.quad_note.empty()) std::cerr << "note: " << binding.quad_note << "\n";
  for (const std::string& w : binding.warnings) std::cerr << "warning: " << w << "\n";
  // The per-frame kernel alone is timed (what the editor pays each frame);
  // the written positions are V_rest + D in double.
  MatrixX3f D;
  method->displacement(binding, posed, D);
  const double deform_ms = median_ms(11, [&] { method->displacement(binding, posed, D); });
  MatrixX3d P;
  method->deform(binding, posed, P);

  const auto t_write = std::chrono::steady_clock::now();
  // The weights first: a matrix that cannot be formed stops the command
  // before any file is written.
  MatrixXfR W;
  if (!a.weights_out.empty()) W = binding.weights().cast<float>();
  if (!a.out.empty()) write_obj(a.out, mesh, P);
  if (!a.weights_out.empty()) write_npy(a.weights_out, W);
  const double write_s = seconds_since(t_write);
  if (a.stats) {
    nlohmann::json j;
    j["method"] = a.method;
    j["read_s"] = read_s;
    j["bind_s"] = bind_total_s - binding.store_seconds;  // the coordinates
    j["store_s"] = binding.store_seconds;                // anything after them
    j["write_s"] = write_s;
    j["pairs_per_s"] = double(mesh.num_vertices()) * rest.num_faces() /
                       std::max(1e-9, bind_total_s - binding.store_seconds);
    j["deform_ms"] = deform_ms;
    j["vertices"] = mesh.num_vertices();
    j["control_points"] = rest.num_points();
    j["cage_faces"] = rest.num_faces();
    j["outside_vertices"] = binding.outside;
    j["outside_note"] = binding.outside_note;
    j["quads"] = rest.num_quads();
    if (rest.num_quads() > 0) {  // vertex-polygon pairs: a quad counts once, as drawn
      j["polygons"] = static_cast<int>(rest.polygons.rows());
      j["polygon_pairs_per_s"] = double(mesh.num_vertices()) * rest.polygons.rows() /
                                 std::max(1e-9, bind_total_s - binding.store_seconds);
    }
    if (!binding.quad_note.empty()) j["quad_note"] = binding.quad_note;
    for (const auto& [key, value] : binding.stats) j[key] = value;
    if (!binding.warnings.empty()) j["warnings"] = binding.warnings;
    j["threads"] = omp_get_max_threads();
    if (binding.dense.size() > 0) j["weights"] = "dense";
    else if (!binding.separable.empty()) j["weights"] = "separable";
    else j["weights_nonzeros"] = binding.sparse.nonZeros();
    std::cout << j.dump() << std::endl;
  }
  return 0;
}

const CommandRegistrar registrar("deform", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<DeformArgs>();
  CLI::App* sub = app.add_subcommand("deform", "Bind a mesh to a cage or lattice and pose it");
  sub->add_option("--mesh", args->mesh, "Mesh to deform (.obj .off .ply .stl)")->required();
  sub->add_option("--cage", args->cage,
                  "Rest control: a closed triangle cage, or for --method ffd the lattice OBJ "
                  "written by `cagedeform lattice`")
      ->required();
  sub->add_option("--pose", args->pose,
                  "The rest control with its points moved (same count and order); default: rest");
  sub->add_option("--method", args->method, "mvc | qmvc | qgc | wachspress | harmonic | green | biharmonic | biharmonic_exact | ffd")->capture_default_str();
  sub->add_option("-o,--output", args->out, "Deformed mesh, OBJ (written atomically)");
  sub->add_option("--grid", args->grid, "Harmonic: resolution N as Blender's Mesh Deform 2^precision (N + 2 cells per axis, about N - 2 across the cage's longest side; 8..256)")
      ->capture_default_str();
  sub->add_option("--basis", args->basis, "FFD: bernstein | bspline")->capture_default_str();
  sub->add_option("--weights-out", args->weights_out,
                  "Write the weights as NumPy .npy (float32, #vertices x #control points)");
  sub->add_flag("--stats", args->stats,
                "Print one JSON line: read_s, bind_s, store_s, write_s, deform_ms (median of 11), "
                "vertices, control_points, outside_vertices, outside_note, method");
  add_stack_options(sub, args->stack);
  return [args] { return run_deform(*args); };
});

}  // namespace
}  // namespace cd::app
