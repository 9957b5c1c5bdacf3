#include "tec/spectral/eigs.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <numeric>

#include "tec/core/disjoint_sets.hpp"
#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/spectral/block_krylov.hpp"
#include "tec/spectral/cholmod.hpp"
#include "tec/spectral/lanczos.hpp"

namespace tec::spectral {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// C − σM (M diagonal).
Eigen::SparseMatrix<double> shifted_by(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, double sigma) {
  Eigen::SparseMatrix<double> a = C;
  for (Eigen::Index i = 0; i < a.rows(); ++i) a.coeffRef(i, i) -= sigma * M[i];
  return a;
}

// The constant vector of each connected part of the cloud, M-normalized, when C maps it to
// zero (a Laplacian: its rows sum to zero): exact null vectors, found directly rather than by
// Lanczos, where their θ = 1/|σ| would dwarf every other by seven decades and cost the
// projected eigenproblem its accuracy on the small ones. Empty when C's rows do not sum to
// zero or the parts are too many to be worth it.
Eigen::MatrixXd null_vectors(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, Eigen::Index at_most) {
  const Eigen::Index n = C.rows();
  DisjointSets sets(static_cast<std::size_t>(n));
  double diagonal = 0;
  for (Eigen::Index j = 0; j < C.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, j); it; ++it) {
      if (it.row() == j) diagonal = std::max(diagonal, std::abs(it.value()));
      else if (it.value() != 0) sets.unite(std::size_t(it.row()), std::size_t(j));
    }
  // Parts numbered in the order of their first (smallest, the root) point.
  std::vector<Eigen::Index> part(static_cast<std::size_t>(n), -1);
  Eigen::Index parts = 0;
  for (std::size_t i = 0; i < std::size_t(n); ++i) {
    const std::size_t r = sets.find(i);
    part[i] = r == i ? parts++ : part[r];
  }
  if (parts > at_most) return Eigen::MatrixXd(n, 0);
  // C couples points of one part only, so C·1_part is the row sums on the part's rows:
  // rounding leaves a few ulps of the largest entry.
  const Eigen::VectorXd row_sums = C * Eigen::VectorXd::Ones(n);
  if (!(row_sums.cwiseAbs().maxCoeff() <= 1e-11 * diagonal)) return Eigen::MatrixXd(n, 0);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n, parts);
  for (Eigen::Index i = 0; i < n; ++i) v(i, part[std::size_t(i)]) = 1;
  for (Eigen::Index c = 0; c < parts; ++c) v.col(c) /= std::sqrt(v.col(c).dot(M.cwiseProduct(v.col(c))));
  return v;
}

void finish(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, Eigenpairs& e, double scale) {
  const Eigen::Index k = e.values.size();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return e.values[a] < e.values[b]; });
  Eigen::VectorXd vals(k);
  Eigen::MatrixXd vecs(e.vectors.rows(), k);
  for (Eigen::Index j = 0; j < k; ++j) {
    vals[j] = e.values[order[std::size_t(j)]];
    vecs.col(j) = e.vectors.col(order[std::size_t(j)]);
  }
  e.values = vals;
  e.vectors = vecs;
  e.residuals.resize(k);
  e.zero_count = 0;
  for (Eigen::Index j = 0; j < k; ++j) {
    auto v = e.vectors.col(j);
    v /= std::sqrt(v.dot(M.cwiseProduct(v)));  // M-orthonormal
    // Sign convention: the entry of largest magnitude (first such) is positive.
    Eigen::Index at = 0;
    v.cwiseAbs().maxCoeff(&at);
    if (v[at] < 0) v = -v;
    const Eigen::VectorXd mv = M.cwiseProduct(v);
    e.residuals[j] = (C * v - e.values[j] * mv).norm() / mv.norm();
    if (std::abs(e.values[j]) < 1e-8 * scale) ++e.zero_count;
  }
}

// The block solver from 10,000 points and 200 pairs on, 8 vectors per block: chosen on the
// plate and spheres of 10k to 100k points at k = 200 against single-vector Lanczos at its
// default threads (docs/benchmarks.md, "The block eigensolver"): 1.1–1.3× from 10k, even at
// 6k. Below 10k, Lanczos's basis passes fit the caches and its partial reorthogonalization
// skips half of them, where a block basis passes over everything at every block; with fewer
// pairs its basis has few blocks (a Krylov degree of 11 for k = 30), its residual vectors are
// rougher, and at k = 30 and 100 it was no faster and its residuals 2–2000× Lanczos's.
constexpr Eigen::Index kBlockFrom = 10000;
constexpr int kBlockPairsFrom = 200;
constexpr int kBlockSize = 8;

}  // namespace

