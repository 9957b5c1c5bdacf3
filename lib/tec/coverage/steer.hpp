#pragma once
// What steers a coverage agent: one small type per controller behind one interface, so the
// loop (cover.cpp) is the same for all of them — the footprint, the coverage, the dynamics,
// the open-edge rule and the stall watch are the loop's; the direction is the controller's.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "tec/coverage/cover.hpp"
#include "tec/coverage/field.hpp"

namespace tec {
class KdTree;
}

namespace tec::coverage {

// What an agent touches this step: its neighbours (nearest first) and their footprint weights.
struct Neighbourhood {
  std::vector<std::uint32_t> idx;
  std::vector<double> weight;
  // At a crease: per neighbour, 1 when it lies on another face than the agent's (its normal
  // more than 50° from the nearest point's, `face_normal`); empty where the neighbourhood is
  // one face. `across`: the unit tangent from the agent's face over the crease toward the other.
  std::vector<std::uint8_t> off_face;
  Eigen::Vector3d face_normal = Eigen::Vector3d::Zero(), across = Eigen::Vector3d::Zero();
  // The side of the tangent plane the other face lies on: −1 behind it (a convex crease), +1
  // in front (concave). A point off the face on the other side lies across another crease.
  double across_side = 0;
  bool at_crease() const { return !off_face.empty(); }
};

// The cosine of the crease angle: a point whose normal lies farther from the agent's face's
// normal is on another face (cover.cpp says why 50°).
double crease_cos();
// Whether normal n lies on the face of `face_normal` (either orientation: a capture's normals
// need not be oriented alike).
bool on_face(const Eigen::Vector3d& n, const Eigen::Vector3d& face_normal);
// An offset d from the agent to a point on the other face of a crease, unfolded into the agent's
// tangent plane (normal n): its tangent part, plus its part out of the plane turned to run
// `across` the crease — the way a tool goes over the edge, at about the distance it goes.
Eigen::Vector3d unfold(const Eigen::Vector3d& d, const Eigen::Vector3d& n, const Eigen::Vector3d& across);

// What every controller may read: the surface, the basis in use, the options in effect.
struct SteerContext {
  const Points& P;
  const KdTree& tree;
  const RowMatrixXd& phi;        // N × n_M, the modes in use
  const Eigen::VectorXd& lambda;  // n_M
  const Eigen::VectorXd& M;
  const Eigen::SparseMatrix<double>* C;
  const Options& o;
  double radius = 0, h = 0;
  long window = 50;  // steps that make "no progress for a while" (the stall watch's window, or its automatic one)
  // Per point, the part of the surface an agent slides within, when the loop flies between
  // parts (journeys then stay on the agent's part); null: journeys go anywhere.
  const std::vector<std::int32_t>* part = nullptr;
  const Points* normals = nullptr;  // the cloud's, when it has them: which face a point is on at a crease
};

struct Steer {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // in the tangent plane; the drive sets the length
  double u_nearest = 0;  // the followed potential at the nearest neighbour (--drive heat)
  int level = -1;        // multiscale: the diffusion scale that steered (0 the finest); −1 otherwise
  int goal = -1;         // multiscale: the region it travels to, −1 when covering where it is
  // On a journey: the point it travels to and its distance along the surface from the agent's
  // nearest point (the loop's shortcut rule weighs a flight against it); −1 and +inf otherwise.
  std::int64_t goal_point = -1;
  double goal_distance = std::numeric_limits<double>::infinity();
};

class Steering {
 public:
  virtual ~Steering() = default;
  // An agent's footprint of this step (SMC's visit statistics).
  virtual void visited(const Neighbourhood&) {}
  // Once per step, after every footprint of step t is in `field`: this step's potential.
  virtual void prepare(long t, const CoverageField& field, Result& res) = 0;
  // The direction for agent number `agent`. `escaping`: the stall watch asks the controller
  // to lead the agent elsewhere (only controllers with can_escape() act on it).
  virtual Steer steer(std::size_t agent, const AgentState& a, const Neighbourhood& nb, bool escaping) = 0;
  // The potential followed, at point i (snapshots and /cover/u).
  virtual double potential(std::uint32_t i) const = 0;
  // The target was re-measured (the closed loop's pause): statistics start over.
  virtual void remeasured(const CoverageField&) {}
  // Agent number `agent` landed from a transit on another part: what it was doing is over.
  virtual void landed(std::size_t) {}
  virtual bool can_escape() const { return false; }
  // What the controller adds to the result at the end (SMC: its own metric).
  virtual void finish(Result&) const {}
  // Multiscale: τ of each level (empty for the others).
  virtual std::vector<double> scale_taus() const { return {}; }
};

// The controller of o.controller, on the field's target.
// The multiscale controller keeps a ledger of regions in the field (track_regions).
std::unique_ptr<Steering> make_steering(const SteerContext& ctx, CoverageField& field);

// The multiscale ladder for a basis: τ_l = τ₀ ratio^l from τ₀ until λ₁ τ ≥ 1 (λ₁ the first
// eigenvalue above the constant modes'), at most `levels` when levels > 0; at least τ₀ alone.
std::vector<double> scale_ladder(double tau0, const Eigen::VectorXd& lambda, double ratio, int levels);

}  // namespace tec::coverage
