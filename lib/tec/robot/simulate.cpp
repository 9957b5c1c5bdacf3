#include "tec/robot/simulate.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "tec/cga/cga.hpp"
#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/coverage/tangent_sphere.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::robot {
namespace {

KDL::Frame kdl_frame(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

// The chain as KDL sees it: a fixed segment per joint origin, then the joint with its body.
KDL::Chain to_kdl(const Chain& c) {
  KDL::Chain k;
  for (const Joint& j : c.joints) {
    k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), kdl_frame(j.origin)));
    const KDL::Vector axis(j.axis.x(), j.axis.y(), j.axis.z());
    const KDL::Joint joint(j.name, KDL::Vector::Zero(), axis, j.prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
    const Eigen::Matrix3d& I = j.inertia;
    k.addSegment(KDL::Segment(joint, KDL::Frame::Identity(),
                              KDL::RigidBodyInertia(j.mass, KDL::Vector(j.com.x(), j.com.y(), j.com.z()),
                                                    KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)))));
  }
  return k;
}

// The local surface under the sponge, from the same CGA fit as the coverage loop. One fit
// per cloud point would make the surface jump (and the contact force spike) each time the
// nearest point changes; the surface is instead a blend of the fits around the k nearest
// points, weighted (1 − d_i/d_{k+1})²: a point's weight is zero when it enters or leaves the
// k nearest, so the surface and its normal are continuous in x.
struct Surface {
  static constexpr int k = 4;
  const Points& P;
  KdTree tree;
  double reach;
  std::vector<std::pair<std::uint32_t, double>> near;
  std::unordered_map<std::uint32_t, coverage::TangentFit> fits;  // by cloud point, computed once
  Surface(const Points& p, double r) : P(p), tree(p), reach(r) {}
  const coverage::TangentFit& fit_at(std::uint32_t i) {
    auto it = fits.find(i);
    if (it != fits.end()) return it->second;
    const Eigen::Vector3d q = P.row(i).transpose();
    tree.radius(q, reach, near);
    std::vector<std::uint32_t> idx;
    if (near.size() < 10) {
      std::vector<double> d2;
      tree.knn(q, 10, idx, d2);
    } else {
      for (const auto& e : near) idx.push_back(e.first);
    }
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::uint32_t j : idx) centroid += P.row(j).transpose();
    centroid /= double(idx.size());
    return fits.emplace(i, coverage::fit_tangent(P, idx, centroid, reach)).first->second;
  }
  // Nearest surface point to x and the normal there, oriented toward x. False when x is
  // farther than `far` from the cloud.
  bool locate(const Eigen::Vector3d& x, double far, Eigen::Vector3d& s, Eigen::Vector3d& n) {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
    tree.knn(x, k + 1, idx, d2);
    if (std::sqrt(d2[0]) > far) return false;
    // The k nearest are blended; the (k+1)-th sets the scale. All at one distance (or a
    // single point): equal weights.
    const std::size_t m = std::max<std::size_t>(idx.size() - 1, 1);
    const double d_out = idx.size() > 1 ? std::sqrt(d2.back()) : 0.0;
    std::vector<double> w(m, 1.0);
    if (d_out > 0)
      for (std::size_t j = 0; j < m; ++j) w[j] = std::pow(1 - std::sqrt(d2[j]) / d_out, 2);
    if (std::none_of(w.begin(), w.end(), [](double wj) { return wj > 0; })) w.assign(1, 1.0);  // k tied with the next: the nearest
    Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    double total = 0;
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (!(w[j] > 0)) continue;
      const coverage::Projected pr = coverage::project_onto(fit_at(idx[j]), x);
      const Eigen::Vector3d nj = pr.normal.dot(x - pr.point) < 0 ? Eigen::Vector3d(-pr.normal) : pr.normal;
      point += w[j] * pr.point, normal += w[j] * nj, total += w[j];
    }
    s = point / total;
    n = normal.normalized();
    return true;
  }
};

}  // namespace

