#pragma once
// What long library calls (the Laplacian, the eigensolve) report as they go: the stage they
// are in and how far through it, for cli::Progress to show. Empty: nobody listens.
#include <functional>
#include <string>

namespace tec {

// fraction in [0, 1]; negative when the stage cannot tell (a factorization).
using ProgressFn = std::function<void(const std::string& stage, double fraction)>;

inline void report(const ProgressFn& f, const std::string& stage, double fraction) {
  if (f) f(stage, fraction);
}

}  // namespace tec
