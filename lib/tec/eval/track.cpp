#include "tec/eval/track.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "tec/core/error.hpp"
#include "tec/geometry/kdtree.hpp"
#include "tec/io/h5.hpp"

namespace tec::eval {

TrackSeries evaluate_track(const std::string& path, double radius) {
  const h5::File f = h5::File::open(path);
  if (!f.has("/track/contact_force")) fail(Exit::data, path, "no /track/contact_force: not a simulated log (make it with tec-track simulate)");
  TrackSeries s;
  s.path = path;
  s.t = f.read_vector("/track/t");
  s.contact_force = f.read_matrix("/track/contact_force");
  s.contact_point = f.read_matrix("/track/contact_point");
  if (f.has_attr("/track", "object_pose")) s.to_cloud = log_to_cloud(f);
  const h5::RowMatrixXd &F = s.contact_force, &C = s.contact_point;
  const h5::RowMatrixXd L = f.read_matrix("/track/line_point"), N = f.read_matrix("/track/line_normal");
  std::vector<std::uint64_t> shape;
  const std::vector<double> contact = f.read_flat("/track/in_contact", shape);
  const Eigen::Index T = s.t.size();
  if (T == 0) fail(Exit::data, path, "the log has no samples (/track/t is empty)");
  const bool has_normal = f.has("/track/contact_normal");
  const h5::RowMatrixXd CN = has_normal ? f.read_matrix("/track/contact_normal") : h5::RowMatrixXd(T, 3);
  // The loop below reads every series at every sample: each must have one row per sample.
  for (const auto& [m, what] : {std::pair{&F, "/track/contact_force"}, std::pair{&C, "/track/contact_point"},
                                std::pair{&L, "/track/line_point"}, std::pair{&N, "/track/line_normal"},
                                std::pair{&CN, "/track/contact_normal"}})
    if (m->rows() != T || m->cols() != 3)
      fail(Exit::data, path, std::string(what) + " is " + std::to_string(m->rows()) + " × " + std::to_string(m->cols()) +
                                 ", not " + std::to_string(T) + " × 3 (one row per sample of /track/t)");
  if (contact.size() != std::size_t(T))
    fail(Exit::data, path, "/track/in_contact has " + std::to_string(contact.size()) + " samples, /track/t " + std::to_string(T));
  s.force.resize(T), s.force_angle_deg.resize(T), s.distance.resize(T);
  s.axis_angle_deg = f.has("/track/axis_angle") ? f.read_vector("/track/axis_angle") : Eigen::VectorXd::Constant(T, NAN);
  if (s.axis_angle_deg.size() != T) fail(Exit::data, path, "/track/axis_angle has " + std::to_string(s.axis_angle_deg.size()) + " samples, /track/t " + std::to_string(T));
  if (f.has_attr("/track", "force")) {
    const nlohmann::json fd = f.attr("/track", "force");
    if (!fd.is_number()) fail(Exit::data, path, "/track attribute force is not a number");
    s.desired_force = fd.get<double>();
  }
  s.contact.resize(std::size_t(T));
  long episodes = 0;
  double in_contact = 0;
  bool touched = false;
  for (Eigen::Index i = 0; i < T; ++i) {
    const bool c = contact[std::size_t(i)] != 0;
    s.contact[std::size_t(i)] = c;
    const Eigen::Vector3d n = N.row(i).transpose().normalized();
    // The normal part: along the surface's normal at the contact where the log has it (as
    // tec-track simulate judges), else along the agent's.
    const Eigen::Vector3d nc = has_normal && c ? Eigen::Vector3d(CN.row(i).transpose()) : n;
    s.force[i] = c ? F.row(i).dot(nc) : 0.0;
    s.distance[i] = c ? (C.row(i) - L.row(i)).norm() : NAN;
    const Eigen::Vector3d f3 = F.row(i).transpose();
    s.force_angle_deg[i] = c && f3.norm() > 0 ? std::acos(std::clamp(f3.normalized().dot(n), -1.0, 1.0)) * 180 / M_PI : NAN;
    if (i > 0 && c) in_contact += s.t[i] - s.t[i - 1];
    if (touched && !c && contact[std::size_t(i - 1)]) ++episodes;
    touched = touched || c;
  }
  s.summary = {{"samples", T}, {"time_in_contact_s", in_contact}, {"loss_of_contact_episodes", episodes}};
  // The acceptance shares, from 1 s after the first contact.
  Eigen::Index first = 0;
  while (first < T && !s.contact[std::size_t(first)]) ++first;
  long judged = 0, force_ok = 0, axis_ok = 0, near_ok = 0;
  for (Eigen::Index i = first; i < T; ++i) {
    if (s.t[i] < s.t[first] + 1.0) continue;
    ++judged;
    if (!s.contact[std::size_t(i)]) continue;
    force_ok += std::abs(s.force[i] - s.desired_force) <= 0.15 * s.desired_force;
    axis_ok += s.axis_angle_deg[i] <= 3.0;
    near_ok += s.distance[i] <= radius;
  }
  const auto share = [&](long k) { return judged > 0 ? double(k) / double(judged) : 0.0; };
  s.summary["judged_samples"] = judged;
  if (std::isfinite(s.desired_force)) s.summary["force_within_15_percent"] = share(force_ok);
  if (f.has("/track/axis_angle")) s.summary["axis_within_3_degrees"] = share(axis_ok);
  s.summary["contact_within_radius"] = share(near_ok);
  return s;
}

Eigen::Isometry3d log_to_cloud(const h5::File& f) {
  if (!f.has_attr("/track", "object_pose")) fail(Exit::data, f.name(), "no object_pose: not a tec-track simulate log");
  const nlohmann::json pose = f.attr("/track", "object_pose");
  const auto number = [](const nlohmann::json& x) { return x.is_number() && std::isfinite(x.get<double>()); };
  if (!pose.is_array() || pose.size() != 16 || !std::all_of(pose.begin(), pose.end(), number))
    fail(Exit::data, f.name(), "/track attribute object_pose is not 16 numbers (a 4 × 4 pose)");
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) m.data()[k] = pose[std::size_t(k)].get<double>();
  Eigen::Isometry3d P;
  P.matrix() = m;
  return P.inverse();
}

}  // namespace tec::eval
