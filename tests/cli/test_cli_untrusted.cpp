// The audit of issue 36 as tests: small inputs that cost gigabytes (config nesting, ROS 2
// declared sizes), non-regular files where a reader seeks, text that is not UTF-8, runs under
// nohup, and values --print-config must give back unchanged. Each case failed on the code the
// audit found; memory cases run under an address-space limit well below what they took, so a
// regression fails instead of swapping (not under the sanitizers: ASan reserves terabytes of
// shadow and cannot start under a limit).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../unit/test_util.hpp"
#include "run.hpp"
#include "tec/io/atomic.hpp"

using nlohmann::json;

namespace {

#ifdef TEC_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tool args` from a shell within `mib` MiB of address space and `seconds` of wall time
// (124 when it hangs); `setup` is shell text run first (a redirection target, a FIFO).
RunResult run_limited(const std::string& tool, const std::vector<std::string>& args, int mib = 512, int seconds = 60,
                      const std::string& redirect = "") {
  std::string cmd = kSanitized ? "" : "ulimit -v " + std::to_string(mib << 10) + "; ";
  cmd += "exec timeout " + std::to_string(seconds) + " " + quoted(tool_path(tool));
  for (const std::string& a : args) cmd += " " + quoted(a);
  RunResult r = run_tool("/bin/sh", {"-c", cmd + " " + redirect});
  split_done_line(r);
  return r;
}

// One line, "<tool>: error: <file>: …", containing `what`.
void expect_one_line(const RunResult& r, const std::string& tool, const std::string& file, const std::string& what) {
  EXPECT_EQ(r.err.rfind(tool + ": error: " + file, 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

}  // namespace

// Item 1: CLI11's config parser costs memory quadratic in a section header's depth (8,000
// levels took 2 GB, 200,000 were killed at 24 GB) and grows with each section; the text is
// bounded (size, line, depth, sections, name length) before it reaches CLI11, in every tool.
TEST(CliUntrusted, ConfigNestingSizeAndSectionsAreBoundedBeforeTheParser) {
  TempDir d;
  std::string deep = "[a";
  for (int i = 1; i < 8000; ++i) deep += ".a";
  tec::io::write_file_atomic(d / "deep.toml", deep + "]\n");
  for (const std::string tool : {"tec-synth", "tec-cover", "tec-track"}) {
    const RunResult r = run_limited(tool, {"--config", d / "deep.toml", "-o", d / "x.ply"}, 256);
    EXPECT_EQ(r.status, 65) << tool << ": " << r.err;
    expect_one_line(r, tool, d / "deep.toml", "line 1: a section name longer than 256 characters");
  }
  tec::io::write_file_atomic(d / "nested.toml", "[a.b.c.d.e]\npoints = 10\n");
  RunResult r = run_limited("tec-synth", {"--config", d / "nested.toml", "-o", d / "x.ply"}, 256);
  EXPECT_EQ(r.status, 65);
  expect_one_line(r, "tec-synth", d / "nested.toml", "line 1: a section nested deeper than 4 levels");
  tec::io::write_file_atomic(d / "key.toml", "a.b.c.d.e = 10\n");
  r = run_limited("tec-synth", {"--config", d / "key.toml", "-o", d / "x.ply"}, 256);
  EXPECT_EQ(r.status, 65);
  expect_one_line(r, "tec-synth", d / "key.toml", "line 1: a key nested deeper than 4 levels");
  std::string many;
  for (int i = 0; i < 20000; ++i) many += "[s" + std::to_string(i) + "]\nx = 1\n";
  tec::io::write_file_atomic(d / "many.toml", many);
  r = run_limited("tec-synth", {"--config", d / "many.toml", "-o", d / "x.ply"}, 256);
  EXPECT_EQ(r.status, 65);
  expect_one_line(r, "tec-synth", d / "many.toml", "line 513: more than 256 sections");
  tec::io::write_file_atomic(d / "long.toml", "points = " + repeat("1", 70000) + "\n");
  r = run_limited("tec-synth", {"--config", d / "long.toml", "-o", d / "x.ply"}, 256);
  EXPECT_EQ(r.status, 65);
  expect_one_line(r, "tec-synth", d / "long.toml", "has a line longer than 64 KiB");
  tec::io::write_file_atomic(d / "big.toml", repeat("# a comment of sixty-four bytes, many times over, to pass 1 MiB\n", 20000));
  r = run_limited("tec-synth", {"--config", d / "big.toml", "-o", d / "x.ply"}, 256);
  EXPECT_EQ(r.status, 65);
  expect_one_line(r, "tec-synth", d / "big.toml", "more than the 1 MiB a config file may be");
  // An endless stream as the config: one line, in well under a second's worth of reading.
  r = run_limited("tec-synth", {"--config", "/dev/zero", "-o", d / "x.ply"}, 256, 20);
  EXPECT_EQ(r.status, 65) << r.err;
  expect_one_line(r, "tec-synth", "/dev/zero", "has a line longer than 64 KiB");
  EXPECT_FALSE(std::filesystem::exists(d / "x.ply"));
  // What a config is for still works: a subcommand's section and a few keys.
  tec::io::write_file_atomic(d / "ok.toml", "# a run\npoints = 300\nseed = 4\n");
  r = run_limited("tec-synth", {"--config", d / "ok.toml", "-o", d / "x.ply", "--json"}, 512);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["points"], 300);
}
