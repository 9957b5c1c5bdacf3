#include "tec/geometry/filters.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec {

Cloud subset(const Cloud& c, const std::vector<std::uint32_t>& keep) {
  Cloud out;
  const auto n = Eigen::Index(keep.size());
  out.points.resize(n, 3);
  if (c.has_normals()) out.normals.resize(n, 3);
  if (c.has_colors()) out.colors.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index i = keep[std::size_t(k)];
    out.points.row(k) = c.points.row(i);
    if (c.has_normals()) out.normals.row(k) = c.normals.row(i);
    if (c.has_colors()) out.colors.row(k) = c.colors.row(i);
  }
  for (const Field& f : c.fields) {
    Eigen::VectorXd v(n);
    for (Eigen::Index k = 0; k < n; ++k) v[k] = f.values[keep[std::size_t(k)]];
    out.set_field(f.name, std::move(v));
  }
  out.comments = c.comments;
  out.history = c.history;
  out.parameters = c.parameters;
  return out;
}

Cloud voxel_average(const Cloud& c, double voxel) {
  if (!(voxel > 0) || !std::isfinite(voxel)) fail(Exit::usage, "", "the voxel size must be positive");
  const Eigen::Index n = c.size();
  if (n == 0) return c;
  const Eigen::RowVector3d lo = c.points.colwise().minCoeff().array() - 0.5 * voxel;
  // Cell keys are int64 and exact only while cells per axis stay below 2^53.
  const double cells = (c.points.colwise().maxCoeff() - lo).maxCoeff() / voxel;
  if (!(cells < 9007199254740992.0))
    fail(Exit::usage, "", "--voxel " + format_double(voxel) + " is too small for a cloud " +
                              format_double((c.points.colwise().maxCoeff() - c.points.colwise().minCoeff()).maxCoeff()) +
                              " across (more than 2^53 cells per axis)");
  std::vector<std::array<std::int64_t, 3>> cell(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) cell[std::size_t(i)][std::size_t(k)] = std::int64_t(std::floor((c.points(i, k) - lo[k]) / voxel));
  std::vector<std::uint32_t> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cell[a] < cell[b]; });
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end) in order
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && cell[order[j]] == cell[order[i]]) ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  const auto m = Eigen::Index(runs.size());
  Cloud out;
  out.points.resize(m, 3);
  if (c.has_normals()) out.normals.resize(m, 3);
  if (c.has_colors()) out.colors.resize(m, 3);
  std::vector<Eigen::VectorXd> fields(c.fields.size(), Eigen::VectorXd(m));
  for (Eigen::Index r = 0; r < m; ++r) {
    const auto [b, e] = runs[std::size_t(r)];
    const double cnt = double(e - b);
    Eigen::RowVector3d ps = Eigen::RowVector3d::Zero(), ns = ps, cs = ps;
    std::vector<double> fs(c.fields.size(), 0.0);
    for (std::size_t q = b; q < e; ++q) {
      const Eigen::Index i = order[q];
      ps += c.points.row(i);
      if (c.has_normals()) ns += c.normals.row(i);
      if (c.has_colors()) cs += c.colors.row(i).cast<double>();
      for (std::size_t f = 0; f < fs.size(); ++f) fs[f] += c.fields[f].values[i];
    }
    out.points.row(r) = ps / cnt;
    if (c.has_normals()) out.normals.row(r) = ns / cnt;
    if (c.has_colors())
      for (int k = 0; k < 3; ++k) out.colors(r, k) = std::uint8_t(std::lround(cs[k] / cnt));
    for (std::size_t f = 0; f < fs.size(); ++f) fields[f][r] = fs[f] / cnt;
  }
  for (std::size_t f = 0; f < fields.size(); ++f) out.set_field(c.fields[f].name, std::move(fields[f]));
  out.comments = c.comments;
  out.history = c.history;
  out.parameters = c.parameters;
  return out;
}

Cloud remove_duplicates(const Cloud& c, std::size_t& removed) {
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(c.size()));
  std::iota(idx.begin(), idx.end(), 0u);
  auto key = [&](std::uint32_t i) { return std::array<double, 3>{c.points(i, 0), c.points(i, 1), c.points(i, 2)}; };
  std::stable_sort(idx.begin(), idx.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  std::vector<char> drop(idx.size(), 0);
  for (std::size_t i = 1; i < idx.size(); ++i)
    if (key(idx[i]) == key(idx[i - 1])) drop[idx[i]] = 1;  // the first occurrence (lowest index) stays
  std::vector<std::uint32_t> keep;
  for (std::uint32_t i = 0; i < drop.size(); ++i)
    if (!drop[i]) keep.push_back(i);
  removed = drop.size() - keep.size();
  return subset(c, keep);
}

Cloud remove_nonfinite(const Cloud& c, std::size_t& removed) {
  std::vector<std::uint32_t> keep;
  for (Eigen::Index i = 0; i < c.size(); ++i)
    if (c.points.row(i).allFinite()) keep.push_back(std::uint32_t(i));
  removed = std::size_t(c.size()) - keep.size();
  return subset(c, keep);
}

Cloud remove_statistical_outliers(const Cloud& c, int k, double std_ratio, std::size_t& removed) {
  const Eigen::Index n = c.size();
  if (k < 1) fail(Exit::usage, "", "outlier removal needs at least 1 neighbour");
  if (Eigen::Index(k) >= n) {
    removed = 0;
    return c;
  }
  KdTree tree(c.points);
  Eigen::VectorXd mean(n);
#pragma omp parallel
  {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      tree.knn(c.points.row(i).transpose(), std::size_t(k) + 1, idx, d2);
      double s = 0;
      for (std::size_t j = 1; j < d2.size(); ++j) s += std::sqrt(d2[j]);
      mean[i] = s / double(k);
    }
  }
  const double mu = mean.mean();
  const double sd = std::sqrt((mean.array() - mu).square().sum() / double(std::max<Eigen::Index>(n - 1, 1)));
  std::vector<std::uint32_t> keep;
  for (Eigen::Index i = 0; i < n; ++i)
    if (mean[i] <= mu + std_ratio * sd) keep.push_back(std::uint32_t(i));
  removed = std::size_t(n) - keep.size();
  return subset(c, keep);
}

}  // namespace tec
