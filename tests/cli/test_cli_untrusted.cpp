// The audit of issue 36 as tests: small inputs that cost gigabytes (config nesting, ROS 2
// declared sizes), non-regular files where a reader seeks, text that is not UTF-8, runs under
// nohup, and values --print-config must give back unchanged. Each case failed on the code the
// audit found; memory cases run under an address-space limit well below what they took, so a
// regression fails instead of swapping (not under the sanitizers: ASan reserves terabytes of
// shadow and cannot start under a limit).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "../unit/test_util.hpp"
#include "limited.hpp"
#include "run.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"

using nlohmann::json;
using namespace untrusted;

namespace {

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

// Item 4: bytes that are not UTF-8 (a file name, an option value) reached nlohmann's writer,
// which throws: --print-config aborted (134), --json exited 70 after the output was kept. They
// are written as U+FFFD now, and the run succeeds.
TEST(CliUntrusted, TextThatIsNotUtf8IsReplacedInSummariesAndConfigs) {
  TempDir d;
  const std::string name = d / "caf\xe9.ply";
  RunResult r = run_tool("tec-synth", {"-n", "300", "-o", name, "--json", "--summary", d / "s.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(name));
  const json s = json::parse(r.out);
  EXPECT_EQ(s["output"], d / "caf\xef\xbf\xbd.ply");
  EXPECT_EQ(json::parse(tec::io::read_all(d / "s.json")), s);
  r = run_tool("tec-synth", {"-n", "300", "-o", name, "--print-config"});
  EXPECT_EQ(r.status, 0) << r.err;
  r = run_tool("tec-info", {name, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["points"], 300);
}

// Item 5: under nohup (SIGHUP ignored) or in a background job (SIGINT ignored) the tools put
// their own handler in place of the ignored disposition and died on the signal (129), losing
// the run; a temporary copy of a config from a pipe stayed behind when a signal ended a run.
TEST(CliUntrusted, AnIgnoredHangupIsKeptAndASignalRemovesTheSpools) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-o", d / "s.ply", "-n", "30000", "-q"}).status, 0);
  const std::string laplace = quoted(tool_path("tec-laplace"));
  // nohup's disposition: the hangup is ignored and the run ends as if nothing happened.
  RunResult r = run_tool("/bin/bash", {"-c", "trap '' HUP; " + laplace + " " + quoted(d / "s.ply") + " --eigs 60 -o " + quoted(d / "l.h5") +
                                                 " -q & p=$!; sleep 0.3; kill -HUP $p; wait $p; echo rc=$?"});
  EXPECT_NE(r.out.find("rc=0"), std::string::npos) << r.out << r.err;
  EXPECT_TRUE(std::filesystem::exists(d / "l.h5"));
  // Not ignored: the hangup ends the run (129) and leaves neither the output nor the copy of
  // the config read from a pipe.
  const std::string tmp = d / "tmp";
  std::filesystem::create_directory(tmp);
  r = run_tool("/bin/bash", {"-c", "TMPDIR=" + quoted(tmp) + " " + laplace + " " + quoted(d / "s.ply") +
                                       " --config <(echo 'k = 40') --eigs 60 -o " + quoted(d / "m.h5") +
                                       " -q & p=$!; sleep 0.3; kill -TERM $p; wait $p; echo rc=$?"});
  EXPECT_NE(r.out.find("rc=143"), std::string::npos) << r.out << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "m.h5"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << std::filesystem::directory_iterator(tmp)->path();
}

// Item 9: `make tiny OUT="…/my results"` made stray folders and failed on quoting, and
// `submit.sh --dry-run tiny "…/a b'c"` exited 0 with every planned task failing. Both refuse
// such a folder up front, saying why, and create nothing.
TEST(CliUntrusted, FoldersTheFrontEndsCannotQuoteAreRefusedUpFront) {
  TempDir d;
  for (const std::string name : {"my results", "it's", "a\"b"}) {
    const RunResult m = run_tool("/usr/bin/make", {"-s", "-C", std::string(TEC_SHARE) + "/experiments", "tiny", "OUT=" + (d / name)});
    EXPECT_EQ(m.status, 2) << name << ": " << m.err;
    EXPECT_NE(m.err.find("a results folder whose path holds spaces, quotes or backslashes cannot be used by make"), std::string::npos) << m.err;
    const RunResult s = run_tool("/bin/sh", {std::string(TEC_SHARE) + "/slurm/submit.sh", "--dry-run", "tiny", d / name});
    EXPECT_EQ(s.status, 64) << name << ": " << s.err;
    EXPECT_NE(s.err.find("an output folder whose path holds spaces, quotes or backslashes cannot be used"), std::string::npos) << s.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

// Item 3: the contained check of an HDF5 file and the read that followed each opened it by
// name, so a file renamed over the input between them was read unchecked (h5-10.h5 swapped in:
// SIGSEGV in 14-44 % of runs), and tec-info reported one version's size with the other's
// contents. The file is opened once; the check, libhdf5 and the size all see that inode. A
// run that keeps losing the race says so (74) rather than read what it did not check.
namespace {

// Renames a new copy over `in`, in turn small, hostile, large, pausing `pause` between swaps.
class Swapper {
 public:
  Swapper(const TempDir& d, const std::string& in, std::chrono::milliseconds pause) {
    const std::string hostile = std::string(TEC_TESTDATA) + "/hostile/libhdf5/h5-10.h5";
    thread_ = std::thread([this, &d, in, pause, hostile] {
      const std::string sources[] = {d / "small.h5", hostile, d / "large.h5"};
      for (int k = 0; !stop_; ++k) {
        const std::string tmp = d / ("next" + std::to_string(k % 2));
        std::filesystem::copy_file(sources[k % 3], tmp, std::filesystem::copy_options::overwrite_existing);
        std::filesystem::rename(tmp, in);
        std::this_thread::sleep_for(pause);
      }
    });
  }
  ~Swapper() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct RaceCount {
  int read = 0, refused = 0, changed = 0;
};

RaceCount race_tec_info(const TempDir& d, std::chrono::milliseconds pause, int runs) {
  const std::string in = d / "in.h5";
  std::filesystem::copy_file(d / "small.h5", in, std::filesystem::copy_options::overwrite_existing);
  const auto small = std::filesystem::file_size(d / "small.h5"), large = std::filesystem::file_size(d / "large.h5");
  RaceCount count;
  Swapper swapper(d, in, pause);
  for (int run = 0; run < runs; ++run) {
    const RunResult r = run_tool("tec-info", {in, "--json"});
    if (r.status == 74) {
      EXPECT_NE(r.err.find("was replaced while it was being opened"), std::string::npos) << r.err;
      ++count.changed;
      continue;
    }
    if (r.status == 65) {  // the hostile file itself was pinned: refused by the check, as it should be
      EXPECT_NE(r.err.find("damaged HDF5 file"), std::string::npos) << r.err;
      ++count.refused;
      continue;
    }
    EXPECT_EQ(r.status, 0) << "run " << run << " (pause " << pause.count() << " ms): " << r.err;
    if (r.status != 0) continue;
    const json s = json::parse(r.out);
    const auto bytes = s["bytes"].get<std::uintmax_t>();
    EXPECT_TRUE(bytes == small || bytes == large) << bytes;
    EXPECT_EQ(s["points"], bytes == small ? 300 : 5000) << "run " << run << ": the size of one file, the points of another";
    ++count.read;
  }
  return count;
}

}  // namespace

TEST(CliUntrusted, AnInputReplacedWhileItIsReadIsReadAsItWasChecked) {
  TempDir d;
  ASSERT_EQ(run_tool("tec-synth", {"-n", "300", "-o", d / "small.h5", "-q"}).status, 0);
  ASSERT_EQ(run_tool("tec-synth", {"-n", "5000", "-o", d / "large.h5", "-q"}).status, 0);
  // As fast as the disk allows: every run races; none may crash or mix, whatever it ends with.
  race_tec_info(d, std::chrono::milliseconds(0), 20);
  // A swap every three runs' time (slower under the sanitizers): some runs lose a race and
  // start again, most find one file, read it if it is sound and refuse it if it is h5-10.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_tool("tec-info", {d / "large.h5", "--json"}).status, 0);
  const auto one_run = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0);
  const RaceCount slow = race_tec_info(d, 3 * one_run, 20);
  EXPECT_GT(slow.read, 0) << slow.refused << " refused, " << slow.changed << " changed";
  EXPECT_LT(slow.changed, 10) << slow.read << " read, " << slow.refused << " refused";
}

// Item 7: --print-config's output did not read back as the values in effect: CLI11 cut a
// value at '#' even inside quotes and kept backslashes, so `--topic 'a # b'` came back as
// "a and "\t" as \t. Every option of every tool and subcommand: the defaults read back byte
// for byte, and each option that takes text or a flag, set to awkward text (or on), prints a
// config that reads back as the same config.
namespace {

struct Command {
  std::string tool;
  std::vector<std::string> sub;  // empty, or the subcommand's name
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Every tec-* tool next to tec-synth, and each one's subcommands (from --help).
std::vector<Command> every_command() {
  std::vector<Command> all;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(tool_path("tec-synth")).parent_path())) {
    const std::string tool = entry.path().filename().string();
    if (tool.rfind("tec-", 0) != 0 || !entry.is_regular_file() || ::access(entry.path().c_str(), X_OK) != 0) continue;
    const std::vector<std::string> help = lines_of(run_tool(tool, {"--help"}).out);
    const auto subs = std::find(help.begin(), help.end(), "Subcommands:");
    if (subs == help.end()) all.push_back({tool, {}});
    for (auto it = subs == help.end() ? subs : subs + 1; it != help.end() && it->rfind("  ", 0) == 0; ++it)
      all.push_back({tool, {it->substr(2, it->find(' ', 2) - 2)}});
  }
  std::sort(all.begin(), all.end(), [](const Command& a, const Command& b) { return a.tool + " " + (a.sub.empty() ? "" : a.sub[0]) < b.tool + " " + (b.sub.empty() ? "" : b.sub[0]); });
  return all;
}

// A command's own long options from its --help that could hold text: name, and whether it is a flag.
std::vector<std::pair<std::string, bool>> options_of(const Command& c) {
  std::vector<std::string> args = c.sub;
  args.push_back("--help");
  std::vector<std::pair<std::string, bool>> options;
  for (const std::string& line : lines_of(run_tool(c.tool, args).out)) {
    if (line.rfind("  -", 0) != 0) continue;
    const std::size_t end = line.find(' ', 2);
    const std::string names = line.substr(2, end == std::string::npos ? std::string::npos : end - 2);
    const std::size_t at = names.find("--");
    if (at == std::string::npos) continue;
    std::string name = names.substr(at + 2);
    name = name.substr(0, name.find_first_of(",{"));
    if (name == "help" || name == "help-all" || name == "version" || name == "config" || name == "print-config" || name == "json" ||
        name == "summary" || name == "threads" || name == "quiet" || name == "progress" || name == "output")
      continue;
    const bool flag = end == std::string::npos || line.compare(end, 2, "  ") == 0;
    const std::string type = flag ? "" : line.substr(end + 1, line.find(' ', end + 1) - end - 1);
    if (type == "FLOAT" || type == "INT" || type == "UINT") continue;  // text is refused there by CLI11's conversion
    options.emplace_back(name, flag);
  }
  return options;
}

// The config a command prints with `extra` set, and the one it prints reading that back.
std::pair<RunResult, RunResult> print_and_read_back(const TempDir& d, const Command& c, const std::vector<std::string>& extra) {
  std::vector<std::string> args = c.sub;
  args.insert(args.end(), extra.begin(), extra.end());
  args.push_back("--print-config");
  const RunResult printed = run_tool(c.tool, args);
  if (printed.status != 0) return {printed, printed};
  tec::io::write_file_atomic(d / "printed.toml", printed.out);
  std::vector<std::string> again = c.sub;
  again.insert(again.end(), {"--config", d / "printed.toml", "--print-config"});
  return {printed, run_tool(c.tool, again)};
}

std::string without_history(const std::string& config) { return config.substr(config.find('\n') + 1); }

}  // namespace

TEST(CliUntrusted, PrintConfigReadsBackAsTheValuesInEffectForEveryOption) {
  TempDir d;
  const std::vector<Command> commands = every_command();
  ASSERT_GE(commands.size(), 20u);  // 12 tools and 10 subcommands of tec-bag and tec-track
  const std::string awkward = "a # b\\c\t\"d'e \xc3\xa9 [x] ;";
  int texts = 0, flags = 0;
  std::set<std::string> took_text;
  for (const Command& c : commands) {
    const std::string what = c.tool + (c.sub.empty() ? "" : " " + c.sub[0]);
    const auto [defaults, read_back] = print_and_read_back(d, c, {});
    ASSERT_EQ(defaults.status, 0) << what << ": " << defaults.err;
    ASSERT_EQ(read_back.status, 0) << what << ": " << read_back.err;
    EXPECT_EQ(without_history(read_back.out), without_history(defaults.out)) << what;
#ifdef TEC_SANITIZED
    if (c.tool != "tec-bag" && c.tool != "tec-synth") continue;  // the defaults of all; the values of two, to keep the stage short
#endif
    for (const auto& [name, flag] : options_of(c)) {
      // (text that looks like a number, "007", is the reader's unit test: tests/unit/test_config_file.cpp)
      std::vector<std::string> set = {"--" + name};
      if (!flag) set.push_back(awkward);
      const auto [printed, again] = print_and_read_back(d, c, set);
      if (printed.status != 0) continue;  // a value the option's check refuses, or a positional's name
      EXPECT_NE(without_history(printed.out), without_history(defaults.out)) << what << " --" << name << " changed nothing";
      ASSERT_EQ(again.status, 0) << what << " --" << name << ": " << again.err << "\n" << printed.out;
      EXPECT_EQ(without_history(again.out), without_history(printed.out)) << what << " --" << name;
      if (flag) ++flags;
      else ++texts, took_text.insert(what + " --" + name);
    }
  }
  EXPECT_TRUE(took_text.count("tec-bag cloud --topic")) << "tec-bag cloud --topic takes any text";
#ifdef TEC_SANITIZED
  const int at_least = 1;  // two tools' options only
#else
  const int at_least = 5;
#endif
  EXPECT_GE(texts, at_least);
  EXPECT_GE(flags, at_least);
}
