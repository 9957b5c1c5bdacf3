#include "tec/robot/simulate.hpp"

#include "tec/core/strings.hpp"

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

// The line's direction from the same fit of the surface as the contact's, seen from just above
// the agent so that the fit's normal keeps the run's side; the first `steps` lines.
void refit(Surface& surface, CoverLines& lines, Eigen::Index steps) {
  for (Eigen::Index k = 0; k < steps; ++k) {
    if (lines.in_transit(k)) continue;  // in the air: the flight's own tool axis
    const Eigen::Vector3d above = (lines.point.row(k) + surface.reach * lines.normal.row(k).normalized()).transpose();
    Eigen::Vector3d foot, normal;
    if (surface.locate(above, INFINITY, foot, normal)) lines.normal.row(k) = normal.transpose();
  }
}

}  // namespace

void fit_line_normals(CoverLines& lines, const Points& cloud, double reach) {
  Surface surface(cloud, reach);
  refit(surface, lines, lines.point.rows());
}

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
double relative_limit_margin(const Chain& c, const Eigen::VectorXd& q) {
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
      c.margin = relative_limit_margin(chain, c.q);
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
        c.margin = std::min(c.margin, residual <= 1e-4 ? relative_limit_margin(chain, q) : -1.0);
      }
      if (c.margin > best.margin) best = c;
    }
  }
  return best;
}

// The sponge against the local surface this sample: where it touches, the force the surface
// puts on it, and that force's derivative in the contact point's velocity (taken implicitly).
struct Contact {
  bool touching = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // on the surface (zero when not touching)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Matrix3d damping = Eigen::Matrix3d::Zero();  // ∂F/∂v
  Vector6 wrench = Vector6::Zero();  // on the tool, about the tool point, base axes
};

// The acceptance figures, counted over the following phase.
struct Acceptance {
  long samples = 0, force_ok = 0, angle_ok = 0, near_ok = 0, lost = 0;
  double worst_force = 0, worst_angle = 0, worst_distance = 0;
};

// What the run records per sample (the log replay reads, and the true contacts).
struct Recording {
  std::vector<double> t, axis_deg;
  std::vector<Eigen::VectorXd> q, dq, tau;
  std::vector<Vector6> wrench;
  std::vector<Eigen::Vector3d> line_point, line_normal, contact_point, contact_force, contact_normal;
  std::vector<std::uint8_t> in_contact, line_free;
};

// Transits (the coverage run's /cover/transit): the arm lifts, flies and lands, and after a
// landing holds the agent where it landed until it is in contact again and has settled, as at
// the start. Counted per landing: how long until contact, the largest force along the normal
// in the settle time after it (against twice the desired), and over the whole run the largest
// torque change per second (against the rate limit).
struct TransitWatch {
  long landings = 0, free_samples = 0;
  double worst_recontact_force = 0, worst_recontact_delay = 0, max_torque_rate = 0;
  bool holding = false;       // landed, the agent held at the landing step
  double hold_u = 0;          // the step it is held at
  double landed_at = 0, contact_at = -1;
};

// The chain whose tool point is the sponge's centre. A plan puts its tool point on the surface
// (where the sponge touches): the centre is the sponge's radius behind it along the tool axis.
Chain sponge_chain(const Chain& arm, const SimOptions& o, double radius) {
  Chain c = arm;
  if (o.plan) c.tool = c.tool * Eigen::Translation3d(0, 0, -radius);
  return c;
}

