#pragma once
// Fine-grained parallel loops that cost nothing when the cores are shared. OpenMP's team
// spins at every barrier (libgomp reads its wait policy once, at load time, before main), and
// the eigensolver runs thousands of sub-millisecond loops: on a busy machine the spinning
// thread takes the core that the thread it waits for needs. These helpers sleep between
// calls, and chunks are claimed one at a time, so a helper that is not scheduled leaves its
// share to the others instead of holding up the loop.
#include <cstdint>
#include <functional>

namespace tec {

// Calls fn(i) for every i in [0, count), on the calling thread and up to threads − 1 helper
// threads (created on first use, kept sleeping). Which thread runs which i is not fixed: fn
// must write results that depend on i only.
void parallel_chunks(std::int64_t count, int threads, const std::function<void(std::int64_t)>& fn);

}  // namespace tec
