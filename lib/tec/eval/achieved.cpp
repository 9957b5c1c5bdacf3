#include "tec/eval/achieved.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/h5.hpp"
#include "tec/robot/replay.hpp"
#include "tec/robot/robot.hpp"

namespace tec::eval {
namespace {

std::string attr_or(const h5::File& f, const char* name, const std::string& fallback) {
  if (!f.has("/track") || !f.has_attr("/track", name)) return fallback;
  const std::optional<std::string> v = f.attr_string("/track", name);
  if (!v) fail(Exit::data, f.name(), std::string("/track attribute ") + name + " is not text");
  return *v;
}

// Points within `radius` of x get `w` each.
void add_disk(const KdTree& tree, const Eigen::Vector3d& x, double radius, double w, Eigen::VectorXd& c,
              std::vector<std::pair<std::uint32_t, double>>& near) {
  tree.radius(x, radius, near);
  for (const auto& q : near) c[q.first] += w;
}

}  // namespace

Dose parse_dose(const std::string& name) {
  if (name == "time") return Dose::time;
  if (name == "force") return Dose::force;
  if (name == "preston") return Dose::preston;
  fail(Exit::usage, "", "--dose must be time, force or preston, not '" + name + "'");
}

// Long because it is one pass over the log's samples that every dose reads (the tool point, its
// speed, the force along the tool axis), then the plan's steps to the one the arm reached.
Achieved achieved_coverage(const std::string& log_path, const Run& run, const AchievedOptions& o) {
  const h5::File f = h5::File::open(log_path);
  if (!f.has("/track/q")) fail(Exit::data, log_path, "no /track log (tec-track simulate or tec-bag log writes one)");
  const std::string robot = !o.robot.empty() ? o.robot : attr_or(f, "robot", robot::default_robot());
  robot::Chain chain = robot::load_urdf(robot, attr_or(f, "base", "panda_link0"), attr_or(f, "tip", "panda_link8"));
  chain.tool = robot::parse_offset(attr_or(f, "tool", robot::kDefaultToolOffset));
  const robot::Log log = robot::read_log(log_path, chain.dof());
  if (!log.object_pose)
    fail(Exit::data, log_path, "no object_pose: where the run's cloud sat is unknown (tec-bag log --object-pose records it)");
  const Eigen::Isometry3d to_cloud = log.object_pose->inverse();
  const double radius = run.radius();
  const KdTree tree(run.points);
  std::vector<std::pair<std::uint32_t, double>> near;
  Achieved a;
  a.arm = Eigen::VectorXd::Zero(run.points.rows());
  const Eigen::Index T = log.t.size();
  std::vector<Eigen::Vector3d> tip(static_cast<std::size_t>(T));  // the tool point on the cloud, per sample
  for (Eigen::Index s = 0; s < T; ++s) tip[std::size_t(s)] = to_cloud * robot::tool_pose(chain, log.q.row(s).transpose()).translation();
  for (Eigen::Index s = 0; s + 1 < T; ++s) {
    const Eigen::Isometry3d pose = robot::tool_pose(chain, log.q.row(s).transpose()), flange = robot::flange_pose(chain, log.q.row(s).transpose());
    // The measured force (the tool's, in the sensor's axes) along the tool axis: what presses.
    const Eigen::Vector3d force = flange.linear() * Eigen::Vector3d(log.wrench.row(s).tail<3>().transpose());
    const double press = force.dot(pose.linear().col(2));
    if (!(press > o.contact_threshold)) continue;
    const double dt = log.t[s + 1] - log.t[s];
    a.contact_s += dt;
    const double dose = o.dose == Dose::time    ? dt
                        : o.dose == Dose::force ? press * dt
                                                : press * (tip[std::size_t(s + 1)] - tip[std::size_t(s)]).norm();  // pressure × speed × time
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
    tree.knn(tip[std::size_t(s)], 1, idx, d2);  // the contact: the cloud's point under the tool
    add_disk(tree, run.points.row(idx[0]).transpose(), radius, dose, a.arm, near);
  }
  if (!(a.arm.sum() > 0)) fail(Exit::data, log_path, "the tool never pressed on the run's surface (no force above the threshold there)");
  a.arm /= a.arm.sum();
  // The plan up to the step the arm reached, counted the same way: a disk of r_a per step.
  const double follow = robot::following_from(log, o.contact_threshold, o.settle).first;
  const double reached = std::floor((log.t[T - 1] - follow) / run.dt());
  a.plan_step = std::clamp<long>(std::isfinite(reached) ? long(std::max(0.0, reached)) : 0, 0, run.steps - 1);
  a.plan = Eigen::VectorXd::Zero(run.points.rows());
  for (long t = 0; t <= a.plan_step; ++t)
    for (std::size_t k = 0; k < run.agents; ++k) add_disk(tree, run.projected[std::size_t(t) * run.agents + k], radius, 1.0, a.plan, near);
  a.plan /= a.plan.sum();
  const Eigen::VectorXd& p = run.p;
  a.epsilon_p = (p - a.arm).cwiseMax(0.0).norm() / p.norm();
  a.plan_epsilon_p = (p - a.plan).cwiseMax(0.0).norm() / p.norm();
  a.total_variation = 0.5 * (a.arm - a.plan).cwiseAbs().sum();
  (a.plan - a.arm).maxCoeff(&a.most_different);  // where the arm fell furthest short of the plan
  return a;
}

nlohmann::json Achieved::to_json(const Run& run) const {
  const Eigen::Vector3d at = run.points.row(most_different).transpose();
  return {{"epsilon_p", epsilon_p},
          {"plan_epsilon_p", plan_epsilon_p},
          {"plan_step", plan_step},
          {"total_variation_to_plan", total_variation},
          {"time_in_contact_s", contact_s},
          {"shortest", {{"point", most_different}, {"at", {at.x(), at.y(), at.z()}}, {"arm", arm[most_different]},
                              {"plan", plan[most_different]}}}};
}

}  // namespace tec::eval