// The arm pressing on the surface at 1 kHz in three phases: approach (down from above the
// first agent position until contact), settle (pressing there for o.settle s), follow (the
// agent in time until the path ends). Each sample: the target line of the phase, the contact,
// the sensor, the controller, the record, the next phase and the acceptance, the dynamics.
class Simulation {
 public:
  Simulation(const SimArm& arm, const SimWork& work, const SimOptions& o)
      : arm_(arm), chain_(sponge_chain(arm.chain, o, work.sponge.radius)), work_(work), o_(o), N_(chain_.dof()), lines_(*work.lines),
        surface_(*work.cloud, o.surface_radius > 0 ? o.surface_radius : 2 * work.agent_radius), kc_(to_kdl(chain_)),
        dyn_(kc_, KDL::Vector::Zero()),  // gravity: compensated by the robot
        kq_(unsigned(N_)), kdq_(unsigned(N_)), kcor_(unsigned(N_)), kM_(unsigned(N_)),
        controller_(chain_, arm.gains, chain_.effort_limits(), arm.torque_rate), rng_(work.sensor.seed) {
    steps_ = o.steps > 0 ? std::min<long>(o.steps, long(lines_.point.rows())) : long(lines_.point.rows());
    if (steps_ < 2) fail(Exit::data, "", "the coverage run has fewer than 2 steps to follow");
    for (const Joint& j : chain_.joints)
      if (!(j.mass > 0)) fail(Exit::data, "", "joint " + j.name + " moves no mass: the URDF needs inertial parameters");
    if (o.refit_line_normals) refit_line_normals();
    p0_ = lines_.point.row(0).transpose(), n0_ = lines_.normal.row(0).normalized().transpose();
    start();
    armature_ = o.armature;
    if (armature_.size() != N_) {
      armature_.resize(N_);
      for (int i = 0; i < N_; ++i) armature_[i] = i < 4 ? 0.3 : 0.1;
    }
  }

  SimResult run() {
    for (;; t_ += o_.dt) {
      TargetLine line{p0_, n0_};
      Eigen::Vector3d agent = p0_;
      if (phase_ == Phase::follow && !along_path(line, agent)) break;
      if (o_.plan) hold_plan_posture();
      const Kinematics kin = kinematics(chain_, q_);
      const Contact k = touch(kin);
      sense(kin, k);
      const ControlOutput out = controller_.step(t_, kin, q_, dq_, held_, line);
      record(kin, k, line, out);
      next_phase(k.touching);
      watch_transit(line, k, out);
      // Judged while following in contact: not in a transit, nor while settling after a landing.
      if (phase_ == Phase::follow && !line.free && !transit_.holding) judge(kin, k, agent);
      count_limits(out);
      integrate(kin, k, out);
    }
    return finish();
  }

 private:
  enum class Phase { approach, settle, follow };

  void refit_line_normals() { refit(surface_, lines_, steps_); }

  // Start: above the first agent position, tool axis into the surface. The line leaves the
  // tool's spin about its axis free, and a 7-joint arm has several postures for one pose: of
  // the spins every 30° from a few seeds, take the posture from which inverse kinematics can
  // follow the whole path (the tool's frame carried along the normals without spin) farthest
  // from a joint limit. A posture chosen at the start alone put the Panda's wrist where the
  // cup's path drove joint 6 past its limit.
  void start() {
    if (o_.plan) {
      // The plan's own start: above its first contact, on the branch it keeps.
      q_ = o_.plan->q.row(0).transpose();
      if (q_.size() != N_) fail(Exit::data, "", "the plan has " + std::to_string(q_.size()) + " joints, the arm " + std::to_string(N_));
      dq_ = Eigen::VectorXd::Zero(N_);
      for (std::size_t k = 0; k < o_.plan->segment.size() && o_.plan->segment[k] == 0; ++k) plan_first_ = Eigen::Index(k) + 1;
      return;
    }
    const StartChoice s = choose_start(chain_, lines_, steps_, work_.sponge.radius, o_.approach_height, o_.home);
    if (!s.reachable)
      fail(Exit::data, "", "the start above the surface is out of the arm's reach (inverse kinematics residual " + std::to_string(s.residual) + ")");
    q_ = s.q;
    ik_residual_ = s.residual;
    dq_ = Eigen::VectorXd::Zero(N_);
  }