Eigen::VectorXd inverse_kinematics(const Chain& c, const Eigen::Isometry3d& goal, Eigen::VectorXd q, double* residual) {
  double err = 0;
  for (int it = 0; it < 500; ++it) {
    const Eigen::Isometry3d T = tool_pose(c, q);
    const Eigen::AngleAxisd rot(goal.linear() * T.linear().transpose());
    Vector6 e;
    e << rot.angle() * rot.axis(), goal.translation() - T.translation();
    err = e.norm();
    if (err < 1e-10) break;
    const Jacobian J = jacobian_base(c, q);
    const double lambda = 0.05;
    const Eigen::MatrixXd A = J * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(6, 6);
    Eigen::VectorXd step = J.transpose() * A.ldlt().solve(e);
    if (step.norm() > 0.2) step *= 0.2 / step.norm();
    q += step;
    for (int i = 0; i < c.dof(); ++i)
      q[i] = std::clamp(q[i], c.joints[std::size_t(i)].lower + 1e-3, c.joints[std::size_t(i)].upper - 1e-3);
  }
  if (residual) *residual = err;
  return q;
}


namespace {

// The smallest distance of a joint from its limits, relative to its range.
double limit_margin(const Chain& c, const Eigen::VectorXd& q) {
  double m = INFINITY;
  for (int i = 0; i < c.dof(); ++i) {
    const Joint& j = c.joints[std::size_t(i)];
    if (j.upper > j.lower) m = std::min(m, std::min(q[i] - j.lower, j.upper - q[i]) / (j.upper - j.lower));
  }
  return m;
}

struct StartChoice {
  Eigen::VectorXd q;
  double residual = INFINITY, margin = -INFINITY;
  bool reachable = false;
};

StartChoice choose_start(const Chain& chain, const CoverLines& lines, long steps, double sponge_radius, double height,
                         const Eigen::VectorXd& home) {
  const int N = chain.dof();
  std::vector<Eigen::VectorXd> seeds;
  if (home.size() == N) {
    seeds.push_back(home);
  } else {
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(N);
    if (N == 7) q0 << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;  // Franka's ready pose
    seeds.push_back(q0);
    if (N == 7)
      for (double w : {-1.5, 1.5}) {  // its wrist turned either way
        Eigen::VectorXd s = q0;
        s[4] += w;
        seeds.push_back(s);
      }
  }
  const Eigen::Vector3d p0 = lines.point.row(0).transpose(), n0 = lines.normal.row(0).normalized().transpose();
  const Eigen::Vector3d z = -n0, x0 = z.unitOrthogonal(), y0 = z.cross(x0);
  // Every agent step for short paths, about 200 samples of a long one.
  const long stride = std::max<long>(1, steps / 200);
  StartChoice best;
  for (const Eigen::VectorXd& seed : seeds) {
    for (int k = 0; k < 12; ++k) {
      const double spin = k * M_PI / 6;
      const Eigen::Vector3d x = std::cos(spin) * x0 + std::sin(spin) * y0;
      Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
      goal.linear().col(0) = x, goal.linear().col(1) = z.cross(x), goal.linear().col(2) = z;
      goal.translation() = p0 + n0 * (sponge_radius + height);
      StartChoice c;
      c.q = inverse_kinematics(chain, goal, seed, &c.residual);
      c.reachable = c.residual <= 1e-6;
      if (!c.reachable) {
        if (!best.reachable) best.residual = std::min(best.residual, c.residual);
        continue;
      }
      c.margin = limit_margin(chain, c.q);
      // Along the path: the tool's frame turned by the smallest rotation onto each normal.
      Eigen::VectorXd q = c.q;
      Eigen::Matrix3d R = goal.linear();
      for (long t = stride; t < steps && c.margin > best.margin; t += stride) {
        const Eigen::Vector3d zt = -lines.normal.row(t).normalized().transpose();
        R = Eigen::Quaterniond::FromTwoVectors(R.col(2), zt).toRotationMatrix() * R;
        Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
        g.linear() = R;
        g.translation() = lines.point.row(t).transpose() - zt * sponge_radius;
        double residual = 0;
        q = inverse_kinematics(chain, g, q, &residual);
        c.margin = std::min(c.margin, residual <= 1e-4 ? limit_margin(chain, q) : -1.0);
      }
      if (c.margin > best.margin) best = c;
    }
  }
  return best;
}

}  // namespace

