#pragma once
// The coverage an arm achieved, from its log (simulated, or recorded and imported with
// tec-bag): each sample's tool point by forward kinematics of the logged joints, put on the
// run's cloud by the log's object pose, in contact while the measured force along the tool
// axis exceeds a threshold; each contact gives the points within r_a of it a dose (time, force
// × time, or Preston's pressure × speed × time), normalized to a coverage. Compared with the
// plan's coverage at the step the arm had reached, both counted the same way (a disk of r_a).
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tec/eval/run.hpp"

namespace tec::eval {

enum class Dose { time, force, preston };

struct AchievedOptions {
  Dose dose = Dose::force;
  double contact_threshold = 0.5;  // N along the tool axis
  double settle = 1.0;             // s after the first contact, for a log that does not record when following began
  std::string robot;               // URDF; empty: the log's /track attribute robot, else the shipped Panda
};

struct Achieved {
  Eigen::VectorXd arm, plan;     // coverages on the run's cloud, each summing to 1
  long plan_step = 0;            // the run's step the arm had reached at its last sample
  double epsilon_p = 0;          // ‖max(p − c_arm, 0)‖₂ / ‖p‖₂
  double plan_epsilon_p = 0;     // the same of the plan's coverage at plan_step
  double total_variation = 0;    // ½ ‖c_arm − c_plan‖₁
  Eigen::Index most_different = 0;  // the point where the arm fell furthest short of the plan (c_plan − c_arm largest)
  double contact_s = 0;          // time in contact
  nlohmann::json to_json(const Run& run) const;
};

// Exit::data naming the log when it has no object pose (it cannot be put on the cloud) or
// never touches the run's surface.
Achieved achieved_coverage(const std::string& log_path, const Run& run, const AchievedOptions& o);

// "time", "force" or "preston" (Exit::usage otherwise).
Dose parse_dose(const std::string& name);

}  // namespace tec::eval
