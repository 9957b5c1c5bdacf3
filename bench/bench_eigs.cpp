// Laplacian + eigenpairs together at the paper's sizes (cup ~1.5k–3k, plate ~6k points) and
// beyond; where the eigen time goes. Run: build/bench/bench_eigs --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <map>

#include "tec/laplace/laplace.hpp"
#include "tec/spectral/blas.hpp"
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

// One Gram–Schmidt pass of a block of b vectors against a basis of j (n rows): h = Vᵀ G, then
// G −= V h, in OpenBLAS, as the block solver runs it (b = 1: dgemv, as single-vector Lanczos).
// The rate is what bench/eigs_block.py prices the orthogonalization floor at.
void BM_BasisPass(benchmark::State& s) {
  const long n = long(s.range(0)), j = long(s.range(1)), b = long(s.range(2));
  const Eigen::MatrixXd V = Eigen::MatrixXd::Random(n, j) / std::sqrt(double(n) / 3);  // columns near unit length
  Eigen::MatrixXd G = Eigen::MatrixXd::Random(n, b), h(j, b);
  for (auto _ : s) {
    if (b == 1) {
      tec::spectral::blas::gemv(true, n, j, 1.0, V.data(), n, G.data(), 0.0, h.data());
      tec::spectral::blas::gemv(false, n, j, -1.0, V.data(), n, h.data(), 1.0, G.data());
    } else {
      tec::spectral::blas::gemm_tn(j, b, n, 1.0, V.data(), n, G.data(), n, 0.0, h.data(), j);
      tec::spectral::blas::gemm(n, b, j, -1.0, V.data(), n, h.data(), j, 1.0, G.data(), n);
    }
    benchmark::DoNotOptimize(G.data());
  }
  s.counters["GFLOPs"] = benchmark::Counter(4.0 * double(n) * double(j) * double(b) * double(s.iterations()) / 1e9,
                                            benchmark::Counter::kIsRate);
  tec::bench::expect(s, G.allFinite(), "the pass stays finite");
}

}  // namespace

BENCHMARK(BM_BasisPass)
    ->ArgsProduct({{6000, 30000, 100000}, {100, 300, 550}, {1, 8, 64}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LaplaceAndEigs)
    ->Args({3000, 100})
    ->Args({6000, 200})
    ->Args({100000, 200})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
TEC_BENCHMARK_MAIN()
