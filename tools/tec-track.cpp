// tec-track: the paper's contact controller, replayed offline against a robot's log, or
// simulated pressing a sponge. Options here; the commands are lib/tec/commands/track.
#include "tec/cli/tool.hpp"
#include "tec/commands/track.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-track", "The paper's geometric-algebra contact controller on a robot arm");
  auto& app = tool.app();
  app.require_subcommand(1, 1);
  app.fallthrough();  // the common options (--json, --quiet, ...) also after the subcommand
  tec::commands::ReplayCommand rc;
  CLI::App* rep = app.add_subcommand("replay", "Replay the controller against a robot's log (offline)");
  rep->add_option("--log", rc.log, "Robot log: CSV with a header, or HDF5 /track")->required()->type_name("FILE");
  rep->add_option("--cover", rc.cover, "tec-cover output: the target line per step (/cover/projected, /cover/normal)")->type_name("FILE");
  rep->add_option("-o,--output", rc.output, "HDF5 output: /track with torques, wrench terms, errors, saturation ('-' = stdout)")
      ->required()->type_name("FILE");
  rep->add_option("--line-by", rc.line_by,
                  "auto (the log's own lines, else follow) | follow (the run from when the arm began following it: the log's "
                  "record, else its first contact + --settle) | time (the step at the log's time from its start) | index | log")
      ->capture_default_str();
  rep->add_option("--settle", rc.settle, "Seconds in contact before following, for a log that does not record when it began")
      ->check(tec::cli::non_negative())->capture_default_str();
  rep->add_option("--line-normals", rc.line_normals, "Following a run: the line's direction from the surface fit at the agent "
                                                     "(as simulate), or the run's recorded normals")
      ->check(CLI::IsMember({"surface", "cover"}))->capture_default_str();
  rep->add_option("--surface-radius", rc.surface_radius, "Radius of that surface fit (m; 0: twice the agent's)")
      ->check(tec::cli::non_negative())->capture_default_str();
  rep->add_option("--agent", rc.agent, "Which agent of the coverage run")->check(tec::cli::non_negative())->capture_default_str();
  rep->add_option("--robot", rc.robot, "URDF of the arm")->capture_default_str()->type_name("FILE");
  rep->add_option("--arm", rc.arm, "panda | ur5e: the shipped model, its base and tip (instead of --robot, --base, --tip)");
  rep->add_option("--base", rc.base, "Base link")->capture_default_str();
  rep->add_option("--tip", rc.tip, "Tip link: the flange, where the F/T sensor sits")->capture_default_str();
  rep->add_option("--tool", rc.tool, "Sensor-to-tool offset X,Y,Z[,R,P,Y] (m, rad) or a JSON file {translation, rpy} "
                                     "(default: the log's /track tool attribute, else 0,0,0.1)")
      ->type_name("SPEC");
  rep->add_option("--object-pose", rc.object_pose, "The coverage run's cloud in the robot base frame X,Y,Z[,R,P,Y] or JSON "
                                                   "(default: the log's /track object_pose, as simulate records it, else identity)")
      ->type_name("SPEC");
  rep->add_option("--time-unit", rc.time_unit, "Unit of the log's t column: s | ms | us | ns (ROS stamps are ns)")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}))->capture_default_str();
  rep->add_option("--force", rc.gains.force, "Desired force along the tool axis (N)")->capture_default_str();
  rep->add_option("--stiffness", rc.stiffness, "K: 6 numbers, rotation then translation (default 30,30,30,750,750,300)")
      ->type_name("K1,...,K6");
  rep->add_option("--damping", rc.damping, "D: 6 numbers (default 10,10,10,150,150,50)")->type_name("D1,...,D6");
  rep->add_option("--kp", rc.gains.kp, "Wrench PID proportional gain")->capture_default_str();
  rep->add_option("--ki", rc.gains.ki, "Wrench PID integral gain")->capture_default_str();
  rep->add_option("--kd", rc.gains.kd, "Wrench PID derivative gain")->capture_default_str();
  rep->add_option("--derivative-filter", rc.gains.derivative_filter, "Low-pass time constant of the PID's derivative (s)")
      ->check(tec::cli::non_negative())->capture_default_str();
  rep->add_option("--integral-limit", rc.gains.integral_limit, "Anti-windup bound of the PID's integral")
      ->check(tec::cli::positive())->capture_default_str();
  rep->add_option("--torque-rate", rc.torque_rate, "Torque-rate limit (N m/s; Franka: 1000)")->check(tec::cli::non_negative())
      ->capture_default_str();
  rep->add_option("--contact-threshold", rc.contact_threshold, "A sample is in contact when the measured force exceeds this (N)")
      ->check(tec::cli::non_negative())->capture_default_str();
  tool.watch_output(rc.output);
  // simulate: the arm in contact, closed loop.
  tec::commands::SimulateCommand sc;
  CLI::App* sim = app.add_subcommand("simulate", "Simulate the arm pressing a sponge while following a coverage run");
  sim->add_option("--cover", sc.cover, "tec-cover output: the surface (its points) and the agent's lines")->required()->type_name("FILE");
  sim->add_option("-o,--output", sc.output, "HDF5 log in replay's format, plus the true contact")->required()->type_name("FILE");
  sim->add_option("--robot", sc.robot, "URDF of the arm, with inertials")->capture_default_str()->type_name("FILE");
  sim->add_option("--base", sc.base, "Base link")->capture_default_str();
  sim->add_option("--tip", sc.tip, "Tip link (the flange)")->capture_default_str();
  sim->add_option("--tool", sc.tool, "Flange-to-sponge-centre offset X,Y,Z[,R,P,Y] or JSON (default 0,0,0.1)")->type_name("SPEC");
  sim->add_option("--object-pose", sc.object_pose, "The cloud's pose in the robot base frame X,Y,Z[,R,P,Y] (default: the path's "
                                                   "mean normal turned up, the cloud's centre at 0.5,0,0.2)")
      ->type_name("SPEC");
  sim->add_option("--force", sc.gains.force, "Desired force (N)")->capture_default_str();
  sim->add_option("--stiffness", sc.stiffness, "K: 6 numbers")->type_name("K1,...,K6");
  sim->add_option("--damping", sc.damping, "D: 6 numbers")->type_name("D1,...,D6");
  sim->add_option("--kp", sc.gains.kp, "Wrench PID proportional gain")->capture_default_str();
  sim->add_option("--ki", sc.gains.ki, "Wrench PID integral gain")->capture_default_str();
  sim->add_option("--kd", sc.gains.kd, "Wrench PID derivative gain")->capture_default_str();
  sim->add_option("--torque-rate", sc.torque_rate, "Torque-rate limit (N m/s)")->capture_default_str();
  sim->add_option("--derivative-filter", sc.gains.derivative_filter, "Low-pass time constant of the PID's derivative (s)")
      ->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--sponge-radius", sc.sponge.radius, "Sponge sphere radius (m)")->check(tec::cli::positive())->capture_default_str();
  sim->add_option("--sponge-stiffness", sc.sponge.stiffness, "Sponge stiffness (N/m)")->check(tec::cli::positive())->capture_default_str();
  sim->add_option("--sponge-damping", sc.sponge.damping, "Sponge damping (N s/m)")->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--friction", sc.sponge.friction, "Coulomb friction coefficient")->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--sensor-rate", sc.sensor.rate, "F/T sensor rate (Hz)")->check(tec::cli::positive())->capture_default_str();
  sim->add_option("--force-noise", sc.sensor.force_noise, "F/T force noise (N, std)")->check(tec::cli::non_negative());
  sim->add_option("--torque-noise", sc.sensor.torque_noise, "F/T torque noise (N m, std)")->check(tec::cli::non_negative());
  sim->add_option("--bias", sc.bias, "F/T bias: 6 numbers (torque, force)")->type_name("B1,...,B6");
  sim->add_option("--steps", sc.sim.steps, "Coverage steps to follow (0: all)")->check(tec::cli::non_negative());
  sim->add_option("--agent", sc.sim.agent, "Which agent of the coverage run")->check(tec::cli::non_negative());
  sim->add_option("--settle", sc.sim.settle, "Seconds in contact before following")->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--approach-height", sc.sim.approach_height, "Start this far above the surface (m)")->check(tec::cli::positive())
      ->capture_default_str();
  sim->add_option("--seed", sc.sensor.seed, "Seed of the sensor noise")->capture_default_str();
  sim->add_option("--surface-radius", sc.sim.surface_radius,
                  "Radius of the local surface fit the sponge touches (m; 0: twice the agent's)")
      ->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--plan", sc.plan, "Follow this joint trajectory (tec-track plan, or tec-bag plan from a ROS file): start in its first "
                                     "configuration, its contact and transit samples at its times, the posture on its configurations")
      ->type_name("FILE");
  sim->add_option("--arm", sc.arm, "panda | ur5e: the shipped model, its base and tip (instead of --robot, --base, --tip)");
  sim->add_option("--line-normals", sc.line_normals, "Target line direction: the surface fit at the agent, or the run's recorded normals")
      ->check(CLI::IsMember({"surface", "cover"}))->capture_default_str();
  tool.watch_output(sc.output);
  // reach: which points the arm can put its tool on.
  tec::commands::ReachCommand ac;
  CLI::App* rch = app.add_subcommand("reach", "Which points of a cloud the arm can reach with its tool along the inward normal");
  rch->add_option("input", ac.input, "Cloud with normals (PLY, HDF5 — a tec-target file's /target/p gives the mass in reach —, PCD, "
                                     "XYZ, CSV; '-' = stdin)")->required()->type_name("FILE");
  rch->add_option("-o,--output", ac.output, "The cloud with fields reachable, reach_tilt, reach_manipulability, reach_margin, "
                                            "reach_reason ('-' = PLY on stdout)")->required()->type_name("FILE");
  rch->add_option("--arm", ac.arm, "A shipped arm: panda | ur5e (sets --robot, --base and --tip)");
  rch->add_option("--robot", ac.robot, "URDF of the arm (limits and collision geometry are used)")->capture_default_str()->type_name("FILE");
  rch->add_option("--base", ac.base, "Base link")->capture_default_str();
  rch->add_option("--tip", ac.tip, "Tip link (the flange)")->capture_default_str();
  rch->add_option("--tool", ac.tool, "Flange-to-tool-point offset X,Y,Z[,R,P,Y] or JSON (default 0,0,0.1)")->type_name("SPEC");
  rch->add_option("--object-pose", ac.object_pose, "The cloud's pose in the robot base frame X,Y,Z[,R,P,Y] (default: its mean "
                                                   "normal turned up, its centre at 0.5,0,0.2, as simulate)")->type_name("SPEC");
  rch->add_option("--tilt", ac.tilt_deg, "How far the tool axis may lean from the normal (degrees)")->capture_default_str();
  rch->add_option("--margin", ac.o.margin, "Kept from every joint limit (rad)")->capture_default_str();
  rch->add_option("--manipulability", ac.o.manipulability, "Least manipulability, as a share of the arm's best")->capture_default_str();
  rch->add_option("--clearance", ac.o.clearance, "A link nearer a cloud point than this collides (m)")->capture_default_str();
  rch->add_option("--contact-zone", ac.o.contact_zone, "Points this near the tool point are the contact, not an obstacle (m)")
      ->capture_default_str();
  rch->add_option("--table-height", ac.o.table_z, "The table's height in the base frame (m); links below it collide")->capture_default_str();
  rch->add_flag("--no-table", ac.no_table, "No table");
  rch->add_flag("--no-cloud-collision", ac.no_cloud, "Do not check the links against the cloud");
  rch->add_option("--restarts", ac.o.restarts, "IK seeds tried where a neighbour's solution does not carry over")->capture_default_str();
  rch->add_option("--brute-force", ac.o.brute_force, "An independent check: every point from N other random seeds, no neighbour's "
                                                       "solution (slow)")->capture_default_str();
  rch->add_flag("--ascii", ac.ascii, "Text PLY output");
  tool.watch_output(ac.output);
  // place: where on the table to put the object.
  tec::commands::PlaceCommand pc;
  CLI::App* plc = app.add_subcommand("place", "Where on the table to put the object so that the arm reaches most of its target");
  plc->add_option("input", pc.reach.input, "Cloud with normals (a tec-target file: its /target/p weighs the points)")->required()->type_name("FILE");
  plc->add_option("-o,--output", pc.reach.output, "The cloud with fields reachable_best and setup (1, 2, ...: the first setup that "
                                                  "reaches a point; 0 none)")->required()->type_name("FILE");
  plc->add_option("--arm", pc.reach.arm, "A shipped arm: panda | ur5e");
  plc->add_option("--robot", pc.reach.robot, "URDF of the arm")->capture_default_str()->type_name("FILE");
  plc->add_option("--base", pc.reach.base, "Base link")->capture_default_str();
  plc->add_option("--tip", pc.reach.tip, "Tip link (the flange)")->capture_default_str();
  plc->add_option("--tool", pc.reach.tool, "Flange-to-tool-point offset X,Y,Z[,R,P,Y] (default 0,0,0.1)")->type_name("SPEC");
  plc->add_option("--object-pose", pc.reach.object_pose, "The object's orientation and height on the table, as reach takes it (the "
                                                         "search moves its centre in x, y and turns it about the vertical)")->type_name("SPEC");
  plc->add_option("--x", pc.x, "Range of the centre's x (m)")->capture_default_str()->type_name("MIN,MAX");
  plc->add_option("--y", pc.y, "Range of the centre's y (m)")->capture_default_str()->type_name("MIN,MAX");
  plc->add_option("--step", pc.po.step, "Grid step in x and y (m)")->capture_default_str();
  plc->add_option("--yaws", pc.po.yaws, "Turns about the vertical tried, over a full turn")->capture_default_str();
  plc->add_option("--max-points", pc.po.max_points, "Target points evaluated per pose (a stride through them)")->capture_default_str();
  plc->add_option("--cover", pc.po.cover, "Setups stop once they reach this share of what some pose reaches")->capture_default_str();
  plc->add_option("--tilt", pc.reach.tilt_deg, "How far the tool axis may lean from the normal (degrees)")->capture_default_str();
  plc->add_option("--margin", pc.reach.o.margin, "Kept from every joint limit (rad)")->capture_default_str();
  plc->add_option("--manipulability", pc.reach.o.manipulability, "Least manipulability, a share of the arm's best")->capture_default_str();
  plc->add_option("--table-height", pc.reach.o.table_z, "The table's height in the base frame (m)")->capture_default_str();
  plc->add_option("--restarts", pc.reach.o.restarts, "IK seeds tried where a neighbour's solution does not carry over")->capture_default_str();
  plc->add_flag("--ascii", pc.reach.ascii, "Text PLY output");
  tool.watch_output(pc.reach.output);
  // plan: a joint trajectory along a coverage run.
  tec::commands::PlanCommand nc;
  CLI::App* pln = app.add_subcommand("plan", "A joint trajectory along a coverage run, within the arm's limits");
  pln->add_option("--cover", nc.cover, "tec-cover output: the path (/cover/projected, /cover/normal) and its cloud")->required()->type_name("FILE");
  pln->add_option("-o,--output", nc.output, "HDF5 /plan: t, q, dq, tool_pose, target, segment")->required()->type_name("FILE");
  pln->add_option("--csv", nc.csv, "The plan as CSV too: t, q1.., dq1.., x, y, z, qx, qy, qz, qw, segment")->type_name("FILE");
  pln->add_option("--arm", nc.arm, "A shipped arm: panda | ur5e");
  pln->add_option("--robot", nc.robot, "URDF of the arm")->capture_default_str()->type_name("FILE");
  pln->add_option("--base", nc.base, "Base link")->capture_default_str();
  pln->add_option("--tip", nc.tip, "Tip link (the flange)")->capture_default_str();
  pln->add_option("--tool", nc.tool, "Flange-to-tool-point offset X,Y,Z[,R,P,Y] (default 0,0,0.1)")->type_name("SPEC");
  pln->add_option("--object-pose", nc.object_pose, "The cloud's pose in the base frame (default: as simulate places it)")->type_name("SPEC");
  pln->add_option("--normals", nc.normals, "The tool's axis: surface (the surface's normal over --surface-radius at each step) | "
                                           "cover (the run's recorded normals)")
      ->check(CLI::IsMember({"surface", "cover"}))->capture_default_str();
  pln->add_flag("--no-cloud", nc.no_cloud, "Do not check the links against the object's points");
  pln->add_flag("--no-table", nc.no_table, "Do not check the links against the table (z = 0 in the base frame)");
  pln->add_option("--clearance", nc.ro.clearance, "A link nearer an object point than this collides (m)")->capture_default_str();
  pln->add_option("--manipulability", nc.ro.manipulability, "Least manipulability along the path, a share of the arm's best")
      ->capture_default_str();
  pln->add_option("--surface-radius", nc.surface_radius, "Radius of the surface fit the axis comes from (m; 0: twice the agent's)")
      ->check(tec::cli::non_negative())->capture_default_str();
  pln->add_option("--agent", nc.agent, "Which agent of the coverage run")->check(tec::cli::non_negative())->capture_default_str();
  pln->add_option("--approach", nc.po.approach, "Approach and retreat along the normal (m)")->capture_default_str();
  pln->add_option("--velocity-scale", nc.po.velocity_scale, "Share of the URDF's velocity limits used")->capture_default_str();
  pln->add_option("--acceleration", nc.acceleration, "Joint acceleration limits, one or one per joint (rad/s^2; default 10)")->type_name("A[,...]");
  pln->add_option("--margin", nc.po.margin, "Kept from every joint limit (rad)")->capture_default_str();
  pln->add_option("--timing", nc.timing, "run (the run's dt per step, slowed uniformly where the limits need: the run's dwell kept) | "
                                         "fastest (every sample as soon as the limits allow)")->capture_default_str();
  pln->add_option("--max-jump", nc.po.max_jump, "A larger step of one joint between samples is a change of branch: refused (rad)")
      ->capture_default_str();
  tool.watch_output(nc.output);
  return tool.run(argc, argv, [&] {
    if (sim->parsed()) tec::commands::run_simulate_command(sc, tool);
    else if (rch->parsed()) tec::commands::run_reach_command(ac, tool);
    else if (plc->parsed()) tec::commands::run_place_command(pc, tool);
    else if (pln->parsed()) tec::commands::run_plan_command(nc, tool);
    else tec::commands::run_replay_command(rc, tool);
  });
}
