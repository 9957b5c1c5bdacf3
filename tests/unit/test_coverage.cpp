#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "tec/core/random.hpp"
#include "tec/coverage/tangent_sphere.hpp"
#include "tec/coverage/cover.hpp"
#include "tec/coverage/smc.hpp"
#include "tec/coverage/steer.hpp"
#include "tec/coverage/field.hpp"
#include "tec/coverage/poly.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/laplace/laplace.hpp"
#include "tec/spectral/eigs.hpp"
#include "tec/synth/synth.hpp"
#include "tec/target/target.hpp"
#include "test_util.hpp"

using namespace tec;
using coverage::RowMatrixXd;

namespace {

std::vector<std::uint32_t> all_of(Eigen::Index n) {
  std::vector<std::uint32_t> v(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::uint32_t(i);
  return v;
}

// A problem on a synthetic surface: Laplacian, eigenpairs, a target from `target`.
struct Surface {
  Cloud cloud;
  laplace::Result lap;
  spectral::Eigenpairs eig;
  RowMatrixXd phi;
  coverage::Problem problem(const Eigen::VectorXd& p) const {
    coverage::Problem pr;
    pr.points = &cloud.points;
    pr.normals = nullptr;
    pr.phi = &phi;
    pr.lambda = eig.values;
    pr.M = lap.op.M;
    pr.C = &lap.op.C;
    pr.p = p / p.sum();
    pr.h = mean_spacing(cloud.points);
    return pr;
  }
};

// The surface of `o`, its Laplacian and k eigenpairs; the cloud's exact normals kept or dropped.
Surface synthetic(const synth::Options& o, int k, bool keep_normals) {
  Surface s;
  s.cloud = synth::generate(o);
  if (!keep_normals) s.cloud.normals.resize(0, 3);
  s.lap = laplace::point_cloud_laplacian(s.cloud.points);
  spectral::EigsOptions eo;
  eo.k = k;
  s.eig = spectral::smallest_eigenpairs(s.lap.op.C, s.lap.op.M, eo);
  s.phi = s.eig.vectors;
  return s;
}

Surface surface(synth::Shape shape, std::size_t n, int k) {
  synth::Options o;
  o.shape = shape;
  o.n = n;
  return synthetic(o, k, false);
}

// How far a projected agent lies from a fresh local fit at it (0 when it is on the surface the
// loop sees): the loop's neighbours, those within r_a or, fewer than 20, the 20 nearest.
double off_local_fit(const KdTree& tree, const Points& P, const Eigen::Vector3d& x, double radius) {
  std::vector<std::pair<std::uint32_t, double>> near;
  tree.radius(x, radius, near);
  std::vector<std::uint32_t> idx;
  for (const auto& q : near) idx.push_back(q.first);
  if (idx.size() < 20) {
    std::vector<double> d2;
    tree.knn(x, 20, idx, d2);
  }
  const coverage::TangentFit f = coverage::fit_tangent(P, idx, x, radius);
  return (coverage::project_onto(f, x).point - x).norm();
}

}  // namespace

TEST(Cga, FitRecoversANoisySphericalPatchAndAPlane) {
  Rng rng(3);
  const Eigen::Vector3d c(0.3, -0.2, 0.5);
  const double R = 0.04;
  Points p(400, 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    // A cap of half-angle 0.4 rad around +z, radial noise 1e-5 (0.025% of R).
    const double th = 0.4 * std::sqrt(rng.uniform()), ph = 2 * M_PI * rng.uniform(), r = R + 1e-5 * rng.normal();
    p.row(i) = (c + r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th))).transpose();
  }
  const Eigen::Vector3d at = c + Eigen::Vector3d(0.001, 0, R + 0.002);
  const coverage::TangentFit f = coverage::fit_tangent(p, all_of(400), at, 0.01);
  ASSERT_FALSE(f.plane);
  EXPECT_NEAR(f.radius, R, 2e-3 * R);
  EXPECT_LT((f.center - c).norm(), 2e-3 * R);
  const std::vector<double> res = coverage::fit_residuals(f, p, all_of(400));
  EXPECT_LT(*std::max_element(res.begin(), res.end()), 6e-5);  // geometric distances, metres
  // Projection: the closer point of the sphere on the line through the centre.
  const coverage::Projected pr = coverage::project_onto(f, at);
  const Eigen::Vector3d closed = f.center + f.radius * (at - f.center).normalized();
  EXPECT_LT((pr.point - closed).norm(), 1e-15);
  EXPECT_LT((pr.normal - (at - f.center).normalized()).norm(), 1e-12);
  // A tilted plane: recognised as a plane; projection along its normal.
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    p.row(i) = (Eigen::Vector3d(0.1, 0.1, 0.1) + 0.01 * rng.uniform(-1, 1) * e1 + 0.01 * rng.uniform(-1, 1) * e2).transpose();
  const coverage::TangentFit g = coverage::fit_tangent(p, all_of(400), Eigen::Vector3d(0.1, 0.1, 0.1) + 0.003 * n, 0.01);
  ASSERT_TRUE(g.plane);
  EXPECT_GT(std::abs(g.normal.dot(n)), 1 - 1e-12);
  const Eigen::Vector3d q = Eigen::Vector3d(0.1, 0.1, 0.1) + 0.002 * e1 + 0.005 * n;
  EXPECT_LT((coverage::project_onto(g, q).point - (q - 0.005 * n)).norm(), 1e-12);
}

TEST(Cga, CubicFitGradientIsExactForACubicField) {
  Rng rng(5);
  const coverage::TangentFrame frame = coverage::tangent_frame(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0.6, 0.8));
  const int n = 40;
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv(n, 2);
  Eigen::VectorXd f(n), w(n);
  const auto field = [](double a, double b) {
    return 0.5 + 2 * a - 3 * b + a * a - 4 * a * b + 0.5 * b * b + 7 * a * a * a - a * a * b + 2 * a * b * b - 3 * b * b * b;
  };
  for (int i = 0; i < n; ++i) {
    uv(i, 0) = 0.01 * rng.uniform(-1, 1);
    uv(i, 1) = 0.01 * rng.uniform(-1, 1);
    f[i] = field(uv(i, 0), uv(i, 1));
    w[i] = 0.2 + rng.uniform();
  }
  const Eigen::Vector3d g = coverage::cubic_gradient(frame, uv, f, w, Eigen::Vector2d::Zero(), 0.01);
  EXPECT_LT((g - (2 * frame.e1 - 3 * frame.e2)).norm(), 1e-9);
  // At another point of the plane: the analytic gradient there.
  const double a = 0.004, b = -0.002;
  const Eigen::Vector3d h = coverage::cubic_gradient(frame, uv, f, w, Eigen::Vector2d(a, b), 0.01);
  const double ga = 2 + 2 * a - 4 * b + 21 * a * a - 2 * a * b + 2 * b * b, gb = -3 - 4 * a + b - a * a + 4 * a * b - 9 * b * b;
  EXPECT_LT((h - (ga * frame.e1 + gb * frame.e2)).norm(), 1e-9);
  EXPECT_NEAR(frame.e1.dot(frame.normal), 0, 1e-15);
  EXPECT_NEAR(frame.e1.cross(frame.e2).dot(frame.normal), 1, 1e-15);
}

