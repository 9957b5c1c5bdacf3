#include <gtest/gtest.h>

#include <fstream>

#include "tec/geometry/filters.hpp"
#include "tec/io/cloud_io.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

std::vector<std::array<double, 3>> sorted_rows(const Points& p) {
  std::vector<std::array<double, 3>> v;
  for (Eigen::Index i = 0; i < p.rows(); ++i) v.push_back({p(i, 0), p(i, 1), p(i, 2)});
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST(Filters, VoxelAverageReproducesThePapersClouds) {
  for (const std::string name : {"cup_X", "plate_shapes"}) {
    const std::string raw = std::string(TEC_SHARED_DATA) + "/" + name + ".ply";
    if (!std::ifstream(raw)) GTEST_SKIP() << "shared data absent";
    SCOPED_TRACE(name);
    const Cloud v = voxel_average(io::read_cloud(raw), 0.003);
    const Cloud ref = io::read_cloud(std::string(TEC_SHARED_DATA) + "/reference/" + name + ".vox3mm.ply");
    ASSERT_EQ(v.size(), ref.size());
    const auto a = sorted_rows(v.points), b = sorted_rows(ref.points);
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(a[i][std::size_t(k)], b[i][std::size_t(k)], 1e-12) << i;
  }
}

TEST(Filters, VoxelAverageMeansEverything) {
  Cloud c;
  c.points.resize(3, 3);
  c.points << 0.0, 0, 0, 0.001, 0, 0, 1, 1, 1;
  c.colors.resize(3, 3);
  c.colors << 255, 0, 0, 254, 0, 0, 0, 0, 0;
  c.set_field("w", Eigen::Vector3d(1, 2, 5));
  const Cloud v = voxel_average(c, 0.01);
  ASSERT_EQ(v.size(), 2);
  EXPECT_DOUBLE_EQ(v.points(0, 0), 0.0005);
  EXPECT_EQ(v.colors(0, 0), 255);  // 254.5 rounds up: a voxel is "full red" only if all of it was
  EXPECT_EQ(v.field("w")->values[0], 1.5);
  expect_error([&] { voxel_average(c, 0); }, Exit::usage, "voxel size must be positive");
}

TEST(Filters, DuplicatesNonFiniteAndOutliers) {
  Cloud c;
  c.points.resize(6, 3);
  c.points << 0, 0, 0, 1, 0, 0, 0, 0, 0, NAN, 0, 0, 0, 1, 0, 1, 1, 0;
  std::size_t removed = 0;
  const Cloud finite = remove_nonfinite(c, removed);
  EXPECT_EQ(removed, 1u);
  const Cloud unique = remove_duplicates(finite, removed);
  EXPECT_EQ(removed, 1u);
  EXPECT_EQ(unique.size(), 4);
  // A grid with one far point: only that one goes.
  Cloud g;
  g.points.resize(101, 3);
  for (int i = 0; i < 100; ++i) g.points.row(i) << 0.01 * (i % 10), 0.01 * (i / 10), 0;
  g.points.row(100) << 5, 5, 5;
  const Cloud kept = remove_statistical_outliers(g, 8, 2.0, removed);
  EXPECT_EQ(removed, 1u);
  EXPECT_EQ(kept.size(), 100);
  EXPECT_LT(kept.points.col(0).maxCoeff(), 1.0);
}
