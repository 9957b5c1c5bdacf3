// Laplacian + eigenpairs together at the paper's sizes (cup ~1.5k–3k, plate ~6k points) and
// beyond; where the eigen time goes. Run: build/bench/bench_eigs --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>

#include "tec/laplace/laplace.hpp"
#include "tec/spectral/eigs.hpp"
#include "bench_common.hpp"

namespace {

const tec::Points& bowl(std::size_t n) { return tec::bench::synthetic(tec::synth::Shape::hemisphere, n, 0.05).points; }

void BM_LaplaceAndEigs(benchmark::State& s) {
  const tec::Points& p = bowl(std::size_t(s.range(0)));
  tec::spectral::EigsOptions o;
  o.k = int(s.range(1));
  tec::spectral::Eigenpairs e;
  double laplace_s = 0;
  for (auto _ : s) {
    const auto t = std::chrono::steady_clock::now();
    const tec::laplace::Result r = tec::laplace::point_cloud_laplacian(p);
    laplace_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    e = tec::spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
    benchmark::DoNotOptimize(e.values.data());
  }
  s.counters["laplace_s"] = laplace_s;
  s.counters["factor_s"] = e.seconds_factor;
  s.counters["solve_s"] = e.seconds_solve;
  s.counters["inertia_s"] = e.seconds_inertia;
  s.counters["lanczos_other_s"] = e.seconds_total - e.seconds_factor - e.seconds_solve - e.seconds_inertia;
  s.counters["solves"] = e.solves;
}

}  // namespace

BENCHMARK(BM_LaplaceAndEigs)
    ->Args({3000, 100})
    ->Args({6000, 200})
    ->Args({100000, 200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();
