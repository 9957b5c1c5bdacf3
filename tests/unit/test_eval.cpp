#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <limits>

#include "tec/eval/aggregate.hpp"
#include "tec/eval/metrics.hpp"
#include "tec/plot/figures.hpp"
#include "tec/eval/table.hpp"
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
  o.goal = 0.5;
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
  EXPECT_DOUBLE_EQ(m.scalars.at("peak_speed_m_s"), 0);  // it never moves (whatever its stored velocity says)
  EXPECT_DOUBLE_EQ(m.scalars.at("mean_speed_m_s"), 0);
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
  runs[0].path = "results/compare/bowl/smc-s1.h5";
  EXPECT_EQ(eval::parameter(runs[0], "dir"), "bowl");
  runs[0].path = "smc-s1.h5";
  EXPECT_EQ(eval::parameter(runs[0], "dir"), ".");
}

TEST(Eval, TheGoalIsOnTheChosenSeriesAndMayBeMissed) {
  eval::MetricOptions o;
  o.goal = 0.5;
  o.goal_metric = "epsilon_p";  // 0.81 on every step: never reached
  EXPECT_DOUBLE_EQ(eval::evaluate(grid_run(3), o).scalars.at("time_to_goal_s"), -1);
  o.goal_metric = "untouched";  // 0.5 ≤ 0.5 from the first step
  EXPECT_DOUBLE_EQ(eval::evaluate(grid_run(3), o).scalars.at("time_to_goal_s"), 0);
  o.goal_metric = "covered";  // rises: reached at ≥ (0.5 from the first step), not at ≤
  o.goal = 0.6;
  EXPECT_DOUBLE_EQ(eval::evaluate(grid_run(3), o).scalars.at("time_to_goal_s"), -1);
  o.goal = 0.5;
  EXPECT_DOUBLE_EQ(eval::evaluate(grid_run(3), o).scalars.at("time_to_goal_s"), 0);
  o.goal_metric = "dirt";  // a run without the dirt model has no such series
  expect_error([&] { eval::evaluate(grid_run(3), o); }, Exit::data, "grid", "no 'dirt' series");
  EXPECT_EQ(eval::evaluate(grid_run(3), {}).scalars.count("time_to_goal_s"), 0u);  // not asked
  EXPECT_DOUBLE_EQ(eval::evaluate(grid_run(3), {}).scalars.at("on_target_share"), 1.0);
}