  // follow: the agent in time along the path (false past its end).
  bool along_path(TargetLine& line, Eigen::Vector3d& agent) const {
    const double u = transit_.holding ? transit_.hold_u : lines_.step_at(t_ - t_follow_ - paused_);
    const auto k = long(std::floor(u));
    if (k >= steps_ - 1) return false;
    const double a = u - double(k);
    agent = (1 - a) * lines_.point.row(k).transpose() + a * lines_.point.row(k + 1).transpose();
    line.point = agent;
    line.normal = ((1 - a) * lines_.normal.row(k) + a * lines_.normal.row(k + 1)).normalized().transpose();
    // A transit: the sponge's centre (the tool point) held a sponge radius above the flight
    // path, which starts and ends on the surface: it lifts off and lands without pressing.
    // Held at a landing step (a = 0), the step's own: a transit right after a single contact
    // step would otherwise make the held line free and the hold never end.
    if (lines_.in_transit(k) || ((!transit_.holding || a > 0) && lines_.in_transit(k + 1)))
      line.free = true, line.point += work_.sponge.radius * line.normal;
    return true;
  }

  // The plan's configuration at this moment (its first contact's until following), for the
  // controller's posture term.
  void hold_plan_posture() {
    const Plan& p = *o_.plan;
    double u = 0;
    if (phase_ == Phase::follow) u = transit_.holding ? transit_.hold_u : lines_.step_at(t_ - t_follow_ - paused_);
    const double row = std::clamp(double(plan_first_) + u, 0.0, double(p.q.rows() - 1));
    const auto k = Eigen::Index(std::floor(row));
    const double a = row - double(k);
    const Eigen::Index k1 = std::min<Eigen::Index>(k + 1, p.q.rows() - 1);
    controller_.set_posture(((1 - a) * p.q.row(k) + a * p.q.row(k1)).transpose());
  }

  // A landing is the first sample after a transit: the agent is held at its step until the
  // sponge touches and has pressed for o.settle s, then the path goes on from there.
  void watch_transit(const TargetLine& line, const Contact& k, const ControlOutput& out) {
    TransitWatch& w = transit_;
    if (!first_sample_) w.max_torque_rate = std::max(w.max_torque_rate, (out.tau - tau_before_).cwiseAbs().maxCoeff() / o_.dt);
    tau_before_ = out.tau, first_sample_ = false;
    if (line.free) {
      ++w.free_samples;
      was_free_ = true;
      return;
    }
    if (was_free_ && phase_ == Phase::follow) {
      ++w.landings, was_free_ = false;
      w.holding = true, w.hold_u = std::ceil(lines_.step_at(t_ - t_follow_ - paused_)), w.landed_at = t_, w.contact_at = -1;
    }
    if (!w.holding) return;
    if (k.touching && w.contact_at < 0) w.contact_at = t_, w.worst_recontact_delay = std::max(w.worst_recontact_delay, t_ - w.landed_at);
    if (k.touching) w.worst_recontact_force = std::max(w.worst_recontact_force, k.force.dot(k.normal));
    if (w.contact_at >= 0 && t_ - w.contact_at >= o_.settle) {
      w.holding = false;
      paused_ = t_ - t_follow_ - lines_.time_of(w.hold_u);  // on from the landing step
    }
    if (t_ - w.landed_at > o_.time_limit_approach)
      fail(Exit::data, "", "no contact " + std::to_string(o_.time_limit_approach) + " s after landing from a transit");
  }

  // The sponge sphere against the local surface: a spring-damper along the normal, and
  // regularized Coulomb friction across it.
  Contact touch(const Kinematics& kin) {
    const Sponge& sp = work_.sponge;
    const Eigen::Vector3d c = kin.tool.translation();
    const Vector6 twist = kin.base * dq_;
    Contact k;
    Eigen::Vector3d s = c, n = Eigen::Vector3d::UnitZ();
    if (surface_.locate(c, 2 * sp.radius, s, n)) {
      const double depth = sp.radius - (c - s).dot(n);
      if (depth > 0) {
        k.point = s;
        const Eigen::Vector3d v = twist.tail<3>() + twist.head<3>().cross(k.point - c);
        const double fn = std::max(0.0, sp.stiffness * depth - sp.damping * v.dot(n));
        const Eigen::Vector3d vt = v - v.dot(n) * n;
        const double slip = std::sqrt(vt.squaredNorm() + sp.slip_velocity * sp.slip_velocity);
        k.force = fn * n - sp.friction * fn * vt / slip;
        k.touching = fn > 0;
        // Regularized friction acts like a stiff viscous damper at low speed (μ f_n / v_s):
        // explicit, it would chatter at 1 kHz.
        if (k.touching)
          k.damping = sp.damping * n * n.transpose() + sp.friction * fn / slip * (Eigen::Matrix3d::Identity() - n * n.transpose());
      }
    }
    k.normal = n;
    k.wrench << (k.point - c).cross(k.force) * double(k.touching), k.force;
    return k;
  }

