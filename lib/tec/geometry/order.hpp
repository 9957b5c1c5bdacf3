#pragma once
// A spatially coherent order of points (Morton / Z-order): neighbours in space become
// neighbours in memory, which is what makes a million-point pass cache friendly.
#include <cstdint>
#include <vector>

#include "tec/io/cloud.hpp"

namespace tec {

// order[k] = index of the point that comes k-th. Deterministic; ties keep input order.
std::vector<std::uint32_t> morton_order(const Points& p);

}  // namespace tec
