#include "tec/coverage/field.hpp"

#include <algorithm>

namespace tec::coverage {

CoverageField::CoverageField(const RowMatrixXd& phi, const Eigen::VectorXd& M, const Eigen::VectorXd& p, bool incremental)
    : phi_(phi), M_(M), incremental_(incremental) {
  reset(p);
}

void CoverageField::reset(const Eigen::VectorXd& p) {
  p_ = p;
  p_sum_ = p.sum();
  const auto n = std::size_t(p.size());
  ctilde_.assign(n, 0.0);
  Z_ = 0;
  is_touched_.assign(n, 0);
  touched_.clear();
  refresh();
}

void CoverageField::add(std::uint32_t i, double amount) {
  if (amount <= 0) return;
  // An active point's terms change by Δa1 = m p Δ φ, Δa2 = m (2 c̃ Δ + Δ²) φ (a0 is p's alone):
  // two axpys instead of taking the old terms out and putting the new ones in.
  if (incremental_ && active_[i]) shift(i, amount);
  ctilde_[i] += amount;
  Z_ += amount;
  if (!is_touched_[i]) {
    is_touched_[i] = 1;
    touched_.push_back(i);
  }
}

void CoverageField::settle() {
  if (!incremental_) {
    for (std::uint32_t i : touched_) is_touched_[i] = 0;
    touched_.clear();
    return;
  }
  // Touched points may have left A (c̃ grew) or, inactive, changed threshold.
  for (std::uint32_t i : touched_) {
    is_touched_[i] = 0;
    if (active_[i] && !should_be_active(i)) leave(i);
    else if (!active_[i] && p_[i] > 0) push_threshold(i);
  }
  touched_.clear();
  // Z grew: every inactive point whose threshold it passed enters A.
  while (!heap_.empty() && heap_.top().first < Z_) {
    const auto [theta, i] = heap_.top();
    heap_.pop();
    if (active_[i] || theta != ctilde_[i] / p_[i]) continue;  // stale entry
    if (should_be_active(i)) enter(i);
  }
}

void CoverageField::refresh() {
  const auto n = std::size_t(p_.size());
  active_.assign(n, 0);
  heap_ = {};
  if (!incremental_) return;
  a0_ = a1_ = a2_ = Eigen::VectorXd::Zero(phi_.cols());
  b0_ = b1_ = b2_ = 0;
  std::fill(r0_.begin(), r0_.end(), 0.0);
  std::fill(r1_.begin(), r1_.end(), 0.0);
  std::fill(r2_.begin(), r2_.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = std::uint32_t(i);
    if (should_be_active(k)) enter(k);
    else if (p_[k] > 0) push_threshold(k);
  }
}

void CoverageField::push_threshold(std::uint32_t i) { heap_.emplace(ctilde_[i] / p_[i], i); }

void CoverageField::contribute(std::uint32_t i, double sign) {
  const double m = M_[i], p = p_[i], c = ctilde_[i];
  const auto row = phi_.row(i);
  a0_.noalias() += (sign * m * p * p) * row.transpose();
  a1_.noalias() += (sign * m * p * c) * row.transpose();
  a2_.noalias() += (sign * m * c * c) * row.transpose();
  b0_ += sign * p * p;
  b1_ += sign * p * c;
  b2_ += sign * c * c;
  if (!region_.empty() && region_[i] >= 0) {
    const auto r = std::size_t(region_[i]);
    r0_[r] += sign * p * p;
    r1_[r] += sign * p * c;
    r2_[r] += sign * c * c;
  }
}

void CoverageField::shift(std::uint32_t i, double delta) {
  const double m = M_[i], p = p_[i], c = ctilde_[i], d2 = (2 * c + delta) * delta;
  const auto row = phi_.row(i);
  a1_.noalias() += (m * p * delta) * row.transpose();
  a2_.noalias() += (m * d2) * row.transpose();
  b1_ += p * delta;
  b2_ += d2;
  if (!region_.empty() && region_[i] >= 0) {
    const auto r = std::size_t(region_[i]);
    r1_[r] += p * delta;
    r2_[r] += d2;
  }
}

void CoverageField::track_regions(std::vector<std::int32_t> cell, int count) {
  region_ = std::move(cell);
  r0_.assign(std::size_t(count), 0.0);
  r1_.assign(std::size_t(count), 0.0);
  r2_.assign(std::size_t(count), 0.0);
  refresh();
}

std::vector<double> CoverageField::region_sources() const {
  std::vector<double> out(r0_.size(), 0.0);
  if (!incremental_) {
    for (std::size_t i = 0; i < region_.size(); ++i)
      if (region_[i] >= 0) out[std::size_t(region_[i])] += source(std::uint32_t(i));
    return out;
  }
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = region_source(int(r));
  return out;
}

double CoverageField::region_source(int r) const {
  const auto k = std::size_t(r);
  if (!incremental_) {  // from scratch: the region's points
    double sum = 0;
    for (std::size_t i = 0; i < region_.size(); ++i)
      if (region_[i] == r) sum += source(std::uint32_t(i));
    return sum;
  }
  if (Z_ <= 0) return r0_[k];
  return std::max(0.0, r0_[k] - (2 / Z_) * r1_[k] + (1 / (Z_ * Z_)) * r2_[k]);
}

void CoverageField::enter(std::uint32_t i) {
  active_[i] = 1;
  contribute(i, +1);
}

void CoverageField::leave(std::uint32_t i) {
  contribute(i, -1);
  active_[i] = 0;
  push_threshold(i);
}

double CoverageField::source(std::uint32_t i) const {
  const double d = p_[i] - coverage(i);
  return d > 0 ? d * d : 0.0;
}

Eigen::VectorXd CoverageField::coverage_vector() const {
  Eigen::VectorXd c(p_.size());
  for (Eigen::Index i = 0; i < c.size(); ++i) c[i] = coverage(std::uint32_t(i));
  return c;
}

Eigen::VectorXd CoverageField::source_vector() const {
  Eigen::VectorXd s(p_.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) s[i] = source(std::uint32_t(i));
  return s;
}

Eigen::VectorXd CoverageField::source_coefficients() const {
  if (!incremental_) return phi_.transpose() * M_.cwiseProduct(source_vector());
  if (Z_ <= 0) return a0_;
  return a0_ - (2 / Z_) * a1_ + (1 / (Z_ * Z_)) * a2_;
}

double CoverageField::source_sum() const {
  if (!incremental_) return source_vector().sum();
  if (Z_ <= 0) return b0_;
  return std::max(0.0, b0_ - (2 / Z_) * b1_ + (1 / (Z_ * Z_)) * b2_);
}

}  // namespace tec::coverage
