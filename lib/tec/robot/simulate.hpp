#pragma once
// The arm pressing a sponge on the captured surface while following the coverage agent:
// rigid-body dynamics of the chain (Orocos KDL's ChainDynParam, gravity compensated as a
// Franka does itself), a compliant contact with the point cloud's local surface, a wrist
// force/torque sensor, and the contact controller in the loop at 1 kHz.
#include <string>

#include <nlohmann/json.hpp>

#include "tec/io/cloud.hpp"
#include "tec/robot/plan.hpp"
#include "tec/robot/replay.hpp"

namespace tec::robot {

struct Sponge {
  double radius = 0.02;     // m: a sphere at the tool point
  double stiffness = 3000;  // N/m along the surface normal
  double damping = 30;      // N·s/m
  double friction = 0.3;    // Coulomb coefficient, regularized
  double slip_velocity = 0.002;  // m/s: below it friction grows linearly with the sliding speed
};

struct SensorModel {
  double rate = 1000;  // Hz; between samples the last reading is held
  double force_noise = 0, torque_noise = 0;  // standard deviations (N, N·m)
  Vector6 bias = Vector6::Zero();
  std::uint64_t seed = 1;
};

struct SimOptions {
  double dt = 0.001;           // s: dynamics and control
  double approach_height = 0.03;  // m above the surface at the start
  double settle = 1.0;         // s in contact before the agent starts moving
  double time_limit_approach = 10;  // s: no contact by then is an error
  long steps = 0;              // coverage steps to follow (0: all)
  int agent = 0;
  Eigen::VectorXd home;        // IK seed (default: Franka's ready pose for 7 joints, else zeros)
  double joint_friction = 1.0; // N·m·s/rad: the arm's own viscous joint friction (damps its self-motion)
  // Reflected rotor inertia of the drives (kg·m²), added to the mass matrix's diagonal: geared
  // motors make a real arm's joints far heavier than its links; empty: 0.3 for the first four
  // joints, 0.1 for the rest (an approximation of the Panda's drives).
  Eigen::VectorXd armature;
  // The surface the sponge touches is the local fit around the contact over this radius
  // (m; 0: twice the agent's radius). A captured cloud's fit over the agent's own radius is
  // noisy (its normal turns ~10° between neighbouring steps on the cup); a sponge presses a
  // patch, and twice the radius halved the axis errors on the cup and plate.
  double surface_radius = 0;
  // Where the target line's direction comes from: the same fit of the surface at the agent's
  // position (true: the controller and the contact see one surface), or the normals the
  // coverage run recorded (false: the fit over the agent's radius, as the agent moved).
  bool refit_line_normals = true;
  // A joint trajectory to follow (tec-track plan, or one read from a ROS file by tec-bag plan):
  // the arm starts in its first configuration, the work's lines are its contact and transit
  // samples at its own times (plan_lines), and the controller's posture term holds the plan's
  // configuration of each moment, so the arm keeps the plan's branch. The plan's tool point is
  // where the sponge touches the surface: the arm's tool offset, the sponge's centre is its
  // radius behind it along the tool axis. Null: the coverage run.
  const Plan* plan = nullptr;
};

struct SimResult {
  Log log;                  // what replay reads: t, q, dq, wrench (sensor), tau applied, target lines
  Eigen::MatrixXd contact_point, contact_force;  // T × 3, true (base frame), zero when not in contact
  std::vector<std::uint8_t> in_contact;
  Eigen::MatrixXd contact_normal;  // T × 3, the surface's normal at the contact (zero when not in contact)
  Eigen::VectorXd axis_angle_deg;  // the tool axis against that normal (NaN when not in contact)
  nlohmann::json summary;   // acceptance figures
};

// The arm that presses: its chain (with inertial parameters), the controller's gains and
// torque rate limit.
struct SimArm {
  const Chain& chain;
  Gains gains;
  double torque_rate = 1000;  // N·m/s
};

// What it presses on: the object's cloud and the coverage run's lines (both in the arm's base
// frame), the run's agent radius, the sponge and the wrist sensor.
struct SimWork {
  const Points* cloud = nullptr;
  const CoverLines* lines = nullptr;
  double agent_radius = 0.01;
  Sponge sponge;
  SensorModel sensor;
};

SimResult simulate(const SimArm& arm, const SimWork& work, const SimOptions& o);

void write_simulation(h5::File& f, const SimResult& r);

// The target lines' directions from the surface the sponge touches, as simulate follows them
// (SimOptions::refit_line_normals): the blended local fit over `reach` at each agent position,
// seen from just above it. Replay uses it to follow a run as simulate did.
void fit_line_normals(CoverLines& lines, const Points& cloud, double reach);

// Damped least squares on the tool Jacobian, within joint limits: q with tool pose ≈ goal.
Eigen::VectorXd inverse_kinematics(const Chain& c, const Eigen::Isometry3d& goal, Eigen::VectorXd q, double* residual = nullptr);

}  // namespace tec::robot
