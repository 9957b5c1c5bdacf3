#pragma once
// Evaluation of a simulated robot log (tec-track simulate): contact force, tool axis, contact
// distance to the agent, loss-of-contact episodes (what the arm achieved: eval/achieved).
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tec/eval/run.hpp"
#include "tec/io/h5.hpp"

namespace tec::eval {

struct TrackSeries {
  std::string path;
  h5::RowMatrixXd contact_point, contact_force;  // T × 3, the log's base frame
  std::optional<Eigen::Isometry3d> to_cloud;     // the log's object pose inverted, when it has one
  // Per sample: normal force (N), angle of the contact force to the agent's normal (°), contact
  // to agent (m), the tool axis to the surface normal at the contact (°; NaN out of contact).
  Eigen::VectorXd t, force, force_angle_deg, distance, axis_angle_deg;
  double desired_force = NAN;  // f_d of the log's /track attribute
  std::vector<std::uint8_t> contact;
  nlohmann::json summary;  // episodes of lost contact, time in contact, the acceptance shares, …
};
// The summary's shares (force within ±15 % of f_d, axis within 3°, contact within `radius`
// of the agent) count the samples from 1 s after the first contact on, as tec-track simulate
// judges (its settling); a sample out of contact fails all three.
TrackSeries evaluate_track(const std::string& log_path, double radius);

// Where a simulated log put the run's cloud, inverted: from the log's base frame back onto the
// cloud (Exit::data, naming the log, when it has no object_pose).
Eigen::Isometry3d log_to_cloud(const h5::File& log);

}  // namespace tec::eval
