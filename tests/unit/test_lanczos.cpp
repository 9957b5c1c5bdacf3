#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <vector>

#include "tec/spectral/lanczos.hpp"

using namespace tec;

namespace {

// A diagonal operator in the weighted product: op = diag(d) is self-adjoint for any weight,
// its eigenvectors the unit vectors scaled to weighted length 1.
struct Diagonal {
  Eigen::VectorXd d;
  spectral::Operator op() const {
    return [this](const double* x, double* y) {
      for (Eigen::Index i = 0; i < d.size(); ++i) y[i] = d[i] * x[i];
    };
  }
};

Eigen::VectorXd weights(Eigen::Index n) {
  Eigen::VectorXd w(n);
  for (Eigen::Index i = 0; i < n; ++i) w[i] = 0.5 + double((i * 37) % 11) / 10;
  return w;
}

}  // namespace

TEST(Lanczos, LargestOfADiagonalOperatorWithWeights) {
  const Eigen::Index n = 2000;
  Diagonal a{Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) a.d[i] = 1.0 / double(1 + (i * 7919) % n);  // 1, 1/2, … shuffled
  const Eigen::VectorXd w = weights(n);
  spectral::LanczosOptions o;
  o.nev = 40;
  const spectral::LanczosResult r = spectral::thick_restart_lanczos(a.op(), w, Eigen::MatrixXd(n, 0), o);
  ASSERT_EQ(r.converged, 40);
  for (int j = 0; j < 40; ++j) EXPECT_NEAR(r.values[j], 1.0 / (j + 1), 1e-12) << j;
  const Eigen::MatrixXd gram = r.vectors.transpose() * w.asDiagonal() * r.vectors;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(40, 40)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(r.restarts, 0);  // the default basis (81) is far smaller than N: restarts were exercised
}

// Issue 33: progress moves while the first basis is built (all of it before any pair can
// converge), one vector at a time, and only then per cycle.
TEST(Lanczos, ReportsEachVectorOfTheFirstBasisBeforeTheFirstCycle) {
  const Eigen::Index n = 2000;
  Diagonal a{Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) a.d[i] = 1.0 / double(1 + (i * 7919) % n);
  spectral::LanczosOptions o;
  o.nev = 40;
  std::vector<std::pair<int, int>> built;
  int cycles = 0, built_before_first_cycle = -1;
  o.on_first_basis = [&](int k, int m) { built.emplace_back(k, m); };
  o.on_cycle = [&](int, int) {
    if (cycles++ == 0) built_before_first_cycle = int(built.size());
  };
  const spectral::LanczosResult r = spectral::thick_restart_lanczos(a.op(), weights(n), Eigen::MatrixXd(n, 0), o);
  ASSERT_GT(r.restarts, 0);
  ASSERT_EQ(built.size(), 81u);  // the default basis, max(2 nev + 1, nev + 32), once
  EXPECT_EQ(built_before_first_cycle, 81);
  for (std::size_t i = 0; i < built.size(); ++i) EXPECT_EQ(built[i], std::make_pair(int(i) + 1, 81)) << i;
}

TEST(Lanczos, LockedDirectionsRevealTheMissingCopiesOfARepeatedValue) {
  // 3 has multiplicity 4: a single Krylov sequence sees one direction of its eigenspace;
  // locking what was found and starting again finds the next.
  const Eigen::Index n = 500;
  Diagonal a{Eigen::VectorXd::LinSpaced(n, 0.001, 1.0)};
  for (int i : {10, 100, 200, 300}) a.d[i] = 3;
  const Eigen::VectorXd w = weights(n);
  spectral::LanczosOptions o;
  o.nev = 1;
  Eigen::MatrixXd locked(n, 0);
  for (int copy = 0; copy < 4; ++copy) {
    const spectral::LanczosResult r = spectral::thick_restart_lanczos(a.op(), w, locked, o);
    ASSERT_EQ(r.converged, 1);
    EXPECT_NEAR(r.values[0], 3, 1e-12) << copy;
    locked.conservativeResize(Eigen::NoChange, locked.cols() + 1);
    locked.rightCols(1) = r.vectors;
    o.seed += 1;
  }
  const Eigen::MatrixXd gram = locked.transpose() * w.asDiagonal() * locked;
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-12);
  const spectral::LanczosResult next = spectral::thick_restart_lanczos(a.op(), w, locked, o);
  EXPECT_NEAR(next.values[0], 1.0, 1e-12);  // the eigenspace of 3 is exhausted
}

TEST(Lanczos, SameBitsWithOneThreadOrTwo) {
  // Many row chunks and a basis wide enough (50,000 × 121 entries) that the basis kernels run
  // on helper threads.
  const Eigen::Index n = 50000;
  Diagonal a{Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) a.d[i] = 1.0 / double(1 + (i * 7919) % n);
  const Eigen::VectorXd w = weights(n);
  spectral::LanczosOptions o;
  o.nev = 60;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const spectral::LanczosResult one = spectral::thick_restart_lanczos(a.op(), w, Eigen::MatrixXd(n, 0), o);
  omp_set_num_threads(2);
  const spectral::LanczosResult two = spectral::thick_restart_lanczos(a.op(), w, Eigen::MatrixXd(n, 0), o);
  omp_set_num_threads(threads);
  ASSERT_EQ(one.vectors.size(), two.vectors.size());
  EXPECT_EQ(std::memcmp(one.vectors.data(), two.vectors.data(), sizeof(double) * std::size_t(one.vectors.size())), 0);
  EXPECT_EQ(std::memcmp(one.values.data(), two.values.data(), sizeof(double) * 12), 0);
}

TEST(Lanczos, BasisAsLargeAsTheSpaceIsExact) {
  const Eigen::Index n = 30;
  Diagonal a{Eigen::VectorXd::LinSpaced(n, 1, 30)};
  spectral::LanczosOptions o;
  o.nev = 29;  // the basis takes all of R^30
  const spectral::LanczosResult r = spectral::thick_restart_lanczos(a.op(), Eigen::VectorXd::Ones(n), Eigen::MatrixXd(n, 0), o);
  EXPECT_EQ(r.converged, 29);
  for (int j = 0; j < 29; ++j) EXPECT_NEAR(r.values[j], 30 - j, 1e-10);
}
