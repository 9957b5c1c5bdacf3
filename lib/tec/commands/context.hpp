#pragma once
// What a command needs from whoever runs it, and nothing of the command line: the seed, the
// summary it fills, stage marks and progress, warnings, provenance, and the closing commit of
// its outputs. cli::Tool runs a command from argv; a test or another program implements the
// few virtual members to run one with no argv at all (GDAL's GDALInfo(dataset, options)).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tec/commands/progress.hpp"
#include "tec/io/cloud.hpp"

namespace tec::h5 {
class File;
}
namespace tec::io {
class AtomicOutput;
class DerivedH5;
class PlySideOutput;
}  // namespace tec::io

namespace tec::commands {

class RunContext {
 public:
  RunContext();  // the run's clock starts
  virtual ~RunContext() = default;

  // "tec-cover": the prefix of messages, and the tool a file's history names.
  virtual const std::string& name() const = 0;
  virtual std::uint64_t seed() const = 0;
  // No notes on stderr (--quiet).
  virtual bool quiet() const = 0;
  // The summary goes to stdout (--json): a command's text report stays off it.
  virtual bool summary_on_stdout() const = 0;
  // Seconds between progress lines for a log (0: none), and the display for long stages.
  virtual double progress_interval() const = 0;
  virtual Progress progress() const = 0;
  // The summary the command fills (printed or written by whoever runs it).
  virtual nlohmann::json& summary() = 0;
  // One warning per line about `file` ("" for none), shown unless quiet.
  virtual void warn(const std::string& file, const std::vector<std::string>& lines) const = 0;
  // The provenance line a file's history gets ("tec-cover 0.1.0 IN -o OUT …").
  virtual std::string history_line() const = 0;
  // The JSON a file's "parameters" attribute holds: {"tool": …, "parameters": {…}}.
  virtual std::string provenance() const = 0;

  // Ends a stage: its seconds since the previous mark go to summary.timings.<stage>_s.
  void mark(const std::string& stage);
  // Seconds since the run's clock started.
  double elapsed() const;

  // A note on stderr ("<tool>: note: <text>") unless quiet.
  void note(const std::string& text) const;
  // What the run did, in one line, for whoever runs it to say at the end ("c.h5: 1000 steps,
  // ε/ε₀ 0.42, 1 agent": cli::Tool adds the tool's name and the seconds).
  void done(std::string what) { outcome_ = std::move(what); }
  const std::string& outcome() const { return outcome_; }
  // Appends history_line() and sets provenance() on a cloud about to be written, and drops the
  // comments its input file had ("Created by Open3D"): they described that file. A conversion,
  // whose output is that file in another format, keeps them.
  void stamp(Cloud& c, bool keep_comments = false) const;
  // Fills an HDF5 output through `fill`, then writes this run's history and parameters at its root.
  void write_h5(io::AtomicOutput& out, const std::function<void(h5::File&)>& fill) const;

  // The closing step of a command: every output's temporary is renamed over its file (a
  // derived HDF5 stamped with this run's history and parameters first), the write stage is
  // marked, and the summary names the output.
  void commit(const std::string& output, io::DerivedH5& derived, io::PlySideOutput* view = nullptr);
  void commit(const std::string& output, io::AtomicOutput& out, io::PlySideOutput* view = nullptr);

 protected:
  // Starts the clock again (a command line's run starts before it is parsed).
  void restart_clock();
  // What a context does when a stage ends, beyond the summary's timing (nothing by default).
  virtual void marked(const std::string& /*stage*/, double /*seconds*/) {}

 private:
  std::chrono::steady_clock::time_point start_, last_mark_;
  std::string outcome_;
};

}  // namespace tec::commands
