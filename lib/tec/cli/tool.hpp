#pragma once
// Everything the tec-* programs share on the command line: CLI11 setup, the common options,
// the one error trap (message format and sysexits codes), the JSON summary, provenance.
// A tool's main() builds a Tool, adds its own options, and passes its body to run().
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tec/cli/progress.hpp"
#include "tec/io/cloud.hpp"

namespace tec::io {
class AtomicOutput;
}

namespace tec::cli {

class Tool {
 public:
  Tool(std::string name, std::string description);

  CLI::App& app() { return app_; }
  const std::string& name() const { return name_; }

  // -o/--output. "-" is stdout; then --json is refused (use --summary FILE).
  CLI::Option* add_output(std::string& path, const std::string& description, bool required = true);
  // Another option naming an output file: "-" there is checked against stdout like -o.
  void watch_output(std::string& path) { outputs_.push_back(&path); }
  // --seed N for tools where randomness enters.
  CLI::Option* add_seed(std::uint64_t default_seed = 1);

  std::uint64_t seed() const { return seed_; }
  int threads() const { return threads_; }
  bool quiet() const { return quiet_; }
  bool json() const { return json_; }
  // "<tool>: warning: <file>: <line>" on stderr for each line, unless --quiet.
  void warn(const std::string& file, const std::vector<std::string>& lines) const;
  // Progress bars and chatter: stderr is a terminal and --quiet was not given.
  bool interactive() const;
  // The progress display the command line asks for (cli/progress.hpp): lines with --progress or
  // TEC_PROGRESS, a bar on a terminal, nothing with --quiet or otherwise.
  Progress progress() const;
  // Seconds between progress lines (--progress, else TEC_PROGRESS), 0 for none.
  double progress_interval() const;

  // The summary object printed by --json / written by --summary. Tools add their figures.
  nlohmann::json& summary() { return summary_; }
  // Adds seconds since the previous mark under summary.timings.<phase>_s.
  void mark(const std::string& phase);

  // "<tool> <version> <args…>", the provenance line appended to a file's history.
  std::string history_line() const { return history_line_; }
  // Options actually used (defaults included), without output paths and plumbing options;
  // with the values a tool resolves itself (presets) in place of the given ones, so that a
  // summary, --print-config and a file's provenance replay the run.
  nlohmann::json parameters() const;
  // Sets how the tool resolves its options (called after parsing, for --print-config too):
  // a JSON object of option names (as in parameters()) and the values in effect.
  void resolve_parameters(std::function<nlohmann::json()> resolve) { resolve_ = std::move(resolve); }
  // The JSON a file's "parameters" attribute holds: {"tool": name, "parameters": parameters()}.
  std::string provenance() const;
  // Appends history_line() and sets parameters() on a cloud that is about to be written, and
  // drops the comments its input file had ("Created by Open3D"): they described that file.
  // tec-convert, whose output is that file in another format, keeps them.
  void stamp(Cloud& c, bool keep_comments = false) const;

  // Parses argv, runs body, maps every failure to a message and an exit code.
  int run(int argc, char** argv, const std::function<void()>& body);

 private:
  void emit_summary(io::AtomicOutput* file);

  std::string name_;
  CLI::App app_;
  std::vector<std::string*> outputs_;
  std::uint64_t seed_ = 1;
  int threads_ = 0;
  std::string threads_source_;
  std::string progress_arg_;  // --progress[=SECONDS] as given
  bool quiet_ = false, json_ = false, print_config_ = false;
  std::string summary_path_;
  nlohmann::json summary_ = nlohmann::json::object();
  std::function<nlohmann::json()> resolve_;
  nlohmann::json resolved_;  // resolve_'s answer, once parsed
  std::string history_line_;
  std::chrono::steady_clock::time_point start_, last_mark_;
};

// Option checks with short messages (CLI11's ranges print the limits of double).
CLI::Validator non_negative();
CLI::Validator positive();
// lo <= x <= hi, said with the limits as typed ("from 0.05 to 5"), not CLI11's "0.050000".
CLI::Validator within(double lo, double hi);

// Default thread count: OMP_NUM_THREADS, else SLURM_CPUS_PER_TASK, else the usable cores
// (affinity) less those other tasks are running on at start; `source` says which.
struct ThreadChoice {
  int threads = 1;
  std::string source;
};
ThreadChoice default_thread_choice();
int default_threads();

}  // namespace tec::cli
