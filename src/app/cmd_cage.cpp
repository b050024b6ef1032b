// `cagedeform cage`: an automatic enclosing cage for a mesh (core/autocage).
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_common.hpp"
#include "app/commands.hpp"
#include "core/autocage.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"

namespace cd::app {
namespace {

struct CageArgs {
  std::string mesh, out;
  int target_vertices = 200;
  double offset = 0.0;
  int resolution = 0;
  bool stats = false;
};

int run_cage(const CageArgs& a) {
  {
    std::filesystem::path dir = std::filesystem::path(a.out).parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw IOError("cannot write " + a.out + ": the folder " + dir.string() +
                    " does not exist; create it or choose another output path.");
  }
  if (a.target_vertices < 8)
    throw InvalidInput("--target-vertices must be at least 8 (got " +
                       std::to_string(a.target_vertices) + ").");
  if (a.offset < 0)
    throw InvalidInput("--offset must be a positive distance in model units (got " +
                       std::to_string(a.offset) + ").");
  const Mesh mesh = read_mesh(a.mesh);
  AutoCageOptions options;
  options.target_vertices = a.target_vertices;
  options.offset = a.offset;
  options.resolution = a.resolution;
  Progress progress;
  const AutoCage cage = [&] {
    const InterruptCancels interrupt(progress);
    return make_auto_cage(mesh, options, progress);
  }();
  const std::string header = "cagedeform automatic cage for " +
                             std::filesystem::path(a.mesh).filename().string() + ": " +
                             std::to_string(cage.V.rows()) + " vertices, offset " +
                             std::to_string(cage.offset);
  write_points_obj(a.out, cage.V, &cage.F, nullptr, header);
  if (a.stats) {
    nlohmann::json j;
    j["vertices"] = cage.V.rows();
    j["faces"] = cage.F.rows();
    j["offset"] = cage.offset;
    j["resolution"] = cage.resolution;
    j["attempts"] = cage.attempts;
    j["mesh_volume"] = cage.mesh_volume;
    j["cage_volume"] = cage.cage_volume;
    j["volume_ratio"] = cage.mesh_volume > 0 ? cage.cage_volume / cage.mesh_volume : 0.0;
    j["seconds"] = cage.seconds;
    std::cout << j.dump() << std::endl;
  }
  return 0;
}

const CommandRegistrar registrar("cage", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<CageArgs>();
  CLI::App* sub = app.add_subcommand(
      "cage",
      "Build a closed, manifold, outward cage without self-intersections that encloses the mesh");
  sub->add_option("--mesh", args->mesh, "Mesh to enclose (.obj .off .ply .stl)")->required();
  sub->add_option("-o,--output", args->out, "Cage OBJ (written atomically)")->required();
  sub->add_option("--target-vertices", args->target_vertices,
                  "Cage vertex budget (the cage gets at most this many)")
      ->capture_default_str();
  sub->add_option("--offset", args->offset,
                  "Initial distance of the cage from the mesh in model units (default: 1.5 "
                  "voxels); grown automatically when a tighter cage fails");
  sub->add_option("--resolution", args->resolution,
                  "Voxels along the longest side (default: 6.8*sqrt(target), 32..160)");
  sub->add_flag("--stats", args->stats,
                "Print one JSON line: vertices, faces, offset, volume_ratio, seconds");
  return [args] { return run_cage(*args); };
});

}  // namespace
}  // namespace cd::app
