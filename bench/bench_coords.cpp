// Bind cost per vertex-triangle pair of the closed-form cage coordinates, all
// through the deformer seam in one run on the same points and cage: MVC,
// Green, Wachspress and biharmonic, on armadillo's 26,002 vertices in its
// convex 152-vertex, 300-triangle ellipsoid cage (the size of the biharmonic
// paper's timing; Wachspress needs a convex cage). pairs_per_s = vertices x
// cage triangles / bind time; for biharmonic, cage_s is the part spent on
// the cage alone (its constraints and their solve) and point_pairs_per_s the
// rate of the rest. Figures, not pass/fail:
//   build/bin/bench_coords
#include <benchmark/benchmark.h>

#include <string>

#include "core/deformer.hpp"
#include "core/io/mesh_io.hpp"
#include "test_util.hpp"

namespace {

const cd::Mesh& points() {
  static const cd::Mesh m = cd::read_mesh(std::string(CAGEDEFORM_TEST_DATA) + "/armadillo.off");
  return m;
}

const cd::Control& cage() {
  static const cd::Control c = [] {
    const cd::Mesh a = cd::read_mesh(std::string(CAGEDEFORM_TEST_DATA) + "/armadillo.off");
    return cd::test::enclosing_cage(a.V, 15, 11);
  }();
  return c;
}

void BindPairs(benchmark::State& state, const char* method) {
  const cd::Deformer* d = cd::find_deformer(method);
  if (!d) {
    state.SkipWithError("method not in this build");
    return;
  }
  double cage_s = 0.0, total_s = 0.0;
  for (auto _ : state) {
    cd::Progress p;
    // The whole bind: cage set-up, coordinates, float storage.
    const cd::Binding b = d->bind(points(), cage(), {}, p);
    for (const auto& [k, v] : b.stats)
      if (k == "cage_s") cage_s += v;
    total_s += b.bind_seconds;
    benchmark::DoNotOptimize(b.dense.data());
  }
  const double pairs = static_cast<double>(points().num_vertices()) * cage().num_faces();
  state.counters["pairs_per_s"] =
      benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  if (cage_s > 0.0) {
    state.counters["cage_s"] = cage_s / state.iterations();
    state.counters["point_pairs_per_s"] = pairs * state.iterations() / (total_s - cage_s);
  }
}
BENCHMARK_CAPTURE(BindPairs, mvc, "mvc")->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK_CAPTURE(BindPairs, green, "green")->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK_CAPTURE(BindPairs, wachspress, "wachspress")->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK_CAPTURE(BindPairs, biharmonic, "biharmonic")->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
