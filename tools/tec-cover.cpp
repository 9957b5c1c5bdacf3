// tec-cover: the paper's virtual coverage agents on a captured surface; streams the
// trajectory, the surface normals the controller tracks, and the coverage metric. The options
// are declared here; what they do is tec::commands::run_cover_command (lib/tec/commands/cover).
#include "tec/cli/tool.hpp"
#include "tec/commands/cover.hpp"

int main(int argc, char** argv) {
  tec::cli::Tool tool("tec-cover", "Tactile ergodic coverage: virtual agents on the surface, the paper's loop");
  tec::commands::CoverCommand c;
  tec::coverage::Options& o = c.o;
  auto& app = tool.app();
  app.add_option("input", c.input, "HDF5 with points, /laplacian, /eigs and /target (tec-laplace, tec-eigs, tec-target; '-' = stdin)")
      ->required()->type_name("FILE");
  tool.add_output(c.output, "HDF5 output: everything the input holds, plus /cover ('-' = stdout)");
  app.add_option("--target", c.target_file, "Take /target/p from this file instead")->type_name("FILE");
  app.add_option("--start", c.start, "Agent start X,Y,Z (m); repeat for several agents")->type_name("X,Y,Z");
  app.add_option("--starts", c.starts_file, "CSV of starts with header x,y,z (the paper's *.starts.csv)")->type_name("FILE");
  app.add_option("--start-index", c.start_index, "Which rows of --starts: I, I,J,... or all")->capture_default_str();
  app.add_option("--preset", c.preset, "default | tec-0.1 (the defaults of tec 0.1: --controller diffusion --edge stop) | notebook (the authors' published loop); options given win")
      ->capture_default_str();
  app.add_option("--voxel", c.voxel, "Voxel size (m) the notebook preset's lengths are in (default: h)")->check(tec::cli::positive());
  app.add_option("--radius", c.radius, "Agent radius r_a: metres, or spacings with h (4h: 4 mean point spacings; default 5h)")
      ->type_name("LENGTH");
  app.add_option("--min-neighbors", o.min_neighbors, "Fewer within r_a: the nearest this many")->check(tec::cli::within(10, 100000))->capture_default_str();
  app.add_option("--footprint", c.footprint, "cga (eq. 37) | disk | gaussian | rbf (the published code's)")->capture_default_str();
  app.add_option("--falloff", o.falloff, "epsilon of the CGA footprint exp(-eps^2 r^2)")->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--controller", c.controller,
                 "multiscale (the paper's diffusion gradient at the finest of a ladder of diffusion times that is signal at the agent) | "
                 "diffusion (the paper: one diffusion time) | smc (spectral multiscale coverage on the eigenbasis) | greedy | random (baselines)")
      ->capture_default_str();
  app.add_option("--edge", c.edge, "At an open edge: slide (put back, pull along the edge) | stop (put back: tec 0.1) | none (the published code)")
      ->capture_default_str();
  app.add_option("--scale-ratio", o.scale_ratio, "--controller multiscale: tau of each level over the one before")
      ->check(tec::cli::within(1.5, 100.0))->capture_default_str();
  app.add_option("--scale-levels", o.scale_levels, "--controller multiscale: at most this many levels (0: up to lambda_1 tau >= 1)")
      ->check(tec::cli::within(0, 12))->capture_default_str();
  app.add_option("--noise-ratio", o.noise_ratio, "--controller multiscale: a level steers where its top quarter of modes carries at most this share of its gradient")
      ->check(tec::cli::within(0.01, 10.0))->capture_default_str();
  app.add_option("--depletion", o.depletion, "--controller multiscale: a level where less than this share of the source it first saw is left defers to a coarser one")
      ->check(tec::cli::within(0.0, 1.0))->capture_default_str();
  app.add_option("--stall-window", o.stall_window, "Stall watch: steps without progress (moved < r_a, touched no source left) that make a stall; 0 off, -1 max(50, 10 r_a/v_max)")
      ->check(tec::cli::within(-1, 1e9))->capture_default_str();
  app.add_option("--tag", c.tag, "A label stored with the run (/cover attribute tag): what a study groups by (tec-eval --group-by tag)")
      ->type_name("TEXT");
  app.add_option("--lookahead", o.lookahead, "--controller greedy: radius searched for the largest source (m; default 5 r_a)")
      ->check(tec::cli::non_negative());
  tool.add_seed(1);
  app.add_option("--smc-s", o.smc_s, "--controller smc: weights (1 + lambda_k)^(-s)")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--heat", c.heat, "spectral (eq. 28) | implicit (backward Euler) | memory (the published code)")->capture_default_str();
  app.add_option("--alpha", c.alpha, "tau = alpha h^2: a number, a schedule STEP:ALPHA,... (e.g. 0:100,300:10), or auto (alpha = KAPPA (r_a/h)^2)")->capture_default_str();
  app.add_option("--kappa", o.auto_kappa, "--alpha auto: tau = KAPPA r_a^2")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--modes", o.modes, "Eigenpairs used (0 = all the file has)")->check(tec::cli::non_negative())->capture_default_str();
  app.add_option("--gradient", c.gradient,
                 "agent (cubic fit at the agent) | nearest-unit (unit, of a fit at the nearest point) | published (the authors' loop: pseudo-inverse cubic)")
      ->capture_default_str();
  app.add_option("--tangent", c.tangent, "cga (the tangent sphere, eq. 31-36) | published (the authors' loop: a plane z = ax + by + c)")
      ->capture_default_str();
  app.add_option("--degree", o.degree, "Degree of the polynomial fit for the gradient (eq. 41: 3)")
      ->check(tec::cli::within(1, 3))->capture_default_str();
  app.add_option("--dynamics", c.dynamics, "second (acceleration) | first (velocity) order agent")->capture_default_str();
  app.add_option("--step-rule", c.step_rule,
                 "limited (no step longer than --v-max) | published (the authors' x + v dt + a dt^2/2: steps up to v-max + a-max/2; "
                 "the notebook preset's)")
      ->capture_default_str();
  app.add_option("--transit", c.transit,
                 "on: lift, fly clear of the cloud and land on another part of the surface when the target left is there | "
                 "off: slide on the surface only (tec 0.3)")
      ->capture_default_str();
  app.add_option("--clearance", c.clearance, "Transit: height of the lift and least distance from the cloud in flight "
                                             "(metres, spacings 4h, or agent radii 1r; default 1r)")
      ->type_name("LENGTH");
  app.add_option("--transit-speed", c.transit_speed, "Transit: metres per step in the air (or 2h, 1r; default --v-max)")->type_name("LENGTH");
  app.add_option("--transit-depletion", o.transit_depletion,
                 "Transit: leave a part once it holds less than this share of the share of its first source another part still holds")
      ->capture_default_str();
  app.add_option("--transit-shortcut", o.transit_shortcut,
                 "Transit: fly to a journey's goal on the same part when the way through the air is clear and takes at most this "
                 "share of the time along the surface (0: never)")
      ->capture_default_str();
  app.add_option("--drive", c.drive, "unit (a_max along the gradient) | gain (gain x gradient) | heat (unit gradient x u at the nearest point); clipped to a_max")->capture_default_str();
  app.add_option("--gain", o.gain, "--drive gain: acceleration per unit gradient")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--v-max", c.v_max, "Speed limit: the longest step, in metres, spacings (1h), or agent radii (0.4r; default 1h); "
                                     "in m/s it is v-max/dt")->type_name("LENGTH");
  app.add_option("--a-max", c.a_max, "Acceleration limit per step^2: metres, spacings (1h), or agent radii (0.4r; default 1h)")
      ->type_name("LENGTH");
  app.add_option("--dt", o.dt, "Seconds per step")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--steps", o.steps, "Steps to run")->check(tec::cli::positive())->capture_default_str();
  app.add_option("--until-epsilon", o.until_epsilon, "Stop once epsilon_t is at or below this")->check(tec::cli::non_negative());
  app.add_flag("--lean", c.lean, "Leave the input's /eigs and /laplacian (but its mass M) out of the output: sweeps on large clouds");
  app.add_flag("--naive", c.naive, "Project the source from scratch every step (O(N n_M)) instead of incrementally");
  app.add_option("--refresh-every", o.refresh_every, "Incremental sums recomputed every this many steps (default max(1000, N/10))")
      ->check(tec::cli::positive());
  app.add_option("--dirt-removal", o.dirt_removal, "Dirt model: fraction of the dirt under the footprint removed per step")
      ->check(tec::cli::within(0.0, 1.0));
  app.add_option("--pause", o.pause, "Dirt model: re-measure the target as the remaining dirt every this many steps")
      ->check(tec::cli::positive());
  app.add_option("--max-start-distance", o.max_start_distance, "A start farther from the surface fails (default 10 r_a)")
      ->check(tec::cli::positive());
  app.add_option("--snapshot-every", c.snapshot_every, "Store c and u every this many steps in /cover/snapshots")
      ->check(tec::cli::positive());
  app.add_option("--ply", c.ply, "Also write the cloud with scalar_coverage, scalar_potential, scalar_source, scalar_target")
      ->type_name("FILE");
  app.add_flag("--ascii", c.ascii, "Text PLY for --ply");
  tool.watch_output(c.ply);
  const auto given = [&](const std::string& name) { return app.count(name) > 0; };
  tool.resolve_parameters([&] { return tec::commands::effective_parameters(c, given); });
  return tool.run(argc, argv, [&] { tec::commands::run_cover_command(c, tool, given); });
}
