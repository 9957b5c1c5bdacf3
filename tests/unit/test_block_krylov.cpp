#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>

#include "tec/laplace/laplace.hpp"
#include "tec/spectral/block_krylov.hpp"
#include "tec/spectral/eigs.hpp"
#include "tec/synth/synth.hpp"

using namespace tec;

namespace {

// diag(d) applied to a block: self-adjoint in any diagonal weight, its eigenvectors the unit
// vectors.
spectral::BlockOperator diagonal_block_operator(const Eigen::VectorXd& d) {
  return [&d](const double* x, double* y, int cols) {
    for (int c = 0; c < cols; ++c)
      for (Eigen::Index i = 0; i < d.size(); ++i) y[c * d.size() + i] = d[i] * x[c * d.size() + i];
  };
}

Eigen::VectorXd cycled_weights(Eigen::Index n) {
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) w[i] = 0.5 + double((i * 37) % 11) / 10;
  return w;
}

laplace::Result unit_bowl(std::size_t n) {
  synth::Options o;
  o.shape = synth::Shape::hemisphere;
  o.n = n;
  o.radius = 1;
  return laplace::point_cloud_laplacian(synth::generate(o).points);
}

double worst_orthogonality(const Eigen::MatrixXd& v, const Eigen::VectorXd& w) {
  const Eigen::MatrixXd gram = v.transpose() * w.asDiagonal() * v;
  return (gram - Eigen::MatrixXd::Identity(v.cols(), v.cols())).cwiseAbs().maxCoeff();
}

}  // namespace

TEST(BlockKrylov, LargestOfADiagonalOperatorWithWeightsAndRestarts) {
  const Eigen::Index n = 3000;
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d[i] = 1.0 / double(1 + (i * 7919) % n);  // 1, 1/2, … shuffled
  const Eigen::VectorXd w = cycled_weights(n);
  spectral::BlockKrylovOptions o;
  o.nev = 40;
  o.ncv = 64;  // small: restarts exercised
  const spectral::LanczosResult r = spectral::block_krylov_schur(diagonal_block_operator(d), w, Eigen::MatrixXd(n, 0), o);
  ASSERT_EQ(r.converged, 40);
  EXPECT_GT(r.restarts, 0);
  EXPECT_EQ(r.steps % 8, 0);  // whole blocks
  for (int j = 0; j < 40; ++j) EXPECT_NEAR(r.values[j], 1.0 / (j + 1), 1e-12) << j;
  EXPECT_LT(worst_orthogonality(r.vectors, w), 1e-12);
}

TEST(BlockKrylov, AnEigenvalueRepeatedUpToTheBlockSizeIsFoundWhole) {
  // 3 six times over, then 1/3, 1/4, …: a single-vector Krylov space holds one direction of an
  // eigenspace (exact arithmetic), a block of 8 up to eight.
  const Eigen::Index n = 1500;
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d[i] = i % 100 == 0 && i < 600 ? 3.0 : 1.0 / double(2 + i);
  const Eigen::VectorXd w = cycled_weights(n);
  spectral::BlockKrylovOptions o;
  o.nev = 20;
  const spectral::LanczosResult r = spectral::block_krylov_schur(diagonal_block_operator(d), w, Eigen::MatrixXd(n, 0), o);
  ASSERT_EQ(r.converged, 20);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(r.values[j], 3.0, 1e-12) << j;
  EXPECT_NEAR(r.values[6], 1.0 / 3, 1e-12);
  EXPECT_LT(worst_orthogonality(r.vectors, w), 1e-12);
}

