#pragma once
// tec-convert as a library function: tools/tec-convert.cpp declares the options into a
// ConvertCommand and calls run_convert_command. A conversion loses nothing without a word:
// every per-point dataset of an HDF5 input becomes a field of the output cloud, and what a
// cloud cannot hold (trajectories, matrices, eigenvalues) is named on stderr and in the summary.
#include <string>
#include <vector>


namespace tec::commands {

class RunContext;

struct ConvertCommand {
  std::string input, output, in_format, out_format;
  std::vector<std::string> drop;  // dataset paths left out on purpose (no note)
  bool ascii = false, double_fields = false;
  double sample_faces = 0;  // > 0: the mesh's faces sampled at this spacing (m) into a cloud
};

void run_convert_command(const ConvertCommand& c, RunContext& ctx);

}  // namespace tec::commands
