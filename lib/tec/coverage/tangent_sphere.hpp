#pragma once
// The local tangent space of the paper (eq. 31–36): a least-squares sphere or plane through
// the neighbours, in conformal geometric algebra, and the projection of a point onto it.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tec/io/cloud.hpp"

namespace tec::coverage {

struct TangentFit {
  bool plane = false;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // sphere
  double radius = 0;                                 // sphere; +inf for a plane
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // plane: unit normal; n·x = offset
  double offset = 0;
  // The dual sphere S = s₁e₁ + s₂e₂ + s₃e₃ + s₄e∞ + s₅e₀ normalized to S² = 1, in the
  // coordinates the fit used (centred at `origin`, scaled by 1/`scale`).
  Eigen::Matrix<double, 5, 1> S;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double scale = 1;
};

// Fits the neighbours `idx` of `p`: B = Σ wᵢwᵢᵀ with wᵢ = (x, y, z, −1, −½|x|²) (eq. 32–33),
// S the eigenvector of the smallest positive eigenvalue of B S = λ 𝒞 S, 𝒞 the metric of
// (e₁, e₂, e₃, e∞, e₀) — so S² = 1 and the residual Pᵢ·S is the geometric distance to first
// order. Coordinates are centred at `origin` and scaled by `scale` first (the fit is
// invariant under similarity, the conditioning is not). A sphere larger than 1e4 × scale is
// taken as its plane.
TangentFit fit_tangent(const Points& p, const std::vector<std::uint32_t>& idx, const Eigen::Vector3d& origin,
                       double scale);

// |Pᵢ·S| for each neighbour: its distance from the fitted primitive (to first order).
std::vector<double> fit_residuals(const TangentFit& f, const Points& p, const std::vector<std::uint32_t>& idx);

struct Projected {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;  // unit; sphere: radial, outward from the centre; plane: its normal
};
// The closer intersection of the primitive with its normal line through x (eq. 35–36).
Projected project_onto(const TangentFit& f, const Eigen::Vector3d& x);

}  // namespace tec::coverage
