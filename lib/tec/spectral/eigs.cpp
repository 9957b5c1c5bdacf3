#include "tec/spectral/eigs.hpp"

#include <Eigen/Eigenvalues>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <chrono>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/spectral/cholmod.hpp"

namespace tec::spectral {
namespace {

// (C − σM)⁻¹ x by the CHOLMOD factor; Spectra calls set_shift once before any solve.
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

class ShiftSolve {
 public:
  using Scalar = double;
  ShiftSolve(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, Eigenpairs& e)
      : C_(C), M_(M), e_(e) {}
  Eigen::Index rows() const { return C_.rows(); }
  Eigen::Index cols() const { return C_.cols(); }
  void set_shift(double sigma) {
    if (factor_ && sigma == sigma_) return;  // a retry with a larger basis keeps the factor
    const auto t = Clock::now();
    Eigen::SparseMatrix<double> a = C_;
    for (Eigen::Index i = 0; i < a.rows(); ++i) a.coeffRef(i, i) -= sigma * M_[i];
    factor_ = std::make_unique<CholmodFactor>(a);
    sigma_ = sigma;
    e_.seconds_factor += since(t);
  }
  void perform_op(const double* x, double* y) const {
    const auto t = Clock::now();
    ++e_.solves;
    factor_->solve(x, y);
    e_.seconds_solve += since(t);
  }

 private:
  const Eigen::SparseMatrix<double>& C_;
  const Eigen::VectorXd& M_;
  std::unique_ptr<CholmodFactor> factor_;
  double sigma_ = 0;
  Eigenpairs& e_;
};

class MassProduct {
 public:
  using Scalar = double;
  explicit MassProduct(const Eigen::VectorXd& M) : M_(M) {}
  Eigen::Index rows() const { return M_.size(); }
  Eigen::Index cols() const { return M_.size(); }
  void perform_op(const double* x, double* y) const {
    for (Eigen::Index i = 0; i < M_.size(); ++i) y[i] = M_[i] * x[i];
  }

 private:
  const Eigen::VectorXd& M_;
};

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

}  // namespace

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
  ShiftSolve op(C, M, e);
  MassProduct bop(M);
  // A few pairs beyond k: the (k+1)-th bounds the window the inertia check counts in, and a
  // cluster cut at k is not left incomplete.
  int want = int(std::min<Eigen::Index>(n - 1, opt.k + std::max(5, opt.k / 10)));
  int ncv = int(std::min<Eigen::Index>(n, opt.ncv > 0 ? std::max(opt.ncv, want + 1) : std::max(2 * want + 1, want + 32)));
  for (int attempt = 0;; ++attempt) {
    Spectra::SymGEigsShiftSolver<ShiftSolve, MassProduct, Spectra::GEigsMode::ShiftInvert> solver(op, bop, want, ncv,
                                                                                               e.sigma);
    solver.init();
    const Eigen::Index converged = solver.compute(Spectra::SortRule::LargestMagn, opt.max_restarts, opt.tolerance,
                                                  Spectra::SortRule::SmallestAlge);
    e.restarts += int(solver.num_iterations());
    if (solver.info() != Spectra::CompInfo::Successful || converged < want)
      fail(Exit::internal, "",
           "Lanczos converged for " + std::to_string(converged) + " of " + std::to_string(want) + " eigenpairs in " +
               std::to_string(solver.num_iterations()) + " iterations (raise --ncv or --max-restarts)");
    Eigen::VectorXd vals = solver.eigenvalues();  // descending in the shifted sense: sort below
    std::vector<double> sorted(vals.data(), vals.data() + vals.size());
    std::sort(sorted.begin(), sorted.end());
    // Count the eigenvalues below μ, in the first gap at or after the k-th found value (a k
    // that cuts a repeated eigenvalue moves μ past the whole cluster): a single-vector
    // Lanczos can miss copies of a repeated eigenvalue.
    std::size_t j = std::size_t(opt.k);
    const double tie = 1e-8 * std::max(scale, std::abs(sorted.back()));
    while (j < sorted.size() && sorted[j] - sorted[j - 1] <= tie) ++j;
    if (j == sorted.size()) {
      if (want >= n - 1 || attempt == 3)
        fail(Exit::internal, "", "the spectrum is one cluster beyond the " + std::to_string(opt.k) +
                                     "th eigenvalue; ask for more pairs or use --dense-below");
      want = int(std::min<Eigen::Index>(n - 1, 2 * want));
      ncv = int(std::min<Eigen::Index>(n, std::max(ncv, 2 * want + 1)));
      continue;
    }
    const double mu = 0.5 * (sorted[j - 1] + sorted[j]);
    Eigen::SparseMatrix<double> shifted = C;
    for (Eigen::Index i = 0; i < n; ++i) shifted.coeffRef(i, i) -= mu * M[i];
    const auto t_inertia = Clock::now();
    const Eigen::Index below = count_negative_eigenvalues(shifted);
    e.seconds_inertia += since(t_inertia);
    e.inertia_checked = true;
    if (below == Eigen::Index(j)) {
      e.values = vals;
      e.vectors = solver.eigenvectors();
      break;
    }
    if (attempt == 3 || ncv >= n)
      fail(Exit::internal, "",
           std::to_string(below) + " eigenvalues lie below " + format_double(mu) + " but Lanczos found " +
               std::to_string(j) + " (a clustered spectrum; try a larger --ncv or --dense-below)");
    ncv = int(std::min<Eigen::Index>(n, 2 * ncv));  // a larger basis picks up the missing copies
  }
  e.method = "shift-invert Lanczos";
  finish(C, M, e, scale);
  e.values.conservativeResize(opt.k);
  e.vectors.conservativeResize(Eigen::NoChange, opt.k);
  e.residuals.conservativeResize(opt.k);
  e.seconds_total = since(start);
  return e;
}

}  // namespace tec::spectral
