#include <gtest/gtest.h>

#include "tec/core/random.hpp"
#include "tec/geometry/kdtree.hpp"

using namespace tec;

TEST(KdTree, KnnAndRadiusAgreeWithBruteForce) {
  Rng rng(5);
  Points p(2000, 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p.row(i) << rng.uniform(), rng.uniform(), rng.uniform();
  KdTree tree(p);
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  std::vector<std::pair<std::uint32_t, double>> within;
  for (int q = 0; q < 50; ++q) {
    const Eigen::Vector3d x(rng.uniform(), rng.uniform(), rng.uniform());
    std::vector<std::pair<double, std::uint32_t>> all;
    for (Eigen::Index i = 0; i < p.rows(); ++i) all.emplace_back((p.row(i).transpose() - x).squaredNorm(), std::uint32_t(i));
    std::sort(all.begin(), all.end());
    tree.knn(x, 10, idx, d2);
    ASSERT_EQ(idx.size(), 10u);
    for (int k = 0; k < 10; ++k) {
      EXPECT_EQ(idx[k], all[k].second);
      EXPECT_DOUBLE_EQ(d2[k], all[k].first);
    }
    tree.radius(x, 0.1, within);
    std::size_t expect = 0;
    while (expect < all.size() && all[expect].first <= 0.01) ++expect;
    ASSERT_EQ(within.size(), expect);
    for (std::size_t k = 0; k < expect; ++k) EXPECT_EQ(within[k].first, all[k].second);
  }
}

TEST(KdTree, MeanSpacingOfAGridIsItsPitch) {
  Points p(100, 3);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) p.row(i * 10 + j) << 0.01 * i, 0.01 * j, 0;
  EXPECT_NEAR(mean_spacing(p), 0.01, 1e-12);
  Points dup(2, 3);
  dup << 1, 2, 3, 1, 2, 3;  // coincident points are 0 apart
  EXPECT_EQ(mean_spacing(dup), 0.0);
}
