#include "tec/geometry/pieces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace tec {
namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::uint32_t(0)); }
  std::uint32_t find(std::uint32_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];  // path halving
    return i;
  }
  // The smaller root becomes the parent: the result does not depend on the order of unions.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Labels from the union-find's roots: pieces by size, largest first, ties by lowest index (a
// root is its set's lowest index).
Pieces number(UnionFind& uf, const Points& P, double join) {
  const auto n = std::size_t(P.rows());
  std::vector<std::uint32_t> root(n);
  std::unordered_map<std::uint32_t, std::size_t> size;
  for (std::size_t i = 0; i < n; ++i) ++size[root[i] = uf.find(std::uint32_t(i))];
  std::vector<std::pair<std::size_t, std::uint32_t>> order;  // size, root
  order.reserve(size.size());
  for (const auto& [r, s] : size) order.emplace_back(s, r);
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  std::unordered_map<std::uint32_t, std::int32_t> label;
  Pieces out;
  out.join = join;
  for (const auto& [s, r] : order) label[r] = std::int32_t(out.points.size()), out.points.push_back(s);
  out.of.resize(n);
  std::vector<Eigen::Vector3d> lo(order.size(), Eigen::Vector3d::Constant(INFINITY)), hi(order.size(), Eigen::Vector3d::Constant(-INFINITY));
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = out.of[i] = label[root[i]];
    lo[std::size_t(k)] = lo[std::size_t(k)].cwiseMin(P.row(Eigen::Index(i)).transpose());
    hi[std::size_t(k)] = hi[std::size_t(k)].cwiseMax(P.row(Eigen::Index(i)).transpose());
  }
  for (std::size_t k = 0; k < order.size(); ++k) out.extent.push_back((hi[k] - lo[k]).norm());
  return out;
}

}  // namespace

Pieces pieces_at(const Points& P, double join) {
  const auto n = std::size_t(P.rows());
  UnionFind uf(n);
  if (n == 0 || !(join > 0)) return number(uf, P, join);
  // Cells whose diagonal is just under `join`: everything in one cell is joined.
  const double side = join / std::sqrt(3.0) * (1 - 1e-12);
  using Key = std::array<std::int64_t, 3>;
  // Cells far out (a stray point 10¹² cells away) clamp to the edge of the key range: they can
  // only share a cell with equally far points, and the cast stays defined.
  const auto key_of = [&](Eigen::Index i) {
    Key k;
    for (int d = 0; d < 3; ++d) k[std::size_t(d)] = std::int64_t(std::clamp(std::floor(P(i, d) / side), -1e15, 1e15));
    return k;
  };
  std::vector<std::pair<Key, std::uint32_t>> keyed(n);
  for (std::size_t i = 0; i < n; ++i) keyed[i] = {key_of(Eigen::Index(i)), std::uint32_t(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> start;  // cells: runs of one key in `keyed`
  for (std::size_t i = 0; i < n; ++i)
    if (i == 0 || keyed[i].first != keyed[i - 1].first) start.push_back(i);
  start.push_back(n);
  const std::size_t cells = start.size() - 1;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {  // unsigned: wrapping is defined
      return std::size_t(std::uint64_t(k[0]) * 73856093u ^ std::uint64_t(k[1]) * 19349663u ^ std::uint64_t(k[2]) * 83492791u);
    }
  };
  std::unordered_map<Key, std::size_t, KeyHash> cell_of;
  cell_of.reserve(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    cell_of[keyed[start[c]].first] = c;
    for (std::size_t i = start[c] + 1; i < start[c + 1]; ++i) uf.unite(keyed[start[c]].second, keyed[i].second);
  }
  // Cells up to two apart can hold joined points (join = √3 sides < 2); each pair once.
  const double join2 = join * join;
  for (std::size_t c = 0; c < cells; ++c) {
    const Key k = keyed[start[c]].first;
    for (std::int64_t dx = -2; dx <= 2; ++dx)
      for (std::int64_t dy = -2; dy <= 2; ++dy)
        for (std::int64_t dz = -2; dz <= 2; ++dz) {
          const Key o{k[0] + dx, k[1] + dy, k[2] + dz};
          if (!(k < o)) continue;
          const auto it = cell_of.find(o);
          if (it == cell_of.end()) continue;
          const std::size_t d = it->second;
          if (uf.find(keyed[start[c]].second) == uf.find(keyed[start[d]].second)) continue;
          for (std::size_t i = start[c]; i < start[c + 1]; ++i) {
            const auto pi = P.row(keyed[i].second);
            bool joined = false;
            for (std::size_t j = start[d]; j < start[d + 1] && !joined; ++j)
              joined = (P.row(keyed[j].second) - pi).squaredNorm() < join2;
            if (joined) {
              uf.unite(keyed[start[c]].second, keyed[start[d]].second);
              break;
            }
          }
        }
  }
  return number(uf, P, join);
}

Pieces graph_components(const Eigen::SparseMatrix<double>& C, const Points& P, double max_length) {
  UnionFind uf(std::size_t(C.rows()));
  const double max2 = max_length * max_length;
  for (Eigen::Index j = 0; j < C.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, j); it; ++it)
      if (it.row() != j && it.value() != 0 && (!(max_length > 0) || (P.row(it.row()) - P.row(j)).squaredNorm() < max2))
        uf.unite(std::uint32_t(it.row()), std::uint32_t(j));
  return number(uf, P, max_length);
}

std::vector<double> mass_per_piece(const Pieces& pieces, const Eigen::VectorXd& p) {
  std::vector<double> m(pieces.points.size(), 0.0);
  for (std::size_t i = 0; i < pieces.of.size(); ++i) m[std::size_t(pieces.of[i])] += p[Eigen::Index(i)];
  return m;
}

}  // namespace tec