TEST(Eval, QuartilesTreatANeverReachedGoalAsInfinite) {
  const double inf = std::numeric_limits<double>::infinity();
  const eval::Quartiles a = eval::quartiles({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(a.median, 2.5);
  EXPECT_DOUBLE_EQ(a.q1, 1.75);
  EXPECT_DOUBLE_EQ(a.q3, 3.25);
  EXPECT_DOUBLE_EQ(a.mean, 2.5);
  const eval::Quartiles b = eval::quartiles({10, inf, 20});  // sorted 10, 20, inf
  EXPECT_DOUBLE_EQ(b.median, 20);                             // on the finite value exactly: not NaN
  EXPECT_DOUBLE_EQ(b.q1, 15);
  EXPECT_TRUE(std::isinf(b.q3));
  EXPECT_DOUBLE_EQ(b.mean, 15);  // of the finite values
  const eval::Quartiles c = eval::quartiles({inf, 5});
  EXPECT_TRUE(std::isinf(c.median));
  // Half the runs unreached (the plate's α = 100 row): the median is infinite, q1 is not.
  const eval::Quartiles half = eval::quartiles({inf, 152, inf, 160, inf, 150, inf, 170, inf, 155});
  EXPECT_TRUE(std::isinf(half.median));
  EXPECT_DOUBLE_EQ(half.q1, 155 + 0.25 * (160 - 155));  // sorted 150 152 155 160 170 ∞…: position 2.25
  const eval::Quartiles none = eval::quartiles({inf, inf});
  EXPECT_TRUE(std::isinf(none.median) && std::isinf(none.mean));
}

TEST(Eval, TablesOfGroups) {
  // Two groups: A with goal times 2 and never, B with 4 and 6; path lengths 1, 3 and 2, 2.
  std::vector<eval::Metrics> m(4);
  const double goal_time[] = {2, -1, 4, 6}, path[] = {1, 3, 2, 2};
  for (int i = 0; i < 4; ++i) {
    m[i].series.values["epsilon_p"] = Eigen::Vector2d(1.0, 0.1 * (i + 1));
    m[i].scalars = {{"time_to_goal_s", goal_time[i]}, {"path_length_m", path[i]}, {"on_target_share", 0.5}, {"mean_speed_m_s", 0.002}};
  }
  // Held at an edge: known for A's runs (1 % and 3 %), not for one of B's (a file before /cover/edge).
  m[0].scalars["edge_stop_share"] = 0.01;
  m[1].scalars["edge_stop_share"] = 0.03;
  m[2].scalars["edge_stop_share"] = 0.0;
  const std::vector<eval::Group> groups = {{{{"controller", "A"}, {"start", "0,1,2"}}, {0, 1}}, {{{"controller", "B"}, {"start", "0,1,2"}}, {2, 3}}};
  const std::vector<eval::GroupRow> rows = eval::group_rows(groups, m, "epsilon_p");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].goal_reached, 1);
  EXPECT_TRUE(std::isinf(rows[0].scalars.at("time_to_goal_s").median));
  EXPECT_DOUBLE_EQ(rows[1].scalars.at("time_to_goal_s").median, 5);
  EXPECT_DOUBLE_EQ(rows[0].final_metric.median, 0.15);
  eval::MetricOptions goal;
  goal.goal = 0.3;
  goal.goal_metric = "epsilon_p";
  const std::string md = eval::format_table(rows, {"controller"}, "epsilon_p", goal, "md");
  EXPECT_EQ(md,
            "| controller | runs | epsilon_p final | time to epsilon_p ≤ 0.3 (s) | reached | path length (m) | time on target (%) | mean speed (mm/s) | held at an edge (%) |\n"
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
            "| A | 2 | 0.15 [0.125, 0.175] | never [never, never] | 1/2 | 2 [1.5, 2.5] | 50 [50, 50] | 2 [2, 2] | 2 [1.5, 2.5] |\n"
            "| B | 2 | 0.35 [0.325, 0.375] | 5 [4.5, 5.5] | 2/2 | 2 [2, 2] | 50 [50, 50] | 2 [2, 2] | n/a |\n");
  // CSV: a start's commas quoted, infinity spelt out, full precision.
  const std::string csv = eval::format_table(rows, {"start", "controller"}, "epsilon_p", goal, "csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "start,controller,n,epsilon_p_final_median,epsilon_p_final_q1,epsilon_p_final_q3,time_to_goal_s_median,time_to_goal_s_q1,"
            "time_to_goal_s_q3,path_length_m_median,path_length_m_q1,path_length_m_q3,on_target_share_median,on_target_share_q1,"
            "on_target_share_q3,mean_speed_m_s_median,mean_speed_m_s_q1,mean_speed_m_s_q3,edge_stop_share_median,edge_stop_share_q1,"
            "edge_stop_share_q3,goal_reached");
  EXPECT_NE(csv.find(",,,2\n"), std::string::npos) << csv;  // B's unknown share: empty cells, then goal_reached
  EXPECT_NE(csv.find("\n\"0,1,2\",A,2,0.15000000000000002,0.125,0.17500000000000002,inf,inf,inf,2,1.5,2.5,"), std::string::npos) << csv;
  EXPECT_EQ(eval::format_table(rows, {}, "epsilon_p", {}, "tsv").substr(0, 30), "n\tepsilon_p_final_median\tepsil");
  expect_error([&] { eval::format_table(rows, {}, "epsilon_p", {}, "xls"); }, Exit::usage, "md, csv or tsv");
  // The goal's own series names the column (--epsilon-goal with --metric epsilon_p), a rising
  // series reads ≥; a '|' in a key is escaped in Markdown, a tab quoted in TSV.
  goal.goal_metric = "covered";
  std::vector<eval::GroupRow> odd = rows;
  odd[0].key["controller"] = "a|b\tc";
  const std::string md2 = eval::format_table(odd, {"controller"}, "epsilon_p", goal, "md");
  EXPECT_NE(md2.find("| time to covered ≥ 0.3 (s) |"), std::string::npos) << md2;
  EXPECT_NE(md2.find("\n| a\\|b\tc | 2 |"), std::string::npos) << md2;
  const std::string tsv = eval::format_table(odd, {"controller"}, "epsilon_p", goal, "tsv");
  EXPECT_NE(tsv.find("\n\"a|b\tc\"\t2\t"), std::string::npos) << tsv;
}

