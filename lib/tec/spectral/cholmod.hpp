#pragma once
// A sparse Cholesky factorization (SuiteSparse CHOLMOD, supernodal) of a symmetric positive
// definite matrix, solved against many right-hand sides.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>

namespace tec::spectral {

class CholmodFactor {
 public:
  // Factorizes A (symmetric; its upper triangle is read). Not positive definite: Exit::data.
  explicit CholmodFactor(const Eigen::SparseMatrix<double>& A);
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;

  Eigen::Index rows() const { return n_; }
  void solve(const double* b, double* x) const;  // x = A⁻¹ b
  // X = A⁻¹ B for B, X n × cols (column-major): the supernodal solve then runs in BLAS-3,
  // about half the time per column of single solves from 8 columns on.
  void solve_block(const double* b, double* x, int cols) const;
  double factor_nonzeros() const;
  // The fill-reducing ordering the factorization chose (row i of the factor is row
  // ordering[i] of A): a matrix of the same pattern can be factorized in it without a search.
  std::vector<std::int64_t> ordering() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Eigen::Index n_ = 0;
};

// The number of negative eigenvalues of a symmetric matrix (its inertia, by Sylvester's law:
// the negative pivots of an LDLᵀ factorization). Applied to C − μM it counts the generalized
// eigenvalues below μ, which checks that no eigenpair was missed.
// ordering: a fill-reducing ordering for A's pattern (CholmodFactor::ordering of a matrix of the
// same pattern), or empty to search for one.
Eigen::Index count_negative_eigenvalues(const Eigen::SparseMatrix<double>& A,
                                        const std::vector<std::int64_t>& ordering = {});

}  // namespace tec::spectral
