// I/O and geometry figures at the scales users meet: the paper's clouds (1.5k–6k points) up to
// a million points. Run: build/bench/bench_io --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tec/geometry/kdtree.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5_probe.hpp"
#include "bench_common.hpp"

#ifdef TEC_BENCH_PCL
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/ply_io.h>
#endif

namespace {

const tec::Cloud& cloud(std::size_t n) {
  return tec::bench::synthetic(tec::synth::Shape::sphere, n, 0.05, tec::synth::Target::x);
}

std::string scratch(const std::string& name) { return (std::filesystem::temp_directory_path() / ("tec-bench-" + name)).string(); }

void points_counter(benchmark::State& s, std::size_t n) {
  s.counters["points/s"] = benchmark::Counter(double(n), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SynthSphere(benchmark::State& s) {
  tec::synth::Options o;
  o.n = std::size_t(s.range(0));
  for (auto _ : s) benchmark::DoNotOptimize(tec::synth::generate(o));
  points_counter(s, o.n);
}

// Writing and reading a cloud of range(0) points as `file` (its extension picks the format).
void write_bench(benchmark::State& s, const std::string& file) {
  const tec::Cloud& c = cloud(std::size_t(s.range(0)));
  const std::string path = scratch(file);
  for (auto _ : s) tec::io::write_cloud(path, c);
  points_counter(s, std::size_t(c.size()));
}

void read_bench(benchmark::State& s, const std::string& file, const tec::io::WriteOptions& o = {}) {
  const std::string path = scratch(file);
  const tec::Cloud& c = cloud(std::size_t(s.range(0)));
  tec::io::write_cloud(path, c, o);
  tec::Cloud back;
  for (auto _ : s) benchmark::DoNotOptimize(back = tec::io::read_cloud(path));
  points_counter(s, std::size_t(s.range(0)));
  // Binary formats give the points back bit for bit, text within its printed digits.
  const double tol = o.ascii ? 1e-6 * c.points.cwiseAbs().maxCoeff() : 0.0;
  tec::bench::expect(s, back.size() == c.size() && (back.points - c.points).cwiseAbs().maxCoeff() <= tol, "the points written");
}

void BM_PlyWriteBinary(benchmark::State& s) { write_bench(s, "w.ply"); }
void BM_PlyReadBinary(benchmark::State& s) { read_bench(s, "r.ply"); }
void BM_PlyReadAscii(benchmark::State& s) {
  tec::io::WriteOptions o;
  o.ascii = true;
  read_bench(s, "ra.ply", o);
}
void BM_H5Write(benchmark::State& s) { write_bench(s, "w.h5"); }
// Includes the probe's walk once per file (lib/tec/io/h5_probe: a file walked is not walked
// again while unchanged), so over many iterations the figure is the read's.
void BM_H5Read(benchmark::State& s) { read_bench(s, "r.h5"); }
// The same read without the child-process walk of libhdf5 (TEC_CONTAIN=0): the probe's cost.
void BM_H5ReadUnprobed(benchmark::State& s) {
  tec::h5::set_probing(false);
  read_bench(s, "r.h5");
  tec::h5::set_probing(true);
}

#ifdef TEC_BENCH_PCL
void BM_PclPlyReadBinary(benchmark::State& s) {  // baseline: PCL's generic PLY reader
  const std::string path = scratch("rp.ply");
  tec::io::write_cloud(path, cloud(std::size_t(s.range(0))));
  pcl::PLYReader reader;
  for (auto _ : s) {
    pcl::PCLPointCloud2 pc;
    reader.read(path, pc);
    benchmark::DoNotOptimize(pc.data.data());
  }
  points_counter(s, std::size_t(s.range(0)));
}
BENCHMARK(BM_PclPlyReadBinary)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
#endif

void BM_MeanSpacing(benchmark::State& s) {
  const tec::Cloud& c = cloud(std::size_t(s.range(0)));
  for (auto _ : s) benchmark::DoNotOptimize(tec::mean_spacing(c.points));
  points_counter(s, std::size_t(c.size()));
}

}  // namespace

BENCHMARK(BM_SynthSphere)->Arg(6000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlyWriteBinary)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlyReadBinary)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlyReadAscii)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_H5Write)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_H5Read)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
// The walk alone, on the file's bytes as an image (as from stdin: never cached), in this
// process: a fork of it, so the figure grows with what the process holds (here the clouds of
// every size, ~0.3 GB); a tool at start holds little.
void BM_H5Probe(benchmark::State& s) {
  const std::string path = scratch("p.h5");
  tec::io::write_cloud(path, cloud(std::size_t(s.range(0))));
  const std::string bytes = tec::io::read_all(path);
  for (auto _ : s) tec::h5::probe_untrusted({}, &bytes, path, {});
  points_counter(s, std::size_t(s.range(0)));
}
BENCHMARK(BM_H5Probe)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_H5ReadUnprobed)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeanSpacing)->Arg(6000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);
TEC_BENCHMARK_MAIN()