TEST(Diffusion, FullBasisEqualsTheDenseExponentialAndImplicitAgreesToFirstOrder) {
  const Surface s = surface(synth::Shape::sphere, 250, 250);  // dense: all N pairs
  const Eigen::Index n = 250;
  const Eigen::VectorXd& M = s.lap.op.M;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) p[i] = s.cloud.points(i, 2) > 0.02 ? 1.0 : 0.0;
  coverage::CoverageField field(s.phi, M, p / p.sum(), true);
  field.add(3, 0.5);
  field.add(7, 1.5);
  field.settle();
  const Eigen::VectorXd src = field.source_vector();
  const Eigen::MatrixXd C = Eigen::MatrixXd(s.lap.op.C);
  const Eigen::VectorXd r = M.cwiseSqrt(), ri = r.cwiseInverse();
  const Eigen::MatrixXd S = ri.asDiagonal() * C * ri.asDiagonal();  // M^-½ C M^-½
  const auto spectral = [&](double tau) {
    const Eigen::VectorXd d = (-tau * s.eig.values.array()).exp().matrix();
    return Eigen::VectorXd(s.phi * d.cwiseProduct(field.source_coefficients()));
  };
  const double tau = 0.01;
  const Eigen::MatrixXd E = (-tau * S).exp();  // Padé, independent of the eigensolver
  const Eigen::VectorXd dense = ri.asDiagonal() * (E * (r.asDiagonal() * src));
  EXPECT_LT((spectral(tau) - dense).cwiseAbs().maxCoeff(), 1e-10 * dense.cwiseAbs().maxCoeff());
  // Backward Euler (M + τC)⁻¹ M s differs from the exponential by O(τ²).
  const auto implicit = [&](double t) {
    const Eigen::MatrixXd A = Eigen::MatrixXd(M.asDiagonal()) + t * C;
    return Eigen::VectorXd(A.ldlt().solve(M.cwiseProduct(src)));
  };
  const double t1 = 0.01 / s.eig.values[n - 1];  // λτ ≪ 1 for every mode
  const double e1 = (spectral(t1) - implicit(t1)).norm(), e2 = (spectral(t1 / 2) - implicit(t1 / 2)).norm();
  EXPECT_GT(e1, 0);
  EXPECT_NEAR(e2 / e1, 0.25, 0.03);
}

TEST(Diffusion, IncrementalProjectionMatchesTheFullOneOver10kSteps) {
  const Surface s = surface(synth::Shape::hemisphere, 1500, 60);
  const Eigen::Index n = 1500;
  Eigen::VectorXd p(n);
  Rng rng(11);
  for (Eigen::Index i = 0; i < n; ++i) p[i] = s.cloud.points(i, 0) > 0 ? 1 + rng.uniform() : 0.0;
  p /= p.sum();
  coverage::CoverageField inc(s.phi, s.lap.op.M, p, true), full(s.phi, s.lap.op.M, p, false);
  double worst = 0, worst_sum = 0;
  for (int t = 0; t < 10000; ++t) {
    // A footprint of 30 points around a wandering centre.
    const auto centre = std::uint32_t(rng.next() % std::uint64_t(n));
    for (int j = 0; j < 30; ++j) {
      const auto i = std::uint32_t((centre + std::uint32_t(j) * 7u) % std::uint32_t(n));
      const double w = rng.uniform();
      inc.add(i, w);
      full.add(i, w);
    }
    inc.settle();
    full.settle();
    if (t % 500 == 499) {
      const Eigen::VectorXd a = inc.source_coefficients(), b = full.source_coefficients();
      worst = std::max(worst, (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff());
      worst_sum = std::max(worst_sum, std::abs(inc.source_sum() - full.source_sum()) / full.source_sum());
    }
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(worst_sum, 1e-12);
}

TEST(Cover, AgentStaysOnTheSurfaceAndReachesTheCapFromTheAntipode) {
  const Surface s = surface(synth::Shape::sphere, 3000, 100);
  const double R = 0.05;
  Eigen::VectorXd p = target::disk(s.cloud.points, Eigen::Vector3d(0, 0, R), 0.015);  // a cap around +z
  coverage::Problem pr = s.problem(p);
  coverage::Options o;
  o.steps = 400;
  o.alpha = {{0, 400}};  // λ₁τ ≈ 1: heat from the cap reaches the antipode
  o.radius = 4 * pr.h;
  o.v_max = o.a_max = 0.5 * pr.h;
  const KdTree tree(s.cloud.points);
  double worst_off = 0;
  long reached = -1;
  const auto seen = [&](const coverage::StepRecord& r) {
    const coverage::AgentState& a = (*r.agents)[0];
    // On the local fit: a fresh fit at the projected point passes through it.
    worst_off = std::max(worst_off, off_local_fit(tree, s.cloud.points, a.projected, o.radius));
    if (reached < 0 && a.projected.z() > R * std::cos(0.015 / R)) reached = r.t;
  };
  const coverage::Result res = coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, -R)}, o, seen);
  EXPECT_LT(worst_off, 0.05 * pr.h);
  EXPECT_GE(reached, 0) << "the agent never reached the cap";
  EXPECT_LT(res.epsilon, res.epsilon0);
}

TEST(Cover, TwoAgentsShareOneCoverage) {
  const Surface s = surface(synth::Shape::sphere, 2000, 50);
  coverage::Problem pr = s.problem(Eigen::VectorXd::Ones(2000));
  coverage::Options o;
  o.steps = 1;
  o.radius = 4 * pr.h;
  const Eigen::Vector3d a(0, 0, 0.05), b(0, 0, -0.05);
  const coverage::Result two = coverage::run_coverage(pr, {a, b}, o, {});
  const coverage::Result one = coverage::run_coverage(pr, {a}, o, {});
  // One footprint each, normalized together: each half of the coverage.
  double top = 0, bottom = 0;
  for (Eigen::Index i = 0; i < 2000; ++i) (s.cloud.points(i, 2) > 0 ? top : bottom) += two.c[i];
  EXPECT_NEAR(top + bottom, 1, 1e-12);
  EXPECT_NEAR(top, 0.5, 0.1);
  EXPECT_GT(bottom, 0.4);
  EXPECT_NEAR(one.c.sum(), 1, 1e-12);
  for (Eigen::Index i = 0; i < 2000; ++i) {
    if (s.cloud.points(i, 2) < 0) {
      EXPECT_EQ(one.c[i], 0.0);
    }
  }
}

