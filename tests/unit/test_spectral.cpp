#include <gtest/gtest.h>

#include <algorithm>

#include "tec/laplace/laplace.hpp"
#include "tec/spectral/cholmod.hpp"
#include "tec/spectral/eigs.hpp"
#include "tec/synth/synth.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

laplace::Result bowl(std::size_t n) {
  synth::Options o;
  o.shape = synth::Shape::hemisphere;
  o.n = n;
  o.radius = 1;
  return laplace::point_cloud_laplacian(synth::generate(o).points);
}

}  // namespace

TEST(Spectral, LanczosAgreesWithTheDenseSolver) {
  const laplace::Result r = bowl(600);
  spectral::EigsOptions dense, lanczos;
  dense.k = lanczos.k = 30;
  dense.dense_below = 100000;
  lanczos.dense_below = 0;
  const spectral::Eigenpairs a = spectral::smallest_eigenpairs(r.op.C, r.op.M, dense);
  const spectral::Eigenpairs b = spectral::smallest_eigenpairs(r.op.C, r.op.M, lanczos);
  EXPECT_EQ(a.method, "dense");
  EXPECT_EQ(b.method, "shift-invert Lanczos");
  EXPECT_TRUE(b.inertia_checked);
  ASSERT_EQ(b.values.size(), 30);
  const Eigen::VectorXd& M = r.op.M;
  for (int j = 1; j < 30; ++j) {
    EXPECT_NEAR(b.values[j], a.values[j], 1e-9 * a.values[j]) << j;
    // Same direction where the eigenvalue is simple (separated from its neighbours).
    const double gap = std::min(a.values[j] - a.values[j - 1], j + 1 < 30 ? a.values[j + 1] - a.values[j] : INFINITY);
    if (gap > 1e-3 * a.values[j]) {
      EXPECT_NEAR(std::abs(a.vectors.col(j).dot(M.cwiseProduct(b.vectors.col(j)))), 1.0, 1e-8) << j;
    }
  }
  for (const spectral::Eigenpairs* e : {&a, &b}) {
    const Eigen::MatrixXd gram = e->vectors.transpose() * M.asDiagonal() * e->vectors;
    EXPECT_LE((gram - Eigen::MatrixXd::Identity(30, 30)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LE(e->residuals.maxCoeff(), 1e-6 * e->values.maxCoeff());
    for (int j = 0; j < 30; ++j) {  // sign convention: the largest-magnitude entry is positive
      Eigen::Index at = 0;
      e->vectors.col(j).cwiseAbs().maxCoeff(&at);
      EXPECT_GT(e->vectors(at, j), 0);
    }
    EXPECT_EQ(e->zero_count, 1);
  }
}

TEST(Spectral, BowlSpectrumIsTheNeumannHemisphere) {
  // Neumann hemisphere: l(l+1) with multiplicity l+1 (0; 2 ×2; 6 ×3).
  const laplace::Result r = bowl(8000);
  spectral::EigsOptions o;
  o.k = 6;
  const Eigen::VectorXd ev = spectral::smallest_eigenpairs(r.op.C, r.op.M, o).values;
  const double expect[6] = {0, 2, 2, 6, 6, 6};
  // The point-cloud Laplacian runs about 5% low here (the method's own bias, rim included).
  for (int j = 1; j < 6; ++j) EXPECT_NEAR(ev[j], expect[j], 0.07 * expect[j]) << j;
  EXPECT_LT(std::abs(ev[1] - ev[2]), 0.01 * ev[1]);  // the pairs stay pairs
  EXPECT_LT(ev.segment(3, 3).maxCoeff() - ev.segment(3, 3).minCoeff(), 0.01 * ev[3]);
}

TEST(Spectral, AKThatCutsARepeatedEigenvalue) {
  // Two identical separate bowls: every eigenvalue is double. k = 1 and k = 3 cut a pair.
  synth::Options o;
  o.shape = synth::Shape::hemisphere;
  o.n = 1200;
  o.radius = 1;
  const Points a = synth::generate(o).points;
  Points p(2400, 3);
  p.topRows(1200) = a;
  p.bottomRows(1200) = a.rowwise() + Eigen::RowVector3d(5, 0, 0);
  const laplace::Result r = laplace::point_cloud_laplacian(p);
  for (int k : {1, 3}) {
    spectral::EigsOptions e;
    e.k = k;
    e.dense_below = 0;
    const spectral::Eigenpairs got = spectral::smallest_eigenpairs(r.op.C, r.op.M, e);
    ASSERT_EQ(got.values.size(), k);
    EXPECT_TRUE(got.inertia_checked);
    EXPECT_LT(std::abs(got.values[0]), 1e-8);
  }
}

TEST(Spectral, ClearErrors) {
  const laplace::Result r = bowl(300);
  spectral::EigsOptions o;
  o.k = 301;
  expect_error([&] { spectral::smallest_eigenpairs(r.op.C, r.op.M, o); }, Exit::usage,
               "301 eigenpairs requested, but 300 points allow at most 300");
  o.k = 5;
  Eigen::VectorXd bad = r.op.M;
  bad[3] = 0;
  expect_error([&] { spectral::smallest_eigenpairs(r.op.C, bad, o); }, Exit::data, "mass matrix must be positive");
}

TEST(Spectral, InertiaCountsEigenvaluesBelowAShift) {
  // diag(1, 2, 3, 4) − 2.5 I has two negative eigenvalues.
  Eigen::SparseMatrix<double> a(4, 4);
  for (int i = 0; i < 4; ++i) a.insert(i, i) = i + 1 - 2.5;
  a.insert(0, 1) = 0.1;
  a.insert(1, 0) = 0.1;
  EXPECT_EQ(spectral::count_negative_eigenvalues(a), 2);
}

// The inertia check reuses the ordering of the factorization before it (the same pattern): the
// count is the one a search for an ordering gives, at each shift across the spectrum.
TEST(Spectral, InertiaInTheOrderingOfAnEarlierFactorizationCountsTheSame) {
  const laplace::Result r = bowl(2000);
  const spectral::Eigenpairs e = [&] {
    spectral::EigsOptions o;
    o.k = 60;
    return spectral::smallest_eigenpairs(r.op.C, r.op.M, o);
  }();
  const Eigen::SparseMatrix<double> shifted = r.op.C + Eigen::SparseMatrix<double>(Eigen::VectorXd(1e-3 * r.op.M).asDiagonal());
  const spectral::CholmodFactor factor(shifted);
  const std::vector<std::int64_t> ordering = factor.ordering();
  ASSERT_EQ(Eigen::Index(ordering.size()), r.op.C.rows());
  std::vector<std::int64_t> sorted = ordering;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], std::int64_t(i));  // a permutation
  for (int j : {5, 20, 59}) {
    const double mu = 0.5 * (e.values[j - 1] + e.values[j]);
    const Eigen::SparseMatrix<double> below = r.op.C - Eigen::SparseMatrix<double>(Eigen::VectorXd(mu * r.op.M).asDiagonal());
    EXPECT_EQ(spectral::count_negative_eigenvalues(below, ordering), j) << mu;
    EXPECT_EQ(spectral::count_negative_eigenvalues(below), j) << mu;
  }
}

