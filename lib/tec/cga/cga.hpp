#pragma once
// Conformal geometric algebra R⁴·¹ (Section III-B of the paper): multivectors over the
// orthonormal basis e₁ e₂ e₃ e₊ e₋ (e₊² = 1, e₋² = −1), with the null basis
// e₀ = ½(e₋ − e₊), e∞ = e₋ + e₊ (e₀·e∞ = −1). Points, lines, planes, spheres; motors
// (translator × rotor) with exp and log; the motor between two lines.
#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tec::cga {

class Multivector {
 public:
  static constexpr int kBlades = 32;  // bit i of an index: basis vector i (e₁ e₂ e₃ e₊ e₋)
  Multivector() { c_.fill(0); }
  static Multivector scalar(double s);
  static Multivector basis(int bits, double coefficient = 1);
  static Multivector vector(const Eigen::Vector3d& x);  // x₁e₁ + x₂e₂ + x₃e₃
  static Multivector e0();
  static Multivector einf();
  static Multivector pseudoscalar();  // e₁e₂e₃e₊e₋

  double operator[](int bits) const { return c_[std::size_t(bits)]; }
  double& operator[](int bits) { return c_[std::size_t(bits)]; }

  Multivector operator+(const Multivector& o) const;
  Multivector operator-(const Multivector& o) const;
  Multivector operator-() const;
  Multivector operator*(double s) const;
  Multivector operator*(const Multivector& o) const;  // geometric product
  Multivector operator^(const Multivector& o) const;  // outer product
  Multivector operator|(const Multivector& o) const;  // left contraction (the inner product ·)

  Multivector reverse() const;
  Multivector grade(int k) const;
  Multivector dual() const;  // X I⁻¹
  double scalar_part() const { return c_[0]; }
  double norm() const;        // √|⟨X X̃⟩₀|
  double max_abs() const;
  // Sandwich M X M̃.
  Multivector sandwich(const Multivector& X) const { return (*this) * X * reverse(); }

 private:
  std::array<double, kBlades> c_;
};

int grade_of(int bits);

// The conformal point x + ½x²e∞ + e₀ (eq. 9) and back (normalized by −X·e∞).
Multivector point(const Eigen::Vector3d& x);
Eigen::Vector3d euclidean(const Multivector& P);
// The line through a point along a direction, P ∧ (P + d) ∧ e∞ (eq. 11), normalized to |L| = 1.
Multivector line(const Eigen::Vector3d& through, const Eigen::Vector3d& direction);
// The point of the line nearest the origin and its unit direction.
void line_parts(const Multivector& L, Eigen::Vector3d& point, Eigen::Vector3d& direction);
Multivector plane(const Eigen::Vector3d& normal, double offset);      // dual: n + offset e∞
Multivector sphere(const Eigen::Vector3d& center, double radius);     // dual: C − ½r²e∞

// Motors: M = T R, T = 1 − ½ t e∞, R = cos(θ/2) − sin(θ/2) B (B the rotation plane).
Multivector translator(const Eigen::Vector3d& t);
Multivector rotor(const Eigen::Matrix3d& R);
Multivector motor(const Eigen::Isometry3d& T);
Eigen::Isometry3d transform(const Multivector& M);  // the rigid motion M X M̃ performs

// Twists ξ = (ω, v): the screw exponential and logarithm of SE(3) (exact, not the decoupled
// rotation-then-translation form): M = exp(ξ) is the motion after unit time at constant ξ.
Multivector exp(const Eigen::Matrix<double, 6, 1>& twist);
Eigen::Matrix<double, 6, 1> log(const Multivector& M);

// The motor taking line L1 onto L2 (Lasenby, Hadfield & Lasenby 2019): Y = 1 + L₂L₁,
// K = YỸ = ⟨K⟩₀ + ⟨K⟩₄, M = Y(1 − ⟨K⟩₄/(2⟨K⟩₀))/√⟨K⟩₀; anti-parallel lines (⟨K⟩₀ < 1e-12,
// within about 1e-6 rad of a half turn) first turned half a turn about a perpendicular through
// `pivot`'s foot on L1 (the controller's tool point; default: L1's point nearest L2), so the
// motor is continuous across the switch.
Multivector line_motor(const Multivector& L1, const Multivector& L2, const Eigen::Vector3d* pivot = nullptr);

}  // namespace tec::cga
