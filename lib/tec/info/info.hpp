#pragma once
// What a file holds, as JSON (tec-info --json) and as text for people.
#include <string>

#include <nlohmann/json.hpp>

#include "tec/io/format.hpp"

namespace tec::info {

struct Options {
  io::Format format = io::Format::unknown;  // unknown: detect
  bool spacing = true;              // mean nearest-neighbour spacing (a k-d tree pass)
  std::uint64_t range_limit = 50'000'000;  // HDF5 datasets larger than this get no min/max
};

nlohmann::json inspect(const std::string& path, const Options& opt = {});
std::string to_text(const nlohmann::json& report);

}  // namespace tec::info
