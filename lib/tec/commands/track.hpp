#pragma once
// tec-track's two commands as library calls: tools/tec-track.cpp declares the options into
// these structs and calls run_replay_command or run_simulate_command. Derived defaults (the
// tool offset a simulated log records, the object's pose) are resolved here, next to the
// summary that reports them.
#include <string>

#include "tec/robot/controller.hpp"
#include "tec/robot/plan.hpp"
#include "tec/robot/reach.hpp"
#include "tec/robot/replay.hpp"
#include "tec/robot/robot.hpp"
#include "tec/robot/simulate.hpp"

namespace tec::commands {

class RunContext;

struct ReplayCommand {
  std::string log, cover, output, robot = robot::default_robot(), base = "panda_link0", tip = "panda_link8";
  std::string arm;  // panda | ur5e: the shipped model (over robot, base, tip)
  std::string tool;         // sensor-to-tool offset; empty: the log's /track tool attribute, else robot::kDefaultToolOffset
  std::string object_pose;  // the cloud's pose in the base frame; empty: the log's object_pose, else identity
  std::string line_by = "auto";  // auto | follow | time | index | log (robot::LineBy)
  std::string time_unit = "s";  // of the log's t column: s | ms | us | ns
  std::string stiffness, damping;  // 6 numbers each, or empty for the gains' defaults
  robot::Gains gains;
  double torque_rate = 1000, contact_threshold = 0.5;
  double settle = 1.0;  // s in contact before following, for a log that does not record it
  // Following a run: its lines' directions from the surface as simulate fits them (surface), or
  // the run's recorded normals (cover); the fit's radius (0: twice the agent's).
  std::string line_normals = "surface";
  double surface_radius = 0;
  int agent = 0;
};

struct SimulateCommand {
  std::string cover, output, robot = robot::default_robot(), base = "panda_link0", tip = "panda_link8";
  std::string arm;   // panda | ur5e: the shipped model (over robot, base, tip)
  std::string plan;  // a /plan to follow (robot::SimOptions::plan); empty: the coverage run
  std::string tool;         // flange-to-sponge offset; empty: robot::kDefaultToolOffset
  std::string object_pose;  // empty: the path's mean normal turned up, the centre at 0.5,0,0.2
  std::string stiffness, damping, bias, line_normals = "surface";
  robot::Gains gains;
  double torque_rate = 1000;
  robot::Sponge sponge;
  robot::SensorModel sensor;
  robot::SimOptions sim;
};

// reach: which points of a cloud the arm can put its tool on (robot/reach.hpp).
struct ReachCommand {
  std::string input, output;
  std::string arm;  // panda | ur5e: the shipped model, its base and tip (over robot, base, tip)
  std::string robot = robot::default_robot(), base = "panda_link0", tip = "panda_link8";
  std::string tool;         // flange-to-tool offset; empty: robot::kDefaultToolOffset
  std::string object_pose;  // the cloud's pose in the base frame; empty: robot::object_in_front
  double tilt_deg = 30;
  bool no_table = false, no_cloud = false, ascii = false;
  robot::ReachOptions o;
};

// "X,Y,Z,ROLL,PITCH,YAW" of a pose, as --object-pose and --tool read it.
std::string pose_text(const Eigen::Isometry3d& P);

// place: where on the table to put the object (robot/reach.hpp, place_object).
struct PlaceCommand {
  ReachCommand reach;  // the arm, the cloud, the checks; reach.object_pose is the grid's orientation
  std::string x = "0.3,0.8", y = "-0.4,0.4";
  robot::PlaceOptions po;
};

// plan: a joint trajectory along a coverage run (robot/plan.hpp).
struct PlanCommand {
  std::string cover, output, csv;
  std::string arm, robot = robot::default_robot(), base = "panda_link0", tip = "panda_link8";
  std::string tool, object_pose;  // as simulate takes them
  std::string acceleration;       // A or A1,...,An (rad/s²); empty: robot::PlanOptions' default
  std::string timing = "run";     // run | fastest (robot::PlanOptions::Timing)
  // The tool's axis: the surface's normal fitted over surface_radius at each step (surface, as
  // simulate presses on it; 0: twice the run's agent radius), or the run's recorded normals
  // (cover: a fit over the agent's radius, which on a capture turns ~10° between steps).
  std::string normals = "surface";
  double surface_radius = 0;
  bool no_cloud = false, no_table = false;  // links not checked against the object, the table
  int agent = 0;
  robot::PlanOptions po;
  robot::ReachOptions ro;
};

void run_replay_command(ReplayCommand& c, RunContext& ctx);
void run_reach_command(ReachCommand& c, RunContext& ctx);
void run_place_command(PlaceCommand& c, RunContext& ctx);
void run_plan_command(PlanCommand& c, RunContext& ctx);
void run_simulate_command(SimulateCommand& c, RunContext& ctx);

}  // namespace tec::commands
