// `cagedeform vfield`: one vector-field stroke (von Funck et al. 2006) on a
// mesh, headless: the tool moves by --move (translate) or turns by --angle
// about --axis (bend, twist) in --steps equal drag steps; the result is
// written as OBJ, and --stats prints one JSON line with the volumes.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "app/cli_common.hpp"
#include "app/cmd_vfield_implicit.hpp"
#include "app/commands.hpp"
#include "core/errors.hpp"
#include "core/io/mesh_io.hpp"
#include "core/methods/vector_field.hpp"

namespace cd::app {
namespace {

struct VfieldArgs {
  std::string mesh, tool = "translate", center, move, axis, pivot, out, sphere;
  double r_inner = std::nan(""), r_outer = std::nan(""), angle_deg = std::nan("");
  int steps = 10;
  int substeps = 0;
  bool stats = false;
  bool implicit = false;
  double voxel = std::nan("");
};

// Builds and checks the tool and the whole motion from the options; throws
// InvalidInput with one sentence naming the option.
void parse_tool(const VfieldArgs& a, VfTool& tool, VfStep& total) {
  tool.kind = parse_vf_tool_kind(a.tool);
  tool.center = parse_vec3(a.center, "--center");
  if (std::isnan(a.r_inner) || std::isnan(a.r_outer))
    throw InvalidInput("--r-inner and --r-outer need finite numbers (the inner and outer radius of the tool).");
  tool.r_inner = a.r_inner;
  tool.r_outer = a.r_outer;
  if (tool.kind == VfToolKind::Translate) {
    if (a.move.empty())
      throw InvalidInput("--tool translate needs --move dx,dy,dz (the motion of the tool centre).");
    if (!a.axis.empty() || !std::isnan(a.angle_deg) || !a.pivot.empty())
      throw InvalidInput("--axis, --angle and --pivot belong to --tool bend or twist, not translate.");
    total = VfStep::translate(parse_vec3(a.move, "--move"));
  } else {
    if (a.axis.empty() || std::isnan(a.angle_deg))
      throw InvalidInput("--tool " + a.tool + " needs --axis x,y,z and a finite --angle in degrees.");
    if (!a.move.empty()) throw InvalidInput("--move belongs to --tool translate, not " + a.tool + ".");
    tool.axis = parse_vec3(a.axis, "--axis");
    if (!a.pivot.empty()) {
      if (tool.kind != VfToolKind::Rotate) throw InvalidInput("--pivot belongs to --tool bend only.");
      tool.pivot = parse_vec3(a.pivot, "--pivot");
    }
    if (!std::isfinite(a.angle_deg)) throw InvalidInput("--angle must be a finite number of degrees.");
    total = VfStep::rotate(a.angle_deg * M_PI / 180.0);
  }
  if (a.steps < 1 || a.steps > 1000000)
    throw InvalidInput("--steps must be between 1 and 1000000, got " + std::to_string(a.steps) + ".");
  if (a.substeps < 0) throw InvalidInput("--substeps must be 0 (automatic) or more.");
  validate_vf_tool(tool);
  validate_vf_step(total);
}

int run_vfield(const VfieldArgs& a) {
  VfTool tool;
  VfStep total;
  parse_tool(a, tool, total);
  check_output_folder(a.out);
  if (!a.implicit && (!a.sphere.empty() || !std::isnan(a.voxel)))
    throw InvalidInput("--sphere and --voxel belong to --implicit (the level-set mode).");
  if (a.implicit)
    return run_vfield_implicit({a.mesh, a.sphere, a.out, a.voxel, a.stats},
                               make_uniform_stroke(tool, total, a.steps));
  if (a.mesh.empty()) throw InvalidInput("vfield needs --mesh M, the mesh to deform.");
  const Mesh mesh = read_mesh(a.mesh);

  const VfStroke stroke = make_uniform_stroke(tool, total, a.steps);
  VfOptions options;
  options.substeps = a.substeps;
  MatrixX3d V = mesh.V;
  const double volume_before = mesh_volume(V, mesh.F);
  const auto t0 = std::chrono::steady_clock::now();
  const VfStepResult result = apply_stroke(V, stroke, options);
  const double stroke_s = seconds_since(t0);
  const double volume_after = mesh_volume(V, mesh.F);
  if (!V.allFinite()) throw SolverError("the stroke produced non-finite positions; use smaller --move or --angle.");

  write_obj(a.out, mesh, V);
  if (a.stats) {
    nlohmann::json j;
    j["method"] = "vfield";
    j["tool"] = std::string(vf_tool_kind_name(tool.kind));
    j["vertices"] = mesh.num_vertices();
    j["moved_vertices"] = result.moved;
    j["steps"] = a.steps;
    j["substeps"] = result.substeps;
    j["volume_before"] = volume_before;
    j["volume_after"] = volume_after;
    j["volume_drift"] = volume_drift(volume_before, volume_after);
    j["stroke_ms"] = stroke_s * 1e3;
    j["step_ms"] = stroke_s * 1e3 / a.steps;
#ifdef _OPENMP
    j["threads"] = omp_get_max_threads();
#else
    j["threads"] = 1;
#endif
    std::cout << j.dump() << std::endl;
  }
  return 0;
}

const CommandRegistrar registrar("vfield", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<VfieldArgs>();
  CLI::App* sub = app.add_subcommand(
      "vfield", "Apply a volume-preserving vector-field stroke (von Funck et al. 2006) to a mesh");
  sub->add_option("--mesh", args->mesh, "Mesh to deform (.obj .off .ply .stl)");
  sub->add_option("--tool", args->tool, "translate | bend | twist")->capture_default_str();
  sub->add_option("--center", args->center, "Tool centre x,y,z")->required();
  sub->add_option("--r-inner", args->r_inner, "Inner radius (rigid region), >= 0")->required();
  sub->add_option("--r-outer", args->r_outer, "Outer radius (nothing beyond moves), > r-inner")->required();
  sub->add_option("--move", args->move, "translate: motion of the tool centre dx,dy,dz");
  sub->add_option("--axis", args->axis, "bend/twist: rotation axis x,y,z (through the centre or --pivot)");
  sub->add_option("--angle", args->angle_deg, "bend/twist: angle in degrees (right-handed about --axis)");
  sub->add_option("--pivot", args->pivot, "bend: a point of the rotation axis; default the centre");
  sub->add_option("--steps", args->steps, "Drag steps the motion is split into")->capture_default_str();
  sub->add_option("--substeps", args->substeps, "RK4 substeps per step; 0 chooses them from r-outer - r-inner")
      ->capture_default_str();
  sub->add_option("-o,--output", args->out, "Deformed mesh, OBJ (written atomically)")->required();
  sub->add_flag("--implicit", args->implicit,
                "Move a level set of the mesh (OpenVDB) and write its re-extracted surface");
  sub->add_option("--voxel", args->voxel, "--implicit: voxel size; default 1/256 of the bounding-box diagonal");
  sub->add_option("--sphere", args->sphere, "--implicit: a sphere cx,cy,cz,r instead of --mesh");
  sub->add_flag("--stats", args->stats,
                "Print one JSON line: volume_before, volume_after, vertices, moved_vertices, stroke_ms");
  return [args] { return run_vfield(*args); };
});

}  // namespace
}  // namespace cd::app
