#pragma once
// tec-info as a library function: tools/tec-info.cpp declares the options into an InfoCommand
// and calls run_info_command, which reports each file (text on stdout unless --json) and puts
// the reports in the JSON summary (one file: its report is the summary; several: "files").
#include <string>
#include <vector>

namespace tec::commands {

class RunContext;

struct InfoCommand {
  std::vector<std::string> files;
  bool no_spacing = false;
  double tool_radius = 0;  // m; 0: 5 h
  std::string from;  // input format name overriding detection; empty: detect
};

// Exit::usage for an unknown --from; the first unreadable file's error otherwise.
void run_info_command(const InfoCommand& c, RunContext& ctx);

}  // namespace tec::commands
