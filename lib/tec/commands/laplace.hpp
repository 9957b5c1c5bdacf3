#pragma once
// tec-laplace as a library function: tools/tec-laplace.cpp declares the options into a
// LaplaceCommand and calls run_laplace_command, which reads, preprocesses, builds the
// Laplacian (and /eigs on request), writes, and fills the tool's JSON summary.
#include <string>
#include <vector>

#include "tec/laplace/laplace.hpp"

namespace tec::commands {

class RunContext;

struct LaplaceCommand {
  std::string input, output, ply, compat = "none", mesh = "tufted";
  laplace::Options o;
  double scale = 1;          // multiply the coordinates first (0.001: a capture in millimetres)
  double voxel = 0;          // average per voxel of this edge (m) first; 0: no
  std::vector<double> sor;   // statistical outlier removal: K, STD ratio; empty: no
  int eigs = 0;              // also the first K eigenpairs
  double tool_radius = 0;    // the pieces reported: a tool of this r_a (m); 0: 5 h
  bool dedupe = false, drop_nonfinite = false, as_cloud = false, ascii = false;
};

// Exit::usage for a malformed option (named), Exit::data for an input that cannot make a
// Laplacian (named by file, and by the preprocessing that emptied it).
void run_laplace_command(const LaplaceCommand& c, RunContext& ctx);

}  // namespace tec::commands
