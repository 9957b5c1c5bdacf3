// tec-track: the paper's contact controller, replayed offline against a robot's log.
#include <filesystem>
#include <fstream>
#include <optional>

#include "tec/cli/tool.hpp"
#include "tec/core/error.hpp"
#include "tec/core/paths.hpp"
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/robot/replay.hpp"
#include "tec/robot/simulate.hpp"
#include "tec/target/build.hpp"

namespace {

// The shipped Panda, found relative to the executable (tec/core/paths).
std::string default_robot() { return tec::data_file("robots/panda.urdf"); }

tec::robot::Vector6 six(const std::string& spec, const char* option) {
  const std::vector<double> v = tec::target::parse_numbers(spec, 6, option);
  return Eigen::Map<const tec::robot::Vector6>(v.data());
}

}  // namespace

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-track", "The paper's geometric-algebra contact controller on a robot arm");
  auto& app = tool.app();
  app.require_subcommand(1, 1);
  app.fallthrough();  // the common options (--json, --quiet, ...) also after the subcommand
  CLI::App* rep = app.add_subcommand("replay", "Replay the controller against a robot's log (offline)");
  std::string log_path, cover, output, robot_path = default_robot(), base = "panda_link0", tip = "panda_link8", tool_spec,
                                       line_by = "time", K, D;
  tec::robot::Gains g;
  double tau_rate = 1000, contact = 0.5;
  int agent = 0;
  rep->add_option("--log", log_path, "Robot log: CSV with a header, or HDF5 /track")->required()->type_name("FILE");
  rep->add_option("--cover", cover, "tec-cover output: the target line per step (/cover/projected, /cover/normal)")->type_name("FILE");
  rep->add_option("-o,--output", output, "HDF5 output: /track with torques, wrench terms, errors, saturation ('-' = stdout)")
      ->required()->type_name("FILE");
  rep->add_option("--line-by", line_by, "time (the cover step at the log's time) | index (sample i, step i) | log (px..nz columns)")
      ->capture_default_str();
  rep->add_option("--agent", agent, "Which agent of the coverage run")->check(tec::cli::non_negative())->capture_default_str();
  rep->add_option("--robot", robot_path, "URDF of the arm")->capture_default_str()->type_name("FILE");
  rep->add_option("--base", base, "Base link")->capture_default_str();
  rep->add_option("--tip", tip, "Tip link: the flange, where the F/T sensor sits")->capture_default_str();
  rep->add_option("--tool", tool_spec, "Sensor-to-tool offset X,Y,Z[,R,P,Y] (m, rad) or a JSON file {translation, rpy}")
      ->type_name("SPEC");
  rep->add_option("--force", g.force, "Desired force along the tool axis (N)")->capture_default_str();
  rep->add_option("--stiffness", K, "K: 6 numbers, rotation then translation (default 30,30,30,750,750,300)")->type_name("K1,...,K6");
  rep->add_option("--damping", D, "D: 6 numbers (default 10,10,10,150,150,50)")->type_name("D1,...,D6");
  rep->add_option("--kp", g.kp, "Wrench PID proportional gain")->capture_default_str();
  rep->add_option("--ki", g.ki, "Wrench PID integral gain")->capture_default_str();
  rep->add_option("--kd", g.kd, "Wrench PID derivative gain")->capture_default_str();
  rep->add_option("--derivative-filter", g.derivative_filter, "Low-pass time constant of the PID's derivative (s)")
      ->check(tec::cli::non_negative())->capture_default_str();
  rep->add_option("--integral-limit", g.integral_limit, "Anti-windup bound of the PID's integral")->check(tec::cli::positive())
      ->capture_default_str();
  rep->add_option("--torque-rate", tau_rate, "Torque-rate limit (N m/s; Franka: 1000)")->check(tec::cli::non_negative())
      ->capture_default_str();
  rep->add_option("--contact-threshold", contact, "A sample is in contact when the measured force exceeds this (N)")
      ->check(tec::cli::non_negative())->capture_default_str();
  tool.watch_output(output);
  // simulate: the arm in contact, closed loop.
  CLI::App* sim = app.add_subcommand("simulate", "Simulate the arm pressing a sponge while following a coverage run");
  std::string sim_cover, sim_out, placement;
  tec::robot::Sponge sponge;
  tec::robot::SensorModel sensor;
  tec::robot::SimOptions so;
  std::string bias;
  sim->add_option("--cover", sim_cover, "tec-cover output: the surface (its points) and the agent's lines")->required()->type_name("FILE");
  sim->add_option("-o,--output", sim_out, "HDF5 log in replay's format, plus the true contact")->required()->type_name("FILE");
  sim->add_option("--robot", robot_path, "URDF of the arm, with inertials")->capture_default_str()->type_name("FILE");
  sim->add_option("--base", base, "Base link")->capture_default_str();
  sim->add_option("--tip", tip, "Tip link (the flange)")->capture_default_str();
  sim->add_option("--tool", tool_spec, "Flange-to-sponge-centre offset X,Y,Z[,R,P,Y] or JSON (default 0,0,0.1)")->type_name("SPEC");
  sim->add_option("--object-pose", placement, "The cloud's pose in the robot base frame X,Y,Z[,R,P,Y] (default: the path's "
                                              "mean normal turned up, the cloud's centre at 0.5,0,0.2)")->type_name("SPEC");
  sim->add_option("--force", g.force, "Desired force (N)")->capture_default_str();
  sim->add_option("--stiffness", K, "K: 6 numbers")->type_name("K1,...,K6");
  sim->add_option("--damping", D, "D: 6 numbers")->type_name("D1,...,D6");
  sim->add_option("--kp", g.kp, "Wrench PID proportional gain")->capture_default_str();
  sim->add_option("--ki", g.ki, "Wrench PID integral gain")->capture_default_str();
  sim->add_option("--kd", g.kd, "Wrench PID derivative gain")->capture_default_str();
  sim->add_option("--torque-rate", tau_rate, "Torque-rate limit (N m/s)")->capture_default_str();
  sim->add_option("--derivative-filter", g.derivative_filter, "Low-pass time constant of the PID's derivative (s)")
      ->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--sponge-radius", sponge.radius, "Sponge sphere radius (m)")->check(tec::cli::positive())->capture_default_str();
  sim->add_option("--sponge-stiffness", sponge.stiffness, "Sponge stiffness (N/m)")->check(tec::cli::positive())->capture_default_str();
  sim->add_option("--sponge-damping", sponge.damping, "Sponge damping (N s/m)")->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--friction", sponge.friction, "Coulomb friction coefficient")->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--sensor-rate", sensor.rate, "F/T sensor rate (Hz)")->check(tec::cli::positive())->capture_default_str();
  sim->add_option("--force-noise", sensor.force_noise, "F/T force noise (N, std)")->check(tec::cli::non_negative());
  sim->add_option("--torque-noise", sensor.torque_noise, "F/T torque noise (N m, std)")->check(tec::cli::non_negative());
  sim->add_option("--bias", bias, "F/T bias: 6 numbers (torque, force)")->type_name("B1,...,B6");
  sim->add_option("--steps", so.steps, "Coverage steps to follow (0: all)")->check(tec::cli::non_negative());
  sim->add_option("--agent", so.agent, "Which agent of the coverage run")->check(tec::cli::non_negative());
  sim->add_option("--settle", so.settle, "Seconds in contact before following")->check(tec::cli::non_negative())->capture_default_str();
  sim->add_option("--approach-height", so.approach_height, "Start this far above the surface (m)")->check(tec::cli::positive())
      ->capture_default_str();
  sim->add_option("--seed", sensor.seed, "Seed of the sensor noise")->capture_default_str();
  sim->add_option("--surface-radius", so.surface_radius, "Radius of the local surface fit the sponge touches (m; 0: twice the agent's)")
      ->check(tec::cli::non_negative())->capture_default_str();
  std::string line_normals = "surface";
  sim->add_option("--line-normals", line_normals, "Target line direction: the surface fit at the agent, or the run's recorded normals")
      ->check(CLI::IsMember({"surface", "cover"}))->capture_default_str();
  tool.watch_output(sim_out);
  return tool.run(argc, argv, [&] {
    if (!K.empty()) g.K = six(K, "--stiffness");
    if (!D.empty()) g.D = six(D, "--damping");
    if (sim->parsed()) {
      so.refit_line_normals = line_normals == "surface";
      tec::io::require_h5_name(sim_out, tool.name());
      tec::io::AtomicOutput out(sim_out);
      tec::robot::Chain chain = tec::robot::load_urdf(robot_path, base, tip);
      chain.tool = tec::robot::parse_offset(tool_spec.empty() ? "0,0,0.1" : tool_spec);
      if (!bias.empty()) sensor.bias = six(bias, "--bias");
      const tec::h5::File cf = tec::h5::File::open(sim_cover);
      tec::robot::CoverLines lines = tec::with_file(sim_cover, [&] { return tec::robot::read_cover_lines(cf, so.agent); });
      tec::Points cloud = tec::with_file(sim_cover, [&] { return tec::io::read_cloud_h5(cf).points; });
      const double r_a = cf.has_attr("/cover", "agent_radius") ? cf.attr("/cover", "agent_radius").get<double>() : 0.01;
      // Place the object in front of the robot.
      Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
      if (!placement.empty()) {
        P = tec::robot::parse_offset(placement);
      } else {
        const Eigen::Vector3d up = lines.normal.colwise().mean().normalized().transpose();
        P.linear() = Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d centre = cloud.colwise().mean().transpose();
        P.translation() = Eigen::Vector3d(0.5, 0, 0.2) - P.linear() * centre;
      }
      for (Eigen::Index i = 0; i < cloud.rows(); ++i) cloud.row(i) = (P * Eigen::Vector3d(cloud.row(i).transpose())).transpose();
      for (Eigen::Index k = 0; k < lines.point.rows(); ++k) {
        lines.point.row(k) = (P * Eigen::Vector3d(lines.point.row(k).transpose())).transpose();
        lines.normal.row(k) = (P.linear() * lines.normal.row(k).transpose()).transpose();
      }
      tool.mark("read");
      const tec::robot::SimResult r = tec::with_file(sim_cover, [&] {
        return tec::robot::simulate(chain, g, tau_rate, cloud, lines, sponge, sensor, so, r_a);
      });
      tool.mark("simulate");
      tec::io::write_h5(out, [&](tec::h5::File& f) {
        tec::robot::write_simulation(f, r);
        f.set_attr("/track", "robot", robot_path);
        f.set_attr("/track", "force", g.force);
        f.set_attr("/track", "tool", tool_spec.empty() ? std::string("0,0,0.1") : tool_spec);
        // Where the object was put: maps the true contacts back onto the coverage run's cloud.
        const Eigen::Matrix4d pm = P.matrix();
        f.set_attr("/track", "object_pose", std::vector<double>(pm.data(), pm.data() + 16));
        tec::io::write_root_attrs(f, {tool.history_line()}, tool.provenance());
      });
      out.commit();
      tool.mark("write");
      auto& s = tool.summary();
      for (const auto& [k, v] : r.summary.items()) s[k] = v;
      s["output"] = sim_out;
      return;
    }
    const tec::robot::LineBy by = line_by == "time"    ? tec::robot::LineBy::time
                                  : line_by == "index" ? tec::robot::LineBy::index
                                  : line_by == "log"   ? tec::robot::LineBy::log
                                                       : (tec::fail(tec::Exit::usage, "", "--line-by must be time, index or log"),
                                                          tec::robot::LineBy::time);
    if (by != tec::robot::LineBy::log && cover.empty())
      tec::fail(tec::Exit::usage, "", "--cover FILE gives the target lines (or --line-by log)");
    tec::io::require_h5_name(output, tool.name());
    tec::io::AtomicOutput out(output);
    tec::robot::Chain chain = tec::robot::load_urdf(robot_path, base, tip);
    // A log written by simulate records its tool offset: the default for replaying it.
    if (tool_spec.empty() && tec::io::detect_input_format(log_path, tec::io::read_head(log_path, 512)) == tec::io::Format::hdf5) {
      const tec::h5::File lf = tec::h5::File::open(log_path);
      if (lf.has("/track") && lf.has_attr("/track", "tool")) {
        const std::optional<std::string> t = lf.attr_string("/track", "tool");
        if (!t) tec::fail(tec::Exit::data, log_path, "/track attribute tool is not text (X,Y,Z[,R,P,Y])");
        tool_spec = *t;
      }
    }
    chain.tool = tec::robot::parse_offset(tool_spec);
    const tec::robot::Log log = tec::robot::read_log(log_path, chain.dof());
    std::unique_ptr<tec::robot::CoverLines> lines;
    if (!cover.empty()) {
      const tec::h5::File cf = tec::h5::File::open(cover);
      lines = std::make_unique<tec::robot::CoverLines>(
          tec::with_file(cover, [&] { return tec::robot::read_cover_lines(cf, agent); }));
    }
    tool.mark("read");
    tec::robot::ContactController controller(chain, g, chain.effort_limits(), tau_rate);
    const tec::robot::ReplayResult r = tec::robot::replay(log, controller, lines.get(), by, contact);
    tool.mark("replay");
    tec::io::write_h5(out, [&](tec::h5::File& f) {
      tec::robot::write_replay(f, log, r);
      f.set_attr("/track", "robot", robot_path);
      f.set_attr("/track", "base", base);
      f.set_attr("/track", "tip", tip);
      f.set_attr("/track", "force", g.force);
      tec::io::write_root_attrs(f, {tool.history_line()}, tool.provenance());
    });
    out.commit();
    tool.mark("write");
    auto& s = tool.summary();
    for (const auto& [k, v] : r.summary.items()) s[k] = v;
    s["output"] = output;
    s["joints"] = chain.dof();
  });
}
