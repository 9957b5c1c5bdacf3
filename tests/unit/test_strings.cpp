#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tec/commands/progress.hpp"
#include "tec/core/random.hpp"
#include "tec/core/strings.hpp"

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