TEST(Cover, StartsAndSchedules) {
  const Surface s = surface(synth::Shape::sphere, 1000, 30);
  coverage::Problem pr = s.problem(Eigen::VectorXd::Ones(1000));
  coverage::Options o;
  o.steps = 2;
  o.radius = 0.01;
  expect_error([&] { coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, 0.2)}, o, {}); }, Exit::data, "start 0 lies",
               "from the surface");
  const coverage::Result r = coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, 0.065)}, o, {});
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("projected onto it"), std::string::npos);
  const std::vector<coverage::AlphaStep> a = coverage::parse_alpha("0:100,200:10");
  EXPECT_EQ(coverage::alpha_at(a, 0), 100);
  EXPECT_EQ(coverage::alpha_at(a, 199), 100);
  EXPECT_EQ(coverage::alpha_at(a, 200), 10);
  EXPECT_TRUE(coverage::parse_alpha("auto").empty());
  expect_error([] { coverage::parse_alpha("0:10,0:5"); }, Exit::usage, "STEP:ALPHA");
  expect_error([] { coverage::parse_alpha("-3"); }, Exit::usage, "alpha > 0");
}

TEST(Cover, AgentStaysOnACup) {
  const Surface s = surface(synth::Shape::cylinder, 3000, 60);
  const Eigen::VectorXd p = target::disk(s.cloud.points, Eigen::Vector3d(0.05, 0, 0.05), 0.03);
  coverage::Problem pr = s.problem(p + 0.01 * Eigen::VectorXd::Ones(3000));
  coverage::Options o;
  o.steps = 300;
  o.radius = 4 * pr.h;
  const KdTree tree(s.cloud.points);
  double worst_off = 0;
  long worst_t = -1;
  int worst_edge = -1;
  const auto seen = [&](const coverage::StepRecord& r) {
    const coverage::AgentState& a = (*r.agents)[0];
    const double off = off_local_fit(tree, s.cloud.points, a.projected, o.radius);
    if (off > worst_off) worst_off = off, worst_t = r.t, worst_edge = a.edge;
  };
  const Eigen::Vector3d start = s.cloud.points.row(0).transpose();
  const coverage::Result res = coverage::run_coverage(pr, {start}, o, seen);
  EXPECT_EQ(res.steps, 300);
  EXPECT_LT(worst_off, 0.05 * pr.h) << "at step " << worst_t << ", edge state " << worst_edge;
  EXPECT_LT(res.epsilon, res.epsilon0);
}

