#pragma once
// tec-geodesic as a library function: tools/tec-geodesic.cpp declares the options into a
// GeodesicCommand and calls run_geodesic_command, which builds the robust Laplacian with its
// intrinsic triangulation, runs the heat method from the sources and writes the distance field.
#include <string>
#include <vector>

#include "tec/geodesic/heat.hpp"
#include "tec/laplace/laplace.hpp"

namespace tec::commands {

class RunContext;

struct GeodesicCommand {
  std::string input, output, mesh = "tufted", from_field;
  std::vector<std::string> from;  // X,Y,Z: the point nearest each
  std::vector<long> from_index;
  laplace::Options lo;
  geodesic::Options go;
  bool as_cloud = false, ascii = false;
};

// Exit::usage without a source or with one out of range (named), Exit::data for an input that
// cannot make a Laplacian.
void run_geodesic_command(const GeodesicCommand& c, RunContext& ctx);

}  // namespace tec::commands
