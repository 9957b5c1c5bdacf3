#pragma once
// tec-synth as a library function: tools/tec-synth.cpp declares the options into a
// SynthCommand and calls run_synth_command, which parses the names, generates, writes and
// fills the JSON summary (with the surface's analytic eigenvalues).
#include <string>
#include <vector>

#include "tec/synth/synth.hpp"

namespace tec::commands {

class RunContext;

struct SynthCommand {
  synth::Options o;  // the seed comes from the tool's --seed
  std::string output, shape = "sphere", sampling = "uniform", target = "none", format;
  std::vector<double> view, target_at;  // DX,DY,DZ and X,Y,Z when given
  std::vector<double> occluder;          // X,Y,Z,R when given
  bool ascii = false;
  int eigenvalues = 20;  // analytic eigenvalues listed in the summary
};

// Exit::usage for an unknown shape, sampling, target or format (named).
void run_synth_command(SynthCommand& c, RunContext& ctx);

}  // namespace tec::commands
