#pragma once
// tec-diff as a library function: tools/tec-diff.cpp declares the options into a DiffCommand
// and calls run_diff_command, which compares, prints the first differences on stderr and puts
// all of them in the JSON summary.
#include <string>
#include <utility>
#include <vector>

#include "tec/diff/diff.hpp"

namespace tec::commands {

class RunContext;

struct DiffCommand {
  std::string actual, expected;
  diff::Options opt;
  std::vector<std::string> tolerances;  // PATH=RTOL[,ATOL]
  std::vector<std::string> ignore;      // added to the default names (or alone with strict)
  bool strict = false;                  // compare the names ignored by default too
  int max_lines = 20;                   // differences printed on stderr at most
};

// "PATH=RTOL[,ATOL]"; ATOL defaults to default_atol. Exit::usage (naming the text) otherwise.
std::pair<std::string, diff::Tolerance> parse_tolerance(const std::string& s, double default_atol);

// The tool's exit status: 0 identical within tolerance, 1 different.
int run_diff_command(DiffCommand& c, RunContext& ctx);

}  // namespace tec::commands