TEST(Spectral, PartialReorthogonalizationSkipsFullPassesAndAgreesWithFull) {
  const laplace::Result r = bowl(3000);
  spectral::EigsOptions partial, full;
  partial.k = full.k = 120;
  full.partial_reorthogonalization = false;
  const spectral::Eigenpairs a = spectral::smallest_eigenpairs(r.op.C, r.op.M, partial);
  const spectral::Eigenpairs b = spectral::smallest_eigenpairs(r.op.C, r.op.M, full);
  EXPECT_EQ(b.full_passes, b.solves);  // full: every step
  EXPECT_LT(a.full_passes, 0.8 * a.solves);
  EXPECT_EQ(a.solves, b.solves);  // the same Krylov spaces, to rounding
  for (int j = 1; j < 120; ++j) EXPECT_NEAR(a.values[j], b.values[j], 1e-11 * b.values[j]) << j;
  const Eigen::MatrixXd gram = a.vectors.transpose() * r.op.M.asDiagonal() * a.vectors;
  EXPECT_LE((gram - Eigen::MatrixXd::Identity(120, 120)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE(a.residuals.maxCoeff(), 1e-8 * a.values.maxCoeff());
}

TEST(Spectral, EachConnectedPartHasItsConstantAsAnExactNullVector) {
  // Two bowls far apart: two zero eigenvalues, each eigenvector constant on one bowl, zero on
  // the other (any rotation of the two would also be a null basis; tec gives these).
  synth::Options o;
  o.shape = synth::Shape::hemisphere;
  o.n = 800;
  o.radius = 1;
  Eigen::MatrixXd one = synth::generate(o).points, two(1600, 3);
  two << one, one.rowwise() + Eigen::RowVector3d(10, 0, 0);
  const laplace::Result r = laplace::point_cloud_laplacian(two);
  spectral::EigsOptions opt;
  opt.k = 12;
  opt.dense_below = 0;
  const spectral::Eigenpairs e = spectral::smallest_eigenpairs(r.op.C, r.op.M, opt);
  EXPECT_EQ(e.zero_count, 2);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LE(std::abs(e.values[j]), 1e-10 * e.values[2]);
    const Eigen::VectorXd& v = e.vectors.col(j);
    const double on_first = v.head(800).cwiseAbs().maxCoeff(), on_second = v.tail(800).cwiseAbs().maxCoeff();
    EXPECT_EQ(std::min(on_first, on_second), 0) << j;
    EXPECT_NEAR(v.maxCoeff(), v.cwiseAbs().maxCoeff(), 0) << j;  // positive constant
    const double spread = v.head(800).maxCoeff() - v.head(800).minCoeff() + v.tail(800).maxCoeff() - v.tail(800).minCoeff();
    EXPECT_LE(spread, 1e-12 * std::max(on_first, on_second)) << j;
  }
  // The next pairs are the bowls' own, each twice: λ ≈ 2 (the Neumann hemisphere's first).
  EXPECT_NEAR(e.values[2], e.values[3], 1e-6 * e.values[2]);
  EXPECT_GT(e.values[2], 1.5);
  EXPECT_LT(e.values[2], 2.5);
}