TEST(Eval, FiguresDecodeAndARedTargetRendersRed) {
  TempDir d;
  plot::LineSet s{"a", {Eigen::Vector3d(1, 0.5, 0.2), Eigen::Vector3d(1, 0.6, 0.3)}, Eigen::Vector3d(1, 0.55, 0.25),
                  Eigen::Vector3d(0, 0.05, 0.05)};
  plot::plot_metric(d / "m.png", {s}, 1.0, "eps", "t");
  cairo_surface_t* png = cairo_image_surface_create_from_png((d / "m.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  // One column, 3.5 × 2.5 in, at 300 dpi.
  EXPECT_EQ(cairo_image_surface_get_width(png), 1050);
  EXPECT_EQ(cairo_image_surface_get_height(png), 750);
  EXPECT_EQ(cairo_image_surface_get_format(png), CAIRO_FORMAT_RGB24);
  cairo_surface_destroy(png);
  plot::plot_boxes(d / "b.svg", {{"5", {1, 2, 3}}, {"10", {2, 3, 9}}}, "alpha", "eps", "t");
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
  plot::Render r;
  r.view = Eigen::Vector3d(0, 0, -1);
  r.up = Eigen::Vector3d(0, 1, 0);
  r.colormap = "grey-red";
  plot::render_cloud(d / "r.png", p, value, {}, r);
  cairo_surface_t* img = cairo_image_surface_create_from_png((d / "r.png").c_str());
  ASSERT_EQ(cairo_surface_status(img), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(img);
  const unsigned char* px = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  const auto rgb = [&](int x, int y) {
    const std::uint32_t v = *reinterpret_cast<const std::uint32_t*>(px + y * stride + 4 * x);
    return Eigen::Vector3i(int((v >> 16) & 255), int((v >> 8) & 255), int(v & 255));
  };
  // 3.5 × 3 in at 300 dpi (1050 × 900 px); the drawing area left of the colour bar (52 pt) is
  // centred at 100 pt, the plate 196.8 pt across it (the height limits), its right fifth the target.
  const double k = 300.0 / 72;
  const int y = int(108 * k), right_x = int((100 + 0.8 * 98.4) * k), left_x = int((100 - 0.8 * 98.4) * k);
  const Eigen::Vector3i red = rgb(right_x, y), grey = rgb(left_x, y);
  EXPECT_GT(red[0], 200);
  EXPECT_LT(red[1], 60);
  EXPECT_LT(red[2], 60);
  // Grey (191) under Lambert shading: a plate facing the viewer, the light over the shoulder.
  EXPECT_NEAR(grey[0], grey[2], 3);
  EXPECT_NEAR(grey[0], 191 * 0.92, 10);
  cairo_surface_destroy(img);
  expect_error([&] { plot::plot_metric(d / "m.jpg", {s}, 1, "", ""); }, Exit::usage, "figures are .png, .pdf or .svg");
  expect_error([] { plot::colormap("rainbow", 0.5); }, Exit::usage, "unknown colour map");
}

namespace {

// The grid's coverage after each step of an agent walking along y = 0.04 (no point at the disk's
// edge, where rounding would decide), by brute force: every
// point within the footprint's 1.5 cm of the agent gets 1 per step, normalized by the total.
std::vector<Eigen::VectorXd> brute_force_coverage(const eval::Run& r) {
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(r.points.rows());
  for (long t = 0; t < r.steps; ++t) {
    for (Eigen::Index i = 0; i < r.points.rows(); ++i)
      if ((r.points.row(i).transpose() - r.x[std::size_t(t)]).norm() <= 0.015) sum[i] += 1;
    out.push_back(sum / sum.sum());
  }
  return out;
}

eval::Run walking_run() {
  eval::Run r = grid_run(6);
  for (long t = 0; t < 6; ++t) r.x[std::size_t(t)] = r.projected[std::size_t(t)] = Eigen::Vector3d(0.01 + 0.0137 * double(t), 0.04, 0);
  return r;
}

}  // namespace

TEST(Eval, EpsilonOfAMovingAgentMatchesABruteForceCount) {
  const eval::Run r = walking_run();
  const eval::Metrics m = eval::evaluate(r, {});
  const std::vector<Eigen::VectorXd> c = brute_force_coverage(r);
  for (long t = 0; t < r.steps; ++t) {
    const double eps = (r.p - c[std::size_t(t)]).cwiseMax(0.0).norm() / r.p.sum();
    EXPECT_NEAR(m.series.values.at("epsilon")[t], eps, 1e-14) << "step " << t;
  }
  // The walk passes the points of the target in turn: the metric is not constant.
  EXPECT_GT(m.series.values.at("epsilon")[0] - m.series.values.at("epsilon")[5], 0.05);
  // Speeds are path over time: 5 steps of 13.7 mm, dt 2 s.
  EXPECT_NEAR(m.scalars.at("path_length_m"), 5 * 0.0137, 1e-12);
  EXPECT_NEAR(m.scalars.at("mean_speed_m_s"), 0.0137 / 2, 1e-12);
  EXPECT_NEAR(m.scalars.at("peak_speed_m_s"), 0.0137 / 2, 1e-12);
}

TEST(Eval, SpectralMetricIsTheSobolevNormOfCoverageMinusTarget) {
  // The grid's own cosine basis (Neumann modes of a 0.1 m square, M = the spacing's area):
  // Σ_k (1 + λ_k)^(−s) (c_k − p_k)², c_k = Σ m_i φ_ik c_i, computed here from the brute-force c.
  eval::Run r = walking_run();
  const int K = 9;
  r.M = Eigen::VectorXd::Constant(100, 1e-4);
  r.phi.resize(100, K);
  r.lambda.resize(K);
  for (int k = 0; k < K; ++k) {
    const int a = k % 3, b = k / 3;
    r.lambda[k] = M_PI * M_PI * (a * a + b * b) / 0.01;
    for (int i = 0; i < 100; ++i)
      r.phi(i, k) = std::cos(a * M_PI * (0.01 * (i % 10) + 0.005) / 0.1) * std::cos(b * M_PI * (0.01 * (i / 10) + 0.005) / 0.1);
  }
  eval::MetricOptions o;
  o.spectral = true;
  const eval::Metrics m = eval::evaluate(r, o);
  const std::vector<Eigen::VectorXd> c = brute_force_coverage(r);
  const Eigen::VectorXd w = (1.0 + r.lambda.array()).pow(-o.sobolev_s).matrix();
  for (long t = 0; t < r.steps; ++t) {
    const Eigen::VectorXd d = r.phi.transpose() * r.M.cwiseProduct(c[std::size_t(t)] - r.p);
    const double want = (w.array() * d.array().square()).sum();
    EXPECT_NEAR(m.series.values.at("spectral")[t], want, 1e-12 * want) << "step " << t;
  }
  // Coverage that equals the target has none.
  eval::Run still = grid_run(1);
  still.p = brute_force_coverage(still)[0];
  still.M = r.M, still.phi = r.phi, still.lambda = r.lambda;
  EXPECT_LT(eval::evaluate(still, o).series.values.at("spectral")[0], 1e-30);
}
