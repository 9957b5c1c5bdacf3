#include "tec/robot/controller.hpp"

#include <cmath>

#include "tec/cga/cga.hpp"
#include "tec/core/error.hpp"

namespace tec::robot {

Vector6 WrenchPid::update(const Vector6& e, double dt) {
  const bool first = first_ || dt <= 0;
  if (!first) {
    integral_ += e * dt;
    integral_ = integral_.cwiseMax(-limit_).cwiseMin(limit_);
  }
  if (first) {
    de_.setZero();
  } else {
    const Vector6 raw = (e - e_prev_) / dt;
    const double a = filter_ > 0 ? dt / (filter_ + dt) : 1.0;
    de_ += a * (raw - de_);
  }
  e_prev_ = e;
  first_ = false;
  return kp_ * e + ki_ * integral_ + kd_ * de_;
}

void WrenchPid::reset() {
  first_ = true;
  integral_.setZero();
  e_prev_.setZero();
  de_.setZero();
}

ContactController::ContactController(Chain chain, Gains gains, Eigen::VectorXd tau_max, double tau_rate)
    : chain_(std::move(chain)), g_(gains), tau_max_(std::move(tau_max)), tau_rate_(tau_rate),
      pid_(gains.kp, gains.ki, gains.kd, gains.integral_limit, gains.derivative_filter) {
  if (tau_max_.size() != chain_.dof()) fail(Exit::usage, "", "torque limits for a different number of joints");
  reset();
}

void ContactController::reset() {
  first_ = true;
  touched_ = false;
  was_free_ = false;
  pid_.reset();
  tau_prev_ = Eigen::VectorXd::Zero(chain_.dof());
}

ControlOutput ContactController::step(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                      const Vector6& wrench_sensor, const TargetLine& target) {
  return step(t, kinematics(chain_, q), q, dq, wrench_sensor, target);
}

// The force term: the wrench PID once in contact; before the first contact (and after a
// transit) the approach set-point; in a transit the hold on the line's point.
Vector6 ContactController::force_wrench(double t, double dt, const Eigen::Isometry3d& tool, const Vector6& measured,
                                        const Vector6& e, const TargetLine& target) {
  Vector6 w = Vector6::Zero();
  if (!touched_ && measured[5] > g_.contact_force) touched_ = true;
  if (target.free) {
    // A transit: the tool point held on the line's point by the line's own K_z, the last push
    // fading over release_time.
    const Eigen::Vector3d into = -target.normal.normalized();
    if (!was_free_) free_since_ = t, release_from_ = last_push_;
    const double fade = g_.release_time > 0 ? std::max(0.0, 1 - (t - free_since_) / g_.release_time) : 0.0;
    w[5] = g_.K[5] * (target.point - tool.translation()).dot(into) + fade * release_from_;
    pid_.reset();
    touched_ = false;
    was_free_ = true;
  } else if (touched_ || g_.approach_speed <= 0) {
    w = pid_.update(e, touched_ ? dt : 0.0);
    was_free_ = false;
  } else {
    const Eigen::Vector3d into = -target.normal.normalized();
    const double along = (tool.translation() - target.point).dot(into);
    if (first_ || was_free_) approach_from_ = along, approach_t0_ = t, was_free_ = false;
    const double lead = approach_from_ + g_.approach_speed * (t - approach_t0_) - along;
    w[5] = g_.D[5] * g_.approach_speed + std::min(g_.K[5] * lead, g_.force);
  }
  return w;
}

ControlOutput ContactController::step(double t, const Kinematics& k, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                      const Vector6& wrench_sensor, const TargetLine& target) {
  const double dt = first_ ? 0.0 : t - t_prev_;
  const Eigen::Isometry3d& tool = k.tool;
  const Jacobian& J = k.tool_frame;
  ControlOutput out;
  // The tool's z axis and the target line, as CGA lines; the motor between them.
  const cga::Multivector ee = cga::line(tool.translation(), tool.linear().col(2));
  const cga::Multivector goal = cga::line(target.point, -target.normal.normalized());
  const Eigen::Vector3d tool_point = tool.translation();
  const cga::Multivector M = cga::line_motor(ee, goal, &tool_point);
  // The motor's screw, as a twist in the base frame, into the tool frame (the current
  // end-effector motor is the reference).
  const Vector6 xi_base = cga::log(M);
  const Vector6 xi = adjoint(tool.inverse()) * xi_base;
  out.w_line = g_.K.cwiseProduct(xi);
  out.w_damping = g_.D.cwiseProduct(J * dq);
  // Force: the measured wrench in the tool frame against f_d along z.
  const Vector6 measured = wrench_to(chain_.tool, wrench_sensor);
  Vector6 desired = Vector6::Zero();
  desired[5] = g_.force;
  const Vector6 e = (desired - measured).cwiseProduct(g_.pid_axes);
  if (!first_ && dt <= 0) fail(Exit::data, "", "time does not advance");
  out.w_force = force_wrench(t, dt, tool, measured, e, target);
  last_push_ = out.w_force[5];
  out.force_error = desired[5] - measured[5];
  // Line error: angle between the axes, distance of the tool point from the target line.
  const Eigen::Vector3d a = tool.linear().col(2), b = -target.normal.normalized();
  out.angle_error = std::atan2(a.cross(b).norm(), a.dot(b));
  out.distance_error = (tool.translation() - target.point).cross(b).norm();
  Eigen::VectorXd tau = J.transpose() * (out.w_line - out.w_damping + out.w_force);
  if (first_ && !posture_set_) posture_ = q;
  if (chain_.dof() > 5 && (g_.nullspace_stiffness > 0 || g_.nullspace_damping > 0)) {
    // The line leaves the tool's spin about its own axis free (and a 7-joint arm its elbow):
    // the posture term acts in the null space of the five constrained directions.
    Eigen::MatrixXd Jc(5, chain_.dof());
    Jc << J.row(0), J.row(1), J.row(3), J.row(4), J.row(5);
    const Eigen::MatrixXd JJt = Jc * Jc.transpose() + 1e-6 * Eigen::MatrixXd::Identity(5, 5);
    const Eigen::MatrixXd pinv = Jc.transpose() * JJt.ldlt().solve(Eigen::MatrixXd::Identity(5, 5));
    const Eigen::MatrixXd null = Eigen::MatrixXd::Identity(chain_.dof(), chain_.dof()) - pinv * Jc;
    tau += null.transpose() * (g_.nullspace_stiffness * (posture_ - q) - g_.nullspace_damping * dq);
  }
  out.saturated.assign(std::size_t(chain_.dof()), 0);
  for (int i = 0; i < chain_.dof(); ++i) {
    if (tau_max_[i] > 0 && std::abs(tau[i]) > tau_max_[i]) {
      tau[i] = std::copysign(tau_max_[i], tau[i]);
      out.saturated[std::size_t(i)] = 1;
    }
    if (!first_ && tau_rate_ > 0 && std::abs(tau[i] - tau_prev_[i]) > tau_rate_ * dt) {
      tau[i] = tau_prev_[i] + std::copysign(tau_rate_ * dt, tau[i] - tau_prev_[i]);
      out.saturated[std::size_t(i)] = 2;
    }
  }
  out.tau = tau;
  tau_prev_ = tau;
  t_prev_ = t;
  first_ = false;
  return out;
}

}  // namespace tec::robot
