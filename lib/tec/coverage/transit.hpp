#pragma once
// Transit moves of the coverage loop: the parts of the surface an agent cannot slide between,
// what target each still holds, when an agent leaves its part, and the flight that takes it to
// another (up along its normal, across clear of the cloud, down along the landing point's).
// The paper leaves such jumps to future work (Section VI); the cost model is here.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "tec/coverage/cover.hpp"
#include "tec/coverage/field.hpp"
#include "tec/geometry/pieces.hpp"

namespace tec {
class KdTree;
}

namespace tec::coverage {

// One transit: the path from the lift-off point to the landing point, and how far along it the
// agent is.
struct Flight {
  std::vector<Eigen::Vector3d> path;
  std::vector<Eigen::Vector3d> normals;  // the tool axis at each vertex of the path
  double along = 0, length = 0;
  double min_clearance = std::numeric_limits<double>::infinity();  // of the path between lift and descent
  std::uint32_t landing = 0;
  bool lifted = true;  // false: a glide across a gap the tool spans
  bool clear = true;   // the straight crossing kept the clearance everywhere (no sample pushed out)
  // Moves `step` further; the position and the tool axis there. True once at the landing point.
  bool advance(double step, Eigen::Vector3d& x, Eigen::Vector3d& normal);
};

class Transits {
 public:
  // radius: r_a; v_max: m per step on the surface (transit_speed's default and the cost model's
  // time on the surface). C may be null: then the parts are the pieces.
  Transits(const Points& P, const Points* normals, const KdTree& tree, const Eigen::SparseMatrix<double>* C, const Options& o,
           double radius, double v_max);

  int parts() const { return part_.count(); }
  const Pieces& part() const { return part_; }
  const Pieces& piece() const { return piece_; }
  const std::vector<std::uint8_t>& reachable() const { return reachable_; }
  // Share of the target's mass on unreachable parts.
  double unreachable_mass(const Eigen::VectorXd& p) const;
  double clearance() const { return clearance_; }
  double speed() const { return speed_; }

  // The first source of each part (Σ p² at the start, or at a re-measurement).
  void remeasured(const CoverageField& field);
  // What each part still holds (Σ s), read from the field: O(N).
  void refresh(const CoverageField& field);
  // For an agent at `a` whose nearest point is `nearest`: a flight to the part it should cover
  // next, or none while its own part holds at least transit_depletion of the freshest
  // reachable part's share (shares of the first source left).
  std::optional<Flight> leave(const AgentState& a, std::uint32_t nearest, const CoverageField& field) const;
  // For an agent journeying to `goal`, `along_surface` away on the surface: a flight there
  // when the straight crossing is clear and the flight takes at most transit_shortcut of the
  // journey's time (the rest of what a flight costs — breaking and making contact — is what
  // that margin pays for); none otherwise.
  std::optional<Flight> shortcut(const AgentState& a, std::uint32_t goal, double along_surface) const;

 private:
  Eigen::Vector3d landing_normal(std::uint32_t q, const Eigen::Vector3d& from, const Eigen::Vector3d& lift) const;
  Flight fly(const AgentState& a, std::uint32_t q, bool lifted) const;

  const Points& P_;
  const Points* normals_;
  const KdTree& tree_;
  const Options& o_;
  double radius_, v_max_, clearance_, speed_;
  Pieces part_, piece_;
  std::vector<std::uint8_t> reachable_;
  std::vector<std::vector<std::uint32_t>> members_;  // per part, its points
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<double> first_, left_;
};

}  // namespace tec::coverage
