#pragma once
// Helpers of the issue-36 tests (test_cli_untrusted*.cpp): a tool run from a shell within an
// address-space and a time limit, and the one-line error check.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "run.hpp"

namespace untrusted {

#ifdef TEC_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

inline std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tool args` from a shell within `mib` MiB of address space (not under the sanitizers:
// ASan reserves terabytes of shadow and cannot start under a limit) and `seconds` of wall time
// (124 when it hangs); `redirect` is shell text after the command ("< /dev/zero").
inline RunResult run_limited(const std::string& tool, const std::vector<std::string>& args, int mib = 512, int seconds = 60,
                             const std::string& redirect = "", const std::vector<std::string>& env = {}) {
  std::string cmd = kSanitized ? "" : "ulimit -v " + std::to_string(mib << 10) + "; ";
  cmd += "exec timeout " + std::to_string(seconds) + " " + quoted(tool_path(tool));
  for (const std::string& a : args) cmd += " " + quoted(a);
  RunResult r = run_tool("/bin/bash", {"-c", cmd + " " + redirect}, "", "", env);
  split_done_line(r);
  return r;
}

// One line, "<tool>: error: <file>: …", containing `what`.
inline void expect_one_line(const RunResult& r, const std::string& tool, const std::string& file, const std::string& what) {
  EXPECT_EQ(r.err.rfind(tool + ": error: " + file, 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

}  // namespace untrusted
