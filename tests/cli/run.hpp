#pragma once
// Runs a tec tool as a child process, as a shell user would, and captures what it did.
#include <string>
#include <vector>

struct RunResult {
  int status = -1;  // exit code, or 128 + signal when killed
  std::string out, err;
  // The line a successful run ends its stderr with ("tec-cover: c.h5: 1000 steps, …, 0.3 s"),
  // taken out of err so that a test of what else a tool says reads the rest alone; empty when
  // there was none (a failure, -q).
  std::string done;
};

// Moves a successful run's closing line from r.err to r.done.
void split_done_line(RunResult& r);

// `tool` is a name like "tec-info" (found in TEC_BIN_DIR) or an absolute path.
RunResult run_tool(const std::string& tool, const std::vector<std::string>& args, const std::string& stdin_data = "",
                   const std::string& cwd = "", const std::vector<std::string>& env = {});  // env: "NAME=VALUE", or "NAME=" to unset
std::string tool_path(const std::string& tool);
// As run_tool, but with stderr on a pseudo-terminal (what a user at a shell sees); stdout
// is discarded. Returns what the terminal received.
RunResult run_tool_on_terminal(const std::string& tool, const std::vector<std::string>& args);

// A coverage run on a tec-synth cylinder (r = 5 cm, 5000 points, a red X) in `dir`, the agent
// walking its side from (0.05, 0, 0.06) at 3 mm/step for `steps` steps: dir/c.h5 (and s.ply,
// l.h5, t.h5). Empty when a stage failed (the test's ASSERT then names it).
std::string cylinder_run(const std::string& dir, int steps);
