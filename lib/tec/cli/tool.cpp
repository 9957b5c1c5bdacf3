#include "tec/cli/tool.hpp"

#include <malloc.h>
#include <omp.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <new>
#include <thread>
#include <vector>

#include "tec/cli/config_file.hpp"
#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/version.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/h5.hpp"
#include "tec/io/temp_file.hpp"

namespace tec::cli {
namespace {

int positive_env(const char* name) {
  const char* v = std::getenv(name);
  if (!v) return 0;
  auto n = parse_int(trim(v));
  return n && *n > 0 ? int(*n) : 0;
}

// Options that steer the tool rather than the computation stay out of parameters().
bool is_plumbing(const CLI::Option* o) {
  for (const char* n : {"help", "version", "config", "json", "summary", "threads", "quiet", "progress", "output", "print-config"})
    if (o->check_lname(n)) return true;
  return false;
}

nlohmann::json typed(const std::string& s) {
  if (auto i = parse_int(s)) return *i;
  if (auto d = parse_double(s)) return *d;
  if (s == "true") return true;
  if (s == "false") return false;
  return s;
}

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~") == std::string::npos) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c == '\n' ? ' ' : c);
  return out + "'";
}

// The file given to --config, if any, and where: CLI11 reads it during parse; it is read and
// checked here first.
struct ConfigArgument {
  std::string path;
  int index = -1;       // of the argv element that holds the path
  bool joined = false;  // "--config=PATH" rather than "--config PATH"
};

ConfigArgument config_argument(int argc, char** argv) {
  ConfigArgument c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "--config" && i + 1 < argc) c = {argv[i + 1], i + 1, false}, ++i;
    else if (starts_with(a, "--config=")) c = {a.substr(9), i, true};
  }
  return c;
}

// The tool's input files, for messages that concern no particular one (out of memory).
std::string first_input(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options())
    if (o->get_positional() && !o->results().empty()) return o->results().front();
  for (const CLI::App* sub : app.get_subcommands()) {
    const std::string in = first_input(*sub);
    if (!in.empty()) return in;
  }
  return "";
}

// Unknown keys in a config file are errors (a misspelt key would otherwise change nothing).
void refuse_config_extras(CLI::App& app) {
  app.allow_config_extras(CLI::config_extras_mode::error);
  for (CLI::App* sub : app.get_subcommands({})) refuse_config_extras(*sub);
}

// A repeatable option takes one argument per occurrence: CLI11's default lets a vector option
// swallow the words after it, so `--start 0,0,0 IN.h5` took the input as a second start.
void one_value_per_occurrence(CLI::App& app) {
  for (CLI::Option* o : app.get_options())
    if (!o->get_positional() && o->get_expected_min() == 1 && o->get_expected_max() > 1) o->allow_extra_args(false);
  for (CLI::App* sub : app.get_subcommands({})) one_value_per_occurrence(*sub);
}

// CLI11 writes each check's description into an option's type in --help
// ("INT:a thread count from 1 to 4096=2"); the help shows the type and the default, and the
// descriptions say the ranges where they matter (a value out of range is refused with them).
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty() || opt->get_type_size() == 0) return CLI::Formatter::make_option_opts(opt);
    std::string type = opt->get_type_name();
    type = type.substr(0, type.find(':'));
    std::string out;
    if (!type.empty()) out += " " + type;
    if (!opt->get_default_str().empty()) out += " (default " + opt->get_default_str() + ")";
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) out += " ...";
    if (opt->get_required()) out += " REQUIRED";
    return out;
  }
};

}  // namespace

CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto v = parse_double(s);
        return v && *v >= 0 && std::isfinite(*v) ? "" : "must be a number >= 0, not '" + s + "'";
      },
      "NUMBER>=0");
}

CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto v = parse_double(s);
        return v && *v > 0 && std::isfinite(*v) ? "" : "must be a number > 0, not '" + s + "'";
      },
      "NUMBER>0");
}

CLI::Validator within(double lo, double hi) {
  const std::string range = format_significant(lo, 6) + " to " + format_significant(hi, 6);
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        const auto v = parse_double(s);
        return v && *v >= lo && *v <= hi ? "" : "must be a number from " + range + ", not '" + s + "'";
      },
      "NUMBER in " + format_significant(lo, 6) + ".." + format_significant(hi, 6));
}

