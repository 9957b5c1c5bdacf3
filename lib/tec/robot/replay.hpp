#pragma once
// Offline replay of the contact controller against a robot's log: joint states and measured
// wrenches per sample, the target line from a coverage run or from the log.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <nlohmann/json.hpp>

#include "tec/io/h5.hpp"
#include "tec/robot/controller.hpp"

namespace tec::robot {

struct Log {
  std::string name;
  Eigen::VectorXd t;
  Eigen::MatrixXd q, dq;       // T × N
  Eigen::MatrixXd wrench;      // T × 6: (τ, f) the tool exerts, sensor frame
  Eigen::MatrixXd tau_applied;  // T × N, or 0 × 0 when the log has none
  Eigen::MatrixXd line_point, line_normal;  // T × 3 each, or empty
  // Where the coverage run's cloud sat in the base frame (tec-track simulate records it as
  // /track attribute object_pose, a column-major 4 × 4 matrix).
  std::optional<Eigen::Isometry3d> object_pose;
  // When the arm started following the coverage run (s on the log's clock): tec-track
  // simulate records it as /track attribute following_from_s; a recorded log has none.
  std::optional<double> following_from_s;
  // Per sample, 1 while the target line was a transit's (TargetLine::free; /track/line_free),
  // or empty; and how far above the flight path the tool point was held (/track attribute
  // free_offset_m: simulate's sponge radius).
  std::vector<std::uint8_t> line_free;
  std::optional<double> free_offset_m;
  std::vector<long double> raw_t;  // the CSV's times as read, while read_log converts them
};

// CSV (header: t, q1..qN, dq1..dqN, tx ty tz fx fy fz, optionally tau1..tauN and
// px py pz nx ny nz) or HDF5 (/track/t, q, dq, wrench_measured, optionally tau_applied,
// line_point, line_normal). Errors name the row and the column. With `seconds_per_unit` ≠ 1
// times become seconds since the first sample (a ROS stamp in ns since 1970 as a double keeps
// only 0.25 µs; the CSV's digits are subtracted exactly first). The median sample period must
// lie in 1e-5 … 1 s (a log in ns read as seconds would saturate the PID's integral silently).
Log read_log(const std::string& path, int dof, double seconds_per_unit = 1);
// Refuses a median sample period outside 1e-5 … 1 s, naming the unit it looks like.
void check_sample_period(const Log& log, double seconds_per_unit);

// Target lines per coverage step: /cover/projected and /cover/normal of one agent.
struct CoverLines {
  Eigen::MatrixXd point, normal;  // T × 3
  std::vector<std::uint8_t> transit;  // T (/cover/transit of the agent), or empty: all in contact
  bool in_transit(Eigen::Index k) const { return !transit.empty() && transit[std::size_t(k)]; }
  double dt = 1;
  // s of each step from the first (a plan's own times, tec-track simulate --plan); empty: k·dt
  std::vector<double> time;
  double agent_radius = 0;  // r_a of the run (0: not recorded)
  // The step (fractional: between steps linear in time) at s seconds from the first, and back.
  double step_at(double s) const;
  double time_of(double step) const;
};
CoverLines read_cover_lines(const h5::File& f, int agent);
// Lines of a coverage run (cloud frame) into the robot's base frame.
void place_lines(CoverLines& lines, const Eigen::Isometry3d& object_pose);

// Which target line each sample of a log is replayed against:
//   automatic  the log's own lines when it has them (a simulated log), else follow;
//   follow     the coverage run in time from when the arm began following it (the log's
//              following_from_s, else its first contact plus `settle`), the first step's line
//              before, the lines between steps interpolated as tec-track simulate does;
//   time       step floor((t − t₀)/dt) from the log's first sample (tec 0.1's default);
//   index      step i at sample i;  log  the log's px..nz columns.
enum class LineBy { automatic, follow, time, index, log };

struct ReplayOptions {
  LineBy by = LineBy::automatic;
  double contact_threshold = 0.5;  // N: a sample is in contact when the measured force exceeds it
  double settle = 1.0;             // s in contact before following, when the log does not say
};

struct ReplayResult {
  Eigen::MatrixXd tau, w_line, w_damping, w_force, target_point, target_normal;
  Eigen::VectorXd angle_error, distance_error, force_error;
  std::vector<std::uint8_t> saturated;  // T × N, row-major
  nlohmann::json summary;
};

// When the arm began following the run, on the log's clock: the log's record, else its first
// contact (a measured force above contact_threshold) plus `settle`, else its first sample;
// and why, in words.
std::pair<double, std::string> following_from(const Log& log, double contact_threshold, double settle);

// The summary says which lines were used ("line_by") and, following, from when and why.
ReplayResult replay(const Log& log, ContactController& c, const CoverLines* lines, const ReplayOptions& o);
void write_replay(h5::File& f, const Log& log, const ReplayResult& r);
// /track attribute object_pose: P as a column-major 4 × 4 matrix (read back by read_log).
void write_object_pose(h5::File& f, const Eigen::Isometry3d& P);
// The log itself under /track, as read_log reads it back: t, q, dq, wrench_measured, and
// tau_applied when the log has it.
void write_log(h5::File& f, const Log& log);

}  // namespace tec::robot
