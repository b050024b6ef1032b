// Figures for quad cages (never assertions): in one run, the bind of
// armadillo (26,002 vertices) in a 152-vertex box cage of 150 quads, by
// quad mean value coordinates and quad Green coordinates on the quads, and by
// MVC and triangle Green coordinates on the same cage split into its 300 fan
// triangles; seconds, vertex-face pairs per second (faces as each method sees
// them: quads or triangles) and the ratios QMVC/MVC and QGC/Green.
//   build/bin/bench_quads
#include <benchmark/benchmark.h>

#include <chrono>

#include "core/cage.hpp"
#include "core/geometry.hpp"
#include "core/io/mesh_io.hpp"
#include "core/methods/green.hpp"
#include "core/methods/mvc.hpp"
#include "core/methods/qgc.hpp"
#include "core/methods/qmvc.hpp"

namespace {

void QuadCageBinds(benchmark::State& state) {
  const cd::Mesh mesh = cd::read_mesh(std::string(CAGEDEFORM_TEST_DATA) + "/armadillo.off");
  const cd::Box box = cd::bounding_box(mesh.V);
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.05 * box.diagonal());
  const cd::Control cage = cd::make_box_cage(box.min - pad, box.max + pad, 5);
  using clock = std::chrono::steady_clock;
  double mvc_s = 0, qmvc_s = 0, green_s = 0, qgc_s = 0;
  for (auto _ : state) {
    cd::Progress progress;
    const auto t0 = clock::now();
    auto W = cd::mean_value_coordinates(mesh.V, cage.points, cage.faces, progress);
    const auto t1 = clock::now();
    auto Q = cd::quad_mean_value_coordinates(mesh.V, cage.points, cage.polygons, progress);
    const auto t2 = clock::now();
    auto G = cd::green_coordinates(mesh.V, cage.points, cage.faces, progress);
    const auto t3 = clock::now();
    auto QG = cd::quad_green_coordinates(mesh.V, cage.points, cage.polygons, progress);
    const auto t4 = clock::now();
    benchmark::DoNotOptimize(W.data());
    benchmark::DoNotOptimize(Q.data());
    benchmark::DoNotOptimize(G.phi.data());
    benchmark::DoNotOptimize(QG.phi.data());
    mvc_s += std::chrono::duration<double>(t1 - t0).count();
    qmvc_s += std::chrono::duration<double>(t2 - t1).count();
    green_s += std::chrono::duration<double>(t3 - t2).count();
    qgc_s += std::chrono::duration<double>(t4 - t3).count();
  }
  const double n = static_cast<double>(state.iterations());
  const double V = static_cast<double>(mesh.V.rows());
  state.counters["mvc_s"] = mvc_s / n;
  state.counters["qmvc_s"] = qmvc_s / n;
  state.counters["green_s"] = green_s / n;
  state.counters["qgc_s"] = qgc_s / n;
  state.counters["mvc_pairs_per_s"] = V * cage.faces.rows() / (mvc_s / n);
  state.counters["qmvc_pairs_per_s"] = V * cage.polygons.rows() / (qmvc_s / n);
  state.counters["green_pairs_per_s"] = V * cage.faces.rows() / (green_s / n);
  state.counters["qgc_pairs_per_s"] = V * cage.polygons.rows() / (qgc_s / n);
  state.counters["qmvc_over_mvc"] = qmvc_s / mvc_s;
  state.counters["qgc_over_green"] = qgc_s / green_s;
}
BENCHMARK(QuadCageBinds)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