namespace {

// Cores this process may run on (taskset, cgroup cpusets), not all the machine has.
int usable_cores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// Tasks running right now (/proc/loadavg "0.32 1.55 1.84 3/345 1234": 3, this process
// included) and the last minute's load average; false if unreadable.
bool read_loadavg(long& running, double& minute) {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return false;
  double l5 = 0, l15 = 0;
  long total = 0;
  const bool ok = std::fscanf(f, "%lf %lf %lf %ld/%ld", &minute, &l5, &l15, &running, &total) == 5;
  std::fclose(f);
  return ok;
}

// Cores other work keeps busy, in this process's share of the machine: the tasks seen running
// in two of three samples 0.3 ms apart (a busy loop is running at every one; the
// tool that ran just before in a pipeline, make, a kernel worker show in one or two, and
// counting those, as the most seen once did, chose one thread on a quiet machine in 4 runs
// of 5), but no more than the last minute's load average; with a load under 0.5 nothing is
// sampled.
int busy_cores(int usable) {
  long running = 0;
  double minute = 0;
  if (!read_loadavg(running, minute) || minute < 0.5) return 0;
  std::vector<long> seen = {running};
  for (int sample = 1; sample < 3; ++sample) {
    std::this_thread::sleep_for(std::chrono::microseconds(300));
    long now = 0;
    double m = 0;
    if (read_loadavg(now, m)) seen.push_back(now);
  }
  return busy_from_load(running_in_most(seen), minute, usable, std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

}  // namespace

long running_in_most(std::vector<long> samples) {
  if (samples.empty()) return 1;
  std::sort(samples.begin(), samples.end());
  // The largest count that at least half the samples (rounded up) reached.
  return samples[(samples.size() - 1) / 2];
}

int busy_from_load(long running, double minute, int usable, long online) {
  if (minute < 0.5 || running <= 1) return 0;
  const double busy = std::min(double(running - 1), minute);
  return int(std::lround(busy * std::min<double>(usable, double(online)) / double(online)));
}

ThreadChoice default_thread_choice() {
  if (const int n = positive_env("OMP_NUM_THREADS")) return {std::min(n, 4096), "OMP_NUM_THREADS"};
  // A Slurm allocation's cores are this job's whatever else runs on the node.
  if (const int n = positive_env("SLURM_CPUS_PER_TASK")) return {std::min(n, 4096), "SLURM_CPUS_PER_TASK"};
  // Threads on cores that other work is using make every parallel loop wait for a thread the
  // scheduler is not running: on a busy machine one thread is faster.
  const int usable = usable_cores(), busy = busy_cores(usable);
  if (busy > 0) return {std::max(1, usable - busy), "free cores (" + std::to_string(usable) + " usable, " + std::to_string(busy) + " busy)"};
  return {usable, "all cores"};
}

int default_threads() { return default_thread_choice().threads; }

Tool::Tool(std::string name, std::string description) : name_(std::move(name)), app_(std::move(description), name_) {
  app_.set_version_flag("--version", name_ + " (tec) " + kVersion, "Print the version and exit");
  app_.set_config("--config", "", "Read options from a TOML or INI file (see --print-config)");
  app_.add_flag("--print-config", print_config_, "Print the options in effect as a config file and exit");
  app_.add_flag("--json", json_, "Print a JSON summary of the run on stdout");
  app_.add_option("--summary", summary_path_, "Write the JSON summary to FILE ('-' = stdout)")->type_name("FILE");
  // The default count is chosen when the run starts (execute), not here: sampling the load
  // costs a few milliseconds that --version, --print-config and a failed parse need not pay.
  app_.add_option("--threads", threads_,
                  "Worker threads (default: OMP_NUM_THREADS, else SLURM_CPUS_PER_TASK, else the cores not busy at start)")
      ->check(CLI::Range(1, 4096, "a thread count from 1 to 4096"));
  app_.add_flag("-q,--quiet", quiet_, "No progress or notes on stderr");
  // A flag with an optional =SECONDS (CLI11 reads a flag's value as an integer: parsed here).
  app_.add_flag("--progress{10}", progress_arg_,
                "Progress as plain lines on stderr, every SECONDS (--progress=SECONDS; default 10) and per finished "
                "stage, for logs (also TEC_PROGRESS=SECONDS); a terminal gets a redrawn line without it")
      ->check([](const std::string& v) {
        const auto d = parse_double(v);
        return d && *d >= 0.1 && *d <= 86400 ? std::string() : "want seconds from 0.1 to 86400, not '" + v + "'";
      });
  app_.formatter(std::make_shared<Formatter>());
  app_.get_formatter()->column_width(30);
  app_.footer("Exit status: 0 ok, 64 usage, 65 bad input data, 66 input missing, 70 internal error,\n"
              "73 cannot create output, 74 I/O error. See " + name_ + "(1) and tec-formats(5).");
}

CLI::Option* Tool::add_output(std::string& path, const std::string& description, bool required) {
  outputs_.push_back(&path);
  auto* o = app_.add_option("-o,--output", path, description)->type_name("FILE");
  if (required) o->required();
  return o;
}

CLI::Option* Tool::add_seed(std::uint64_t default_seed) {
  seed_ = default_seed;
  return app_.add_option("--seed", seed_, "Random seed; the same seed gives the same bytes")->capture_default_str();
}

bool Tool::interactive() const { return !quiet_ && ::isatty(STDERR_FILENO); }

void Tool::warn(const std::string& file, const std::vector<std::string>& lines) const {
  if (quiet_) return;
  for (const std::string& w : lines) std::cerr << name_ << ": warning: " << file << ": " << w << "\n";
}

double Tool::progress_interval() const {
  if (!progress_arg_.empty()) return parse_double(progress_arg_).value_or(10);
  const char* v = std::getenv("TEC_PROGRESS");
  if (!v || !*v) return 0;
  const auto d = parse_double(v);
  return d && *d > 0 ? *d : 0;  // (validated at parse time: run() refuses a malformed one)
}

commands::Progress Tool::progress() const {
  const double every = progress_interval();
  using commands::ProgressMode;
  const ProgressMode mode = quiet_ ? ProgressMode::off : every > 0 ? ProgressMode::lines : interactive() ? ProgressMode::bar : ProgressMode::off;
  return commands::Progress(mode, name_, every);
}

namespace {

// The options of one (sub)command as given or defaulted; a parsed subcommand's own, nested
// under its name (tec-track simulate: {"simulate": {...}}), as a config file's section holds them.
// `typed`: numbers and true/false as JSON numbers and booleans (the summary); otherwise every
// value as the text CLI11 holds (--print-config, which must give back "007" as "007").
nlohmann::json options_of(const CLI::App& app, bool typed_values = true) {
  nlohmann::json p = nlohmann::json::object();
  for (const CLI::Option* o : app.get_options()) {
    if (is_plumbing(o)) continue;
    std::string key = o->get_lnames().empty() ? o->get_name(true, false) : o->get_lnames().front();
    if (key.empty()) continue;
    if (o->get_expected_max() == 0) {  // a flag: its value, which a config file may set to false
      p[key] = o->count() > 0 && o->as<bool>();
      continue;
    }
    std::vector<std::string> vals = o->count() > 0 ? o->results() : std::vector<std::string>{};
    if (vals.empty()) {
      if (o->get_default_str().empty()) continue;
      vals = {o->get_default_str()};
    }
    const auto value = [&](const std::string& v) { return typed_values ? typed(v) : nlohmann::json(v); };
    if (vals.size() == 1 && o->get_expected_max() <= 1) p[key] = value(vals[0]);
    else {
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& v : vals) arr.push_back(value(v));
      p[key] = arr;
    }
  }
  for (const CLI::App* sub : app.get_subcommands()) p[sub->get_name()] = options_of(*sub, typed_values);
  return p;
}

}  // namespace

nlohmann::json Tool::parameters() const {
  nlohmann::json p = options_of(app_);
  for (const auto& [key, value] : resolved_.items()) p[key] = value;
  return p;
}

std::string Tool::provenance() const { return limits::json_text(nlohmann::json{{"tool", name_}, {"parameters", parameters()}}); }

void Tool::emit_summary(io::AtomicOutput* file) {
  summary_["tool"] = name_;
  summary_["version"] = kVersion;
  summary_["parameters"] = parameters();
  summary_["threads"] = threads_;
  summary_["threads_from"] = app_.count("--threads") ? std::string("--threads") : threads_source_;
  summary_["timings"]["total_s"] = elapsed();
  // The peak resident memory, this process's or a contained child's (a first read of a file
  // runs in one), whichever is larger: what a batch job's memory request must cover.
  struct rusage self {}, children {};
  ::getrusage(RUSAGE_SELF, &self);
  ::getrusage(RUSAGE_CHILDREN, &children);
  summary_["peak_memory_bytes"] = std::int64_t(std::max(self.ru_maxrss, children.ru_maxrss)) * 1024;
  const std::string text = limits::json_text(summary_, 2) + "\n";
  if (json_) std::cout << text << std::flush;
  if (file) {
    file->write(text);
    file->commit();
  }
}

Tool::~Tool() = default;

int Tool::error(const std::string& message, Exit code) const {
  std::cerr << name_ << ": error: " << message << "\n";
  if (h5::write_failed()) {
    // libhdf5 may crash in its exit handler closing what a failed write left open; the
    // outputs' temporaries are already gone (unwound), so end here.
    std::cout.flush();
    std::fflush(nullptr);
    ::_exit(int(code));
  }
  return int(code);
}

std::optional<int> Tool::parse(int argc, char** argv) {
  refuse_config_extras(app_);
  one_value_per_occurrence(app_);
  const ConfigArgument config = config_argument(argc, argv);
  config_path_ = config.path;
  std::vector<char*> args(argv, argv + argc);
  std::string config_arg;  // the rewritten argv element
  if (!config.path.empty()) {
    try {
      io::ReadLimits lim;  // a config is small: /dev/zero or a huge file ends here, not in CLI11
      lim.max_bytes = limits::kMaxConfigBytes;
      lim.max_line = limits::kMaxConfigLine;
      lim.what = "a config file";
      const std::string text = io::read_all(config.path, lim);
      // Parsed once, here (a malformed line fails naming it); CLI11 applies these entries,
      // not what the file holds when it opens it again.
      app_.config_formatter(std::make_shared<ConfigReader>(parse_config(text, display_input(config.path))));
      // CLI11 still opens the file by name before asking for the entries: a FIFO opened again
      // blocks once its writer is gone, and "-" is no file, so such a config is given a copy.
      if (!io::is_regular_file(config.path)) {
        config_copy_ = std::make_unique<io::TempFile>("tec-config", display_input(config.path));
        config_copy_->write(text);
        config_copy_->close();
        config_arg = (config.joined ? "--config=" : "") + config_copy_->path();
        args[std::size_t(config.index)] = config_arg.data();
      }
    } catch (const Error& e) {
      return error(e.message(), e.code());
    }
  }
  try {
    try {
      app_.parse(int(args.size()), args.data());
    } catch (const CLI::RequiredError&) {
      // --print-config shows the options in effect, as --help does, without the required ones.
      if (!print_config_) throw;
    }
  } catch (const CLI::CallForHelp&) {
    show_thread_default();
    std::cout << app_.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    show_thread_default();
    std::cout << app_.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << app_.version() << "\n";
    return 0;
  } catch (const CLI::ConfigError& e) {
    std::string what = e.what();
    const std::string extra = "INI was not able to parse ";  // CLI11's text for an unknown key
    if (starts_with(what, extra))
      what = "unknown key '" + what.substr(extra.size()) + "' (no such option of " + name_ + "; --print-config lists them)";
    return error(display_input(config_path_) + ": " + what, Exit::usage);
  } catch (const CLI::ParseError& e) {
    return error(std::string(e.what()) + " (try --help)", Exit::usage);
  }
  return std::nullopt;
}

std::optional<int> Tool::resolve() {
  if (resolve_) {
    try {
      resolved_ = resolve_();
    } catch (const Error& e) {
      return error(e.message(), e.code());
    }
  }
  if (const char* v = std::getenv("TEC_PROGRESS"); v && *v && progress_arg_.empty()) {
    const auto d = parse_double(v);
    if (!d || !(*d >= 0) || *d > 86400) return error(std::string("TEC_PROGRESS: want seconds between progress lines (0: none), not '") + v + "'", Exit::usage);
  }
  return std::nullopt;
}

std::optional<int> Tool::print_config() const {
  if (!print_config_) return std::nullopt;
  // The parameters as TOML that parse_config reads back to the same texts (config_file.hpp).
  nlohmann::json params = options_of(app_, false);
  for (const auto& [key, value] : resolved_.items()) params[key] = value;
  std::string out = "# " + history_line_ + "\n";
  for (const auto& [key, value] : params.items())
    if (!value.is_object()) out += key + "=" + toml_value(value) + "\n";
  for (const auto& [section, values] : params.items()) {
    if (!values.is_object()) continue;
    out += "[" + section + "]\n";
    for (const auto& [key, value] : values.items()) out += key + "=" + toml_value(value) + "\n";
  }
  std::cout << out;
  return 0;
}

std::optional<int> Tool::check_outputs() const {
  int on_stdout = 0;
  for (const std::string* o : outputs_) on_stdout += *o == "-";
  if (on_stdout > 1) return error("only one output can go to stdout ('-')", Exit::usage);
  if (on_stdout && (json_ || summary_path_ == "-"))
    return error("a summary on stdout would mix with the data there; use --summary FILE", Exit::usage);
  if (summary_path_ == "-" && json_) return error("--json and --summary - both print on stdout", Exit::usage);
  return std::nullopt;
}

void Tool::show_thread_default() {
  if (CLI::Option* o = app_.get_option_no_throw("--threads")) o->default_str(std::to_string(default_thread_choice().threads));
}

int Tool::execute(const std::function<void()>& body) {
  if (threads_ == 0) {  // not given: the default, chosen now
    const ThreadChoice choice = default_thread_choice();
    threads_ = choice.threads;
    threads_source_ = choice.source;
  }
  omp_set_num_threads(threads_);
  Eigen::setNbThreads(threads_);
  try {
    // Opened first, so an unwritable summary fails the run before any output exists.
    std::unique_ptr<io::AtomicOutput> summary_file;
    if (!summary_path_.empty()) summary_file = std::make_unique<io::AtomicOutput>(summary_path_);
    body();
    if (json_ || summary_file) emit_summary(summary_file.get());
    // A full disk or /dev/full behind stdout shows only here (buffered writes succeed).
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0) fail(Exit::io, "<stdout>", std::string("write error: ") + std::strerror(errno));
    // The one line saying what the run did (a log of a pipeline reads as what happened).
    if (!quiet_ && !outcome().empty()) std::cerr << name_ << ": " << outcome() << ", " << commands::seconds_text(elapsed()) << "\n";
  } catch (const Error& e) {
    return error(e.message(), e.code());
  } catch (const CLI::Error& e) {
    return error(std::string(e.what()), Exit::usage);
  } catch (const std::bad_alloc&) {
    const std::string input = first_input(app_);
    return error((input.empty() ? "" : display_input(input) + ": ") + "out of memory (the input needs more memory than this machine has free)",
                 Exit::internal);
  } catch (const std::exception& e) {
    return error(std::string("internal error: ") + e.what(), Exit::internal);
  }
  return 0;
}

int Tool::run(int argc, char** argv, const std::function<void()>& body) {
  restart_clock();
  // Buffers of a few MB (the eigensolver's basis blocks, Ritz rotations, LAPACK workspace) are
  // allocated and freed many times: glibc's defaults map each afresh and return it at free,
  // and the page faults of zeroing it again were a seventh of a 1,500-point eigensolve.
  // Reused from the heap instead; buffers above 64 MB are still mapped and returned.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  history_line_ = name_ + " " + kVersion;
  for (int i = 1; i < argc; ++i) history_line_ += " " + shell_quote(argv[i]);
  if (auto ended = parse(argc, argv)) return *ended;
  if (auto ended = resolve()) return *ended;
  if (auto ended = print_config()) return *ended;
  if (auto ended = check_outputs()) return *ended;
  return execute(body);
}

}  // namespace tec::cli
