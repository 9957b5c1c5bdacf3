#include <gtest/gtest.h>

#include "tec/cga/cga.hpp"
#include "tec/core/random.hpp"

using namespace tec;
using cga::Multivector;

namespace {

Eigen::Vector3d random_unit(Rng& r) {
  Eigen::Vector3d v(r.normal(), r.normal(), r.normal());
  return v.normalized();
}

Eigen::Isometry3d random_motion(Rng& r) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(r.uniform(-M_PI, M_PI), random_unit(r)).toRotationMatrix();
  T.translation() = Eigen::Vector3d(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
  return T;
}

}  // namespace

TEST(Cga, NullBasisAndPoints) {
  const Multivector e0 = Multivector::e0(), ei = Multivector::einf();
  EXPECT_NEAR((e0 * e0).max_abs(), 0, 1e-15);
  EXPECT_NEAR((ei * ei).max_abs(), 0, 1e-15);
  EXPECT_NEAR((e0 | ei).scalar_part(), -1, 1e-15);
  const Eigen::Vector3d a(0.3, -1, 2), b(1, 0.5, -0.25);
  // P·Q = −½|a − b|², and P² = 0.
  EXPECT_NEAR((cga::point(a) | cga::point(b)).scalar_part(), -0.5 * (a - b).squaredNorm(), 1e-14);
  EXPECT_NEAR((cga::point(a) * cga::point(a)).scalar_part(), 0, 1e-14);
  EXPECT_LT((cga::euclidean(cga::point(a) * 3.0) - a).norm(), 1e-15);
  // A point on a dual sphere or plane: P·S = 0.
  EXPECT_NEAR((cga::point(Eigen::Vector3d(1, 2, 5)) | cga::sphere(Eigen::Vector3d(1, 2, 3), 2)).scalar_part(), 0, 1e-14);
  EXPECT_NEAR((cga::point(Eigen::Vector3d(7, -3, 2)) | cga::plane(Eigen::Vector3d(0, 0, 1), 2)).scalar_part(), 0, 1e-14);
}

TEST(Cga, MotorsSandwichAsRigidTransformsAndExpInvertsLog) {
  Rng r(7);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Isometry3d T = random_motion(r);
    const Multivector M = cga::motor(T);
    EXPECT_LT((M * M.reverse() - Multivector::scalar(1)).max_abs(), 1e-12);
    const Eigen::Vector3d x(r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-2, 2));
    EXPECT_LT((cga::euclidean(M.sandwich(cga::point(x))) - T * x).norm(), 1e-12);
    EXPECT_LT((cga::transform(M).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12);
    const Multivector back = cga::exp(cga::log(M));
    // exp(log M) = M, up to the sign a motor and its negative share.
    const double s = (back * M.reverse()).scalar_part() > 0 ? 1 : -1;
    EXPECT_LT((back * s - M).max_abs(), 1e-11) << k;
  }
  // exp of a pure rotation twist: a quarter turn about z takes e₁ to e₂.
  Eigen::Matrix<double, 6, 1> xi = Eigen::Matrix<double, 6, 1>::Zero();
  xi[2] = M_PI / 2;
  EXPECT_LT((cga::euclidean(cga::exp(xi).sandwich(cga::point(Eigen::Vector3d::UnitX()))) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(Cga, LinesAndTheMotorBetweenThem) {
  Rng r(9);
  const Eigen::Vector3d p0(0.5, -0.2, 0.1), d0 = Eigen::Vector3d(1, 2, -1).normalized();
  Eigen::Vector3d p, d;
  cga::line_parts(cga::line(p0, d0), p, d);
  EXPECT_LT((d - d0).norm(), 1e-12);
  EXPECT_NEAR((p - p0).cross(d0).norm(), 0, 1e-12);  // on the line
  EXPECT_NEAR(p.dot(d0), 0, 1e-12);                  // nearest the origin
  for (int k = 0; k < 300; ++k) {
    const Multivector L1 = cga::line(Eigen::Vector3d(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)), random_unit(r));
    Eigen::Vector3d q1, u1;
    cga::line_parts(L1, q1, u1);
    Eigen::Vector3d dir = random_unit(r);
    if (k % 3 == 1) dir = (u1 + 1e-7 * random_unit(r)).normalized();  // nearly parallel
    if (k % 3 == 2) dir = -u1;                                         // anti-parallel
    const Multivector L2 = cga::line(Eigen::Vector3d(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)), dir);
    const Multivector M = cga::line_motor(L1, L2);
    EXPECT_LT((M * M.reverse() - Multivector::scalar(1)).max_abs(), 1e-10) << k;
    EXPECT_LT((M.sandwich(L1) - L2).max_abs(), 1e-10) << k;
  }
}

// Issue 22: within ~1e-6 rad of anti-parallel the motor takes the special branch. It must be
// the limit of the general one: lines through the same point give a half turn about an axis
// through that point (the point stays), not a swing about the line's foot nearest the origin.
TEST(Cga, AntiParallelMotorIsContinuousWithTheGeneralCase) {
  const Eigen::Vector3d P(0.4, 0.3, 0.5), d = Eigen::Vector3d(0.2, -0.1, 1).normalized();
  const Eigen::Vector3d across = d.unitOrthogonal();
  const Multivector L1 = cga::line(P, d);
  for (double off : {0.0, 1e-8, 1e-7, 3e-7, 5e-7, 7e-7, 1e-6, 3e-6, 1e-5, 1e-3}) {
    const Eigen::Vector3d d2 = -(Eigen::AngleAxisd(off, across) * d);
    const Multivector L2 = cga::line(P, d2);
    for (const Eigen::Vector3d* pivot : {static_cast<const Eigen::Vector3d*>(nullptr), &P}) {
      const Multivector M = cga::line_motor(L1, L2, pivot);
      EXPECT_LT((M.sandwich(L1) - L2).max_abs(), 1e-9) << off;
      // Without a pivot, lines that coincide say nothing of which point to hold.
      if (pivot) {
        EXPECT_LT((cga::euclidean(M.sandwich(cga::point(P))) - P).norm(), 1e-6) << off;
      }
      EXPECT_NEAR(cga::log(M).head<3>().norm(), M_PI - off, 1e-6) << off;
    }
  }
  // Parallel offset by w: the point moves by |w| (onto L2 the shortest way), not by metres.
  const Eigen::Vector3d w = 0.01 * across;
  const Multivector M = cga::line_motor(L1, cga::line(P + w, -d), &P);
  EXPECT_NEAR((cga::euclidean(M.sandwich(cga::point(P))) - P).norm(), 0.01, 1e-9);
}
