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
  // Vectors per block of the block Krylov–Schur solver (block_krylov.hpp); 0: single-vector
  // thick-restart Lanczos (lanczos.hpp); −1: by the number of points (block_size_for).
  int block = -1;
  ProgressFn progress;  // stages factorize, lanczos (the share of pairs converged), inertia
};

struct Eigenpairs {
  Eigen::VectorXd values;   // ascending
  Eigen::MatrixXd vectors;  // N × k, M-orthonormal, largest-|.| entry of each positive
  Eigen::VectorXd residuals;  // ‖Cφ − λMφ‖ / ‖Mφ‖
  int zero_count = 0;         // eigenvalues below 1e-8 × the median diagonal ratio: one per component
  double sigma = 0;
  std::string method;         // "dense", "shift-invert Lanczos" or "shift-invert block Krylov-Schur"
  int block = 0;              // vectors per block of the block solver (0: single-vector Lanczos)
  int basis = 0, computed = 0;  // the Krylov basis's vectors and the pairs it converged (first attempt)
  int restarts = 0, solves = 0;
  int full_passes = 0;  // Lanczos steps orthogonalized against the whole basis (the rest: locally)
  bool inertia_checked = false;  // the count of eigenvalues below the k-th was confirmed
  // Where the time went: factorizing C − σM, solving with it, the inertia check, and the
  // rest (Lanczos orthogonalization, restarts, Ritz vectors).
  double seconds_factor = 0, seconds_solve = 0, seconds_inertia = 0, seconds_total = 0;
};

// The block size smallest_eigenpairs uses for N points: opt.block, or when that is −1 the
// default (8 from 10,000 points and 200 pairs, else 0).
int block_size_for(const EigsOptions& opt, Eigen::Index n);

// Fails with Exit::usage if k > N, Exit::internal with what converged if Lanczos does not.
Eigenpairs smallest_eigenpairs(const Eigen::SparseMatrix<double>& C, const Eigen::VectorXd& M, const EigsOptions& opt);

}  // namespace tec::spectral
