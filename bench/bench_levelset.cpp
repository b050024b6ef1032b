// Level-set strokes (core/levelset/level_set.hpp) on armadillo at 1/128,
// 1/256 and 1/512 of the bounding-box diagonal: seconds to voxelise, per
// stroke (a translation by r2 in 8 drag steps and a 45° bend in 8 steps,
// r2 = 0.1·diagonal, r1 = r2/2, centred on the topmost vertex), to extract
// the surface; active voxels, voxels touched (active voxels where the field
// is non-zero, summed over the CFL sub-steps), CFL sub-steps, and the
// volume change of the extracted surface. Prints one line per case.
//   build/bin/bench_levelset [voxels-per-diagonal ...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/geometry.hpp"
#include "core/levelset/level_set.hpp"
#include "test_util.hpp"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> divisions;
  for (int i = 1; i < argc; ++i) divisions.push_back(std::atof(argv[i]));
  if (divisions.empty()) divisions = {128, 256, 512};
  const cd::Mesh& m = cd::test::test_mesh("armadillo");
  const double diag = cd::bounding_box(m.V).diagonal();
  Eigen::Index top = 0;
  m.V.col(1).maxCoeff(&top);
  std::printf("armadillo: %d vertices, diagonal %.4g\n", m.num_vertices(), diag);
  std::printf("%-8s %-10s %10s %10s %12s %14s %6s %10s %10s %9s\n", "voxels", "stroke", "voxelise_s",
              "stroke_s", "active", "touched", "cfl", "extract_s", "triangles", "volume");
  for (const double div : divisions) {
    const double h = diag / div;
    auto t0 = std::chrono::steady_clock::now();
    const cd::LevelSet rest = cd::LevelSet::from_mesh(m.V, m.F, h);
    const double voxelise_s = seconds_since(t0);
    cd::MatrixX3d V;
    cd::MatrixX3i F;
    rest.extract(V, F);
    const double v0 = cd::signed_volume(V, F);
    for (int which = 0; which < 2; ++which) {
      cd::VfTool tool;
      tool.center = m.V.row(top).transpose();
      tool.r_outer = 0.1 * diag;
      tool.r_inner = 0.05 * diag;
      cd::VfStep total = cd::VfStep::translate(Eigen::Vector3d(tool.r_outer, 0, 0));
      if (which == 1) {
        tool.kind = cd::VfToolKind::Rotate;
        tool.axis = Eigen::Vector3d::UnitZ();
        tool.pivot = tool.center - Eigen::Vector3d(0.5 * tool.r_outer, 0, 0);
        total = cd::VfStep::rotate(M_PI / 4);
      }
      cd::LevelSet ls = rest;
      t0 = std::chrono::steady_clock::now();
      const cd::LevelSetAdvectResult r = ls.advect(cd::make_uniform_stroke(tool, total, 8));
      const double stroke_s = seconds_since(t0);
      t0 = std::chrono::steady_clock::now();
      ls.extract(V, F);
      const double extract_s = seconds_since(t0);
      const double v1 = cd::signed_volume(V, F);
      std::printf("1/%-6.0f %-10s %10.2f %10.2f %12lld %14lld %6d %10.2f %10lld %+8.3f%%\n", div,
                  which == 0 ? "translate" : "bend45", voxelise_s, stroke_s,
                  static_cast<long long>(ls.active_voxels()), static_cast<long long>(r.voxels_touched),
                  r.cfl_steps, extract_s, static_cast<long long>(F.rows()), 100.0 * (v1 - v0) / v0);
      std::fflush(stdout);
    }
  }
  return 0;
}
