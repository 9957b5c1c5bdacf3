#pragma once
// What the Laplacian's stages share: their clock, and the tangent basis of the reference.
#include <chrono>
#include <cmath>

#include <Eigen/Core>

namespace tec::laplace::detail {

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The tangent basis of the reference about a unit direction n: X = unit(t × n), Y = unit(n × X),
// t = the x-axis unless nearly parallel to n.
inline void tangent_basis(const Eigen::Vector3d& n, Eigen::Vector3d& bx, Eigen::Vector3d& by) {
  Eigen::Vector3d t(1, 0, 0);
  if (std::abs(t.dot(n)) > 0.9) t = Eigen::Vector3d(0, 1, 0);
  bx = t.cross(n).normalized();
  by = n.cross(bx).normalized();
}

}  // namespace tec::laplace::detail
