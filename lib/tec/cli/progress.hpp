#pragma once
// A progress line on stderr, drawn only when stderr is a terminal (Tool::interactive()).
#include <chrono>
#include <cstdint>
#include <string>

namespace tec::cli {

class Progress {
 public:
  Progress(bool enabled, std::string label, std::uint64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  void update(std::uint64_t done);  // cheap when called often: redraws at most 10 times a second

 private:
  void draw(std::uint64_t done);
  bool enabled_;
  std::string label_;
  std::uint64_t total_;
  std::chrono::steady_clock::time_point last_;
  bool drawn_ = false;
  std::uint64_t done_ = 0;
};

}  // namespace tec::cli
