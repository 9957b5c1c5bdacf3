#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tec/commands/progress.hpp"
#include "tec/core/lengths.hpp"
#include "tec/core/random.hpp"
#include "tec/core/strings.hpp"

#include "test_util.hpp"

using namespace tec;

TEST(Strings, DoubleTextRoundTripIsExact) {
  Rng rng(7);
  for (int i = 0; i < 10000; ++i) {
    const double v = (rng.uniform() - 0.5) * std::pow(10.0, rng.uniform(-300, 300));
    const auto back = parse_double(format_double(v));
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, v) << format_double(v);
  }
}

TEST(Strings, ParsesOtherWritersSpellings) {
  EXPECT_EQ(*parse_double("+1.5"), 1.5);
  EXPECT_TRUE(std::isinf(*parse_double("inf")));
  EXPECT_TRUE(std::isnan(*parse_double("NaN")));
  EXPECT_FALSE(parse_double("1.5x").has_value());
  EXPECT_FALSE(parse_double("").has_value());
  EXPECT_FALSE(parse_int("3.0").has_value());
  EXPECT_EQ(*parse_int("-42"), -42);
}

TEST(Strings, SplitDropsEmptyTokens) {
  auto t = split_tokens("  a \t bb  c ");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1], "bb");
  EXPECT_EQ(trim("  x y \n"), "x y");
}

TEST(Random, StreamIsFixedAcrossPlatforms) {
  // The first draws of seed 1 are part of the determinism contract (tec-synth outputs).
  Rng a(1), b(1), c(2);
  const std::uint64_t first = a.next();
  EXPECT_EQ(first, b.next());
  EXPECT_NE(first, c.next());
  Rng d(3);
  double mean = 0, var = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = d.normal();
    mean += x;
    var += x * x;
  }
  mean /= n;
  var = var / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.01);
}

TEST(Progress, ClockTextRoundsToSecondsAndGrowsAnHourField) {
  EXPECT_EQ(tec::commands::clock_text(0), "0:00");
  EXPECT_EQ(tec::commands::clock_text(59.6), "1:00");
  EXPECT_EQ(tec::commands::clock_text(65.4), "1:05");
  EXPECT_EQ(tec::commands::clock_text(3725), "1:02:05");
  EXPECT_EQ(tec::commands::clock_text(-3), "0:00");
}

// Issue 33: every length is checked against the cloud both ways, and the message gives the value
// in metres and millimetres and, where it fits, the reading in the other unit.
TEST(Lengths, AFootprintLargerThanTheCloudOrSmallerThanATenthOfASpacingIsAnError) {
  const CloudScale cup{0.0025, 0.15};
  std::vector<std::string> w;
  expect_error([&] { check_length("--radius", 7.5, cup, kFootprintLength, w); }, Exit::usage,
               "--radius 7.5 m is more than the whole cloud (0.15 m across)", "7.5 mm is --radius 0.0075");
  expect_error([&] { check_length("--radius", 0.0002, cup, kFootprintLength, w); }, Exit::usage,
               "--radius 0.0002 m (0.2 mm) is 1/13 of the point spacing", "holds no point but the nearest");
  EXPECT_TRUE(w.empty());
  // The same value on a cloud captured in millimetres (points 2.5 units apart, 150 across): the
  // check names the other unit.
  const CloudScale mm{2.5, 150};
  expect_error([&] { check_length("--radius", 0.01, mm, kFootprintLength, w); }, Exit::usage, "is 1/250 of the point spacing",
               "is the cloud in millimetres (150 units across)? then it is --radius 10");
}

TEST(Lengths, UnusualButWorkableLengthsWarnAndOrdinaryOnesSayNothing) {
  const CloudScale cup{0.0025, 0.15};
  std::vector<std::string> w;
  check_length("--radius", 0.0125, cup, kFootprintLength, w);  // 5h: the default
  check_length("--v-max", 0.0025, cup, kStepLength, w);
  check_length("--voxel", 0.003, cup, kVoxelLength, w);
  EXPECT_TRUE(w.empty());
  check_length("--radius", 0.001, cup, kFootprintLength, w);  // under one spacing
  check_length("--radius", 0.1, cup, kFootprintLength, w);    // over half the cloud
  check_length("--v-max", 1e-5, cup, kStepLength, w);         // a hundredth of a spacing
  check_length("--voxel", 0.02, cup, kVoxelLength, w);        // over a tenth of the cloud
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0], "--radius 0.001 m (1 mm) is 1/2.5 of the point spacing (0.0025 m): the footprint holds a point or two");
  EXPECT_EQ(w[1], "--radius 0.1 m (100 mm) is more than half the cloud (0.15 m across); lengths are in metres");
  EXPECT_NE(w[2].find("crossing one spacing takes more than 100 steps"), std::string::npos) << w[2];
  EXPECT_EQ(w[3], "--voxel 0.02 m (20 mm) is more than a tenth of the cloud (0.15 m across); lengths are in metres");
}

TEST(Lengths, APointOffTheSurfaceWarnsWithItsDistanceAndOneOutsideTheCloudFails) {
  const CloudScale cup{0.0025, 0.15};
  std::vector<std::string> w;
  check_position("--disk centre", 0.005, 0.0075, cup, "measured from there", w);
  EXPECT_TRUE(w.empty());
  check_position("--disk centre", 0.02, 0.0075, cup, "measured from there", w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "--disk centre lies 0.02 m (20 mm) from the nearest point of the cloud: measured from there");
  expect_error([&] { check_position("--disk centre", 30, 0.0075, cup, "", w); }, Exit::usage, "lies 30 m from the nearest point",
               "farther than the cloud is across (0.15 m): is it in the cloud's frame and in metres?");
  EXPECT_EQ(millimetre_cloud_warning(cup), "");
  EXPECT_NE(millimetre_cloud_warning({2.5, 150}).find("give --scale 0.001"), std::string::npos);
}
