#pragma once
// Evaluation of a simulated robot log (tec-track simulate): contact force, tool axis, contact
// distance to the agent, loss-of-contact episodes, and the coverage the sponge really
// achieved next to the virtual agent's.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tec/eval/run.hpp"

namespace tec::eval {

struct TrackSeries {
  // Per sample: normal force (N), angle of the contact force to the agent's normal (°), contact to agent (m).
  Eigen::VectorXd t, force, force_angle_deg, distance;
  std::vector<std::uint8_t> contact;
  nlohmann::json summary;  // episodes of lost contact, time in contact, …
};
TrackSeries evaluate_track(const std::string& log_path);

// The sponge's coverage on the run's cloud: each sample in contact adds its normal force × dt
// to the points within `radius` of the true contact point (mapped back by the log's
// object_pose), normalized to sum 1; compared with the run's virtual coverage c.
struct ActualCoverage {
  Eigen::VectorXd c;
  double epsilon_p = 0;            // ‖max(p − c, 0)‖₂/‖p‖₂ of the actual coverage
  double virtual_epsilon_p = 0;    // the same of the virtual agent's coverage
  double difference = 0;           // ‖c_actual − c_virtual‖₁ / 2 (total variation)
};
ActualCoverage actual_coverage(const std::string& log_path, const Run& run, double radius);

}  // namespace tec::eval