  // The sensor: what the tool exerts (the opposite), in the flange frame, noisy, sampled at
  // its rate and held in between.
  void sense(const Kinematics& kin, const Contact& k) {
    const SensorModel& sn = work_.sensor;
    if (t_ + 1e-12 < next_sample_) return;
    const Eigen::Vector3d c = kin.tool.translation();
    Vector6 about_origin;
    about_origin << k.wrench.head<3>() + c.cross(k.force), k.force;
    held_ = -wrench_to(kin.flange, about_origin) + sn.bias;
    for (int i = 0; i < 3; ++i) held_[i] += sn.torque_noise * rng_.normal();
    for (int i = 3; i < 6; ++i) held_[i] += sn.force_noise * rng_.normal();
    next_sample_ += 1.0 / sn.rate;
  }

  void record(const Kinematics& kin, const Contact& k, const TargetLine& line, const ControlOutput& out) {
    Recording& r = rec_;
    r.t.push_back(t_);
    r.q.push_back(q_);
    r.dq.push_back(dq_);
    r.wrench.push_back(held_);
    r.tau.push_back(out.tau);
    r.line_point.push_back(line.point);
    r.line_normal.push_back(line.normal);
    r.contact_point.push_back(k.touching ? k.point : Eigen::Vector3d::Zero());
    r.contact_force.push_back(k.force);
    r.in_contact.push_back(k.touching);
    r.line_free.push_back(line.free);
    angle_ = k.touching ? std::acos(std::clamp(kin.tool.linear().col(2).dot(-k.normal), -1.0, 1.0)) : M_PI;
    r.contact_normal.push_back(k.touching ? k.normal : Eigen::Vector3d::Zero());
    r.axis_deg.push_back(k.touching ? angle_ * 180 / M_PI : NAN);
  }

  // approach → settle at the first contact; settle → follow after o.settle s in contact.
  void next_phase(bool touching) {
    if (phase_ == Phase::approach && touching) phase_ = Phase::settle, t_contact_ = t_;
    if (phase_ == Phase::approach && t_ > o_.time_limit_approach)
      fail(Exit::data, "", "no contact after " + std::to_string(o_.time_limit_approach) + " s of approach");
    if (phase_ == Phase::settle && t_ - t_contact_ >= o_.settle) phase_ = Phase::follow, t_follow_ = t_;
  }

  // The acceptance figures of a following sample: the force within 15 %, the axis within 3°,
  // the contact within the agent's radius of the agent.
  void judge(const Kinematics&, const Contact& k, const Eigen::Vector3d& agent) {
    Acceptance& a = acc_;
    const double fd = arm_.gains.force;
    ++a.samples;
    if (!k.touching) ++a.lost;
    const double fnorm = k.touching ? k.force.dot(k.normal) : 0;
    const double ferr = std::abs(fnorm - fd) / fd;
    a.worst_force = std::max(a.worst_force, ferr);
    if (ferr <= 0.15) ++a.force_ok;
    a.worst_angle = std::max(a.worst_angle, angle_);
    if (angle_ <= 3 * M_PI / 180) ++a.angle_ok;
    const double dist = k.touching ? (k.point - agent).norm() : INFINITY;
    a.worst_distance = std::max(a.worst_distance, dist);
    if (dist <= work_.agent_radius) ++a.near_ok;
  }

