// Per-step cost of the coverage loop, naive (Φᵀ M s from scratch, O(N n_M)) and incremental,
// from the cup's size to a million points. Run: build/bench/bench_cover --benchmark_counters_tabular=true
//
// The surface is a uniformly sampled square plate of side L; its basis is the Neumann
// Laplacian's own eigenfunctions cos(aπx/L) cos(bπy/L) (λ = π²(a² + b²)/L²), so no eigensolve
// is needed even at a million points. The agent radius is 5.8 spacings, the plate's r_a/h.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "bench_common.hpp"
#include "tec/coverage/cover.hpp"
#include "tec/geometry/kdtree.hpp"

namespace {

struct Plate {
  tec::Cloud cloud;
  tec::coverage::RowMatrixXd phi;
  Eigen::VectorXd lambda, M, p;
  double h = 0;
};

const Plate& plate(std::size_t n, int k) {
  static std::map<std::pair<std::size_t, int>, std::unique_ptr<Plate>> cache;
  auto& slot = cache[{n, k}];
  if (slot) return *slot;
  slot = std::make_unique<Plate>();
  Plate& pl = *slot;
  const double L = 0.2;
  pl.cloud = tec::bench::synthetic(tec::synth::Shape::square, n, 1.0);  // side 0.2 m, z = 0
  const Eigen::Index N = pl.cloud.size();
  std::vector<std::pair<int, int>> modes;
  for (int a = 0; a < 40; ++a)
    for (int b = 0; b < 40; ++b) modes.emplace_back(a, b);
  std::stable_sort(modes.begin(), modes.end(),
                   [](auto x, auto y) { return x.first * x.first + x.second * x.second < y.first * y.first + y.second * y.second; });
  pl.phi.resize(N, k);
  pl.lambda.resize(k);
  pl.M = Eigen::VectorXd::Constant(N, L * L / double(N));
  for (int m = 0; m < k; ++m) {
    const auto [a, b] = modes[std::size_t(m)];
    pl.lambda[m] = M_PI * M_PI * (a * a + b * b) / (L * L);
    const double norm = std::sqrt((a ? 2.0 : 1.0) * (b ? 2.0 : 1.0)) / L;  // unit L² norm
    for (Eigen::Index i = 0; i < N; ++i) {
      const double x = pl.cloud.points(i, 0) + L / 2, y = pl.cloud.points(i, 1) + L / 2;
      pl.phi(i, m) = norm * std::cos(a * M_PI * x / L) * std::cos(b * M_PI * y / L);
    }
  }
  pl.p = Eigen::VectorXd::Zero(N);
  for (Eigen::Index i = 0; i < N; ++i)
    if (pl.cloud.points.row(i).head<2>().norm() < L / 4) pl.p[i] = 1;
  pl.p /= pl.p.sum();
  pl.h = tec::mean_spacing(pl.cloud.points);
  return pl;
}

// Seconds per step between step `from` and the last: set-up (k-d tree, initial sums) and the
// first steps are not counted.
double per_step_seconds(benchmark::State& s, const Plate& pl, const tec::coverage::Options& o, long from) {
  tec::coverage::Problem pr;
  pr.points = &pl.cloud.points;
  pr.phi = &pl.phi;
  pr.lambda = pl.lambda;
  pr.M = pl.M;
  pr.p = pl.p;
  pr.h = pl.h;
  std::chrono::steady_clock::time_point t0, t1;
  const auto seen = [&](const tec::coverage::StepRecord& r) {
    if (r.t == from) t0 = std::chrono::steady_clock::now();
    if (r.t == o.steps - 1) t1 = std::chrono::steady_clock::now();
  };
  const tec::coverage::Result r = tec::coverage::run_coverage(pr, {Eigen::Vector3d(0.06, 0.06, 0)}, o, seen);
  benchmark::DoNotOptimize(r.epsilon);
  // What the timed loop computed: its running ε (sums kept step by step) is the paper's
  // ‖max(p − c, 0)‖₂ / Σp of the coverage it ends with, and the incremental projection stayed
  // the full one wherever it was compared.
  const double eps = (pr.p - r.c).cwiseMax(0.0).norm() / pr.p.sum();
  tec::bench::expect(s, r.steps == o.steps && std::abs(r.epsilon - eps) <= 1e-9 * eps, "epsilon = ||max(p - c, 0)|| / sum p");
  tec::bench::expect(s, r.max_incremental_drift < 1e-9, "incremental drift below 1e-9");
  return std::chrono::duration<double>(t1 - t0).count() / double(o.steps - 1 - from);
}

void BM_CoverStep(benchmark::State& s) {
  const Plate& pl = plate(std::size_t(s.range(0)), 200);
  tec::coverage::Options o;
  o.controller = tec::coverage::Controller::diffusion;  // the paper's step, naive against incremental
  o.incremental = s.range(1) == 1;
  o.radius = 5.8 * pl.h;
  o.alpha = {{0, 10}};
  o.steps = o.incremental ? 2000 : 120;
  double per_step = 0;
  for (auto _ : s) {
    per_step = per_step_seconds(s, pl, o, o.incremental ? 200 : 20);
    s.SetIterationTime(per_step);
  }
  s.counters["us_per_step"] = 1e6 * per_step;
  s.counters["incremental"] = double(o.incremental);
}

// Each controller on the same loop (incremental source), from 1.5k to 1M points: SMC's step
// is O(n_M × neighbours) like diffusion's; multiscale's too (one fit for every level, D = G Φ_nb,
// plus the exact heat over the points within 3√τ₀ where the basis does not resolve τ₀, and a
// pass over the regions of the target); greedy adds a radius query of 5 r_a (a fixed number of
// points at a fixed r_a/h); random only the move.
void BM_ControllerStep(benchmark::State& s) {
  const Plate& pl = plate(std::size_t(s.range(0)), 200);
  tec::coverage::Options o;
  o.controller = tec::coverage::Controller(s.range(1));
  o.radius = 5.8 * pl.h;
  o.alpha = {{0, 10}};
  o.steps = 2000;
  double per_step = 0;
  for (auto _ : s) {
    per_step = per_step_seconds(s, pl, o, 200);
    s.SetIterationTime(per_step);
  }
  s.counters["us_per_step"] = 1e6 * per_step;
  s.counters["controller"] = double(s.range(1));
}

}  // namespace

BENCHMARK(BM_ControllerStep)
    ->ArgsProduct({{1500, 6000, 100000, 1000000},
                   {int(tec::coverage::Controller::multiscale), int(tec::coverage::Controller::diffusion),
                    int(tec::coverage::Controller::smc), int(tec::coverage::Controller::greedy),
                    int(tec::coverage::Controller::random)}})
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CoverStep)
    ->ArgsProduct({{1500, 6000, 100000, 1000000}, {0, 1}})
    ->UseManualTime()
    ->Iterations(1)
    ->Unit(benchmark::kMicrosecond);
TEC_BENCHMARK_MAIN()