int block_size_for(const EigsOptions& opt, Eigen::Index n) {
  if (opt.block >= 0) return opt.block;
  return n >= kBlockFrom && opt.k >= kBlockPairsFrom ? kBlockSize : 0;
}

// Long because it is the solver's driver (checks, the dense path for small problems, the shift,
// the factorization, the Krylov solver, the zero modes set aside, the inertia check and its
// retry), every phase reading the same factorization and found pairs.
Eigenpairs smallest_eigenpairs(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, const EigsOptions& opt) {
  const Eigen::Index n = C.rows();
  if (opt.k < 1) fail(Exit::usage, "", "the number of eigenpairs must be at least 1");
  if (opt.k > n)
    fail(Exit::usage, "", std::to_string(opt.k) + " eigenpairs requested, but " + std::to_string(n) +
                              " points allow at most " + std::to_string(n));
  if (M.size() != n || !(M.array() > 0).all()) fail(Exit::data, "", "the mass matrix must be positive, one entry per point");
  // The typical diagonal ratio, as a unit for eigenvalues (median: a few tiny masses must not
  // dominate it).
  std::vector<double> ratio(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) ratio[std::size_t(i)] = C.coeff(i, i) / M[i];
  std::nth_element(ratio.begin(), ratio.begin() + std::ptrdiff_t(n / 2), ratio.end());
  const double scale = ratio[std::size_t(n / 2)];
  Eigenpairs e;
  if (n <= opt.dense_below || opt.k >= n - 1) {
    report(opt.progress, "dense", -1);
    // Dense: with M diagonal, C φ = λ M φ is the symmetric problem M^-½ C M^-½ ψ = λ ψ.
    const Eigen::VectorXd s = M.cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd a = s.asDiagonal() * Eigen::MatrixXd(C) * s.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a);
    if (es.info() != Eigen::Success) fail(Exit::internal, "", "the dense eigensolver did not converge");
    e.values = es.eigenvalues().head(opt.k);
    e.vectors = s.asDiagonal() * es.eigenvectors().leftCols(opt.k);
    e.method = "dense";
    finish(C, M, e, scale);
    return e;
  }
  const auto start = Clock::now();
  e.sigma = -opt.shift_fraction * scale;
  std::unique_ptr<CholmodFactor> factor;
  {
    const auto t = Clock::now();
    report(opt.progress, "factorize", -1);
    factor = std::make_unique<CholmodFactor>(shifted_by(C, M, e.sigma));
    e.seconds_factor = since(t);
  }
  // op = (C − σM)⁻¹ M on a block of columns (Lanczos: one), its solves counted and timed.
  Eigen::MatrixXd mx;
  const BlockOperator block_op = [&](const double* x, double* y, int cols) {
    const auto t = Clock::now();
    mx = M.asDiagonal() * Eigen::Map<const Eigen::MatrixXd>(x, n, cols);
    factor->solve_block(mx.data(), y, cols);
    e.solves += cols;
    e.seconds_solve += since(t);
  };
  const Operator op = [&](const double* x, double* y) { block_op(x, y, 1); };
  // A few pairs beyond k: the (k+1)-th bounds the window the inertia check counts in, and a
  // cluster cut at k is not left incomplete.
  const int want = int(std::min<Eigen::Index>(n - 1, opt.k + std::max(5, opt.k / 10)));
  LanczosOptions lo;
  lo.ncv = opt.ncv;
  lo.tolerance = opt.tolerance;
  lo.max_restarts = opt.max_restarts;
  lo.partial = opt.partial_reorthogonalization;
  if (opt.progress) {
    lo.on_first_basis = [&](int built, int basis) { opt.progress("lanczos/first basis", double(built) / basis); };
    lo.on_cycle = [&](int converged, int wanted) { opt.progress("lanczos", double(converged) / wanted); };
  }
  // At most 16 parts: each is a dense column of the locked block (a scan in a hundred pieces
  // would hold a hundred N-vectors); more are left to Lanczos, as before.
  Eigen::MatrixXd found = null_vectors(C, M, std::min<Eigen::Index>(16, want / 2));
  std::vector<double> lambda;
  for (Eigen::Index c = 0; c < found.cols(); ++c) {
    const auto v = found.col(c);
    lambda.push_back(v.dot(C * v));  // the Rayleigh quotient (v is M-normalized): 0 up to rounding
  }
  lo.nev = int(want - found.cols());
  // Without the zero modes the projected matrix is no longer graded over seven decades.
  lo.graded = found.cols() == 0;
  e.block = block_size_for(opt, n);
  for (int attempt = 0;; ++attempt) {
    report(opt.progress, "lanczos", 0);
    // Too few dimensions beside the pairs even for blocks of one (the block solver halves its
    // block until three fit): single-vector Lanczos, and the summary says so.
    if (e.block > 0 && lo.nev + 3 > n - found.cols()) e.block = 0;
    LanczosResult lr;
    if (e.block > 0) {
      BlockKrylovOptions bo;
      bo.nev = lo.nev;
      bo.block = e.block;
      bo.ncv = lo.ncv;
      bo.tolerance = lo.tolerance;
      bo.max_restarts = lo.max_restarts;
      bo.seed = lo.seed;
      bo.graded = lo.graded;
      bo.on_cycle = lo.on_cycle;
      bo.on_first_basis = lo.on_first_basis;
      lr = block_krylov_schur(block_op, M, found, bo);
    } else {
      lr = thick_restart_lanczos(op, M, found, lo);
    }
    e.restarts += lr.restarts;
    e.full_passes += lr.full_passes;
    if (attempt == 0) {
      e.basis = lr.basis;
      e.computed = lo.nev;
    }
    if (lr.converged < lo.nev)
      fail(Exit::internal, "",
           std::string(e.block > 0 ? "block Krylov-Schur" : "Lanczos") + " converged for " +
               std::to_string(lr.converged) + " of " + std::to_string(lo.nev) + " eigenpairs in " +
               std::to_string(lr.restarts) + " restarts (raise --ncv or --max-restarts)");
    // θ = 1 / (λ − σ), descending: λ ascending.
    const Eigen::Index old = found.cols();
    found.conservativeResize(Eigen::NoChange, old + lr.vectors.cols());
    found.rightCols(lr.vectors.cols()) = lr.vectors;
    for (Eigen::Index i = 0; i < lr.values.size(); ++i) lambda.push_back(e.sigma + 1.0 / lr.values[i]);
    std::vector<double> sorted = lambda;
    std::sort(sorted.begin(), sorted.end());
    // Count the eigenvalues below μ, in the first gap at or after the k-th found value (a k
    // that cuts a repeated eigenvalue moves μ past the whole cluster): a single-vector
    // Lanczos can miss copies of a repeated eigenvalue.
    std::size_t j = std::size_t(opt.k);
    const double tie = 1e-8 * std::max(scale, std::abs(sorted.back()));
    while (j < sorted.size() && sorted[j] - sorted[j - 1] <= tie) ++j;
    if (j == sorted.size()) {
      // Every extra pair is a copy of the k-th eigenvalue: compute the next ones as well.
      if (attempt == 3 || found.cols() + 1 >= n)
        fail(Exit::internal, "", "the spectrum is one cluster beyond the " + std::to_string(opt.k) +
                                     "th eigenvalue; ask for more pairs or use --dense-below");
      lo.nev = int(std::min<Eigen::Index>(n - 1 - found.cols(), want));
      lo.ncv = 0;
      lo.seed += 1;
      continue;
    }
    const double mu = 0.5 * (sorted[j - 1] + sorted[j]);
    const auto t_inertia = Clock::now();
    report(opt.progress, "inertia", -1);
    const Eigen::Index below = count_negative_eigenvalues(shifted_by(C, M, mu), factor->ordering());
    e.seconds_inertia += since(t_inertia);
    e.inertia_checked = true;
    if (below == Eigen::Index(j)) break;
    if (below < Eigen::Index(j) || attempt == 3 || found.cols() + 1 >= n)
      fail(Exit::internal, "",
           std::to_string(below) + " eigenvalues lie below " + format_double(mu) + " but Lanczos found " +
               std::to_string(j) + " (a clustered spectrum; try a larger --ncv or --dense-below)");
    // Copies of a repeated eigenvalue were missed: look for them in the complement of what
    // was found, where they are now among the largest of the operator.
    lo.nev = int(std::min<Eigen::Index>(n - 1 - found.cols(), below - Eigen::Index(j) + 5));
    lo.ncv = 0;
    lo.seed += 1;
  }
  e.values = Eigen::Map<const Eigen::VectorXd>(lambda.data(), Eigen::Index(lambda.size()));
  e.vectors = std::move(found);
  e.method = e.block > 0 ? "shift-invert block Krylov-Schur" : "shift-invert Lanczos";
  finish(C, M, e, scale);
  e.values.conservativeResize(opt.k);
  e.vectors.conservativeResize(Eigen::NoChange, opt.k);
  e.residuals.conservativeResize(opt.k);
  e.seconds_total = since(start);
  return e;
}

}  // namespace tec::spectral
