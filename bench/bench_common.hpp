#pragma once
// Synthetic inputs for the benchmarks, generated once per size and kept; and the check each
// benchmark makes of what it timed: a benchmark that measured a wrong result measured nothing,
// so it states the property its result must have and the program fails (exit 1) without it.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include "tec/synth/synth.hpp"

namespace tec::bench {

// A tec-synth cloud (random order: the worst case for memory locality).
inline const Cloud& synthetic(synth::Shape shape, std::size_t n, double radius = 1.0,
                              synth::Target target = synth::Target::none) {
  static std::map<std::tuple<int, std::size_t, double, int>, Cloud> cache;
  const auto key = std::make_tuple(int(shape), n, radius, int(target));
  auto it = cache.find(key);
  if (it == cache.end()) {
    synth::Options o;
    o.shape = shape;
    o.n = n;
    o.radius = radius;
    o.target = target;
    it = cache.emplace(key, synth::generate(o)).first;
  }
  return it->second;
}

inline int& failures() {
  static int n = 0;
  return n;
}

// The result of this benchmark has the property `what` (else it is reported and the run fails).
inline void expect(benchmark::State& s, bool ok, const std::string& what) {
  if (ok) return;
  ++failures();
  std::fprintf(stderr, "wrong result: not %s\n", what.c_str());
  s.SkipWithError(("wrong result: not " + what).c_str());
}

}  // namespace tec::bench

// BENCHMARK_MAIN, and exit 1 when a benchmark's result failed its check.
#define TEC_BENCHMARK_MAIN()                                                                  \
  int main(int argc, char** argv) {                                                           \
    benchmark::Initialize(&argc, argv);                                                       \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;                         \
    benchmark::RunSpecifiedBenchmarks();                                                      \
    benchmark::Shutdown();                                                                    \
    if (tec::bench::failures() > 0) std::fprintf(stderr, "%d result(s) failed their check\n", \
                                                 tec::bench::failures());                     \
    return tec::bench::failures() > 0 ? 1 : 0;                                                \
  }