TEST(Smc, CoefficientsOfATrajectoryAtOnePointAreTheEigenfunctionsThere) {
  const Surface s = surface(synth::Shape::sphere, 1000, 30);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(1000);
  p[17] = 1;  // the target: all mass at point 17
  coverage::SmcState smc(s.phi, s.eig.values, p, 1.5);
  EXPECT_LT((smc.pk - s.phi.row(17).transpose()).cwiseAbs().maxCoeff(), 1e-14);
  for (int t = 0; t < 5; ++t) smc.visit(s.phi.row(17));
  EXPECT_LT((smc.ck() - s.phi.row(17).transpose()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT(smc.metric(), 1e-20);  // the trajectory's statistics are the target's
  smc.visit(s.phi.row(400));
  EXPECT_GT(smc.metric(), 0);
  // Λ_k = (1 + λ_k)^(−3/2), and w's coefficients are Λ ⊙ (p_k − c_k).
  EXPECT_NEAR(smc.weights[5], std::pow(1 + s.eig.values[5], -1.5), 1e-15);
  EXPECT_LT((smc.field_coefficients() - smc.weights.cwiseProduct(smc.pk - smc.ck())).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(Smc, OnASphereWithAUniformTargetTheMetricFallsAndTheAgentStaysOnTheSurface) {
  const Surface s = surface(synth::Shape::sphere, 2000, 60);
  coverage::Problem pr = s.problem(Eigen::VectorXd::Ones(2000));
  coverage::Options o;
  o.controller = coverage::Controller::smc;
  o.radius = 4 * pr.h;
  o.v_max = o.a_max = 0.5 * pr.h;
  const KdTree tree(s.cloud.points);
  double worst_off = 0, fastest = 0;
  const auto seen = [&](const coverage::StepRecord& r) {
    const coverage::AgentState& a = (*r.agents)[0];
    worst_off = std::max(worst_off, off_local_fit(tree, s.cloud.points, a.projected, o.radius));
    fastest = std::max(fastest, a.v.norm());
  };
  o.steps = 200;
  const double early = coverage::run_coverage(pr, {Eigen::Vector3d(0.05, 0, 0)}, o, {}).smc_metric;
  o.steps = 2000;
  const coverage::Result late = coverage::run_coverage(pr, {Eigen::Vector3d(0.05, 0, 0)}, o, seen);
  EXPECT_GT(early, 0);
  EXPECT_LT(late.smc_metric, 0.5 * early);
  EXPECT_EQ(late.edge_stops, 0);  // a closed surface has no edge: the hull test never fires
  EXPECT_LT(late.epsilon, late.epsilon0);
  EXPECT_LT(worst_off, 0.05 * pr.h);
  EXPECT_LE(fastest, o.v_max * (1 + 1e-9));
  o.heat = coverage::Heat::implicit;
  expect_error([&] { coverage::run_coverage(pr, {Eigen::Vector3d(0.05, 0, 0)}, o, {}); }, Exit::usage, "--heat spectral");
}

TEST(Baselines, GreedyAndRandomStayOnTheSurfaceWithinLimitsAndRandomIsSeeded) {
  const Surface s = surface(synth::Shape::sphere, 2000, 40);
  const double R = 0.05;
  coverage::Problem pr = s.problem(target::disk(s.cloud.points, Eigen::Vector3d(0, 0, R), 0.015) + 0.001 * Eigen::VectorXd::Ones(2000));
  const KdTree tree(s.cloud.points);
  const auto run = [&](coverage::Controller c, std::uint64_t seed, std::vector<Eigen::Vector3d>* path) {
    coverage::Options o;
    o.controller = c;
    o.seed = seed;
    o.steps = 600;
    o.radius = 4 * pr.h;
    o.v_max = o.a_max = 0.5 * pr.h;
    double worst_off = 0, fastest = 0;
    const auto seen = [&](const coverage::StepRecord& r) {
      const coverage::AgentState& a = (*r.agents)[0];
      worst_off = std::max(worst_off, off_local_fit(tree, s.cloud.points, a.projected, o.radius));
      fastest = std::max(fastest, a.v.norm());
      if (path) path->push_back(a.x);
    };
    const coverage::Result r = coverage::run_coverage(pr, {Eigen::Vector3d(R, 0, 0)}, o, seen);
    EXPECT_LT(worst_off, 0.05 * pr.h);
    EXPECT_EQ(r.edge_stops, 0);  // closed
    EXPECT_LE(fastest, o.v_max * (1 + 1e-9));
    return r;
  };
  const coverage::Result g = run(coverage::Controller::greedy, 1, nullptr);
  EXPECT_LT(g.epsilon, g.epsilon0);
  std::vector<Eigen::Vector3d> a, b, c;
  run(coverage::Controller::random, 7, &a);
  run(coverage::Controller::random, 7, &b);
  run(coverage::Controller::random, 8, &c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t t = 0; t < a.size(); ++t) ASSERT_EQ(a[t], b[t]) << t;  // the same seed, the same walk
  double apart = 0;
  for (std::size_t t = 0; t < a.size(); ++t) apart = std::max(apart, (a[t] - c[t]).norm());
  EXPECT_GT(apart, pr.h);  // another seed, another walk
}

TEST(Cover, EveryControllerStaysWithinAnOpenPlate) {
  // A 20 cm plate, the target along one edge: the agents reach the rim often, and before the
  // edge rule the fits extrapolated past it and agents wandered off (up to 80 r_a away).
  const Surface s = surface(synth::Shape::square, 2000, 60);
  const double half = 0.1;
  Eigen::VectorXd p = Eigen::VectorXd::Constant(2000, 0.01);
  for (Eigen::Index i = 0; i < 2000; ++i)
    if (s.cloud.points(i, 0) > 0.07) p[i] = 1;
  coverage::Problem pr = s.problem(p);
  for (coverage::Controller c : {coverage::Controller::multiscale, coverage::Controller::diffusion, coverage::Controller::smc, coverage::Controller::greedy,
                                 coverage::Controller::random}) {
    coverage::Options o;
    o.controller = c;
    o.steps = 1500;
    o.radius = 3 * pr.h;
    o.v_max = o.a_max = 0.5 * pr.h;
    double worst_outside = 0;  // how far beyond the plate's square the agent's surface point went
    const auto seen = [&](const coverage::StepRecord& r) {
      for (const coverage::AgentState& a : *r.agents)
        worst_outside = std::max({worst_outside, std::abs(a.projected.x()) - half, std::abs(a.projected.y()) - half});
    };
    const coverage::Result r =
        coverage::run_coverage(pr, {Eigen::Vector3d(0.05, 0.02, 0), Eigen::Vector3d(-0.09, -0.09, 0)}, o, seen);
    EXPECT_LT(worst_outside, pr.h) << int(c);
    if (c != coverage::Controller::diffusion) {
      EXPECT_GT(r.edge_contacts, 0) << int(c);  // they meet the rim and are kept
    }
  }
}

TEST(Poly, GradientOperatorIsTheFitAsALinearMap) {
  Rng rng(7);
  const coverage::TangentFrame f = coverage::tangent_frame(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, -0.2, 1));
  for (int degree : {1, 2, 3}) {
    for (int n : {4, 8, 30}) {  // fewer points than terms: a lower degree, as the fit itself
      Eigen::Matrix<double, Eigen::Dynamic, 2> uv(n, 2);
      Eigen::VectorXd w(n), values(n);
      for (int k = 0; k < n; ++k) uv(k, 0) = rng.uniform(-0.01, 0.01), uv(k, 1) = rng.uniform(-0.01, 0.01), w[k] = rng.uniform(0.2, 1);
      const Eigen::Matrix<double, 2, Eigen::Dynamic> G = coverage::gradient_operator(uv, w, Eigen::Vector2d::Zero(), 0.01, degree);
      for (int trial = 0; trial < 3; ++trial) {
        for (int k = 0; k < n; ++k) values[k] = rng.normal();
        const Eigen::Vector3d fit = coverage::cubic_gradient(f, uv, values, w, Eigen::Vector2d::Zero(), 0.01, degree);
        const Eigen::Vector2d mapped = G * values;
        EXPECT_NEAR((mapped.x() * f.e1 + mapped.y() * f.e2 - fit).norm(), 0, 1e-9 * fit.norm()) << degree << " " << n;
      }
    }
  }
  // Collinear points: the fit's rank-deficient solve, and the map agrees with it there too.
  Eigen::Matrix<double, Eigen::Dynamic, 2> line(12, 2);
  Eigen::VectorXd ones = Eigen::VectorXd::Ones(12), v(12);
  for (int k = 0; k < 12; ++k) line(k, 0) = 0.001 * k - 0.005, line(k, 1) = 0, v[k] = std::sin(100.0 * k);
  const Eigen::Vector2d g = coverage::gradient_operator(line, ones, Eigen::Vector2d::Zero(), 0.01, 3) * v;
  EXPECT_NEAR((g.x() * f.e1 + g.y() * f.e2 - coverage::cubic_gradient(f, line, v, ones, Eigen::Vector2d::Zero(), 0.01, 3)).norm(), 0, 1e-9);
}

TEST(Poly, PublishedGradientIsTheCubicWhereTheNormalEquationsAreWellPosed) {
  // In unit-scale coordinates the pseudo-inverse is the inverse: the published fit is the
  // weighted cubic, evaluated at the first point, unit length. (In metres, as the authors use
  // it, the pseudo-inverse drops the smallest singular directions: then it is not the cubic.)
  Rng rng(3);
  const coverage::TangentFrame f = coverage::tangent_frame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const int n = 20;
  Eigen::Matrix<double, Eigen::Dynamic, 2> uv(n, 2);
  Eigen::VectorXd value(n), w(n);
  for (int k = 0; k < n; ++k) uv(k, 0) = rng.uniform(-1, 1), uv(k, 1) = rng.uniform(-1, 1);
  const double rmax = uv.rowwise().norm().maxCoeff();
  for (int k = 0; k < n; ++k) {
    const double a = uv(k, 0), b = uv(k, 1);
    value[k] = 1 + 2 * a - b + 0.5 * a * b + a * a * a;  // a cubic: every fit of degree 3 recovers it
    w[k] = std::exp(-uv.row(k).squaredNorm() / rmax);
  }
  const Eigen::Vector3d got = coverage::published_gradient(f, uv, value);
  const double a = uv(0, 0), b = uv(0, 1);
  const Eigen::Vector3d want = Eigen::Vector3d(2 + 0.5 * b + 3 * a * a, -1 + 0.5 * a, 0).normalized();
  EXPECT_NEAR((got.x() * f.e1 + got.y() * f.e2 - (want.x() * f.e1 + want.y() * f.e2)).norm(), 0, 1e-9);
  EXPECT_NEAR(got.norm(), 1, 1e-12);
}

TEST(Field, RegionLedgerMatchesAFullCount) {
  const Surface s = surface(synth::Shape::hemisphere, 800, 20);
  Eigen::VectorXd p = Eigen::VectorXd::Zero(800);
  for (Eigen::Index i = 0; i < 800; ++i) p[i] = s.cloud.points(i, 0) > 0 ? 1 + s.cloud.points(i, 1) * 10 : 0;
  p /= p.sum();
  std::vector<std::int32_t> region(800, -1);
  for (Eigen::Index i = 0; i < 800; ++i)
    if (p[i] > 0) region[std::size_t(i)] = s.cloud.points(i, 2) < -0.025 ? 0 : s.cloud.points(i, 1) < 0 ? 1 : 2;
  for (bool incremental : {true, false}) {
    coverage::CoverageField field(s.phi, s.lap.op.M, p, incremental);
    field.track_regions(region, 3);
    Rng rng(5);
    for (int step = 0; step < 300; ++step) {
      for (int k = 0; k < 12; ++k) field.add(std::uint32_t(rng.uniform() * 800), rng.uniform(0, 1));
      field.settle();
      if (step % 50 != 49) continue;
      double want[3] = {0, 0, 0};
      for (Eigen::Index i = 0; i < 800; ++i)
        if (region[std::size_t(i)] >= 0) want[region[std::size_t(i)]] += field.source(std::uint32_t(i));
      const std::vector<double> got = field.region_sources();
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(got[std::size_t(r)], want[r], 1e-12 * field.source_sum() + 1e-18) << incremental << " " << r;
        EXPECT_NEAR(field.region_source(r), want[r], 1e-12 * field.source_sum() + 1e-18);
      }
    }
  }
}

TEST(Multiscale, TheLadderRunsFromTauZeroUntilLambdaOneTauReachesOne) {
  Eigen::VectorXd lambda(5);
  lambda << 1e-12, 2e-12, 400, 900, 5000;  // two pieces: two near-zero eigenvalues, then λ₁ = 400
  const std::vector<double> t = coverage::scale_ladder(1e-4, lambda, 4, 0);
  ASSERT_EQ(t.size(), 4u);  // 1e-4 · 4^k until 400 τ ≥ 1: 1e-4, 4e-4, 1.6e-3, 6.4e-3 (400 τ = 2.56), no more
  EXPECT_DOUBLE_EQ(t[0], 1e-4);
  EXPECT_DOUBLE_EQ(t[3], 1e-4 * 64);
  EXPECT_LT(t[2] * 400, 1);
  EXPECT_GE(t[3] * 400, 1);
  EXPECT_EQ(coverage::scale_ladder(1e-4, lambda, 4, 2).size(), 2u);  // at most two levels
  EXPECT_EQ(coverage::scale_ladder(1e-1, lambda, 4, 0).size(), 1u);  // τ₀ already global: one level
}

namespace {

// A 20 cm square plate of 3000 points with a 60-mode basis: the corpus's kind of capture, small.
const Surface& plate3000() {
  static const Surface s = surface(synth::Shape::square, 3000, 120);
  return s;
}

Eigen::VectorXd disk_target(const Points& P, const Eigen::Vector3d& c, double r) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if ((P.row(i).transpose() - c).norm() <= r) p[i] = 1;
  return p;
}

}  // namespace

TEST(Multiscale, AStartTenRadiiFromASmallTargetReachesIt) {
  const Surface& s = plate3000();
  coverage::Problem pr0 = s.problem(Eigen::VectorXd::Ones(3000));
  const double ra = 4 * pr0.h;
  const Eigen::Vector3d target(0.05, 0.05, 0), start = target + Eigen::Vector3d(-10 * ra / std::sqrt(2.0), -10 * ra / std::sqrt(2.0), 0);
  coverage::Problem pr = s.problem(disk_target(s.cloud.points, target, 1.5 * ra));
  const auto reached = [&](coverage::Controller c, double kappa) {
    coverage::Options o;
    o.controller = c;
    o.auto_kappa = kappa;
    o.radius = ra;
    o.v_max = o.a_max = 0.4 * ra;
    o.steps = 400;
    long first = -1;
    const auto seen = [&](const coverage::StepRecord& r) {
      if (first < 0 && ((*r.agents)[0].projected - target).norm() < 1.5 * ra) first = r.t;
    };
    coverage::run_coverage(pr, {start}, o, seen);
    return first;
  };
  const long multiscale = reached(coverage::Controller::multiscale, 0.5);
  EXPECT_GE(multiscale, 0) << "the default never reached a target 10 r_a away";
  EXPECT_LT(multiscale, 200);  // 10 r_a at 0.4 r_a per step: 25 steps straight, a few times that at most
  EXPECT_LT(reached(coverage::Controller::diffusion, 0.6), 0) << "tec 0.1's single diffusion time reaches it too: not a test";
}

TEST(Multiscale, AfterOnePatchItGoesToTheOther) {
  const Surface& s = plate3000();
  coverage::Problem pr0 = s.problem(Eigen::VectorXd::Ones(3000));
  const double ra = 4 * pr0.h;
  const Eigen::Vector3d a(-0.07, -0.07, 0), b(0.07, 0.07, 0);
  coverage::Problem pr = s.problem(disk_target(s.cloud.points, a, 2 * ra) + disk_target(s.cloud.points, b, 2 * ra));
  coverage::Options o;
  o.radius = ra;
  o.v_max = o.a_max = 0.4 * ra;
  o.steps = 1000;
  long at_a = 0, at_b = 0, switches = 0;
  int last = 0;
  const auto seen = [&](const coverage::StepRecord& r) {
    const Eigen::Vector3d x = (*r.agents)[0].projected;
    const int here = (x - a).norm() < 2 * ra ? 1 : (x - b).norm() < 2 * ra ? 2 : 0;
    at_a += here == 1, at_b += here == 2;
    if (here && last && here != last) ++switches;
    if (here) last = here;
  };
  const coverage::Result r = coverage::run_coverage(pr, {a + Eigen::Vector3d(0.01, 0, 0)}, o, seen);
  EXPECT_GT(at_b, 100) << "the other patch, 28 r_a away, was never covered";
  EXPECT_GT(at_a, 100);
  EXPECT_GE(switches, 1);
  EXPECT_GT(r.goal_steps, 0);  // it got there by a journey
}

TEST(Edge, PulledStraightAcrossAnOpenEdgeTheAgentSlidesAlongIt) {
  // The target is the plate's rim band x > 9.5 cm: the potential pulls the agent straight at
  // the edge x = 10 cm. The slide rule moves it along the rim; tec 0.1's rule held it there.
  const Surface& s = plate3000();
  Eigen::VectorXd p = Eigen::VectorXd::Zero(3000);
  for (Eigen::Index i = 0; i < 3000; ++i) p[i] = s.cloud.points(i, 0) > 0.095 ? 1 : 0;
  coverage::Problem pr = s.problem(p);
  const auto run = [&](coverage::Edge edge, double& along) {
    coverage::Options o;
    o.controller = coverage::Controller::diffusion;
    o.edge = edge;
    o.stall_window = 0;
    o.radius = 4 * pr.h;
    o.v_max = o.a_max = 0.4 * o.radius;
    o.steps = 400;
    along = 0;
    double last_y = 0;
    bool was_at_edge = false;
    const auto seen = [&](const coverage::StepRecord& r) {
      const coverage::AgentState& ag = (*r.agents)[0];
      if (ag.edge > 0 && was_at_edge) along += std::abs(ag.projected.y() - last_y);  // while at the edge
      was_at_edge = ag.edge > 0;
      last_y = ag.projected.y();
    };
    return coverage::run_coverage(pr, {Eigen::Vector3d(0.085, 0.0, 0)}, o, seen);
  };
  double slide_along = 0, stop_along = 0;
  const coverage::Result slide = run(coverage::Edge::slide, slide_along), stop = run(coverage::Edge::stop, stop_along);
  EXPECT_GT(slide.edge_contacts, 0);  // it does meet the edge
  EXPECT_GT(slide_along, 10 * 4 * pr.h) << "no motion along the edge";  // ten footprints along the rim
  EXPECT_LT(double(slide.edge_stops), 0.05 * double(slide.steps));  // and it is not held there
  EXPECT_GT(stop.edge_stops, 2 * slide.edge_stops) << "tec 0.1's rule holds it more";
}

TEST(Stall, AStalledRunIsReportedAndTheMultiscaleControllerEscapes) {
  // Far from a small target, tec 0.1's controller (one diffusion time) dithers on noise: the
  // watch reports it. The multiscale controller's own watch rarely fires, and when it does the
  // agent escapes; here it reaches the target.
  const Surface& s = plate3000();
  coverage::Problem pr0 = s.problem(Eigen::VectorXd::Ones(3000));
  const double ra = 4 * pr0.h;
  coverage::Problem pr = s.problem(disk_target(s.cloud.points, Eigen::Vector3d(0.07, 0.07, 0), 1.5 * ra));
  coverage::Options o;
  o.controller = coverage::Controller::diffusion;
  o.auto_kappa = 0.6;
  o.radius = ra;
  o.v_max = o.a_max = 0.4 * ra;
  o.steps = 600;
  const coverage::Result r = coverage::run_coverage(pr, {Eigen::Vector3d(-0.06, -0.06, 0)}, o, {});
  ASSERT_GT(r.stalls, 0);
  ASSERT_FALSE(r.stall_steps.empty());
  EXPECT_GE(r.stall_steps[0], coverage::stall_window_of(o, ra, o.v_max));  // a whole window first
  bool said = false;
  for (const std::string& w : r.warnings) said = said || (w.find("stalled") != std::string::npos && w.find("no escape") != std::string::npos);
  EXPECT_TRUE(said);
  o.stall_window = 0;  // off: nothing found
  EXPECT_EQ(coverage::run_coverage(pr, {Eigen::Vector3d(-0.06, -0.06, 0)}, o, {}).stalls, 0);
  o.stall_window = -1;
  o.controller = coverage::Controller::multiscale;
  o.auto_kappa = 0.5;
  double closest = 1;
  const coverage::Result m = coverage::run_coverage(pr, {Eigen::Vector3d(-0.06, -0.06, 0)}, o, [&](const coverage::StepRecord& st) {
    closest = std::min(closest, ((*st.agents)[0].projected - Eigen::Vector3d(0.07, 0.07, 0)).norm());
  });
  EXPECT_LT(closest, ra) << "the multiscale controller did not reach the target";
  EXPECT_LT(m.epsilon, m.epsilon0);
}

// An α schedule switches at its step: the run equals the one of the first α until the move of
// that step, which the second α's potential steers; the snapshot's potential there is the heat
// at the new τ of that step's source (the paper's eq. 28 in the eigenbasis, computed here).
TEST(Alpha, AScheduleSwitchesAtItsStep) {
  const Surface& s = plate3000();
  const Eigen::VectorXd target = disk_target(s.cloud.points, Eigen::Vector3d(0.05, 0.05, 0), 0.03);
  const coverage::Problem pr = s.problem(target);
  coverage::Options o;
  o.controller = coverage::Controller::diffusion;
  o.radius = 4 * pr.h;
  o.v_max = o.a_max = 0.5 * pr.h;
  o.steps = 80;
  const auto path = [&](const std::vector<coverage::AlphaStep>& alpha, Eigen::VectorXd* u_at_50 = nullptr) {
    coverage::Options oo = o;
    oo.alpha = alpha;
    std::vector<Eigen::Vector3d> x;
    coverage::run_coverage(
        pr, {Eigen::Vector3d(-0.05, -0.05, 0)}, oo, [&](const coverage::StepRecord& r) { x.push_back((*r.agents)[0].x); },
        [&](long t, const Eigen::VectorXd&, const Eigen::VectorXd& u) {
          if (t == 50 && u_at_50) *u_at_50 = u;
        },
        u_at_50 ? 10 : 0);
    return x;
  };
  EXPECT_EQ(coverage::parse_alpha("0:100,50:10").size(), 2u);
  Eigen::VectorXd u50;
  const std::vector<Eigen::Vector3d> first = path({{0, 100}}), switched = path(coverage::parse_alpha("0:100,50:10"), &u50),
                                     second = path({{0, 10}});
  // x[t] is where the agent stands at step t (moved by step t − 1's potential): the same through
  // step 50, moved differently by step 50's.
  for (long t = 0; t <= 50; ++t) EXPECT_EQ(switched[std::size_t(t)], first[std::size_t(t)]) << t;
  EXPECT_GT((switched[51] - first[51]).norm(), 1e-6 * pr.h);
  EXPECT_GT((switched[1] - second[1]).norm(), 1e-6 * pr.h);  // and it was not the second α from the start
  // The potential at step 50 is Φ e^(−λ τ) Φᵀ M s with τ = 10 h² (the source: that step's).
  coverage::Options oo = o;
  oo.alpha = coverage::parse_alpha("0:100,50:10");
  oo.steps = 51;
  const coverage::Result r = coverage::run_coverage(pr, {Eigen::Vector3d(-0.05, -0.05, 0)}, oo, {});
  const double tau = 10 * pr.h * pr.h;
  const Eigen::VectorXd u = s.phi * ((-tau * s.eig.values.array()).exp().matrix().cwiseProduct(s.phi.transpose() * pr.M.cwiseProduct(r.s)));
  EXPECT_LT((u50 - u).cwiseAbs().maxCoeff(), 1e-9 * u.cwiseAbs().maxCoeff());
  EXPECT_LT((r.u - u).cwiseAbs().maxCoeff(), 1e-9 * u.cwiseAbs().maxCoeff());
}

// Issue 33: --v-max limits what a step does. On a closed surface (no edge to put an agent
// back) every step, from where the agent stood to where it moved, is at most v_max, and it
// reaches it; the recorded velocity is in m/s (v_max / dt at most). The authors' update moves
// further (v + ½ a), as they wrote it.
TEST(Cover, NoStepIsLongerThanVMax) {
  const Surface s = surface(synth::Shape::sphere, 2000, 40);
  coverage::Problem pr = s.problem(target::disk(s.cloud.points, Eigen::Vector3d(0, 0, 0.05), 0.02));
  coverage::Options o;
  o.radius = 4 * pr.h;
  o.v_max = o.a_max = 0.5 * pr.h;
  o.dt = 0.5;
  o.steps = 300;
  const auto longest = [&](coverage::StepRule rule, double* fastest) {
    coverage::Options oo = o;
    oo.step_rule = rule;
    std::vector<coverage::AgentState> states;
    coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, -0.05)}, oo, [&](const coverage::StepRecord& r) { states.push_back((*r.agents)[0]); });
    double step = 0;
    *fastest = 0;
    for (std::size_t t = 1; t < states.size(); ++t) {
      step = std::max(step, (states[t].x - states[t - 1].projected).norm());
      *fastest = std::max(*fastest, states[t].v.norm());
    }
    return step;
  };
  double fastest = 0;
  const double limited = longest(coverage::StepRule::limited, &fastest);
  EXPECT_LE(limited, o.v_max * (1 + 1e-12));
  EXPECT_GT(limited, 0.95 * o.v_max);
  EXPECT_LE(fastest, o.v_max / o.dt * (1 + 1e-12));
  o.dt = 1;  // the published update scales its steps by dt: at 1 s they overshoot by up to a_max/2
  double published_fastest = 0;
  EXPECT_GT(longest(coverage::StepRule::published, &published_fastest), 1.01 * o.v_max);
}

