#pragma once
// Progress of long work on stderr, in stages ("eigs/lanczos 42%, 0:12, ETA 0:17"):
//   bar    stderr is a terminal: one line redrawn, a line per finished stage;
//   lines  --progress[=SECONDS] or TEC_PROGRESS=SECONDS (a Slurm or make log): a plain line
//          every SECONDS and one per finished stage, nothing redrawn;
//   off    otherwise, and with --quiet.
// commands::RunContext::progress() makes one in the mode the command line asks for.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "tec/core/progress.hpp"

namespace tec::commands {

enum class ProgressMode { off, bar, lines };

class Progress {
 public:
  Progress(ProgressMode mode, std::string label, double interval_s = 10);
  ~Progress();  // closes the last stage ("stopped" when unwinding from an error)
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Starts a stage of `total` units (0: its fraction comes from fraction(), or is unknown);
  // the stage before it is reported finished.
  void stage(const std::string& name, std::uint64_t total = 0);
  void update(std::uint64_t done);  // cheap when called often
  void fraction(double f);          // negative: unknown
  // For library calls: a stage name that changes starts a new stage, "NAME" under `prefix/`.
  ProgressFn sink(const std::string& prefix = "");
  ProgressMode mode() const { return mode_; }

 private:
  using Clock = std::chrono::steady_clock;
  // These three expect mu_ held.
  void finish_stage(bool failed);
  void set_fraction(double f);
  void show();
  std::string line() const;

  ProgressMode mode_;
  std::string label_, stage_;
  double interval_s_;
  std::uint64_t total_ = 0, done_ = 0;
  double fraction_ = -1;
  Clock::time_point stage_start_, last_shown_;
  bool shown_ = false;  // the current stage has been drawn (bar) or logged (lines)
  // The ticker redraws (bar) or logs (lines) while a stage reports nothing.
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread ticker_;
};

// "m:ss" (or "h:mm:ss").
std::string clock_text(double seconds);
// "0.31 s", "42 s", "2 min 5 s", "1 h 2 min": a run's length, read at a glance.
std::string seconds_text(double seconds);

}  // namespace tec::commands