  void count_limits(const ControlOutput& out) {
    bool beyond = false, clipped = false, rate = false;
    for (int i = 0; i < N_; ++i) {
      const Joint& j = chain_.joints[std::size_t(i)];
      beyond = beyond || q_[i] < j.lower || q_[i] > j.upper || (j.velocity > 0 && std::abs(dq_[i]) > j.velocity);
      clipped = clipped || out.saturated[std::size_t(i)] == 1;
      rate = rate || out.saturated[std::size_t(i)] == 2;
    }
    over_limit_ += beyond;
    saturated_ += clipped;
    rate_limited_ += rate;
  }

  // Dynamics: M q̈ = τ + Jᵀ W_contact − C q̇ (gravity compensated), the controller's damping
  // and the contact's taken implicitly so that the stiff wrist joints stay stable at 1 kHz.
  void integrate(const Kinematics& kin, const Contact& k, const ControlOutput& out) {
    for (int i = 0; i < N_; ++i) kq_(unsigned(i)) = q_[i], kdq_(unsigned(i)) = dq_[i];
    dyn_.JntToMass(kq_, kM_);
    dyn_.JntToCoriolis(kq_, kdq_, kcor_);
    const Jacobian& J = kin.base;
    const Jacobian& Jt = kin.tool_frame;
    Eigen::MatrixXd A = kM_.data + o_.dt * Jt.transpose() * arm_.gains.D.asDiagonal() * Jt;
    A.diagonal().array() += o_.dt * o_.joint_friction;
    A.diagonal() += armature_;
    if (k.touching) {
      // The contact point's velocity Jacobian: v_p = v + ω × (p − c).
      const Eigen::Vector3d arm = k.point - kin.tool.translation();
      Eigen::Matrix3d rx;
      rx << 0, -arm.z(), arm.y(), arm.z(), 0, -arm.x(), -arm.y(), arm.x(), 0;
      const Eigen::MatrixXd Jp = J.bottomRows<3>() - rx * J.topRows<3>();
      A += o_.dt * Jp.transpose() * k.damping * Jp;
    }
    const Eigen::VectorXd rhs = out.tau + J.transpose() * k.wrench - kcor_.data - o_.joint_friction * dq_;
    const Eigen::VectorXd ddq = A.ldlt().solve(rhs);
    dq_ += o_.dt * ddq;
    q_ += o_.dt * dq_;
  }

