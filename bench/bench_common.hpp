#pragma once
// Synthetic inputs for the benchmarks, generated once per size and kept.
#include <map>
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

}  // namespace tec::bench