TEST(Transit, TheAgentFliesToTheOtherPieceClearOfTheCloudAndCoversNothingInTheAir) {
  // A 40 cm square cut in two 12 cm apart, a tool 10 cm wide: two pieces, a disk target on each.
  synth::Options so;
  so.shape = synth::Shape::square;
  so.size = 0.4;
  so.n = 4000;
  so.cut = 0.12;
  Surface s;
  s.cloud = synth::generate(so);
  s.cloud.normals.resize(0, 3);
  s.lap = laplace::point_cloud_laplacian(s.cloud.points);
  spectral::EigsOptions eo;
  eo.k = 60;
  s.eig = spectral::smallest_eigenpairs(s.lap.op.C, s.lap.op.M, eo);
  s.phi = s.eig.vectors;
  const Points& P = s.cloud.points;
  const Eigen::VectorXd p = target::disk(P, Eigen::Vector3d(-0.13, 0, 0), 0.04) + target::disk(P, Eigen::Vector3d(0.13, 0, 0), 0.04);
  const coverage::Problem pr = s.problem(p);
  coverage::Options o;
  o.steps = 1200;
  o.radius = 0.05;
  const KdTree tree(P);
  double eps_before = -1, worst_change_in_air = 0, highest = 0;
  long air = 0;
  const auto seen = [&](const coverage::StepRecord& r) {
    const coverage::AgentState& a = (*r.agents)[0];
    if (a.transit) {
      ++air;
      worst_change_in_air = std::max(worst_change_in_air, std::abs(r.epsilon - eps_before));
      std::vector<std::uint32_t> idx;
      std::vector<double> d2;
      tree.knn(a.x, 1, idx, d2);
      highest = std::max(highest, std::sqrt(d2[0]));
    }
    eps_before = r.epsilon;
  };
  const coverage::Result on = coverage::run_coverage(pr, {Eigen::Vector3d(-0.15, 0.1, 0)}, o, seen);
  ASSERT_GE(on.transits, 1);
  EXPECT_EQ(on.glides, 0);  // the gap is wider than the tool
  EXPECT_GT(air, 0);
  EXPECT_EQ(on.transit_steps, air);
  EXPECT_EQ(worst_change_in_air, 0.0);                 // nothing covered in the air
  EXPECT_GE(on.transit_min_clearance, 0.05 * (1 - 1e-9));  // clear of the cloud by r_a
  EXPECT_GE(highest, 0.05 * (1 - 1e-9));
  const auto covered_right = [&](const coverage::Result& r) {
    double c = 0;
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      if (P(i, 0) > 0) c += r.c[i];
    return c;
  };
  EXPECT_GT(covered_right(on), 0.2);
  o.transit = coverage::Transit::off;
  const coverage::Result off = coverage::run_coverage(pr, {Eigen::Vector3d(-0.15, 0.1, 0)}, o, {});
  EXPECT_EQ(covered_right(off), 0.0);  // surface only: the far piece is never touched
  EXPECT_EQ(off.transits, 0);
  EXPECT_LT(on.epsilon, 0.8 * off.epsilon);
  // Two parts, both reachable, one label per point.
  ASSERT_EQ(on.part.size(), std::size_t(P.rows()));
  EXPECT_EQ(*std::max_element(on.part.begin(), on.part.end()), 1);
  EXPECT_EQ(on.part_reachable, (std::vector<std::uint8_t>{1, 1}));
}

