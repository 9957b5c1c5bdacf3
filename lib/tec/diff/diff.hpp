#pragma once
// Comparing an output with its golden file: HDF5 dataset by dataset and attribute by
// attribute, PLY element by element and property by property, JSON key by key, other
// clouds field by field — numbers within |a − b| ≤ atol + rtol·|b|.
#include <string>
#include <utility>
#include <vector>

namespace tec::diff {

struct Tolerance {
  double rtol = 1e-9;
  double atol = 1e-12;
};

struct Options {
  Tolerance tol;
  // Per-object tolerances: the longest matching prefix of an HDF5 path, PLY
  // "element.property" or JSON pointer wins.
  std::vector<std::pair<std::string, Tolerance>> per_path;
  // Names skipped: attributes, JSON keys, PLY comments are matched by name.
  std::vector<std::string> ignore = {"history", "tec_version", "parameters", "timings", "peak_memory_bytes", "threads", "version",
                                     "comments"};
};

struct Difference {
  std::string where;  // "/eigs/values[17]", "vertex.x", "/timings/total_s"
  std::string what;   // one line, with the values and the tolerance
};

std::vector<Difference> compare_files(const std::string& actual, const std::string& expected, const Options& opt);

}  // namespace tec::diff
