#pragma once
// The cloud's extent, which lengths are checked against (tec/core/lengths.hpp).
#include "tec/io/cloud.hpp"

namespace tec::commands {

// The diagonal of the points' bounding box (0 for fewer than two points).
double extent(const Points& points);

}  // namespace tec::commands
