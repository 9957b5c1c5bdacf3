#pragma once
// The paper's contact controller (Section IV-D, eq. 43–56): a task-space impedance that keeps
// the tool's z axis on the line L⊥ normal to the surface through the agent, and a wrench PID
// that presses with the desired force along it.
//
//   L_ee = M(q) (e₀∧e₃∧e∞) M̃(q)                 the tool's z axis
//   M_L  = motor from L_ee to L⊥ (line_motor)    ξ_L = log M_L, brought into the tool frame
//   W_L  = K ⊙ ξ_L                               the twist made a wrench (the conjugate-pseudoscalar duality)
//   W_V  = D ⊙ (J_tool q̇)                        damping of the tool's twist
//   W_C  = K_p W_e + K_i ∫W_e + K_d Ẇ_e,  W_e = W_d − W′_m (measured wrench in the tool frame)
//   τ    = J_toolᵀ (W_L − W_V + W_C)
// The paper writes τ = −𝒥ᵀ·𝒲 with its multivector Jacobian; with 6-vectors (ω, v) and
// (τ, f) paired by the dot product, the sign is the ordinary one above.
#include <vector>

#include "tec/robot/robot.hpp"

namespace tec::robot {

struct Gains {
  Vector6 K = (Vector6() << 30, 30, 30, 750, 750, 300).finished();  // (rotation, translation)
  Vector6 D = (Vector6() << 10, 10, 10, 150, 150, 50).finished();
  double kp = 0.5, ki = 5, kd = 0.5;
  // Which wrench components the PID controls (its gain matrices are these times kp, ki, kd):
  // the force along the tool axis only. Controlling the tangential force too would fight the
  // impedance on every move: sliding friction is a tangential wrench the PID would try to null.
  Vector6 pid_axes = (Vector6() << 0, 0, 0, 0, 0, 1).finished();
  double force = 5;            // f_d (N) along the tool's z axis, pressing into the surface
  double integral_limit = 20;  // anti-windup: |∫W_e| per component at most this (N·s, N·m·s)
  double derivative_filter = 0.1;  // s: low-pass time constant of the PID's derivative (0.01 still chattered at 3 kN/m)
  // Before the first contact (the measured force along the tool axis never above
  // contact_force), the PID waits, so the integral does not wind up in free air: the tool
  // tracks a set-point moving down the line at approach_speed instead, with the line's
  // K_z and D_z (a constant push D_z × speed alone crawled where joint friction and the
  // posture term resist it), the set-point's lead force capped at f_d.
  double approach_speed = 0.01;  // m/s (0: the PID from the start)
  // The line and the force constrain five directions; the tool's spin about its axis and a
  // 7-joint arm's elbow are free and drift (to a joint limit) without a posture term:
  // τ_null = (I − J₅⁺J₅)ᵀ (k (q₀ − q) − d q̇), q₀ the first sample's posture.
  double nullspace_stiffness = 5, nullspace_damping = 1;  // N·m/rad, N·m·s/rad
  double contact_force = 0.2;    // N: below the approach push D_z × approach_speed (0.5 N by default)
  // A transit's lift-off: the push along the axis the PID last commanded fades linearly over
  // this time (s) instead of vanishing in one sample (a step the torque rate limit would cut).
  double release_time = 0.5;
};

// The wrench PID (eq. 49–50) with anti-windup: the integral clamped per component.
class WrenchPid {
 public:
  // derivative_filter: time constant (s) of a first-order low-pass on the error's derivative
  // (0: none) — a raw derivative of a stiff contact's force destabilizes the loop at 1 kHz.
  WrenchPid(double kp, double ki, double kd, double integral_limit, double derivative_filter = 0)
      : kp_(kp), ki_(ki), kd_(kd), limit_(integral_limit), filter_(derivative_filter) {}
  // The control wrench for error e at time step dt (dt = 0 on the first call: no integral, no derivative).
  Vector6 update(const Vector6& e, double dt);
  void reset();

 private:
  double kp_, ki_, kd_, limit_, filter_;
  bool first_ = true;
  Vector6 integral_ = Vector6::Zero(), e_prev_ = Vector6::Zero(), de_ = Vector6::Zero();
};

struct TargetLine {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // out of the surface: the tool presses along −normal
  // In a transit between two parts of the surface (tec-cover's /cover/transit): nothing to
  // press on. The tool point is held at `point` along the line (K_z, D_z) instead of the force,
  // and the next contact starts as the first did (the approach set-point, then the PID afresh).
  bool free = false;
};

struct ControlOutput {
  Eigen::VectorXd tau;  // after the limits
  Vector6 w_line, w_damping, w_force;
  double angle_error = 0, distance_error = 0;  // between the tool's axis and the target line (rad, m)
  double force_error = 0;                      // f_d − measured force along the tool's z (N)
  std::vector<std::uint8_t> saturated;         // per joint: 1 torque limit, 2 rate limit
};

class ContactController {
 public:
  ContactController(Chain chain, Gains gains, Eigen::VectorXd tau_max, double tau_rate);
  // One control step at time t: joint state, the measured wrench (τ, f) the tool exerts, in the
  // sensor frame (the flange), and the target line.
  ControlOutput step(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Vector6& wrench_sensor,
                     const TargetLine& target);
  // The same with the arm's kinematics at q already computed.
  ControlOutput step(double t, const Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                     const Vector6& wrench_sensor, const TargetLine& target);
  void reset();
  // The posture the null-space term holds (a 7-joint arm's elbow): the first sample's unless
  // set, as tec-track simulate --plan sets it to the plan's configuration at each sample.
  void set_posture(const Eigen::VectorXd& q) { posture_ = q, posture_set_ = true; }
  const Chain& chain() const { return chain_; }

 private:
  Vector6 force_wrench(double t, double dt, const Eigen::Isometry3d& tool, const Vector6& measured, const Vector6& e,
                       const TargetLine& target);
  Chain chain_;
  Gains g_;
  Eigen::VectorXd tau_max_;
  double tau_rate_;
  WrenchPid pid_;
  bool first_ = true, touched_ = false, was_free_ = false;
  double free_since_ = 0, release_from_ = 0, last_push_ = 0;  // the lift-off's fade of the last push
  double approach_from_ = 0, approach_t0_ = 0;  // the set-point's start along the line, and when
  Eigen::VectorXd posture_;
  bool posture_set_ = false;
  double t_prev_ = 0;
  Eigen::VectorXd tau_prev_;
};

}  // namespace tec::robot
