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
  // The open hemisphere of radius R: one constant mode, then the pair x, y at 2/R² (Neumann at
  // the rim; the cloud's Laplacian within 5 %), residuals at the solver's tolerance.
  const double R = 0.05, exact = 2 / (R * R);
  tec::bench::expect(s, e.zero_count == 1, "one zero eigenvalue");
  tec::bench::expect(s, std::abs(e.values[1] / exact - 1) < 0.05 && std::abs(e.values[2] / exact - 1) < 0.05,
                     "lambda_1, lambda_2 within 5 % of 2/R^2 = " + std::to_string(exact) + " (" + std::to_string(e.values[1]) +
                         ", " + std::to_string(e.values[2]) + ")");
  tec::bench::expect(s, e.residuals.maxCoeff() < 1e-8, "residuals below 1e-8");
}

}  // namespace

BENCHMARK(BM_LaplaceAndEigs)
    ->Args({3000, 100})
    ->Args({6000, 200})
    ->Args({100000, 200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
TEC_BENCHMARK_MAIN()
