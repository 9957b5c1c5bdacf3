#include "tec/geometry/normals.hpp"

#include <deque>

#include <Eigen/Eigenvalues>

#include "tec/geometry/kdtree.hpp"

namespace tec {

Points estimate_normals(const Points& P, int k, const Eigen::Vector3d& up) {
  const Eigen::Index n = P.rows();
  Points N = Points::Zero(n, 3);
  if (n < 3) return N;
  const KdTree tree(P);
  const auto kk = std::size_t(std::min<Eigen::Index>(std::max(3, k), n));
  std::vector<std::vector<std::uint32_t>> near(static_cast<std::size_t>(n));
  std::vector<double> d2;
  for (Eigen::Index i = 0; i < n; ++i) {
    std::vector<std::uint32_t>& idx = near[std::size_t(i)];
    tree.knn(P.row(i).transpose(), kk, idx, d2);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t j : idx) mean += P.row(j).transpose();
    mean /= double(idx.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::uint32_t j : idx) cov += (P.row(j).transpose() - mean) * (P.row(j).transpose() - mean).transpose();
    N.row(i) = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0).transpose();
  }
  // Orientation: walks over the neighbour graph, each from the unvisited point whose normal
  // is most nearly along `up` (turned toward it).
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(n), 0);
  std::vector<std::pair<double, Eigen::Index>> order(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) order[std::size_t(i)] = {-std::abs(N.row(i).dot(up.transpose())), i};
  std::sort(order.begin(), order.end());
  std::deque<Eigen::Index> queue;
  for (const auto& [unused, root] : order) {
    if (seen[std::size_t(root)]) continue;
    if (N.row(root).dot(up.transpose()) < 0) N.row(root) *= -1;
    seen[std::size_t(root)] = 1;
    queue.push_back(root);
    while (!queue.empty()) {
      const Eigen::Index i = queue.front();
      queue.pop_front();
      for (std::uint32_t j : near[std::size_t(i)]) {
        if (seen[j]) continue;
        seen[j] = 1;
        if (N.row(j).dot(N.row(i)) < 0) N.row(j) *= -1;
        queue.push_back(j);
      }
    }
  }
  return N;
}

}  // namespace tec
