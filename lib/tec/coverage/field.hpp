#pragma once
// The coverage state of the loop — accumulated footprints c̃, their total Z, the target p —
// and the spectral projection of the source s = max(p − c̃/Z, 0)² it needs every step.
//
// Full: Φᵀ M s from scratch, O(N n_M). Incremental: with A = {i : p_i Z > c̃_i},
//   Φᵀ M s = Σ_A m_i φ_i (p_i² − 2 p_i c̃_i / Z + c̃_i² / Z²),
// three n_M-vectors over A updated where footprints land and where points enter A as Z
// grows (a heap of thresholds c̃_i / p_i): O((footprint + entries) · n_M) per step.
#include <cstdint>
#include <queue>
#include <vector>

#include <Eigen/Core>

namespace tec::coverage {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class CoverageField {
 public:
  // phi: N × n_M, rows contiguous (row i is φ(x_i)); M the lumped mass; p the target (copied).
  // phi and M are kept by reference: they must outlive the field.
  CoverageField(const RowMatrixXd& phi, const Eigen::VectorXd& M, const Eigen::VectorXd& p, bool incremental);

  // c̃_i += amount (amount ≥ 0). Call settle() once all of a step's footprints are added.
  void add(std::uint32_t i, double amount);
  void settle();
  // Recomputes the sums from scratch (bounds the drift of the incremental ones).
  void refresh();
  // Starts over with a new target and no coverage (the closed loop's re-measurement).
  void reset(const Eigen::VectorXd& p);

  // Φᵀ M s, and Σ s = ‖max(p − c, 0)‖² (so ε_t = √(Σs) / Σp).
  Eigen::VectorXd source_coefficients() const;
  double source_sum() const;
  double target_sum() const { return p_sum_; }
  double total() const { return Z_; }
  double coverage(std::uint32_t i) const { return Z_ > 0 ? ctilde_[i] / Z_ : 0.0; }
  double source(std::uint32_t i) const;
  const Eigen::VectorXd& target() const { return p_; }
  Eigen::VectorXd coverage_vector() const;
  Eigen::VectorXd source_vector() const;
  bool incremental() const { return incremental_; }

  // Regions of the surface whose remaining source Σ s is kept too (incrementally, as the
  // whole field's): cell[i] the region of point i, −1 for none. The multiscale controller's
  // ledger of where source is left.
  void track_regions(std::vector<std::int32_t> cell, int count);
  double region_source(int r) const;
  std::vector<double> region_sources() const;  // all of them: O(regions), from scratch O(N)
  int regions() const { return int(r0_.size()); }

 private:
  void enter(std::uint32_t i);
  void leave(std::uint32_t i);
  void contribute(std::uint32_t i, double sign);
  void shift(std::uint32_t i, double delta);  // an active point's c̃_i grows by delta
  // In A: p_i > c_i (with no coverage yet, c = 0: every point of the target).
  bool should_be_active(std::uint32_t i) const { return p_[i] > 0 && (Z_ <= 0 || ctilde_[i] < p_[i] * Z_); }
  void push_threshold(std::uint32_t i);

  const RowMatrixXd& phi_;
  const Eigen::VectorXd& M_;
  Eigen::VectorXd p_;
  bool incremental_;
  std::vector<double> ctilde_;
  double Z_ = 0, p_sum_ = 0;
  std::vector<std::uint8_t> active_;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint8_t> is_touched_;
  Eigen::VectorXd a0_, a1_, a2_;  // Σ_A m φ p², Σ_A m φ p c̃, Σ_A m φ c̃²
  double b0_ = 0, b1_ = 0, b2_ = 0;  // Σ_A p², Σ_A p c̃, Σ_A c̃²
  std::vector<std::int32_t> region_;  // per point, −1 for none
  std::vector<double> r0_, r1_, r2_;  // b0, b1, b2 per region
  using Entry = std::pair<double, std::uint32_t>;  // threshold c̃_i / p_i of an inactive point
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap_;
};

}  // namespace tec::coverage
