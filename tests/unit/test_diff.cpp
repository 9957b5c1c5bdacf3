#include <gtest/gtest.h>

#include "tec/diff/diff.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "test_util.hpp"

using namespace tec;

TEST(Compare, Hdf5DatasetsWithinAndBeyondTolerance) {
  TempDir d;
  auto make = [&](const std::string& name, double bump, bool extra) {
    h5::File f = h5::File::create(d / name);
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(100, 0, 1);
    v[42] += bump;
    f.write_vector("/eigs/values", v);
    f.set_attr("/", "history", name);  // ignored by default
    if (extra) f.write_vector("/extra", v);
  };
  make("a.h5", 0, false);
  make("b.h5", 1e-12, false);
  make("c.h5", 1e-3, true);
  diff::Options o;
  EXPECT_TRUE(diff::compare_files(d / "a.h5", d / "b.h5", o).empty());
  const auto diffs = diff::compare_files(d / "c.h5", d / "a.h5", o);
  ASSERT_EQ(diffs.size(), 2u);
  EXPECT_EQ(diffs[0].where, "/eigs/values");
  EXPECT_NE(diffs[0].what.find("1 of 100 values differ; worst at [42]"), std::string::npos) << diffs[0].what;
  EXPECT_NE(diffs[0].what.find("|diff| 0.001"), std::string::npos) << diffs[0].what;
  EXPECT_EQ(diffs[1].where, "/extra");
  o.per_path = {{"/eigs", {1e-2, 0}}};
  EXPECT_EQ(diff::compare_files(d / "c.h5", d / "a.h5", o).size(), 1u);  // only /extra now
  o.ignore.clear();
  EXPECT_EQ(diff::compare_files(d / "a.h5", d / "b.h5", o).size(), 1u);  // history differs
}

TEST(Compare, EqualInfinitiesAreEqual) {
  TempDir d;
  io::write_file_atomic(d / "a.json", R"({"v": [1, 2]})");
  h5::File f = h5::File::create(d / "inf.h5");
  f.write_vector("/v", Eigen::Vector2d(INFINITY, -INFINITY));
  f.close();
  EXPECT_TRUE(diff::compare_files(d / "inf.h5", d / "inf.h5", {}).empty());
  // A relative tolerance of an infinity must not accept a finite value.
  h5::File g = h5::File::create(d / "fin.h5");
  g.write_vector("/v", Eigen::Vector2d(5, -INFINITY));
  g.close();
  diff::Options loose;
  loose.tol.rtol = 0.5;
  const auto diffs = diff::compare_files(d / "fin.h5", d / "inf.h5", loose);
  ASSERT_EQ(diffs.size(), 1u);
  EXPECT_NE(diffs[0].what.find("1 of 2 values differ; worst at [0]"), std::string::npos) << diffs[0].what;
}

TEST(Compare, JsonByContentWhateverTheName) {
  TempDir d;
  io::write_file_atomic(d / "a.out", R"({"x": 1})");
  io::write_file_atomic(d / "b.out", R"({"x": 2})");
  const auto diffs = diff::compare_files(d / "a.out", d / "b.out", {});
  ASSERT_EQ(diffs.size(), 1u);
  EXPECT_EQ(diffs[0].where, "/x");
}

TEST(Compare, JsonKeyByKey) {
  TempDir d;
  io::write_file_atomic(d / "a.json", R"({"points": 10, "h": 0.5, "timings": {"total_s": 1}, "list": [1, 2, 3]})");
  io::write_file_atomic(d / "b.json", R"({"points": 11, "h": 0.5, "timings": {"total_s": 9}, "list": [1, 2, 4], "new": 1})");
  const auto diffs = diff::compare_files(d / "a.json", d / "b.json", {});
  ASSERT_EQ(diffs.size(), 3u);
  EXPECT_EQ(diffs[0].where, "/list");
  EXPECT_EQ(diffs[1].where, "/new");
  EXPECT_EQ(diffs[2].where, "/points");
}

TEST(Compare, PlyPropertyByProperty) {
  TempDir d;
  Cloud c;
  c.points = Points::Random(20, 3);
  c.set_field("target", Eigen::VectorXd::Zero(20));
  io::write_cloud(d / "a.ply", c);
  io::WriteOptions ascii;
  ascii.ascii = true;
  io::write_cloud(d / "a_ascii.ply", c, ascii);
  EXPECT_TRUE(diff::compare_files(d / "a_ascii.ply", d / "a.ply", {}).empty());  // encoding is not content
  c.points(7, 1) += 0.5;
  c.fields.clear();
  io::write_cloud(d / "b.ply", c);
  const auto diffs = diff::compare_files(d / "b.ply", d / "a.ply", {});
  ASSERT_EQ(diffs.size(), 2u);
  EXPECT_EQ(diffs[0].where, "vertex.scalar_target");
  EXPECT_EQ(diffs[1].where, "vertex.y");
  EXPECT_NE(diffs[1].what.find("worst at [7]"), std::string::npos);
}
