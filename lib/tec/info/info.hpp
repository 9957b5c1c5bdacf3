#pragma once
// What a file holds, as JSON (tec-info --json) and as text for people.
#include <string>

#include <nlohmann/json.hpp>

#include "tec/io/cloud.hpp"
#include "tec/io/format.hpp"

namespace tec::info {

struct Options {
  io::Format format = io::Format::unknown;  // unknown: detect
  bool spacing = true;              // mean nearest-neighbour spacing (a k-d tree pass)
  std::uint64_t range_limit = 50'000'000;  // HDF5 datasets larger than this get no min/max
  double tool_radius = 0;  // the pieces reported are those of a tool of this radius r_a (m); 0: 5 h, tec-cover's default
};

nlohmann::json inspect(const std::string& path, const Options& opt = {});
// The surface's pieces for a tool of radius r_a (points closer than 2 r_a joined): their count
// and, for the largest twenty and any other holding target, points, extent (m) and the share
// of the target's mass (when p is given).
nlohmann::json pieces_report(const Points& points, double tool_radius, const Eigen::VectorXd* p = nullptr);
std::string to_text(const nlohmann::json& report);

}  // namespace tec::info
