#pragma once
// Lengths far outside a cloud's scale: a value typed in millimetres where metres are meant
// (--radius 7.5 on a 10 cm cup) runs, silently wrong, unless someone says so.
#include <string>

#include "tec/io/cloud.hpp"

namespace tec::commands {

// The diagonal of the points' bounding box (0 for fewer than two points).
double extent(const Points& points);

// A warning when `value` (metres) exceeds `share` of the cloud's extent, naming the option, the
// extent, and (beyond the whole extent) the value read as millimetres; empty when it does not.
std::string scale_warning(const std::string& option, double value, double extent, double share = 1.0);

}  // namespace tec::commands
