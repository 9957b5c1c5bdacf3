#pragma once
// tec-eigs as a library function: tools/tec-eigs.cpp declares the options into an EigsCommand
// and calls run_eigs_command, which reads /laplacian, solves, writes /eigs and fills the JSON
// summary from the solver's own report.
#include <string>

#include "tec/spectral/eigs.hpp"

namespace tec::commands {

class RunContext;

struct EigsCommand {
  std::string input, output;
  spectral::EigsOptions o;
  bool float32 = false;             // store the eigenvectors as float32
  std::string reorth = "partial";   // partial | full
};

// Exit::usage for a non-HDF5 output name or more eigenpairs than points, Exit::data for a
// file without a usable /laplacian (named), Exit::internal when the solver does not converge.
void run_eigs_command(EigsCommand& c, RunContext& ctx);

}  // namespace tec::commands
