#pragma once
// The /target group: p (N,) the normalized target (Σp = 1), raw (N,) the values before
// normalization (what the closed loop compares and carries over), attrs sources, mass.
#include <string>

#include "tec/io/h5.hpp"

namespace tec::target {

struct Stored {
  Eigen::VectorXd p, raw;
};

void write_target(h5::File& f, const Eigen::VectorXd& p, const Eigen::VectorXd& raw, const std::string& sources);
// Reads /target; a file with only /target/p gives raw = p. `hint` finishes a missing-group message.
Stored read_target(const h5::File& f, const std::string& hint = "make it with tec-target");

// One column of a text table (comma, tab or space separated; '#' comments; a first line that
// is not numeric is a header): `column` is a 1-based number or a header name.
Eigen::VectorXd read_text_column(const std::string& path, const std::string& column);

}  // namespace tec::target