TEST(Transit, OnOnePieceTransitsChangeNothing) {
  const Surface s = surface(synth::Shape::sphere, 2000, 50);
  const Eigen::VectorXd p = target::disk(s.cloud.points, Eigen::Vector3d(0, 0, 0.05), 0.02);
  const coverage::Problem pr = s.problem(p);
  coverage::Options o;
  o.steps = 300;
  const coverage::Result on = coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, -0.05)}, o, {});
  o.transit = coverage::Transit::off;
  const coverage::Result off = coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, -0.05)}, o, {});
  EXPECT_EQ(on.c, off.c);
  EXPECT_EQ(on.transit_steps, 0);
}

// Issue 34: a far part of the same piece reached through the air. In a deep channel an agent
// on one wall's top journeys for the other wall's (down, across the floor and up: four times
// the way across); a shortcut flies there clear of the cloud. In an open tube the straight way
// to the opposite side runs through the wall: no flight takes it.
TEST(Transit, AShortcutFliesAcrossAChannelAndNeverThroughAWall) {
  synth::Options so;
  so.shape = synth::Shape::channel, so.size = 0.2, so.width = 0.06, so.height = 0.12, so.n = 5000;
  const Surface ch = synthetic(so, 60, true);
  coverage::Problem pr = ch.problem(target::disk(ch.cloud.points, Eigen::Vector3d(-0.03, -0.05, 0.1), 0.02) +
                                    target::disk(ch.cloud.points, Eigen::Vector3d(0.03, 0.05, 0.1), 0.02));
  pr.normals = &ch.cloud.normals;
  coverage::Options o;
  o.steps = 1500;
  o.radius = 0.012;
  const KdTree tree(ch.cloud.points);
  double lowest = std::numeric_limits<double>::infinity();
  const auto seen = [&](const coverage::StepRecord& r) {
    const coverage::AgentState& a = (*r.agents)[0];
    if (!a.transit) return;
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
    tree.knn(a.x, 1, idx, d2);
    // Between the lift and the descent (farther than the clearance from both ends' points).
    if (std::abs(a.x.x()) < 0.03 - 0.012) lowest = std::min(lowest, std::sqrt(d2[0]));
  };
  const coverage::Result on = coverage::run_coverage(pr, {Eigen::Vector3d(-0.03, -0.05, 0.1)}, o, seen);
  EXPECT_GE(on.shortcuts, 1);
  EXPECT_EQ(on.transits, on.shortcuts);  // one part: every flight is a shortcut
  EXPECT_GE(on.transit_min_clearance, 0.012 * (1 - 1e-9));
  EXPECT_GE(lowest, 0.5 * 0.012);
  o.transit_shortcut = 0;
  const coverage::Result along = coverage::run_coverage(pr, {Eigen::Vector3d(-0.03, -0.05, 0.1)}, o, {});
  EXPECT_EQ(along.transits, 0);
  EXPECT_GT(along.goal_steps, 0);
  EXPECT_LT(on.epsilon, 0.8 * along.epsilon);

  synth::Options to;
  to.shape = synth::Shape::cylinder, to.radius = 0.04, to.height = 0.1, to.n = 4000;
  const Surface tube = synthetic(to, 60, true);
  coverage::Problem tp = tube.problem(target::disk(tube.cloud.points, Eigen::Vector3d(0.04, 0, 0.05), 0.015) +
                                      target::disk(tube.cloud.points, Eigen::Vector3d(-0.04, 0, 0.05), 0.015));
  tp.normals = &tube.cloud.normals;
  coverage::Options t;
  t.steps = 1500;
  t.radius = 0.01;
  t.transit_shortcut = 1;  // any flight shorter than the way round would do: only the wall stops it
  const coverage::Result r = coverage::run_coverage(tp, {Eigen::Vector3d(0.04, 0, 0.05)}, t, {});
  EXPECT_GT(r.goal_steps, 0);  // it journeyed to the far side
  EXPECT_EQ(r.shortcuts, 0);
  EXPECT_EQ(r.transit_steps, 0);
}