  SimResult finish() {
    SimResult r;
    const Recording& x = rec_;
    const auto T = Eigen::Index(x.t.size());
    Log& L = r.log;
    L.name = "simulation";
    L.t = Eigen::Map<const Eigen::VectorXd>(x.t.data(), T);
    if (t_follow_ >= 0) L.following_from_s = t_follow_;  // replay aligns the coverage run to it
    L.q.resize(T, N_);
    L.dq.resize(T, N_);
    L.tau_applied.resize(T, N_);
    L.wrench.resize(T, 6);
    L.line_point.resize(T, 3);
    L.line_normal.resize(T, 3);
    r.contact_point.resize(T, 3);
    r.contact_force.resize(T, 3);
    r.contact_normal.resize(T, 3);
    r.axis_angle_deg = Eigen::Map<const Eigen::VectorXd>(x.axis_deg.data(), T);
    r.in_contact = x.in_contact;
    if (transit_.free_samples > 0) L.line_free = x.line_free, L.free_offset_m = work_.sponge.radius;
    for (Eigen::Index s = 0; s < T; ++s) {
      const auto i = std::size_t(s);
      L.q.row(s) = x.q[i].transpose();
      L.dq.row(s) = x.dq[i].transpose();
      L.tau_applied.row(s) = x.tau[i].transpose();
      L.wrench.row(s) = x.wrench[i].transpose();
      L.line_point.row(s) = x.line_point[i].transpose();
      L.line_normal.row(s) = x.line_normal[i].transpose();
      r.contact_point.row(s) = x.contact_point[i].transpose();
      r.contact_force.row(s) = x.contact_force[i].transpose();
      r.contact_normal.row(s) = x.contact_normal[i].transpose();
    }
    const Acceptance& a = acc_;
    const auto share = [&](long k) { return a.samples > 0 ? double(k) / double(a.samples) : 0.0; };
    r.summary = {{"samples", T},
                 {"duration_s", t_},
                 {"contact_at_s", t_contact_},
                 {"following_from_s", t_follow_},
                 {"evaluated_samples", a.samples},
                 {"force_within_15_percent", share(a.force_ok)},
                 {"axis_within_3_degrees", share(a.angle_ok)},
                 {"contact_within_agent_radius", share(a.near_ok)},
                 {"loss_of_contact_samples", a.lost},
                 {"samples_beyond_joint_limits", over_limit_},
                 {"samples_torque_clipped", saturated_},
                 {"samples_torque_rate_limited", rate_limited_},
                 {"worst_force_error_relative", a.worst_force},
                 {"worst_axis_angle_deg", a.worst_angle * 180 / M_PI},
                 {"worst_contact_distance_m", a.worst_distance},
                 {"ik_residual", ik_residual_}};
    const TransitWatch& w = transit_;
    r.summary["transits"] = {{"landings", w.landings},
                             {"free_samples", w.free_samples},
                             {"worst_recontact_force_n", w.worst_recontact_force},
                             {"worst_recontact_force_ratio", w.worst_recontact_force / arm_.gains.force},
                             {"worst_recontact_delay_s", w.worst_recontact_delay},
                             {"max_torque_rate", w.max_torque_rate},
                             {"torque_rate_limit", arm_.torque_rate}};
    // Each criterion that failed, with what was measured and what it needs: "accepted": false
    // alone sends a user to read every figure.
    nlohmann::json failed = nlohmann::json::array();
    const auto percent = [](double v) { return format_significant(100 * v, 3) + " %"; };
    const auto need = [&](double got, const std::string& what) {
      if (got < 0.95) failed.push_back(what + " on " + percent(got) + " of the samples following (needs 95 %)");
    };
    need(share(a.force_ok), "force within 15 % of the desired");
    need(share(a.angle_ok), "tool axis within 3 degrees of the contact normal");
    need(share(a.near_ok), "contact within the agent radius of the agent");
    if (a.lost > 0) failed.push_back("contact lost on " + std::to_string(a.lost) + " samples (needs none)");
    if (w.worst_recontact_force > 2 * arm_.gains.force)
      failed.push_back("a landing pressed with " + format_significant(w.worst_recontact_force, 3) + " N (needs at most twice the desired)");
    if (over_limit_ > 0) failed.push_back(std::to_string(over_limit_) + " samples beyond the joint limits (needs none)");
    if (saturated_ > 0) failed.push_back(std::to_string(saturated_) + " samples with torques clipped at the effort limits (needs none)");
    r.summary["accepted"] = failed.empty();
    r.summary["failed_criteria"] = failed;
    return r;
  }

  const SimArm& arm_;
  const Chain chain_;
  const SimWork& work_;
  const SimOptions& o_;
  const int N_;
  CoverLines lines_;  // the run's, their normals refitted
  Surface surface_;
  KDL::Chain kc_;
  KDL::ChainDynParam dyn_;
  KDL::JntArray kq_, kdq_, kcor_;
  KDL::JntSpaceInertiaMatrix kM_;
  ContactController controller_;
  Rng rng_;
  long steps_ = 0;
  Eigen::Vector3d p0_, n0_;  // the first agent position and its normal
  Eigen::VectorXd q_, dq_, armature_;
  double ik_residual_ = 0;
  Eigen::Index plan_first_ = 0;  // the plan's first contact sample (o.plan)
  Phase phase_ = Phase::approach;
  double t_ = 0, t_contact_ = -1, t_follow_ = -1;
  Vector6 held_ = Vector6::Zero();  // the sensor's last reading
  double next_sample_ = 0;
  double angle_ = M_PI;  // this sample's tool axis against the contact normal (π out of contact)
  Recording rec_;
  Acceptance acc_;
  TransitWatch transit_;
  bool was_free_ = false, first_sample_ = true;
  double paused_ = 0;  // s the path waited at landings
  Eigen::VectorXd tau_before_;
  long over_limit_ = 0, saturated_ = 0, rate_limited_ = 0;
};

}  // namespace

SimResult simulate(const SimArm& arm, const SimWork& work, const SimOptions& o) { return Simulation(arm, work, o).run(); }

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
