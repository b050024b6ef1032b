// `cagedeform vfield --implicit`: the stroke moves a level set (an OpenVDB
// narrow-band signed-distance grid of the mesh, or of --sphere) instead of
// the mesh's vertices; the re-extracted surface is written as OBJ, and
// --stats prints one JSON line with the volumes, voxel counts and seconds.
#include "app/cmd_vfield_implicit.hpp"

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/cli_common.hpp"
#include "core/errors.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "core/mesh.hpp"
#ifdef CAGEDEFORM_HAVE_LEVELSET
#include "core/levelset/level_set.hpp"
#endif

namespace cd::app {

#ifdef CAGEDEFORM_HAVE_LEVELSET
namespace {

// "cx,cy,cz,r" → centre and radius; throws InvalidInput naming --sphere.
void parse_sphere(const std::string& text, Eigen::Vector3d& c, double& r) {
  const std::size_t comma = text.rfind(',');
  if (comma == std::string::npos)
    throw InvalidInput("--sphere needs cx,cy,cz,r (the centre and the radius), got '" + excerpt(text) + "'.");
  c = parse_vec3(text.substr(0, comma), "--sphere");
  char* end = nullptr;
  const std::string rs = text.substr(comma + 1);
  r = std::strtod(rs.c_str(), &end);
  if (rs.empty() || *end != '\0' || !std::isfinite(r) || !(r > 0))
    throw InvalidInput("--sphere needs a positive finite radius after the centre (cx,cy,cz,r).");
}

}  // namespace

int run_vfield_implicit(const ImplicitArgs& a, const VfStroke& stroke) {
  const auto t0 = std::chrono::steady_clock::now();
  LevelSet ls;
  std::vector<std::string> warnings;
  double diag = 0.0;
  if (!a.sphere.empty()) {
    if (!a.mesh.empty()) throw InvalidInput("Give either --mesh or --sphere, not both.");
    Eigen::Vector3d c;
    double r = 0.0;
    parse_sphere(a.sphere, c, r);
    diag = 2.0 * std::sqrt(3.0) * r;
    ls = LevelSet::sphere(c, r, std::isnan(a.voxel) ? diag / kDefaultVoxelsPerDiagonal : a.voxel);
  } else {
    if (a.mesh.empty()) throw InvalidInput("vfield needs --mesh M (or, with --implicit, --sphere cx,cy,cz,r).");
    const Mesh mesh = read_mesh(a.mesh);
    diag = bounding_box(mesh.V).diagonal();
    try {
      ls = LevelSet::from_mesh(mesh.V, mesh.F, std::isnan(a.voxel) ? diag / kDefaultVoxelsPerDiagonal : a.voxel,
                               &warnings);
    } catch (const InvalidInput& e) {
      throw InvalidInput(a.mesh + ": " + e.what());
    }
    for (const std::string& w : warnings) std::cerr << "warning: " << a.mesh << ": " << w << "\n";
  }
  const double voxelise_s = seconds_since(t0);
  MatrixX3d V;
  MatrixX3i F;
  ls.extract(V, F);
  const double volume_before = signed_volume(V, F);
  const std::int64_t voxels_before = ls.active_voxels();

  const auto t1 = std::chrono::steady_clock::now();
  const LevelSetAdvectResult res = ls.advect(stroke);
  const double stroke_s = seconds_since(t1);
  const auto t2 = std::chrono::steady_clock::now();
  ls.extract(V, F);
  const double extract_s = seconds_since(t2);
  if (F.rows() == 0) throw SolverError("the stroke left no surface in the level set; use a smaller --move or --angle.");
  const double volume_after = signed_volume(V, F);
  write_obj(a.out, make_mesh(V, F), V);
  if (a.stats) {
    nlohmann::json j;
    j["method"] = "vfield-implicit";
    j["voxel"] = ls.voxel_size();
    j["voxels_per_diagonal"] = diag / ls.voxel_size();
    j["voxels_before"] = voxels_before;
    j["voxels_after"] = ls.active_voxels();
    j["voxels_touched"] = res.voxels_touched;
    j["cfl_steps"] = res.cfl_steps;
    j["steps"] = stroke.steps.size();
    j["volume_before"] = volume_before;
    j["volume_after"] = volume_after;
    j["volume_drift"] = volume_before != 0.0 ? (volume_after - volume_before) / std::abs(volume_before) : 0.0;
    j["vertices"] = V.rows();
    j["triangles"] = F.rows();
    j["voxelise_s"] = voxelise_s;
    j["stroke_s"] = stroke_s;
    j["extract_s"] = extract_s;
    j["warnings"] = warnings;
    std::cout << j.dump() << std::endl;
  }
  return 0;
}
#else
int run_vfield_implicit(const ImplicitArgs&, const VfStroke&) {
  throw InvalidInput("--implicit needs OpenVDB, which this build of cagedeform was made without (install libopenvdb-dev and rebuild).");
}
#endif

}  // namespace cd::app
