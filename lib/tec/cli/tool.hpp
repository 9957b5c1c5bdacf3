#pragma once
// Everything the tec-* programs share on the command line: CLI11 setup, the common options,
// the one error trap (message format and sysexits codes), the JSON summary, provenance.
// A tool's main() builds a Tool, adds its own options, and passes its body to run(); the body
// calls one commands::run_*_command with the Tool as its run context.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/error.hpp"

namespace tec::io {
class AtomicOutput;
class TempFile;
}  // namespace tec::io

namespace tec::cli {

class Tool : public commands::RunContext {
 public:
  Tool(std::string name, std::string description);
  ~Tool() override;

  CLI::App& app() { return app_; }
  const std::string& name() const override { return name_; }

  // -o/--output. "-" is stdout; then --json is refused (use --summary FILE).
  CLI::Option* add_output(std::string& path, const std::string& description, bool required = true);
  // Another option naming an output file: "-" there is checked against stdout like -o.
  void watch_output(std::string& path) { outputs_.push_back(&path); }
  // --seed N for tools where randomness enters.
  CLI::Option* add_seed(std::uint64_t default_seed = 1);

  std::uint64_t seed() const override { return seed_; }
  int threads() const { return threads_; }
  bool quiet() const override { return quiet_; }
  bool json() const { return json_; }
  bool summary_on_stdout() const override { return json_; }
  // "<tool>: warning: <file>: <line>" on stderr for each line, unless --quiet.
  void warn(const std::string& file, const std::vector<std::string>& lines) const override;
  // Progress bars and chatter: stderr is a terminal and --quiet was not given.
  bool interactive() const;
  // The progress display the command line asks for (cli/progress.hpp): lines with --progress or
  // TEC_PROGRESS, a bar on a terminal, nothing with --quiet or otherwise.
  commands::Progress progress() const override;
  // Seconds between progress lines (--progress, else TEC_PROGRESS), 0 for none.
  double progress_interval() const override;

  // The summary object printed by --json / written by --summary. Tools add their figures.
  nlohmann::json& summary() override { return summary_; }

  // "<tool> <version> <args…>", the provenance line appended to a file's history.
  std::string history_line() const override { return history_line_; }
  // Options actually used (defaults included), without output paths and plumbing options;
  // with the values a tool resolves itself (presets) in place of the given ones, so that a
  // summary, --print-config and a file's provenance replay the run.
  nlohmann::json parameters() const;
  // Sets how the tool resolves its options (called after parsing, for --print-config too):
  // a JSON object of option names (as in parameters()) and the values in effect.
  void resolve_parameters(std::function<nlohmann::json()> resolve) { resolve_ = std::move(resolve); }
  // The JSON a file's "parameters" attribute holds: {"tool": name, "parameters": parameters()}.
  std::string provenance() const override;

  // Parses argv, runs body, maps every failure to a message and an exit code: the steps below,
  // in order, each returning an exit code when the run ends there (help, a usage error).
  int run(int argc, char** argv, const std::function<void()>& body);

 private:
  std::optional<int> parse(int argc, char** argv);  // the config file checked, then argv
  std::optional<int> resolve();                     // presets and environment, once parsed
  std::optional<int> print_config() const;          // --print-config
  std::optional<int> check_outputs() const;         // stdout for at most one thing
  int execute(const std::function<void()>& body);  // the body, the summary, stdout flushed
  void show_thread_default();  // --help shows the count a run would take now
  int error(const std::string& message, Exit code) const;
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
  std::string config_path_;  // --config as given, for messages
  std::unique_ptr<io::TempFile> config_copy_;  // what CLI11 reads for a --config that is not a regular file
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
// The cores other work keeps busy, in this process's share of the machine, from the tasks
// running (this process included; running_in_most of the samples) and the last minute's load
// average: none on a quiet machine (a load under 0.5: the other tools of a pipeline starting
// alongside do not count), else the other running tasks, at most the load, scaled to the
// usable cores.
int busy_from_load(long running, double minute, int usable, long online);
// The running-task count seen in at least half of the samples (the median, the lower one of an even count):
// work that keeps a core busy is running at every sample, a passing task at one or two.
long running_in_most(std::vector<long> samples);
int default_threads();

}  // namespace tec::cli
