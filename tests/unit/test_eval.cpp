#include <gtest/gtest.h>

#include <cairo.h>

#include "tec/eval/aggregate.hpp"
#include "tec/eval/metrics.hpp"
#include "tec/eval/plot.hpp"
#include "tec/io/bytes.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

// A 10 × 10 grid of 1 cm spacing in the plane z = 0, the target 1/4 on four points, an agent
// that sits at (0.04, 0.04) for `steps` steps with a disk footprint of 1.5 cm: it covers the 3 × 3
// block around it.
eval::Run grid_run(long steps) {
  eval::Run r;
  r.path = "grid";
  r.points.resize(100, 3);
  for (int i = 0; i < 100; ++i) r.points.row(i) << 0.01 * (i % 10), 0.01 * (i / 10), 0;
  r.p = Eigen::VectorXd::Zero(100);
  for (int i : {44, 45, 47, 48}) r.p[i] = 0.25;  // (4,4), (5,4) under the footprint; (7,4), (8,4) not
  r.steps = steps;
  r.agents = 1;
  for (long t = 0; t < steps; ++t) {
    r.x.emplace_back(0.04, 0.04, 0);
    r.projected.emplace_back(0.04, 0.04, 0);
    r.v.emplace_back(0.001 * double(t), 0, 0);
  }
  r.epsilon = Eigen::VectorXd::Zero(steps);
  r.attrs = {{"footprint", "disk"}, {"agent_radius", 0.015}, {"min_neighbors", 5.0}, {"dt", 2.0}};
  return r;
}

}  // namespace

TEST(Eval, MetricsOfAHandComputedCase) {
  const eval::Run r = grid_run(3);
  eval::MetricOptions o;
  o.epsilon_goal = 0.5;
  const eval::Metrics m = eval::evaluate(r, o);
  // c = 1/9 on the block; p − c = 0.25 − 1/9 on two points, 0.25 on two.
  const double inside = 0.25 - 1.0 / 9, eps = std::sqrt(2 * inside * inside + 2 * 0.0625);
  for (long t = 0; t < 3; ++t) {
    EXPECT_NEAR(m.series.values.at("epsilon")[t], eps, 1e-15);
    EXPECT_NEAR(m.series.values.at("epsilon_p")[t], eps / 0.5, 1e-15);
    EXPECT_NEAR(m.series.values.at("untouched")[t], 0.5, 1e-15);
    EXPECT_NEAR(m.series.values.at("covered")[t], 0.5, 1e-15);
    EXPECT_NEAR(m.series.values.at("judge")[t], eps / 0.5, 1e-15);  // the judge's disk is the footprint here
  }
  EXPECT_EQ(m.series.values.count("dirt"), 0u);  // no dirt model
  EXPECT_DOUBLE_EQ(m.scalars.at("path_length_m"), 0);
  EXPECT_DOUBLE_EQ(m.scalars.at("time_on_target_s"), 6);  // 3 steps × dt 2 s on a target point
  EXPECT_DOUBLE_EQ(m.scalars.at("peak_speed_m_s"), 0.002 / 2);
  EXPECT_DOUBLE_EQ(m.scalars.at("mean_speed_m_s"), 0.001 / 2);
  EXPECT_DOUBLE_EQ(m.scalars.at("time_to_goal_s"), 0);  // ε = 0.404 ≤ 0.5 from the first step
}

TEST(Eval, StatisticsOverRuns) {
  const Eigen::VectorXd a = Eigen::Vector3d(1, 10, 0), b = Eigen::Vector3d(2, 20, 0), c = Eigen::Vector3d(3, 30, 0);
  const Eigen::VectorXd d = Eigen::Vector2d(4, 40);  // shorter: the statistics cover the common length
  const eval::Stats s = eval::statistics({&a, &b, &c, &d});
  ASSERT_EQ(s.mean.size(), 2);
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean[0], 2.5);
  EXPECT_NEAR(s.std[0], std::sqrt(5.0 / 3), 1e-15);
  EXPECT_DOUBLE_EQ(s.median[1], 25);
  EXPECT_DOUBLE_EQ(s.q1[0], 1.75);
  EXPECT_DOUBLE_EQ(s.q3[0], 3.25);
  EXPECT_DOUBLE_EQ(s.min[1], 10);
  EXPECT_DOUBLE_EQ(s.max[1], 40);
  EXPECT_EQ(eval::statistics({&a}).std[0], 0);
}