TEST(BlockKrylov, LockedDirectionsAreLeftOut) {
  const Eigen::Index n = 1000;
  const Eigen::VectorXd d = Eigen::VectorXd::LinSpaced(n, 1, 1000).cwiseInverse();  // 1, 1/2, …
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd locked = Eigen::MatrixXd::Zero(n, 3);
  for (int j = 0; j < 3; ++j) locked(j, j) = 1;  // the three largest
  spectral::BlockKrylovOptions o;
  o.nev = 10;
  const spectral::LanczosResult r = spectral::block_krylov_schur(diagonal_block_operator(d), w, locked, o);
  ASSERT_EQ(r.converged, 10);
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(r.values[j], 1.0 / (j + 4), 1e-12) << j;
  EXPECT_LT((locked.transpose() * r.vectors).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BlockKrylov, AgreesWithLanczosOnABowlToTenDigits) {
  const laplace::Result r = unit_bowl(4000);
  spectral::EigsOptions lanczos, block;
  lanczos.k = block.k = 100;
  lanczos.block = 0;
  block.block = 8;
  const spectral::Eigenpairs a = spectral::smallest_eigenpairs(r.op.C, r.op.M, lanczos);
  const spectral::Eigenpairs b = spectral::smallest_eigenpairs(r.op.C, r.op.M, block);
  EXPECT_EQ(a.method, "shift-invert Lanczos");
  EXPECT_EQ(b.method, "shift-invert block Krylov-Schur");
  EXPECT_EQ(b.block, 8);
  EXPECT_TRUE(b.inertia_checked);
  EXPECT_EQ(b.zero_count, 1);
  for (int j = 1; j < 100; ++j) EXPECT_NEAR(b.values[j], a.values[j], 1e-10 * a.values[j]) << j;
  EXPECT_LE(worst_orthogonality(b.vectors, r.op.M), 1e-12);
  EXPECT_LE(b.residuals.maxCoeff(), 1e-8 * b.values.maxCoeff());
}

TEST(BlockKrylov, NeumannHemisphereAndTwoSeparateBowls) {
  // Analytic: l(l+1) with multiplicity l + 1 (0; 2 ×2; 6 ×3), about 5% low (the method's bias).
  spectral::EigsOptions o;
  o.block = 8;
  o.dense_below = 0;
  o.k = 6;
  const laplace::Result one = unit_bowl(8000);
  const Eigen::VectorXd ev = spectral::smallest_eigenpairs(one.op.C, one.op.M, o).values;
  const double expect[6] = {0, 2, 2, 6, 6, 6};
  for (int j = 1; j < 6; ++j) EXPECT_NEAR(ev[j], expect[j], 0.07 * expect[j]) << j;
  // Two identical bowls far apart: two zero modes, then every eigenvalue twice.
  synth::Options s;
  s.shape = synth::Shape::hemisphere;
  s.n = 1200;
  s.radius = 1;
  const Eigen::MatrixXd a = synth::generate(s).points;
  Eigen::MatrixXd two(2400, 3);
  two << a, a.rowwise() + Eigen::RowVector3d(10, 0, 0);
  const laplace::Result r = laplace::point_cloud_laplacian(two);
  o.k = 14;
  const spectral::Eigenpairs e = spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
  EXPECT_EQ(e.zero_count, 2);
  EXPECT_TRUE(e.inertia_checked);
  for (int j = 2; j + 1 < 14; j += 2) EXPECT_NEAR(e.values[j], e.values[j + 1], 1e-8 * e.values[j]) << j;
}

TEST(BlockKrylov, SameBitsWithOneThreadOrTwo) {
  const laplace::Result r = unit_bowl(3000);
  spectral::EigsOptions o;
  o.k = 60;
  o.block = 8;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const spectral::Eigenpairs one = spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
  omp_set_num_threads(2);
  const spectral::Eigenpairs two = spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.vectors.size(), two.vectors.size());
  EXPECT_EQ(std::memcmp(one.vectors.data(), two.vectors.data(), sizeof(double) * std::size_t(one.vectors.size())), 0);
  EXPECT_EQ(std::memcmp(one.values.data(), two.values.data(), sizeof(double) * std::size_t(one.values.size())), 0);
}

TEST(BlockKrylov, TheDefaultBlockSizeFollowsTheNumberOfPointsAndPairs) {
  spectral::EigsOptions o;  // block = −1: by size; k = 200
  EXPECT_EQ(spectral::block_size_for(o, 9999), 0);
  EXPECT_EQ(spectral::block_size_for(o, 10000), 8);
  o.k = 199;
  EXPECT_EQ(spectral::block_size_for(o, 1000000), 0);
  o.k = 200;
  o.block = 0;
  EXPECT_EQ(spectral::block_size_for(o, 1000000), 0);
  o.block = 16;
  EXPECT_EQ(spectral::block_size_for(o, 100), 16);
}

TEST(BlockKrylov, ASpaceTooSmallForBlocksIsSolvedByLanczosAndSaysSo) {
  // 400 points, 397 pairs: 399 are computed beside the zero mode's one dimension.
  const laplace::Result r = unit_bowl(400);
  spectral::EigsOptions o;
  o.k = 397;
  o.block = 8;
  o.dense_below = 0;
  const spectral::Eigenpairs e = spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
  EXPECT_EQ(e.block, 0);
  EXPECT_EQ(e.method, "shift-invert Lanczos");
  EXPECT_EQ(e.values.size(), 397);
}

// Shift-invert of the diagonal pencil C = diag(c), M = I: op = diag(1/c). Most of c is huge
// (as where a point cloud's masses are tiny), which a random start block holds as much of as
// anything else; the residual in C, ‖C x − λ x‖, amplifies what of it is left in a wanted
// Ritz vector by up to 1e11. Starting from the block multiplied by op twice, it is not left.
TEST(BlockKrylov, ASmoothedStartKeepsTheRoughestDirectionsOutOfTheResidualsInC) {
  const Eigen::Index n = 3000;
  Eigen::VectorXd c(n);
  for (Eigen::Index i = 0; i < n; ++i)
    c[i] = i < 600 ? 1.0 + double(i) : std::pow(10.0, 3.0 + 8.0 * double(i - 600) / double(n - 600));  // to 1e11
  const Eigen::VectorXd theta = c.cwiseInverse();
  const Eigen::VectorXd unit = Eigen::VectorXd::Ones(n);
  const auto worst_residual_in_c = [&](int smoothing) {
    spectral::BlockKrylovOptions o;
    o.nev = 100;
    o.block = 8;
    o.graded = false;
    o.start_smoothing = smoothing;
    const spectral::LanczosResult r =
        spectral::block_krylov_schur(diagonal_block_operator(theta), unit, Eigen::MatrixXd(n, 0), o);
    EXPECT_EQ(r.converged, 100);
    double worst = 0;
    for (Eigen::Index j = 0; j < r.vectors.cols(); ++j) {
      const Eigen::VectorXd x = r.vectors.col(j);
      worst = std::max(worst, (c.cwiseProduct(x) - x / r.values[j]).norm());
    }
    return worst;
  };
  const double rough = worst_residual_in_c(0), smoothed = worst_residual_in_c(2);
  // Measured: 1.9e-4 from the random block, 3.4e-11 from the smoothed one.
  EXPECT_LT(smoothed, 1e-8) << "random start: " << rough;
  EXPECT_LT(smoothed * 1000, rough);
}
