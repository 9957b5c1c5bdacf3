// tec-diff: compare an output with its golden file, within tolerances. The options are declared
// here; what they do is tec::commands::run_diff_command (lib/tec/commands/diff).
#include "tec/cli/tool.hpp"
#include "tec/commands/diff.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-diff", "Compare a file with its expected (golden) version, within tolerances");
  tec::commands::DiffCommand c;
  tec::diff::Options& opt = c.opt;
  auto& app = tool.app();
  app.add_option("actual", c.actual, "File produced by the run")->required()->type_name("FILE");
  app.add_option("expected", c.expected, "Golden file")->required()->type_name("FILE");
  app.add_option("--rtol", opt.tol.rtol, "Relative tolerance")->capture_default_str();
  app.add_option("--atol", opt.tol.atol, "Absolute tolerance")->capture_default_str();
  app.add_option("--tolerance", c.tolerances, "Per-object tolerance PATH=RTOL[,ATOL] (longest prefix wins; ATOL defaults to --atol); repeatable")
      ->type_name("PATH=R,A");
  app.add_option("--ignore", c.ignore, "Also skip attributes / JSON keys / PLY comments of this name; repeatable");
  app.add_flag("--strict", c.strict,
               "Compare history, tec_version, parameters, timings, peak_memory_bytes, threads, version and comments too");
  app.add_option("--max-lines", c.max_lines, "Differences printed on stderr at most (all are in the JSON summary)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  int status = 0;
  const int rc = tool.run(argc, argv, [&] { status = tec::commands::run_diff_command(c, tool); });
  return rc != 0 ? rc : status;
}
