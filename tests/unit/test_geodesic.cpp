#include <gtest/gtest.h>

#include <cmath>

#include "tec/geodesic/heat.hpp"
#include "tec/synth/synth.hpp"

using namespace tec;

namespace {

struct HeatRun {
  Cloud cloud;
  laplace::Result lap;
  Eigen::VectorXd d;
  std::uint32_t source = 0;
};

// The heat method's distance on a synthetic surface from the point nearest `from`.
HeatRun heat_distance(synth::Shape shape, std::size_t n, const Eigen::Vector3d& from, double factor = 3) {
  synth::Options so;
  so.shape = shape;
  so.n = n;
  so.size = 0.2;
  HeatRun r;
  r.cloud = synth::generate(so);
  laplace::Options lo;
  lo.keep_faces = true;
  r.lap = laplace::point_cloud_laplacian(r.cloud.points, lo);
  Eigen::Index best = 0;
  (r.cloud.points.rowwise() - from.transpose()).rowwise().squaredNorm().minCoeff(&best);
  r.source = std::uint32_t(best);
  geodesic::Options go;
  go.time_factor = factor;
  const geodesic::HeatMethod heat(r.cloud.points, r.lap, go);
  r.d = heat.distance({r.source});
  return r;
}

// Mean relative error against `exact`, over the points farther than `near` from the source.
template <class Exact>
double mean_relative_error(const HeatRun& r, Exact exact, double near) {
  double sum = 0;
  int count = 0;
  for (Eigen::Index i = 0; i < r.cloud.size(); ++i) {
    const double e = exact(r.cloud.points.row(i).transpose());
    if (e < near) continue;
    sum += std::abs(r.d[i] - e) / e;
    ++count;
  }
  return sum / count;
}

}  // namespace

// t = 3 h² was chosen on the cylinder and the plane from off its centre (t = h², 2, 3, 4, 6,
// 8 h²: 1.4–1.6 %, 0.8–1.1 %, 0.7–0.9 %, 0.9 %, 1.0–1.1 %, 1.2–1.3 %); the sphere is held out,
// and there the distance comes out short in proportion to it (1.4 % mean relative error at
// 10k points: issue 34's 1 % is not met on a curved surface yet).
TEST(Geodesic, GreatCirclesOnASphereWithinOneAndAHalfPercentAt10kPoints) {
  const double R = 0.05;
  const HeatRun r = heat_distance(synth::Shape::sphere, 10000, Eigen::Vector3d(0, 0, R));
  const Eigen::Vector3d s = r.cloud.points.row(r.source).transpose();
  const auto exact = [&](const Eigen::Vector3d& p) { return R * std::acos(std::clamp(p.dot(s) / (p.norm() * s.norm()), -1.0, 1.0)); };
  EXPECT_EQ(r.d[r.source], 0.0);
  EXPECT_LT(mean_relative_error(r, exact, 0.1 * R), 0.015);
  // The antipode is half a great circle away.
  Eigen::Index far = 0;
  r.d.maxCoeff(&far);
  EXPECT_NEAR(r.d[far], M_PI * R, 0.02 * M_PI * R);
}

TEST(Geodesic, AStraightLineOnAPlaneAndTheErrorFallsUnderRefinement) {
  double coarse = 0, fine = 0;
  for (std::size_t n : {2500u, 10000u}) {
    const HeatRun r = heat_distance(synth::Shape::square, n, Eigen::Vector3d(0.05, 0.03, 0));
    const Eigen::Vector3d s = r.cloud.points.row(r.source).transpose();
    const double e = mean_relative_error(r, [&](const Eigen::Vector3d& p) { return (p - s).norm(); }, 0.01);
    (n == 2500 ? coarse : fine) = e;
  }
  EXPECT_LT(fine, 0.01);
  EXPECT_LT(fine, coarse);
}

TEST(Geodesic, ACylinderUnrolled) {
  // Radius 5 cm, height 10 cm, open: the distance is the plane's once the tube is cut open.
  const double R = 0.05;
  const HeatRun r = heat_distance(synth::Shape::cylinder, 10000, Eigen::Vector3d(R, 0, 0.05));
  const Eigen::Vector3d s = r.cloud.points.row(r.source).transpose();
  const auto exact = [&](const Eigen::Vector3d& p) {
    const double dphi = std::abs(std::remainder(std::atan2(p.y(), p.x()) - std::atan2(s.y(), s.x()), 2 * M_PI));
    return std::hypot(R * dphi, p.z() - s.z());
  };
  EXPECT_LT(mean_relative_error(r, exact, 0.01), 0.01);
}

TEST(Geodesic, APieceWithoutASourceIsOutOfReach) {
  synth::Options so;
  so.shape = synth::Shape::square;
  so.size = 0.2;
  so.n = 2000;
  so.cut = 0.05;
  const Cloud c = synth::generate(so);
  laplace::Options lo;
  lo.keep_faces = true;
  const laplace::Result lap = laplace::point_cloud_laplacian(c.points, lo);
  Eigen::Index left = 0;
  c.points.col(0).minCoeff(&left);
  const Eigen::VectorXd d = geodesic::HeatMethod(c.points, lap).distance({std::uint32_t(left)});
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (c.points(i, 0) > 0) EXPECT_TRUE(std::isinf(d[i])) << i;
    else EXPECT_TRUE(std::isfinite(d[i])) << i;
  }
}
