#pragma once
// Spectral multiscale coverage (Mathew & Mezić) on the surface, with the Laplacian's
// eigenfunctions for the Fourier basis (Jacobs, Nair & Marsden 2010): the agent follows
// B = −Σ_k Λ_k (c_k − p_k) ∇φ_k, which is the gradient of the field w = Σ_k Λ_k (p_k − c_k) φ_k
// — so the loop fits w on the neighbours exactly as it fits the diffusion potential.
#include <Eigen/Core>

namespace tec::coverage {

struct SmcState {
  // p_k of a target of point masses p (Σp = 1): Σ_i p_i φ_k(i), i.e. φ_kᵀ M (p/M) — the
  // trajectory's c_k average φ_k at the agent's points, so both are masses of one measure.
  Eigen::VectorXd pk, weights, sum;  // Λ_k = (1 + λ_k)^(−s); Σ over visits of φ_k(x)
  long visits = 0;
  SmcState(const Eigen::Ref<const Eigen::MatrixXd>& phi, const Eigen::VectorXd& lambda, const Eigen::VectorXd& p, double s);
  // The agent at a point whose eigenfunction values are `row` (one visit per agent and step).
  void visit(const Eigen::Ref<const Eigen::RowVectorXd>& row);
  Eigen::VectorXd ck() const;  // (1/visits) Σ φ_k(x)
  // The coefficients of w: Λ_k (p_k − c_k).
  Eigen::VectorXd field_coefficients() const;
  // The SMC metric Σ_k Λ_k (c_k − p_k)² (Mathew & Mezić's Φ).
  double metric() const;
};

}  // namespace tec::coverage
