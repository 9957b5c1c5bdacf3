#include "tec/geometry/kdtree.hpp"

#include <algorithm>
#include <nanoflann.hpp>
#include <numeric>

namespace tec {
namespace {

struct Adaptor {
  const Points& p;
  std::size_t kdtree_get_point_count() const { return std::size_t(p.rows()); }
  double kdtree_get_pt(std::uint32_t i, std::size_t d) const { return p(Eigen::Index(i), Eigen::Index(d)); }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, 3, std::uint32_t>;

void sort_ties(std::vector<std::uint32_t>& idx, std::vector<double>& d2) {
  std::vector<std::size_t> order(idx.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return d2[a] != d2[b] ? d2[a] < d2[b] : idx[a] < idx[b];
  });
  std::vector<std::uint32_t> i2(idx.size());
  std::vector<double> e2(idx.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    i2[k] = idx[order[k]];
    e2[k] = d2[order[k]];
  }
  idx.swap(i2);
  d2.swap(e2);
}

}  // namespace

struct KdTree::Impl {
  explicit Impl(const Points& p) : adaptor{p}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
  Adaptor adaptor;
  Tree tree;
};

KdTree::KdTree(const Points& points) : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;

void KdTree::knn(const Eigen::Vector3d& q, std::size_t k, std::vector<std::uint32_t>& index,
                 std::vector<double>& dist2) const {
  k = std::min<std::size_t>(k, std::size_t(impl_->adaptor.p.rows()));
  index.resize(k);
  dist2.resize(k);
  nanoflann::KNNResultSet<double, std::uint32_t> rs(k);
  rs.init(index.data(), dist2.data());
  impl_->tree.findNeighbors(rs, q.data(), nanoflann::SearchParams());
  index.resize(rs.size());
  dist2.resize(rs.size());
  sort_ties(index, dist2);
}

void KdTree::radius(const Eigen::Vector3d& q, double r, std::vector<std::pair<std::uint32_t, double>>& out) const {
  out.clear();
  nanoflann::SearchParams sp;
  sp.sorted = false;
  impl_->tree.radiusSearch(q.data(), r * r, out, sp);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second < b.second : a.first < b.first;
  });
}

double mean_spacing(const Points& points) {
  const Eigen::Index n = points.rows();
  if (n < 2) return 0.0;
  KdTree tree(points);
  std::vector<double> nearest(std::size_t(n), 0.0);
#pragma omp parallel
  {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      tree.knn(points.row(i).transpose(), 2, idx, d2);
      // The point itself comes first unless a coincident twin has a lower index.
      nearest[std::size_t(i)] = std::sqrt(idx.size() > 1 ? d2[1] : 0.0);
    }
  }
  double sum = 0;  // sequential, so the result does not depend on the thread count
  for (double d : nearest) sum += d;
  return sum / double(n);
}

}  // namespace tec
