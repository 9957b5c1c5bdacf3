#pragma once
// tec-collect as a library function: tools/tec-collect.cpp declares the options into a
// CollectCommand and calls run_collect_command, which reads the summaries, writes the index,
// table and figure asked for (all or none: each to a temporary, renamed once nothing can fail)
// and fills the JSON summary with what was drawn.
#include <string>
#include <vector>

namespace tec::commands {

class RunContext;

struct CollectCommand {
  std::vector<std::string> inputs;       // summaries or folders; empty: "."
  std::vector<std::string> where_specs;  // KEY[=VALUE][|...], all must hold
  std::vector<std::string> y_keys;       // KEY or KEY=LABEL
  std::string index, table, columns = "file,tool,output", plot, x_key, series, xlabel, ylabel, title;
  bool log_x = false, log_y = false, first_y = false;
  std::string fig_size;  // W,H[UNIT]; empty: the print default
  double font_pt = 8, dpi = 300;
};

// Exit::usage when nothing is asked for or --plot lacks --x/--y.
void run_collect_command(CollectCommand& c, RunContext& ctx);

}  // namespace tec::commands
