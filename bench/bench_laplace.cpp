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
  tec::laplace::Result r;
  for (auto _ : s) {
    r = tec::laplace::point_cloud_laplacian(p, o);
    t = r.seconds;
    benchmark::DoNotOptimize(r.op.C.nonZeros());
  }
  // The weak Laplacian of a closed unit sphere: symmetric, constants in its kernel, and its
  // lumped mass the sphere's area 4π (the cloud's sampling within 2 %).
  const Eigen::SparseMatrix<double> Ct = r.op.C.transpose();
  const double scale = r.op.C.diagonal().maxCoeff();
  tec::bench::expect(s, (Ct - r.op.C).cwiseAbs().sum() <= 1e-12 * scale * double(r.op.C.nonZeros()), "C symmetric");
  tec::bench::expect(s, (r.op.C * Eigen::VectorXd::Ones(p.rows())).cwiseAbs().maxCoeff() <= 1e-9 * scale, "C 1 = 0");
  tec::bench::expect(s, std::abs(r.op.M.sum() / (4 * M_PI) - 1) < 0.02, "sum M within 2 % of 4 pi");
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
TEC_BENCHMARK_MAIN()