namespace {

// A machined solid of tec-synth with its exact normals (at a crease they tell the faces apart).
Surface solid(synth::Shape shape, double size, double height, double radius, std::size_t n, int k) {
  synth::Options o;
  o.shape = shape, o.size = size, o.height = height, o.radius = radius, o.n = n;
  return synthetic(o, k, true);
}

}  // namespace

// Issue 34: a journey to a target on the far face of a closed part goes along the surface. Under
// a straight line in the tangent plane, an agent on a can's bottom heading for its top stopped
// under the goal (goal mode on 96 % of 1,500 steps, never on the top).
TEST(Multiscale, AJourneyFromACansBottomGoesOverTheRimToItsTop) {
  const Surface s = solid(synth::Shape::can, 0, 0.1, 0.05, 6000, 100);
  coverage::Problem pr = s.problem(disk_target(s.cloud.points, Eigen::Vector3d(0, 0, 0), 0.015) +
                                   disk_target(s.cloud.points, Eigen::Vector3d(0.01, 0, 0.1), 0.015));
  pr.normals = &s.cloud.normals;
  coverage::Options o;
  o.steps = 1500;
  long first_on_top = -1;
  const auto seen = [&](const coverage::StepRecord& r) {
    if (first_on_top < 0 && (*r.agents)[0].projected.z() > 0.099) first_on_top = r.t;
  };
  const coverage::Result r = coverage::run_coverage(pr, {Eigen::Vector3d(0, 0, 0)}, o, seen);
  EXPECT_GE(first_on_top, 0) << "never reached the top";
  EXPECT_LT(first_on_top, 600);
  EXPECT_LT(r.epsilon / r.epsilon0, 0.6);
}

