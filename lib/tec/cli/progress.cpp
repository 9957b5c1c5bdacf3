#include "tec/cli/progress.hpp"

#include <cstdio>

namespace tec::cli {

Progress::Progress(bool enabled, std::string label, std::uint64_t total)
    : enabled_(enabled), label_(std::move(label)), total_(total), last_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (enabled_ && drawn_) {
    draw(done_);  // where it got to: a failed run does not jump to 100%
    std::fputs("\n", stderr);
  }
}

void Progress::update(std::uint64_t done) {
  done_ = done;
  if (!enabled_) return;
  if (done == total_) {  // always show completion
    draw(done);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(done);
}

void Progress::draw(std::uint64_t done) {
  const double frac = total_ ? double(done) / double(total_) : 1.0;
  const int width = 30, filled = int(frac * width + 0.5);
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %llu/%llu", label_.c_str(), filled, "==============================",
               width - filled, "", int(frac * 100 + 0.5), static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total_));
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace tec::cli
