#pragma once
// The virtual coverage agents of the paper (Section IV-C), simulated kinematically on the
// point cloud: each step, the local tangent sphere (CGA fit), the footprint, the coverage,
// the source, its diffusion, the gradient at the agent, and a move along it.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "tec/coverage/field.hpp"
#include "tec/io/cloud.hpp"

namespace tec {
class KdTree;
}

namespace tec::coverage {

// rbf: the published code's kernel exp(−d²/r_a), d in metres (nearly 1 over the whole disk).
enum class Footprint { cga, disk, gaussian, rbf };
enum class Heat { spectral, implicit, memory };
enum class Gradient { agent, nearest_unit };
// heat: the published code — unit gradient times the potential at the nearest neighbour.
enum class Drive { unit, gain, heat };
// What steers the agent: the diffusion potential's gradient (the paper); spectral multiscale
// coverage (SMC) on the eigenbasis, −Σ_k Λ_k (c_k − p_k) ∇φ_k (Mathew & Mezić; smc.hpp); or a
// baseline: greedy (toward the largest remaining source within a look-ahead radius) or random
// (a seeded random walk). All share the agent dynamics, limits and surface projection.
enum class Controller { diffusion, smc, greedy, random };

struct AlphaStep {
  long from_step = 0;
  double alpha = 10;
};

struct Options {
  double radius = 0;        // r_a (m); 0: 5 h
  int min_neighbors = 20;
  Footprint footprint = Footprint::cga;
  double falloff = 1;       // ε of eq. 37
  Heat heat = Heat::spectral;
  std::vector<AlphaStep> alpha;  // τ = α h², piecewise in time; empty: α = auto_kappa (r_a/h)²
  double auto_kappa = 0.6;
  int modes = 0;            // n_M used: 0 = all the file has
  Gradient gradient = Gradient::agent;
  int degree = 3;           // of the polynomial the gradient comes from (eq. 41: 3)
  bool second_order = true;
  Drive drive = Drive::unit;
  Controller controller = Controller::diffusion;
  double smc_s = 1.5;  // SMC: Λ_k = (1 + λ_k)^(−s); 3/2 for surfaces (Sobolev H^(−3/2))
  double lookahead = 0;  // greedy: the radius searched for the largest source (0: 5 r_a)
  std::uint64_t seed = 1;  // random: the walk's seed
  double gain = 1;
  double v_max = 0, a_max = 0;  // m/step, m/step²; 0: h per step (per step²)
  double dt = 1;
  long steps = 1000;
  double until_epsilon = 0;  // stop when ε_t ≤ this (0: never)
  bool incremental = true;
  long refresh_every = 0;  // 0: max(1000, N/10), so the O(N n_M) refresh costs < 10 n_M flops per step
  double dirt_removal = 0;   // fraction of the dirt under the footprint removed per step (0: no dirt model)
  long pause = 0;            // re-measure the target as the remaining dirt every this many steps
  double max_start_distance = 0;  // a start farther from the surface fails; 0: 10 r_a
};

struct Problem {
  const Points* points = nullptr;
  const Points* normals = nullptr;      // may be empty: orientation by continuity
  const RowMatrixXd* phi = nullptr;     // N × n_M rows contiguous
  Eigen::VectorXd lambda;               // n_M
  Eigen::VectorXd M;                    // lumped mass
  const Eigen::SparseMatrix<double>* C = nullptr;  // for Heat::implicit
  Eigen::VectorXd p;                    // target, Σ = 1
  Eigen::VectorXd dirt;                 // initial dirt (dirt model), default p
  double h = 0;                         // mean point spacing
};

struct AgentState {
  Eigen::Vector3d x, v = Eigen::Vector3d::Zero();  // position (after the move), velocity
  Eigen::Vector3d projected, normal;              // P'_a and the surface normal there
  double fit_radius = 0;                          // +inf for a plane
  int neighbors = 0;
};

struct StepRecord {
  long t = 0;
  double epsilon = 0;  // ‖max(p − c_t, 0)‖₂ / Σp
  const std::vector<AgentState>* agents = nullptr;
};

struct Result {
  long steps = 0;
  double epsilon0 = 0, epsilon = 0;
  Eigen::VectorXd c, u, s, remaining;
  std::vector<std::string> warnings;
  long refreshes = 0, remeasures = 0;
  double max_incremental_drift = 0;  // largest |incremental − full| / |full| seen at refreshes
  long edge_stops = 0;      // steps an agent was put back from beyond the cloud's edge
  double smc_metric = -1;  // SMC: Σ_k Λ_k (c_k − p_k)² at the end (−1: another controller)
  double setup_s = 0;      // before the first step: the k-d tree, the projected source, the starts
  double factorize_s = 0;  // --heat implicit: time spent factorizing M + τC (once per α)
  long factorizations = 0;
};

// Runs the loop from `starts` (one agent each). `on_step` sees every step (for streaming
// output); `on_snapshot` (when set) every `snapshot_every` steps, with the full c and u.
Result run_coverage(const Problem& pr, const std::vector<Eigen::Vector3d>& starts, const Options& o,
                    const std::function<void(const StepRecord&)>& on_step,
                    const std::function<void(long t, const Eigen::VectorXd& c, const Eigen::VectorXd& u)>& on_snapshot = {},
                    long snapshot_every = 0);

// What an agent at x covers, as the loop computes it: its neighbours, their footprint
// weights, and the projected point (for recomputing metrics from a stored trajectory).
struct Touch {
  std::vector<std::uint32_t> idx;
  std::vector<double> weight;
  Eigen::Vector3d projected;
};
Touch touch_at(const Points& P, const KdTree& tree, const Eigen::Vector3d& x, const Options& o, double radius);

// The alpha in force at step t.
double alpha_at(const std::vector<AlphaStep>& schedule, long t);
// "100", "0:100,200:10" (from step 0 α = 100, from step 200 α = 10), or "auto" (empty);
// Exit::usage if malformed.
std::vector<AlphaStep> parse_alpha(const std::string& spec);

}  // namespace tec::coverage