// Issue 34: on a box the footprint and the fit take the agent's face alone at a crease, and the
// agent crosses edges to targets on three faces: it stays on the surface (a sphere fitted across
// a crease bulges past the faces, and an agent projected onto it left the box), and reaches
// ε ≤ 0.6 as SMC on the same basis does.
TEST(Crease, OnABoxTheAgentCrossesEdgesStaysOnTheFacesAndCoversThreeOfThem) {
  const Surface s = solid(synth::Shape::box, 0.1, 0.06, 0, 6000, 100);
  const Points& P = s.cloud.points;
  coverage::Problem pr = s.problem(disk_target(P, Eigen::Vector3d(0, 0, 0.06), 0.015) + disk_target(P, Eigen::Vector3d(0.05, 0.02, 0.03), 0.015) +
                                   disk_target(P, Eigen::Vector3d(-0.02, -0.05, 0.02), 0.015));
  pr.normals = &s.cloud.normals;
  coverage::Options o;
  o.radius = 0.01;
  o.steps = 1500;
  double off_box = 0;
  const auto seen = [&](const coverage::StepRecord& r) {
    const Eigen::Vector3d x = (*r.agents)[0].projected;
    // Distance from the box's surface: outside, to the box; inside, to the nearest face.
    const Eigen::Vector3d q = (x - Eigen::Vector3d(0, 0, 0.03)).cwiseAbs() - Eigen::Vector3d(0.05, 0.05, 0.03);
    off_box = std::max(off_box, q.maxCoeff() > 0 ? q.cwiseMax(0.0).norm() : -q.maxCoeff());
  };
  const Eigen::Vector3d start(-0.05, 0.01, 0.03);
  const coverage::Result r = coverage::run_coverage(pr, {start}, o, seen);
  EXPECT_GT(r.crease_steps, 0);
  EXPECT_LT(off_box, 0.3 * o.radius);
  EXPECT_LT(r.epsilon / r.epsilon0, 0.6);
  o.controller = coverage::Controller::smc;
  const coverage::Result smc = coverage::run_coverage(pr, {start}, o, nullptr);
  EXPECT_LT(r.epsilon, smc.epsilon + 0.02 * r.epsilon0);
}
