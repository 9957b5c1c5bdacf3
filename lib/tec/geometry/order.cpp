#include "tec/geometry/order.hpp"

#include <algorithm>
#include <numeric>

namespace tec {
namespace {

// Spreads the low 21 bits of x so that two zero bits follow each.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::vector<std::uint32_t> morton_order(const Points& p) {
  const Eigen::Index n = p.rows();
  std::vector<std::uint32_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0u);
  if (n < 2) return order;
  const Eigen::RowVector3d lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
  // One cube for all axes keeps the curve's cells cubic.
  const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
  const double scale = 2097151.0 / extent;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> key(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint64_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = std::uint64_t(std::clamp((p(i, k) - lo[k]) * scale, 0.0, 2097151.0));
    key[std::size_t(i)] = {spread3(c[0]) | spread3(c[1]) << 1 | spread3(c[2]) << 2, std::uint32_t(i)};
  }
  std::sort(key.begin(), key.end());
  for (std::size_t k = 0; k < key.size(); ++k) order[k] = key[k].second;
  return order;
}

}  // namespace tec
