#pragma once
// The gradient of a field on the surface at a point (eq. 38–42): neighbours projected onto
// the tangent plane, their values as heights, a weighted cubic least-squares fit, its
// analytic gradient.
#include <Eigen/Core>

namespace tec::coverage {

struct TangentFrame {
  Eigen::Vector3d origin, normal, e1, e2;  // e1, e2, normal: right-handed orthonormal
};
// A frame with e1 chosen from the axis least aligned with the normal (deterministic).
TangentFrame tangent_frame(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal);

// Fits f(a, b) = Σ_{i+j≤degree} c_ij aⁱbʲ (degree 1–3) to (uv, value) with weights w, uv in
// the frame's tangent coordinates; returns the gradient (∂f/∂a, ∂f/∂b) at `at` as a 3-D tangent
// vector. Too few points for the degree: a lower one (quadratic from 6, linear from 3), never
// an undetermined fit.
Eigen::Vector3d cubic_gradient(const TangentFrame& frame, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                               const Eigen::VectorXd& value, const Eigen::VectorXd& weight, const Eigen::Vector2d& at,
                               double scale, int degree = 3);

// The authors' gradient (the published loop): the full cubic in (u, v) over the rows of uv
// (the 20 nearest, nearest first), weights exp(−r²/max r) with r = |(u, v)|, the normal
// equations solved through a pseudo-inverse that zeroes singular values below 1e-15 of the
// largest (numpy's pinv), evaluated at the first row; unit length (zero if it vanishes).
Eigen::Vector3d published_gradient(const TangentFrame& frame, const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                   const Eigen::VectorXd& value);

// The same fit as a linear map: the 2 × n matrix G with (G · value) the gradient's components
// on the frame's e1, e2 — G · value = cubic_gradient(…, value, …) for every value vector (the
// fit depends on the values only linearly, to rounding). Several fields on one neighbourhood
// then cost one fit: the multiscale controller's ladder of potentials.
Eigen::Matrix<double, 2, Eigen::Dynamic> gradient_operator(const Eigen::Matrix<double, Eigen::Dynamic, 2>& uv,
                                                           const Eigen::VectorXd& weight, const Eigen::Vector2d& at,
                                                           double scale, int degree = 3);

}  // namespace tec::coverage
