#pragma once
// A joint trajectory an arm can execute from a coverage run: an approach from above the first
// point, the run's path (its contact steps and its transits) with the tool axis along the
// inward normal, a retreat; IK along it on one branch (each sample from the last, no jump
// larger than `max_jump` in any joint), time-parametrized within the URDF's velocity limits
// and the acceleration limits of PlanOptions.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tec/robot/reach.hpp"
#include "tec/robot/replay.hpp"

namespace tec::robot {

struct PlanOptions {
  double approach = 0.05;    // m above the first and the last point, along their normals
  double max_jump = 0.35;    // rad: a larger step of one joint between samples is a branch change
  double velocity_scale = 1; // of the URDF's velocity limits
  // rad/s² per joint; empty: 10 rad/s² for every joint (below the Panda's published 15–20, and
  // what a UR arm's controller allows at its defaults' scale)
  std::vector<double> acceleration;
  double margin = 0.05;      // rad kept from every joint limit
  // run: the run's own timing (dt per step), slowed uniformly where a joint's limits need it,
  // so the time the tool spends over each part of the surface — what coverage is made of — is
  // the run's; fastest: every sample as soon as the limits allow (the dwell then follows the
  // joints, not the run). Approach and retreat are always as fast as the limits allow.
  enum class Timing { run, fastest } timing = Timing::run;
};

struct Plan {
  Eigen::VectorXd t;        // s, from 0
  Eigen::MatrixXd q, dq;    // K × n
  Eigen::MatrixXd tool;     // K × 7: position (m) and quaternion (x, y, z, w) of the tool in the base frame
  Eigen::MatrixXd target;   // K × 6: the path's point and inward axis
  std::vector<std::uint8_t> segment;  // K: 0 approach, 1 contact, 2 transit, 3 retreat
  double worst_position = 0, worst_angle = 0;  // of the IK against the path (m, rad)
  double slowdown = 1;  // Timing::run: the uniform factor on the run's dt the limits needed
};

// The plan for `lines` (in the base frame); fails (Exit::data) naming the step where no
// configuration within the limits is found, or where the branch would change.
Plan plan_path(const Chain& c, const CoverLines& lines, const PlanOptions& o, const ReachOptions& ro);

}  // namespace tec::robot
