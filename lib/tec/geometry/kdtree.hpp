#pragma once
// k-d tree over a cloud's points (nanoflann behind a pimpl, so its header stays out of users).
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "tec/io/cloud.hpp"

namespace tec {

class KdTree {
 public:
  // `points` must outlive the tree.
  explicit KdTree(const Points& points);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;

  // The k nearest points to q (a point of the set finds itself first), nearest first.
  // Ties are ordered by index so results do not depend on traversal details.
  void knn(const Eigen::Vector3d& q, std::size_t k, std::vector<std::uint32_t>& index,
           std::vector<double>& dist2) const;
  // All points within radius r of q, nearest first: (index, squared distance).
  void radius(const Eigen::Vector3d& q, double r, std::vector<std::pair<std::uint32_t, double>>& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Mean distance from each point to its nearest other point (coincident points count as 0).
// This is the h of the paper's τ = α h² unless a tool is told otherwise.
double mean_spacing(const Points& points);

}  // namespace tec