SimResult simulate(const Chain& chain, const Gains& gains, double tau_rate, const Points& cloud, const CoverLines& raw_lines,
                   const Sponge& sponge, const SensorModel& sensor, const SimOptions& o, double agent_radius) {
  const int N = chain.dof();
  CoverLines lines = raw_lines;
  const long steps = o.steps > 0 ? std::min<long>(o.steps, long(lines.point.rows())) : long(lines.point.rows());
  if (steps < 2) fail(Exit::data, "", "the coverage run has fewer than 2 steps to follow");
  for (const Joint& j : chain.joints)
    if (!(j.mass > 0)) fail(Exit::data, "", "joint " + j.name + " moves no mass: the URDF needs inertial parameters");
  KDL::Chain kc = to_kdl(chain);
  KDL::ChainDynParam dyn(kc, KDL::Vector::Zero());  // gravity: compensated by the robot
  const auto dof = static_cast<unsigned>(N);
  KDL::JntArray kq(dof), kdq(dof), kcor(dof);
  KDL::JntSpaceInertiaMatrix kM(dof);
  Surface surface(cloud, o.surface_radius > 0 ? o.surface_radius : 2 * agent_radius);
  if (o.refit_line_normals) {
    for (Eigen::Index k = 0; k < steps; ++k) {  // the steps followed
      // Seen from just above the agent, so that the fit's normal keeps the run's side.
      const Eigen::Vector3d above = (lines.point.row(k) + surface.reach * lines.normal.row(k).normalized()).transpose();
      Eigen::Vector3d foot, normal;
      if (surface.locate(above, INFINITY, foot, normal)) lines.normal.row(k) = normal.transpose();
    }
  }
  // Start: above the first agent position, tool axis into the surface. The line leaves the
  // tool's spin about its axis free, and a 7-joint arm has several postures for one pose: of
  // the spins every 30° from a few seeds, take the posture from which inverse kinematics can
  // follow the whole path (the tool's frame carried along the normals without spin) farthest
  // from a joint limit. A posture chosen at the start alone put the Panda's wrist where the
  // cup's path drove joint 6 past its limit.
  const Eigen::Vector3d p0 = lines.point.row(0).transpose(), n0 = lines.normal.row(0).normalized().transpose();
  const StartChoice start = choose_start(chain, lines, steps, sponge.radius, o.approach_height, o.home);
  if (!start.reachable)
    fail(Exit::data, "", "the start above the surface is out of the arm's reach (inverse kinematics residual " + std::to_string(start.residual) + ")");
  Eigen::VectorXd q = start.q;
  const double ik_residual = start.residual;
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(N);
  Eigen::VectorXd armature = o.armature;
  if (armature.size() != N) {
    armature.resize(N);
    for (int i = 0; i < N; ++i) armature[i] = i < 4 ? 0.3 : 0.1;
  }
  ContactController controller(chain, gains, chain.effort_limits(), tau_rate);
  Rng rng(sensor.seed);
  SimResult r;
  std::vector<double> t_log;
  std::vector<Eigen::VectorXd> q_log, dq_log, tau_log;
  std::vector<Vector6> w_log;
  std::vector<Eigen::Vector3d> lp, ln, cp, cf, cn;
  std::vector<double> axis_deg;
  Vector6 held = Vector6::Zero();
  double next_sample = 0;
  enum Phase { approach, settle, follow } phase = approach;
  double t = 0, t_contact = -1, t_follow = -1;
  long samples_eval = 0, force_ok = 0, angle_ok = 0, near_ok = 0, lost = 0, over_limit = 0, saturated = 0;
  double worst_force = 0, worst_angle = 0, worst_distance = 0;
  const double fd = gains.force;
  for (long step = 0;; ++step, t += o.dt) {
    // The target line: the first agent position until following, then the agent in time.
    TargetLine line{p0, n0};
    Eigen::Vector3d agent = p0;
    if (phase == follow) {
      const double u = (t - t_follow) / lines.dt;
      const auto k = long(std::floor(u));
      if (k >= steps - 1) break;
      const double a = u - double(k);
      agent = (1 - a) * lines.point.row(k).transpose() + a * lines.point.row(k + 1).transpose();
      line.point = agent;
      line.normal = ((1 - a) * lines.normal.row(k) + a * lines.normal.row(k + 1)).normalized().transpose();
    }
    const Kinematics kin = kinematics(chain, q);
    const Eigen::Isometry3d& flange = kin.flange;
    const Eigen::Isometry3d& tool = kin.tool;
    const Eigen::Vector3d c = tool.translation();
    const Jacobian& J = kin.base;
    const Vector6 twist = J * dq;
    // Contact of the sponge sphere with the local surface.
    Eigen::Vector3d s = c, n = Eigen::Vector3d::UnitZ(), F = Eigen::Vector3d::Zero(), contact = Eigen::Vector3d::Zero();
    bool touching = false;
    Eigen::Matrix3d contact_damping = Eigen::Matrix3d::Zero();  // ∂F/∂v, taken implicitly below
    if (surface.locate(c, 2 * sponge.radius, s, n)) {
      const double depth = sponge.radius - (c - s).dot(n);
      if (depth > 0) {
        contact = s;
        const Eigen::Vector3d v = twist.tail<3>() + twist.head<3>().cross(contact - c);
        const double fn = std::max(0.0, sponge.stiffness * depth - sponge.damping * v.dot(n));
        const Eigen::Vector3d vt = v - v.dot(n) * n;
        const double slip = std::sqrt(vt.squaredNorm() + sponge.slip_velocity * sponge.slip_velocity);
        F = fn * n - sponge.friction * fn * vt / slip;
        touching = fn > 0;
        // Regularized friction acts like a stiff viscous damper at low speed (μ f_n / v_s):
        // explicit, it would chatter at 1 kHz.
        if (touching)
          contact_damping = sponge.damping * n * n.transpose() +
                            sponge.friction * fn / slip * (Eigen::Matrix3d::Identity() - n * n.transpose());
      }
    }
    // The wrench the surface puts on the tool, about the tool point, base axes.
    Vector6 w_tool;
    w_tool << (contact - c).cross(F) * double(touching), F;
    // The sensor: what the tool exerts (the opposite), in the flange frame, noisy, sampled.
    if (t + 1e-12 >= next_sample) {
      Vector6 about_origin;
      about_origin << w_tool.head<3>() + c.cross(F), F;
      held = -wrench_to(flange, about_origin) + sensor.bias;
      for (int i = 0; i < 3; ++i) held[i] += sensor.torque_noise * rng.normal();
      for (int i = 3; i < 6; ++i) held[i] += sensor.force_noise * rng.normal();
      next_sample += 1.0 / sensor.rate;
    }
    const ControlOutput out = controller.step(t, kin, q, dq, held, line);
    t_log.push_back(t);
    q_log.push_back(q);
    dq_log.push_back(dq);
    w_log.push_back(held);
    tau_log.push_back(out.tau);
    lp.push_back(line.point);
    ln.push_back(line.normal);
    cp.push_back(touching ? contact : Eigen::Vector3d::Zero());
    cf.push_back(F);
    r.in_contact.push_back(touching);
    const double ang = touching ? std::acos(std::clamp(tool.linear().col(2).dot(-n), -1.0, 1.0)) : M_PI;
    cn.push_back(touching ? n : Eigen::Vector3d::Zero());
    axis_deg.push_back(touching ? ang * 180 / M_PI : NAN);
    // Phases and the acceptance figures.
    if (phase == approach && touching) phase = settle, t_contact = t;
    if (phase == approach && t > o.time_limit_approach) fail(Exit::data, "", "no contact after " + std::to_string(o.time_limit_approach) + " s of approach");
    if (phase == settle && t - t_contact >= o.settle) phase = follow, t_follow = t;
    if (phase == follow) {
      ++samples_eval;
      if (!touching) ++lost;
      const double fnorm = touching ? F.dot(n) : 0;
      const double ferr = std::abs(fnorm - fd) / fd;
      worst_force = std::max(worst_force, ferr);
      if (ferr <= 0.15) ++force_ok;
      worst_angle = std::max(worst_angle, ang);
      if (ang <= 3 * M_PI / 180) ++angle_ok;
      const double dist = touching ? (contact - agent).norm() : INFINITY;
      worst_distance = std::max(worst_distance, dist);
      if (dist <= agent_radius) ++near_ok;
    }
    bool beyond = false, clipped = false;
    for (int i = 0; i < N; ++i) {
      const Joint& j = chain.joints[std::size_t(i)];
      beyond = beyond || q[i] < j.lower || q[i] > j.upper || (j.velocity > 0 && std::abs(dq[i]) > j.velocity);
      clipped = clipped || out.saturated[std::size_t(i)];
    }
    over_limit += beyond;
    saturated += clipped;
    // Dynamics: M q̈ = τ + Jᵀ W_contact − C q̇ (gravity compensated), the controller's damping
    // taken implicitly so that the stiff wrist joints stay stable at 1 kHz.
    for (int i = 0; i < N; ++i) kq(unsigned(i)) = q[i], kdq(unsigned(i)) = dq[i];
    dyn.JntToMass(kq, kM);
    dyn.JntToCoriolis(kq, kdq, kcor);
    const Jacobian& Jt = kin.tool_frame;
    Eigen::MatrixXd A = kM.data + o.dt * Jt.transpose() * gains.D.asDiagonal() * Jt;
    A.diagonal().array() += o.dt * o.joint_friction;
    A.diagonal() += armature;
    if (touching) {
      // The contact point's velocity Jacobian: v_p = v + ω × (p − c).
      const Eigen::Vector3d arm = contact - c;
      Eigen::Matrix3d rx;
      rx << 0, -arm.z(), arm.y(), arm.z(), 0, -arm.x(), -arm.y(), arm.x(), 0;
      const Eigen::MatrixXd Jp = J.bottomRows<3>() - rx * J.topRows<3>();
      A += o.dt * Jp.transpose() * contact_damping * Jp;
    }
    const Eigen::VectorXd rhs = out.tau + J.transpose() * w_tool - kcor.data - o.joint_friction * dq;
    const Eigen::VectorXd ddq = A.ldlt().solve(rhs);
    dq += o.dt * ddq;
    q += o.dt * dq;
  }
  const auto T = Eigen::Index(t_log.size());
  Log& L = r.log;
  L.name = "simulation";
  L.t = Eigen::Map<const Eigen::VectorXd>(t_log.data(), T);
  L.q.resize(T, N);
  L.dq.resize(T, N);
  L.tau_applied.resize(T, N);
  L.wrench.resize(T, 6);
  L.line_point.resize(T, 3);
  L.line_normal.resize(T, 3);
  r.contact_point.resize(T, 3);
  r.contact_force.resize(T, 3);
  r.contact_normal.resize(T, 3);
  r.axis_angle_deg = Eigen::Map<const Eigen::VectorXd>(axis_deg.data(), T);
  for (Eigen::Index s = 0; s < T; ++s) {
    L.q.row(s) = q_log[std::size_t(s)].transpose();
    L.dq.row(s) = dq_log[std::size_t(s)].transpose();
    L.tau_applied.row(s) = tau_log[std::size_t(s)].transpose();
    L.wrench.row(s) = w_log[std::size_t(s)].transpose();
    L.line_point.row(s) = lp[std::size_t(s)].transpose();
    L.line_normal.row(s) = ln[std::size_t(s)].transpose();
    r.contact_point.row(s) = cp[std::size_t(s)].transpose();
    r.contact_force.row(s) = cf[std::size_t(s)].transpose();
    r.contact_normal.row(s) = cn[std::size_t(s)].transpose();
  }
  const auto share = [&](long k) { return samples_eval > 0 ? double(k) / double(samples_eval) : 0.0; };
  r.summary = {{"samples", T},
               {"duration_s", t},
               {"contact_at_s", t_contact},
               {"following_from_s", t_follow},
               {"evaluated_samples", samples_eval},
               {"force_within_15_percent", share(force_ok)},
               {"axis_within_3_degrees", share(angle_ok)},
               {"contact_within_agent_radius", share(near_ok)},
               {"loss_of_contact_samples", lost},
               {"samples_beyond_joint_limits", over_limit},
               {"samples_torque_clipped", saturated},
               {"worst_force_error_relative", worst_force},
               {"worst_axis_angle_deg", worst_angle * 180 / M_PI},
               {"worst_contact_distance_m", worst_distance},
               {"ik_residual", ik_residual}};
  r.summary["accepted"] = share(force_ok) >= 0.95 && share(angle_ok) >= 0.95 && share(near_ok) >= 0.95 && lost == 0 && over_limit == 0 && saturated == 0;
  return r;
}

void write_simulation(h5::File& f, const SimResult& r) {
  const Log& L = r.log;
  write_log(f, L);
  f.write_matrix("/track/line_point", L.line_point);
  f.write_matrix("/track/line_normal", L.line_normal);
  f.write_matrix("/track/contact_point", r.contact_point);
  f.write_matrix("/track/contact_force", r.contact_force);
  f.write_matrix("/track/contact_normal", r.contact_normal);
  f.write_vector("/track/axis_angle", r.axis_angle_deg);
  f.set_attr("/track/axis_angle", "units", std::string("degree"));
  f.write_u8("/track/in_contact", r.in_contact.data(), std::uint64_t(r.in_contact.size()), 0);
  f.set_attr("/track", "wrench_frame", std::string("sensor (flange): (torque, force) the tool exerts"));
  f.set_attr("/track", "source", std::string("tec-track simulate"));
}

}  // namespace tec::robot
