// The robust Laplacian at the paper's scales and up to a million points, time per stage.
// Run: build/bench/bench_laplace --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <map>

#include "tec/laplace/laplace.hpp"
#include "bench_common.hpp"

namespace {

const tec::Points& sphere(std::size_t n) { return tec::bench::synthetic(tec::synth::Shape::sphere, n).points; }

void run(benchmark::State& s, tec::laplace::Compat compat) {
  const tec::Points& p = sphere(std::size_t(s.range(0)));
  tec::laplace::Options o;
  o.compat = compat;
  tec::laplace::Timings t;
  for (auto _ : s) {
    const tec::laplace::Result r = tec::laplace::point_cloud_laplacian(p, o);
    t = r.seconds;
    benchmark::DoNotOptimize(r.op.C.nonZeros());
  }
  s.counters["reorder_s"] = t.reorder;
  s.counters["knn_s"] = t.knn;
  s.counters["normals_s"] = t.normals;
  s.counters["fans_s"] = t.fans;
  s.counters["cover_s"] = t.cover;
  s.counters["flips_s"] = t.flips;
  s.counters["assembly_s"] = t.assembly;
}

void BM_Laplace(benchmark::State& s) { run(s, tec::laplace::Compat::none); }
void BM_LaplaceCompat(benchmark::State& s) { run(s, tec::laplace::Compat::robust_laplacian); }

}  // namespace

BENCHMARK(BM_Laplace)->Arg(1500)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LaplaceCompat)->Arg(1500)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
