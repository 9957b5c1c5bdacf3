#pragma once
// tec-convert as a library function: tools/tec-convert.cpp declares the options into a
// ConvertCommand and calls run_convert_command. A conversion loses nothing without a word:
// every per-point dataset of an HDF5 input becomes a field of the output cloud, and what a
// cloud cannot hold (trajectories, matrices, eigenvalues) is named on stderr and in the summary.
#include <string>
#include <vector>

#include "tec/io/cloud.hpp"
#include "tec/io/h5.hpp"

namespace tec::cli {
class Tool;
}

namespace tec::io {

struct ConvertCommand {
  std::string input, output, in_format, out_format;
  std::vector<std::string> drop;  // dataset paths left out on purpose (no note)
  bool ascii = false, double_fields = false;
};

struct Carried {
  std::vector<std::string> fields;   // the fields made, in order
  std::vector<std::string> dropped;  // "PATH (shape)": not per point, so not carried
};

// The per-point datasets of `f` outside the cloud's own (/points, /normals, /colors, /faces,
// /fields): any numeric dataset whose first dimension is the number of points, as fields named
// by path (/target/p → target_p; an (N,k) dataset → k fields NAME_0 … NAME_{k-1}). Datasets
// under a path in `drop` are skipped silently; the rest are reported in `dropped`. Exit::data
// if a made name is already a field.
Carried carry_per_point(const h5::File& f, Cloud& c, const std::vector<std::string>& drop);

void run_convert_command(const ConvertCommand& c, cli::Tool& tool);

}  // namespace tec::io
