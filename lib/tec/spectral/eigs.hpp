#pragma once
// The first k generalized eigenpairs C φ = λ M φ of a weak Laplacian C and a lumped
// (diagonal) mass M: shift-invert thick-restart Lanczos (lanczos.hpp) on a CHOLMOD factorization of C − σM with
// σ just below zero, or a dense solver for small problems.
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include "tec/core/progress.hpp"

namespace tec::spectral {

struct EigsOptions {
  int k = 200;
  int ncv = 0;  // Lanczos basis size; 0: min(N, max(2m + 1, m + 32)) for the m = k + max(5, k/10) pairs computed
  double tolerance = 1e-10;  // relative, on the Ritz values
  int max_restarts = 1000;
  // σ = −shift_fraction × (median of C_ii / M_ii): below the zero eigenvalues, whatever the units.
  double shift_fraction = 1e-8;
  // N at or below this: dense solver. Lanczos wins early: 0.02 s against 0.09 s at 400 points
  // (k = 50), 0.5 s against 3.2 s at 1,400 (k = 200).
  Eigen::Index dense_below = 300;
  bool partial_reorthogonalization = true;  // false: every Lanczos step against the whole basis
  ProgressFn progress;  // stages factorize, lanczos (the share of pairs converged), inertia
};

struct Eigenpairs {
  Eigen::VectorXd values;   // ascending
  Eigen::MatrixXd vectors;  // N × k, M-orthonormal, largest-|.| entry of each positive
  Eigen::VectorXd residuals;  // ‖Cφ − λMφ‖ / ‖Mφ‖
  int zero_count = 0;         // eigenvalues below 1e-8 × the median diagonal ratio: one per component
  double sigma = 0;
  std::string method;         // "dense" or "shift-invert Lanczos"
  int restarts = 0, solves = 0;
  int full_passes = 0;  // Lanczos steps orthogonalized against the whole basis (the rest: locally)
  bool inertia_checked = false;  // the count of eigenvalues below the k-th was confirmed
  // Where the time went: factorizing C − σM, solving with it, the inertia check, and the
  // rest (Lanczos orthogonalization, restarts, Ritz vectors).
  double seconds_factor = 0, seconds_solve = 0, seconds_inertia = 0, seconds_total = 0;
};

// Fails with Exit::usage if k > N, Exit::internal with what converged if Lanczos does not.
Eigenpairs smallest_eigenpairs(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, const EigsOptions& opt);

}  // namespace tec::spectral
