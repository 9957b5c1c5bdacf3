#pragma once
// tec-target as a library function: tools/tec-target.cpp declares the options into a
// TargetCommand (the sources in command-line order) and calls run_target_command, which
// parses the cameras, builds the target, writes /target (and the PLY view) and fills the
// JSON summary.
#include <string>
#include <vector>

#include "tec/target/build.hpp"

namespace tec::commands {

class RunContext;

struct TargetCommand {
  std::string input, output, ply;
  target::BuildOptions o;                   // o.sources: one term per source option, in order
  std::string combine = "sum";      // sum | max
  std::vector<std::string> ortho, pinhole;  // every --ortho / --pinhole given: the last counts
  std::string pose;
  std::string image_center, up = "0,1,0";
  double image_width = 0;
  bool ascii = false;
};

// Exit::usage for a missing input or source, a bad --combine, a malformed camera or a pose
// that is not a rotation (each named); the source's error (naming the file) otherwise.
void run_target_command(TargetCommand& c, RunContext& ctx);

}  // namespace tec::commands
