#include "tec/spectral/eigs.hpp"

#include <Eigen/Eigenvalues>
#include <Spectra/SymGEigsShiftSolver.h>
#include <algorithm>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/spectral/cholmod.hpp"

namespace tec::spectral {
namespace {

// (C − σM)⁻¹ x by the CHOLMOD factor; Spectra calls set_shift once before any solve.
class ShiftSolve {
 public:
  using Scalar = double;
  ShiftSolve(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, int& solves)
      : C_(C), M_(M), solves_(solves) {}
  Eigen::Index rows() const { return C_.rows(); }
  Eigen::Index cols() const { return C_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> a = C_;
    for (Eigen::Index i = 0; i < a.rows(); ++i) a.coeffRef(i, i) -= sigma * M_[i];
    factor_ = std::make_unique<CholmodFactor>(a);
  }
  void perform_op(const double* x, double* y) const {
    ++solves_;
    factor_->solve(x, y);
  }

 private:
  const Eigen::SparseMatrix<double>& C_;
  const Eigen::VectorXd& M_;
  std::unique_ptr<CholmodFactor> factor_;
  int& solves_;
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
  e.sigma = -opt.shift_fraction * scale;
  ShiftSolve op(C, M, e.solves);
  MassProduct bop(M);
  const int ncv = int(std::min<Eigen::Index>(n, opt.ncv > 0 ? opt.ncv : std::max(2 * opt.k + 1, opt.k + 32)));
  Spectra::SymGEigsShiftSolver<ShiftSolve, MassProduct, Spectra::GEigsMode::ShiftInvert> solver(op, bop, opt.k, ncv,
                                                                                             e.sigma);
  solver.init();
  const Eigen::Index converged = solver.compute(Spectra::SortRule::LargestMagn, opt.max_restarts, opt.tolerance,
                                                Spectra::SortRule::SmallestAlge);
  e.restarts = int(solver.num_iterations());
  if (solver.info() != Spectra::CompInfo::Successful || converged < opt.k)
    fail(Exit::internal, "",
         "Lanczos converged for " + std::to_string(converged) + " of " + std::to_string(opt.k) + " eigenpairs after " +
             std::to_string(solver.num_iterations()) + " restarts (raise --ncv or --max-restarts)");
  e.values = solver.eigenvalues();
  e.vectors = solver.eigenvectors();
  e.method = "shift-invert Lanczos";
  finish(C, M, e, scale);
  return e;
}

}  // namespace tec::spectral
