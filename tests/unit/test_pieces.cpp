#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "tec/core/random.hpp"
#include "tec/geometry/pieces.hpp"

using namespace tec;

namespace {

// A regular grid of side `n` points spaced `step`, its corner at (x0, 0, 0).
Points grid(int n, double step, double x0) {
  Points P(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) P.row(i * n + j) << x0 + i * step, j * step, 0;
  return P;
}

Points stack(const Points& a, const Points& b) {
  Points P(a.rows() + b.rows(), 3);
  P << a, b;
  return P;
}

// The partition as sets of point indices, whatever the labels.
std::vector<std::vector<std::uint32_t>> partition(const std::vector<std::int32_t>& of) {
  std::map<std::int32_t, std::vector<std::uint32_t>> by;
  for (std::size_t i = 0; i < of.size(); ++i) by[of[i]].push_back(std::uint32_t(i));
  std::vector<std::vector<std::uint32_t>> out;
  for (auto& [k, v] : by) out.push_back(v);
  std::sort(out.begin(), out.end());
  return out;
}

// Brute force: every pair closer than join united.
std::vector<std::int32_t> brute_pieces(const Points& P, double join) {
  const auto n = std::size_t(P.rows());
  std::vector<std::int32_t> label(n);
  std::iota(label.begin(), label.end(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if ((P.row(Eigen::Index(i)) - P.row(Eigen::Index(j))).norm() < join && label[i] != label[j])
          label[i] = label[j] = std::min(label[i], label[j]), changed = true;
  }
  return label;
}

}  // namespace

TEST(Pieces, AGapNarrowerThanTheJoinIsOnePieceAWiderOneTwo) {
  // Two 5 × 5 cm patches (1 cm spacing), the second larger; gaps of 1.5 and 2.5 cm, join 2 cm.
  const Points narrow = stack(grid(6, 0.01, 0), grid(7, 0.01, 0.05 + 0.015));
  const Points wide = stack(grid(6, 0.01, 0), grid(7, 0.01, 0.05 + 0.025));
  const Pieces one = pieces_at(narrow, 0.02);
  EXPECT_EQ(one.count(), 1);
  const Pieces two = pieces_at(wide, 0.02);
  ASSERT_EQ(two.count(), 2);
  EXPECT_EQ(two.points[0], 49u);  // the larger first
  EXPECT_EQ(two.points[1], 36u);
  EXPECT_EQ(two.of[0], 1);
  EXPECT_EQ(two.of[40], 0);
  EXPECT_NEAR(two.extent[1], std::sqrt(2.0) * 0.05, 1e-12);
  const std::vector<double> mass = mass_per_piece(two, Eigen::VectorXd::Ones(85));
  EXPECT_EQ(mass[0], 49);
  EXPECT_EQ(mass[1], 36);
}

TEST(Pieces, TheCellsFindWhatEveryPairFinds) {
  Rng rng(7);
  for (double join : {0.03, 0.06, 0.11, 0.2}) {
    Points P(500, 3);
    for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i) << rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.05, 0.05);
    const Pieces got = pieces_at(P, join);
    EXPECT_EQ(partition(got.of), partition(brute_pieces(P, join))) << "join " << join;
    // Numbered by size, largest first.
    EXPECT_TRUE(std::is_sorted(got.points.begin(), got.points.end(), std::greater<>())) << join;
    // The same pieces in another order of the points.
    std::vector<Eigen::Index> perm(500);
    std::iota(perm.begin(), perm.end(), 0);
    std::reverse(perm.begin(), perm.end());
    Points Q(500, 3);
    for (Eigen::Index i = 0; i < 500; ++i) Q.row(i) = P.row(perm[std::size_t(i)]);
    EXPECT_EQ(pieces_at(Q, join).points, got.points) << join;
  }
}

TEST(Pieces, GraphComponentsOnTheEdgesShorterThanAMaximum) {
  // A path 0-1-2-3 whose middle edge is long.
  Points P(4, 3);
  P << 0, 0, 0, 0.01, 0, 0, 0.05, 0, 0, 0.06, 0, 0;
  Eigen::SparseMatrix<double> C(4, 4);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < 3; ++i) t.emplace_back(i, i + 1, -1), t.emplace_back(i + 1, i, -1);
  for (int i = 0; i < 4; ++i) t.emplace_back(i, i, 2);
  C.setFromTriplets(t.begin(), t.end());
  EXPECT_EQ(graph_components(C, P).count(), 1);
  const Pieces cut = graph_components(C, P, 0.02);
  ASSERT_EQ(cut.count(), 2);
  EXPECT_EQ(cut.of[0], cut.of[1]);
  EXPECT_NE(cut.of[1], cut.of[2]);
  EXPECT_EQ(cut.of[0], 0);  // ties: the piece of the lowest index first
}

TEST(Pieces, AStrayPointFarOutIsAPieceOfItsOwn) {
  // 10²⁰ m away: its cell key is clamped, not an overflowing cast (UBSan checks this).
  Points P = grid(5, 0.01, 0);
  P.conservativeResize(26, 3);
  P.row(25) << 1e20, -1e20, 3e19;
  const Pieces p = pieces_at(P, 0.02);
  ASSERT_EQ(p.count(), 2);
  EXPECT_EQ(p.points, (std::vector<std::size_t>{25, 1}));
  EXPECT_EQ(p.of[25], 1);
}