TEST(Eval, GroupsByParametersAndRefusesMixedClouds) {
  std::vector<eval::Run> runs = {grid_run(2), grid_run(2), grid_run(2)};
  runs[0].attrs["alpha_at_start"] = 10.0;
  runs[1].attrs["alpha_at_start"] = 5.0;
  runs[2].attrs["alpha_at_start"] = 10.0;
  for (auto& r : runs) r.cloud_id = 7;
  const std::vector<eval::Group> g = eval::group_runs(runs, {"alpha"});
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0].label(), "alpha=10");
  EXPECT_EQ(g[0].runs, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(g[1].runs, (std::vector<std::size_t>{1}));
  runs[2].cloud_id = 8;
  runs[2].path = "other.h5";
  expect_error([&] { eval::group_runs(runs, {"alpha"}); }, Exit::data, "other.h5", "another cloud");
  EXPECT_EQ(eval::group_runs(runs, {"alpha", "object"}).size(), 3u);
  expect_error([&] { eval::group_runs(runs, {"heat"}); }, Exit::data, "no /cover attribute 'heat'");
  expect_error([&] { eval::group_runs({}, {}); }, Exit::usage, "no runs");
}

TEST(Eval, FiguresDecodeAndARedTargetRendersRed) {
  TempDir d;
  eval::LineSet s{"a", {Eigen::Vector3d(1, 0.5, 0.2), Eigen::Vector3d(1, 0.6, 0.3)}, Eigen::Vector3d(1, 0.55, 0.25),
                  Eigen::Vector3d(0, 0.05, 0.05)};
  eval::plot_metric(d / "m.png", {s}, 1.0, "eps", "t");
  cairo_surface_t* png = cairo_image_surface_create_from_png((d / "m.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 900);
  EXPECT_EQ(cairo_image_surface_get_height(png), 560);
  EXPECT_EQ(cairo_image_surface_get_format(png), CAIRO_FORMAT_RGB24);
  cairo_surface_destroy(png);
  eval::plot_boxes(d / "b.svg", {{"5", {1, 2, 3}}, {"10", {2, 3, 9}}}, "alpha", "eps", "t");
  const std::string svg = io::read_all(d / "b.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // A plate with its target on the +x half, seen from above: red on the right of the image.
  Points p(400, 3);
  Eigen::VectorXd value(400);
  for (int i = 0; i < 400; ++i) {
    p.row(i) << 0.005 * (i % 20), 0.005 * (i / 20), 0;
    value[i] = i % 20 >= 15 ? 1.0 : 0.0;
  }
  eval::Render r;
  r.view = Eigen::Vector3d(0, 0, -1);
  r.up = Eigen::Vector3d(0, 1, 0);
  r.colormap = "grey-red";
  eval::render_cloud(d / "r.png", p, value, {}, r);
  cairo_surface_t* img = cairo_image_surface_create_from_png((d / "r.png").c_str());
  ASSERT_EQ(cairo_surface_status(img), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(img);
  const unsigned char* px = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  const auto rgb = [&](int x, int y) {
    const std::uint32_t v = *reinterpret_cast<const std::uint32_t*>(px + y * stride + 4 * x);
    return Eigen::Vector3i(int((v >> 16) & 255), int((v >> 8) & 255), int(v & 255));
  };
  // The plate spans the drawing area (710 × 600 less margins); its right quarter is the target.
  const int y = 300, right_x = 355 + 230, left_x = 355 - 230;
  const Eigen::Vector3i red = rgb(right_x, y), grey = rgb(left_x, y);
  EXPECT_GT(red[0], 200);
  EXPECT_LT(red[1], 60);
  EXPECT_LT(red[2], 60);
  EXPECT_NEAR(grey[0], 191, 10);
  EXPECT_NEAR(grey[1], 191, 10);
  cairo_surface_destroy(img);
  expect_error([&] { eval::plot_metric(d / "m.jpg", {s}, 1, "", ""); }, Exit::usage, "figures are .png or .svg");
  expect_error([] { eval::colormap("rainbow", 0.5); }, Exit::usage, "unknown colour map");
}
