// Cold against warm binds, as a user binds (figures, never assertions).
//
// A user's bind is cold: the weight matrix is a fresh allocation whose pages
// the kernel faults in as the threads write them (the command line binds once
// per process; the editor after freeing the previous binding). The warm
// figure reuses memory that is already mapped. Both run d->bind() on
// armadillo (26,002 vertices) in its 256-triangle ellipsoid cage, in one
// process: cold with glibc's mmap threshold pinned at 128 KiB (every big
// allocation is a fresh mmap, every free a munmap), warm with the threshold
// and the trim threshold raised so freed blocks stay mapped and are reused.
//   build/bin/bench_cold
#include <benchmark/benchmark.h>
#include <malloc.h>

#include "core/deformer.hpp"
#include "core/lattice.hpp"
#include "test_util.hpp"

namespace {

const cd::Mesh& armadillo() { return cd::test::test_mesh("armadillo"); }

const cd::Control& control_for(const std::string& method) {
  static const cd::Control cage = cd::test::enclosing_cage(armadillo().V);
  static const cd::Control lattice = cd::make_lattice(cd::fit_lattice(armadillo().V, {6, 6, 6}));
  return method.rfind("ffd", 0) == 0 ? lattice : cage;
}

void set_cold(bool cold) {
  if (cold) {
    mallopt(M_MMAP_THRESHOLD, 128 * 1024);
    mallopt(M_TRIM_THRESHOLD, 128 * 1024);
  } else {
    mallopt(M_MMAP_THRESHOLD, 512 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
  }
  malloc_trim(0);
}

// state.range(0): 1 cold, 0 warm. name: a method's name, ffd (Bernstein) or
// ffd-bspline.
void Bind(benchmark::State& state, const std::string& name) {
  const bool cold = state.range(0) != 0;
  const std::string method = name.rfind("ffd", 0) == 0 ? "ffd" : name;
  const cd::Deformer* d = cd::find_deformer(method);
  cd::BindOptions o;
  o.grid = 32;
  o.basis = name == "ffd-bspline" ? "bspline" : "bernstein";
  const cd::Control& rest = control_for(name);
  set_cold(cold);
  {  // one bind first, so the warm runs find their memory mapped
    cd::Progress p;
    benchmark::DoNotOptimize(d->bind(armadillo(), rest, o, p));
  }
  double seconds = 0.0;
  for (auto _ : state) {
    cd::Progress p;
    const auto t0 = std::chrono::steady_clock::now();
    cd::Binding b = d->bind(armadillo(), rest, o, p);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(b.dense.data());
    state.PauseTiming();
    b = cd::Binding();  // freed outside the timed region
    state.ResumeTiming();
  }
  set_cold(false);
  const double faces = rest.is_lattice() ? rest.num_points() : rest.num_faces();
  state.counters["pairs_per_s"] = armadillo().num_vertices() * faces * state.iterations() / seconds;
  state.counters["cold"] = cold;
}

void MvcBind(benchmark::State& s) { Bind(s, "mvc"); }
void GreenBind(benchmark::State& s) { Bind(s, "green"); }
void HarmonicBind32(benchmark::State& s) { Bind(s, "harmonic"); }
void FfdBernsteinBind(benchmark::State& s) { Bind(s, "ffd"); }
void FfdBsplineBind(benchmark::State& s) { Bind(s, "ffd-bspline"); }
void QmvcBind(benchmark::State& s) { Bind(s, "qmvc"); }
void WachspressBind(benchmark::State& s) { Bind(s, "wachspress"); }
void BiharmonicBind(benchmark::State& s) { Bind(s, "biharmonic"); }
BENCHMARK(MvcBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(GreenBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(HarmonicBind32)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(FfdBernsteinBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(FfdBsplineBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(QmvcBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(WachspressBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(BiharmonicBind)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
