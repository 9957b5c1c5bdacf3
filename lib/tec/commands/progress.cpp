#include "tec/commands/progress.hpp"

#include <cmath>
#include <cstdio>
#include <exception>

namespace tec::commands {

std::string clock_text(double seconds) {
  const long s = long(std::max(0.0, seconds) + 0.5);
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else std::snprintf(b, sizeof b, "%ld:%02ld", s / 60, s % 60);
  return b;
}

std::string seconds_text(double seconds) {
  const double t = std::max(0.0, seconds);
  char b[48];
  if (t < 9.95) std::snprintf(b, sizeof b, "%.2g s", t < 0.001 ? 0.001 : t);
  else if (t < 59.5) std::snprintf(b, sizeof b, "%.0f s", t);
  else if (t < 3600) std::snprintf(b, sizeof b, "%ld min %ld s", long(t + 0.5) / 60, long(t + 0.5) % 60);
  else std::snprintf(b, sizeof b, "%ld h %ld min", long(t + 30) / 3600, (long(t + 30) / 60) % 60);
  return b;
}

Progress::Progress(ProgressMode mode, std::string label, double interval_s)
    : mode_(mode), label_(std::move(label)), interval_s_(interval_s > 0 ? interval_s : 10) {
  if (mode_ == ProgressMode::off) return;
  // A stage that reports nothing while it runs (a factorization) still shows its time going
  // by: redrawn every second on a terminal, a line every interval in a log.
  const auto period = mode_ == ProgressMode::bar ? std::chrono::duration<double>(1.0) : std::chrono::duration<double>(interval_s_);
  ticker_ = std::thread([this, period] {
    std::unique_lock<std::mutex> lock(mu_);
    while (!stop_) {
      if (cv_.wait_for(lock, period, [this] { return stop_; })) break;
      if (!stage_.empty() && Clock::now() - last_shown_ >= std::chrono::duration_cast<Clock::duration>(period) * 0.9) show();
    }
  });
}

Progress::~Progress() {
  const bool failed = std::uncaught_exceptions() > 0;
  if (ticker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    ticker_.join();
  }
  std::lock_guard<std::mutex> lock(mu_);
  finish_stage(failed);
}

void Progress::stage(const std::string& name, std::uint64_t total) {
  if (mode_ == ProgressMode::off) return;
  std::lock_guard<std::mutex> lock(mu_);
  finish_stage(false);
  stage_ = name;
  total_ = total;
  done_ = 0;
  fraction_ = total > 0 ? 0.0 : -1.0;
  stage_start_ = last_shown_ = Clock::now();
  shown_ = false;
  if (mode_ == ProgressMode::bar) show();
}

void Progress::update(std::uint64_t done) {
  if (mode_ == ProgressMode::off) return;
  std::lock_guard<std::mutex> lock(mu_);
  done_ = done;
  if (total_ > 0) set_fraction(double(done) / double(total_));
}

void Progress::fraction(double f) {
  if (mode_ == ProgressMode::off) return;
  std::lock_guard<std::mutex> lock(mu_);
  set_fraction(f);
}

void Progress::set_fraction(double f) {
  fraction_ = f;
  // A terminal follows at up to ten redraws a second; a log gets its lines from the ticker.
  if (mode_ != ProgressMode::bar || stage_.empty()) return;
  const auto now = Clock::now();
  if (now - last_shown_ < std::chrono::milliseconds(100) && f < 1) return;  // completion always shows
  show();
}

ProgressFn Progress::sink(const std::string& prefix) {
  if (mode_ == ProgressMode::off) return {};
  return [this, prefix](const std::string& name, double f) {
    const std::string full = prefix.empty() ? name : prefix + "/" + name;
    bool same;
    {
      std::lock_guard<std::mutex> lock(mu_);
      same = full == stage_;
    }
    if (!same) stage(full);
    fraction(f);
  };
}

std::string Progress::line() const {
  const double elapsed = std::chrono::duration<double>(Clock::now() - stage_start_).count();
  std::string s = label_ + ": " + stage_;
  char b[96];
  if (fraction_ >= 0) {
    std::snprintf(b, sizeof b, " %3d%%", int(std::floor(100 * std::min(fraction_, 1.0))));
    s += b;
    if (total_ > 0) s += " (" + std::to_string(done_) + "/" + std::to_string(total_) + ")";
  }
  s += ", " + clock_text(elapsed);
  // An estimate only once there is something to extrapolate from.
  if (fraction_ > 0.02 && fraction_ < 1 && elapsed > 1) s += ", ETA " + clock_text(elapsed * (1 - fraction_) / fraction_);
  return s;
}

void Progress::show() {
  if (mode_ == ProgressMode::bar) std::fprintf(stderr, "\r%s\033[K", line().c_str());
  else std::fprintf(stderr, "%s\n", line().c_str());
  std::fflush(stderr);
  last_shown_ = Clock::now();
  shown_ = true;
}

void Progress::finish_stage(bool failed) {
  if (mode_ == ProgressMode::off || stage_.empty()) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - stage_start_).count();
  // Only the stages worth a line stay: in a log, those that outlasted a line's interval or were
  // logged; on a terminal, those that took a second or more (a quick one's line is erased).
  const bool brief = mode_ == ProgressMode::lines ? !shown_ && elapsed < interval_s_ : elapsed < 1;
  if (brief && !failed) {
    if (mode_ == ProgressMode::bar && shown_) std::fputs("\r\033[K", stderr), std::fflush(stderr);
    stage_.clear();
    return;
  }
  const std::string text = label_ + ": " + stage_ + (failed ? " stopped" : " done") + " in " + clock_text(elapsed);
  if (mode_ == ProgressMode::bar) std::fprintf(stderr, "\r%s\033[K\n", text.c_str());
  else std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
  stage_.clear();
}

}  // namespace tec::commands
