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
  std::vector<std::string> joint_names;  // the columns of q and dq
  std::string frame;        // the base link: the frame of tool and target
  Eigen::VectorXd t;        // s, from 0
  Eigen::MatrixXd q, dq;    // K × n
  Eigen::MatrixXd tool;     // K × 7: position (m) and quaternion (x, y, z, w) of the tool in the base frame
  Eigen::MatrixXd target;   // K × 6: the path's point and inward axis
  // K: 0 approach, 1 contact, 2 transit, 3 retreat; empty in a plan read from a ROS file,
  // which holds only the trajectory and the tool's path (see segments_from_surface)
  std::vector<std::uint8_t> segment;
  double worst_position = 0, worst_angle = 0;  // of the IK against the path (m, rad)
  double least_manipulability = 0;  // along the path, a share of the arm's best
  int branches_tried = 0, branches_complete = 0;  // first configurations tried, and those whose branch followed the path
  double slowdown = 1;  // Timing::run: the uniform factor on the run's dt the limits needed
};

// The plan for `lines` (in the base frame): of up to 8 first configurations (the middle of the
// ranges, then seeded restarts), the branch that follows the whole path with the most
// manipulability at its least, every sample within the limits less the margin, above ro's
// manipulability share and, with `obstacles` (the object's points in the base frame; ro.cloud,
// ro.table, ro.clearance, ro.contact_zone as tec-track reach takes them), its links clear of
// the object and the table. Fails (Exit::data) naming the sample where the farthest branch
// stopped, and why.
Plan plan_path(const Chain& c, const CoverLines& lines, const PlanOptions& o, const ReachOptions& ro, const Points* obstacles = nullptr);

// HDF5 /plan: t, q, dq, tool_pose, target, segment, and the joint names and frame as
// attributes (man/tec-formats.5). read_plan checks shapes, finite values and increasing t;
// target and segment may be absent (a plan from a ROS file): target is then the tool's
// position and axis.
void write_plan(h5::File& f, const Plan& p);
Plan read_plan(const h5::File& f);

// Segments for a plan that has none: contact from the first sample whose tool point lies within
// `near` (m) of the cloud's surface (the plane of its 8 nearest points, within 3 mean spacings of
// the nearest) to the last, approach before and retreat after, a transit between where the
// tool point is off the surface.
std::vector<std::uint8_t> segments_from_surface(const Plan& p, const Points& cloud, double near);

// The plan's contact and transit samples as the lines tec-track simulate follows, in the base
// frame, at the plan's own times (CoverLines::time).
CoverLines plan_lines(const Plan& p);

}  // namespace tec::robot
