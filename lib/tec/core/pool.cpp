#include "tec/core/pool.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace tec {
namespace {

class Pool {
 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : helpers_) t.join();
  }

  void run(std::int64_t count, int threads, const std::function<void(std::int64_t)>& fn) {
    std::lock_guard<std::mutex> serial(call_);  // one loop at a time (callers may be threads too)
    const int helpers = int(std::min<std::int64_t>(threads, count)) - 1;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (int(helpers_.size()) < helpers) helpers_.emplace_back([this] { serve(); });
      fn_ = &fn;
      count_ = count;
      next_.store(0);
      wanted_ = helpers;
      claimed_ = 0;
      open_ = true;
      ++generation_;
    }
    wake_.notify_all();
    work();
    // Wait only for helpers that took a chunk; one not yet awake finds the call closed.
    std::unique_lock<std::mutex> lock(mutex_);
    open_ = false;
    done_.wait(lock, [&] { return running_ == 0; });
    fn_ = nullptr;
  }

 private:
  void work() {
    for (std::int64_t i; (i = next_.fetch_add(1)) < count_;) (*fn_)(i);
  }
  void serve() {
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && open_ && claimed_ < wanted_); });
      if (stop_) return;
      seen = generation_;
      ++claimed_;
      ++running_;
      lock.unlock();
      work();
      lock.lock();
      if (--running_ == 0) done_.notify_one();
    }
  }

  std::mutex call_, mutex_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> helpers_;
  const std::function<void(std::int64_t)>* fn_ = nullptr;
  std::int64_t count_ = 0;
  std::atomic<std::int64_t> next_{0};
  int wanted_ = 0, claimed_ = 0, running_ = 0;
  std::uint64_t generation_ = 0;
  bool open_ = false, stop_ = false;
};

}  // namespace

void parallel_chunks(std::int64_t count, int threads, const std::function<void(std::int64_t)>& fn) {
  if (count <= 0) return;
  if (threads <= 1 || count == 1) {
    for (std::int64_t i = 0; i < count; ++i) fn(i);
    return;
  }
  static Pool pool;
  pool.run(count, threads, fn);
}

}  // namespace tec
