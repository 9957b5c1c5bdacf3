// libFuzzer entry: --config files are users' text, checked by tec and then read by CLI11: any
// bytes must end in a run or an error message, never a crash. Through Tool::run, the public entry.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "tec/cli/config_file.hpp"
#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"

namespace {

struct Discard : std::streambuf {
  int overflow(int c) override { return c == EOF ? 0 : c; }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  ::setenv("OMP_NUM_THREADS", "1", 1);  // else every run samples the load (about a millisecond)
  static Discard discard;
  std::cout.rdbuf(&discard);  // help, --print-config, error messages
  std::cerr.rdbuf(&discard);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The config and the run's summary, in memory, one pair per process.
  static const std::string stem = "/dev/shm/tec-fuzz-config-" + std::to_string(::getpid());
  static const std::string config = stem + ".toml", summary = stem + ".json";
  std::ofstream(config, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  tec::cli::Tool tool("tec-fuzz", "fuzzing --config");
  int n = 10;
  double alpha = 1, scale = 1;
  std::string shape = "sphere", label;
  std::vector<double> start;
  bool flag = false;
  tool.add_seed(7);
  tool.app().add_option("-n,--points", n, "points")->check(CLI::Range(1, 1000000));
  tool.app().add_option("--alpha", alpha, "alpha")->check(tec::cli::non_negative());
  tool.app().add_option("--scale", scale, "scale")->check(tec::cli::positive());
  tool.app().add_option("--shape", shape, "shape")->check(CLI::IsMember({"sphere", "disk", "torus"}));
  tool.app().add_option("--start", start, "start")->expected(3);
  tool.app().add_flag("--flag", flag, "flag");
  CLI::App* sub = tool.app().add_subcommand("sub", "a subcommand");
  sub->add_option("--label", label, "label");
  sub->add_option("--starts", start, "several");
  tool.resolve_parameters([&] { return nlohmann::json{{"points", n}, {"shape", shape}}; });
  // --summary on the command line wins over a config's, so nothing else is written.
  std::vector<std::string> args = {"tec-fuzz", "--config", config, "--summary", summary};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  (void)tool.run(int(argv.size()), argv.data(), [&] {
    tool.summary()["n"] = n;
    (void)tool.provenance();
  });
  ::unlink(config.c_str());  // a leak report ends the process before any destructor
  ::unlink(summary.c_str());
  // What the reader takes from any text, the writer gives back: each value, written as
  // --print-config writes it, reads back as the same bytes.
  try {
    for (const tec::cli::ConfigEntry& e : tec::cli::parse_config(std::string(reinterpret_cast<const char*>(data), size), "fuzz"))
      for (const std::string& v : e.values)
        if (tec::cli::parse_config("k=" + tec::cli::toml_text(v) + "\n", "again").front().values != std::vector<std::string>{v}) std::abort();
  } catch (const tec::Error&) {
  }
  return 0;
}
