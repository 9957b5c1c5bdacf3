#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "tec/core/pool.hpp"

TEST(Pool, EveryChunkRunsExactlyOnceWhateverTheThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    for (std::int64_t count : {0, 1, 2, 7, 1000}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
      tec::parallel_chunks(count, threads, [&](std::int64_t i) { hits[std::size_t(i)].fetch_add(1); });
      for (std::int64_t i = 0; i < count; ++i) EXPECT_EQ(hits[std::size_t(i)].load(), 1) << threads << " " << count;
    }
  }
}

TEST(Pool, UsesHelperThreadsAndSurvivesManyShortCalls) {
  // Thousands of short loops, as the eigensolver runs them: no lost wake-up (a hang here is
  // the failure). Chunks of tens of microseconds: a helper wakes in time to take some (with
  // tinier ones the calling thread rightly finishes alone).
  std::atomic<int> off_main{0};
  const std::thread::id main = std::this_thread::get_id();
  long sum = 0;
  for (int call = 0; call < 2000; ++call) {
    std::vector<long> part(16, 0);
    tec::parallel_chunks(16, 2, [&](std::int64_t i) {
      if (std::this_thread::get_id() != main) off_main.fetch_add(1);
      volatile long acc = 0;
      for (int k = 0; k < 20000; ++k) acc = acc + k % 7;
      part[std::size_t(i)] = acc + i;
    });
    for (long p : part) sum += p;
  }
  long per_chunk = 0;
  for (int k = 0; k < 20000; ++k) per_chunk += k % 7;
  EXPECT_EQ(sum, 2000L * (16 * per_chunk + 120));
  EXPECT_GT(off_main.load(), 0);
}

TEST(Pool, CallsFromTwoThreadsAtOnceDoNotMix) {
  std::vector<long> a(64, 0), b(64, 0);
  std::thread other([&] {
    for (int r = 0; r < 200; ++r) tec::parallel_chunks(64, 2, [&](std::int64_t i) { b[std::size_t(i)] += 2; });
  });
  for (int r = 0; r < 200; ++r) tec::parallel_chunks(64, 2, [&](std::int64_t i) { a[std::size_t(i)] += 1; });
  other.join();
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ(a[std::size_t(i)], 200);
    EXPECT_EQ(b[std::size_t(i)], 400);
  }
}
