#pragma once
// The virtual coverage agents of the paper (Section IV-C), simulated kinematically on the
// point cloud: each step, the local tangent sphere (CGA fit), the footprint, the coverage,
// the source, its diffusion, the gradient at the agent, and a move along it.
#include <cstdint>
#include <functional>
#include <limits>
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

// rbf: the published code's kernel exp(−(d²)²/r_a), d in metres — Open3D's hybrid search
// returns squared distances, which the code squares again (nearly 1 over the whole disk).
enum class Footprint { cga, disk, gaussian, rbf };
enum class Heat { spectral, implicit, memory };
// published: as the authors' loop — the cubic in the published frame's (u, v) over the 20
// nearest, weights exp(−r²/max r), normal equations through a pseudo-inverse that drops
// singular values below 1e-15 of the largest (in metres: the cubic and some quadratic
// directions), evaluated at the nearest neighbour, unit length.
enum class Gradient { agent, nearest_unit, published };
// The local tangent space: cga — the tangent sphere of the neighbours (eq. 31–36); published —
// the authors' loop, a plane z = ax + by + c through the 20 nearest by least squares, its
// frame t₁ = (−b, a, 0), t₂ = n × t₁, the agent projected onto it, no velocity projection.
enum class Tangent { cga, published };
// heat: the published code — unit gradient times the potential at the nearest neighbour.
enum class Drive { unit, gain, heat };
// What steers the agent (steer.hpp): multiscale (the default) — the diffusion potential's
// gradient at the finest of a ladder of diffusion times τ₀·4^l whose gradient at the agent is
// signal rather than the basis's truncation ringing, so the agent is guided from anywhere on
// the surface and locally once near the source; diffusion — the paper's single τ; spectral
// multiscale coverage (SMC) on the eigenbasis, −Σ_k Λ_k (c_k − p_k) ∇φ_k (Mathew & Mezić;
// smc.hpp); or a baseline: greedy (toward the largest remaining source within a look-ahead
// radius) or random (a seeded random walk). All share the agent dynamics, limits, surface
// projection, open-edge rule and stall watch.
enum class Controller { diffusion, smc, greedy, random, multiscale };
// At an open edge (the agent outside its neighbours' hull): slide — put back on the hull,
// without its outward velocity, and the pull's outward part removed while it is at the edge,
// so it moves along the edge; stop — put back without its outward velocity only (tec 0.1:
// an agent pulled across the edge is held there); none — no rule (the published code).
enum class Edge { slide, stop, none };
// How an agent moves in a step: limited — by its velocity and half its acceleration, the
// displacement then no longer than v_max (a speed limit on what it does, in m per step);
// published — the authors' loop, x + v dt + ½ a dt² with only v limited, so a step reaches
// v_max + ½ a_max (the notebook preset's, kept as they wrote it).
enum class StepRule { limited, published };

// Transit moves between the parts of the surface an agent cannot slide between (a capture in
// pieces): on — when the part the agent is on holds less than `transit_depletion` of the share
// of its first source that another part still holds, the agent lifts off along its normal,
// flies clear of the cloud and lands on the other part; off — surface only (tec 0.3).
enum class Transit { on, off };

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
  double auto_kappa = 0.5;  // tec 0.1: 0.6 (the best single τ for the diffusion controller alone)
  int modes = 0;            // n_M used: 0 = all the file has
  Gradient gradient = Gradient::agent;
  Tangent tangent = Tangent::cga;
  int degree = 3;           // of the polynomial the gradient comes from (eq. 41: 3)
  bool second_order = true;
  StepRule step_rule = StepRule::limited;
  Drive drive = Drive::unit;
  Controller controller = Controller::multiscale;
  Edge edge = Edge::slide;
  // Multiscale: τ_{l+1} = scale_ratio τ_l from τ₀ (the α rule) until λ₁ τ ≥ 1 (scale_levels
  // > 0: at most that many); a level is trusted where its highest quarter of modes carries at
  // most noise_ratio of its gradient at the agent, and the finest trusted level steers.
  double scale_ratio = 4;
  int scale_levels = 0;
  double noise_ratio = 0.5;
  double depletion = 0.3;
  int global_guide = 0;  // 0 the coarsest level, 1 SMC  // a level whose reach keeps less than this share of its first source defers to a coarser one
  // Stall watch: an agent that moved less than r_a in stall_window steps and touched no point
  // with source left is stalled (reported; multiscale then steers by its coarsest level for a
  // window). 0: off; −1: max(50, ⌈10 r_a / v_max⌉).
  long stall_window = -1;
  double smc_s = 1.5;  // SMC: Λ_k = (1 + λ_k)^(−s); 3/2 for surfaces (Sobolev H^(−3/2))
  double lookahead = 0;  // greedy: the radius searched for the largest source (0: 5 r_a)
  std::uint64_t seed = 1;  // random: the walk's seed
  double gain = 1;
  double v_max = 0, a_max = 0;  // m/step, m/step²; 0: h per step (per step²)
  double dt = 1;                // s per step: what step counts become in time (/cover/t, speeds)
  long steps = 1000;
  double until_epsilon = 0;  // stop when ε_t ≤ this (0: never)
  bool incremental = true;
  long refresh_every = 0;  // 0: max(1000, N/10), so the O(N n_M) refresh costs < 10 n_M flops per step
  double dirt_removal = 0;   // fraction of the dirt under the footprint removed per step (0: no dirt model)
  long pause = 0;            // re-measure the target as the remaining dirt every this many steps
  double max_start_distance = 0;  // a start farther from the surface fails; 0: 10 r_a
  // Transits (Transit::on). The parts an agent slides within: the Laplacian's graph on its
  // edges shorter than the footprint's width 2 r_a; a part of fewer than min_neighbors points
  // or less than r_a across is unreachable (not chased). A flight: up `clearance` along the
  // normal, across at least `clearance` from every point, down along the landing point's
  // normal, at `transit_speed`; between parts of one piece (a gap narrower than 2 r_a: the
  // tool spans it) without lifting. A shortcut: a flight within a part, toward the goal of a
  // journey, when the straight way there is clear of the cloud and the flight takes at most
  // `transit_shortcut` of the time the journey would take on the surface (0: never).
  Transit transit = Transit::on;
  double clearance = 0;          // m; 0: r_a
  double transit_speed = 0;      // m per step; 0: v_max
  double transit_depletion = 0.3;
  double transit_shortcut = 0.5;
};

struct Problem {
  const Points* points = nullptr;
  const Points* normals = nullptr;      // may be empty: orientation by continuity
  const RowMatrixXd* phi = nullptr;     // N × n_M rows contiguous
  Eigen::VectorXd lambda;               // n_M
  Eigen::VectorXd M;                    // lumped mass
  const Eigen::SparseMatrix<double>* C = nullptr;  // for Heat::implicit, and the parts an agent slides within (null: pieces)
  Eigen::VectorXd p;                    // target, Σ = 1
  Eigen::VectorXd dirt;                 // initial dirt (dirt model), default p
  double h = 0;                         // mean point spacing
};

struct AgentState {
  // Position (after the move) and velocity (m per step; StepRule::published: m/s, its update's
  // own); a StepRecord shows the velocity in m/s.
  Eigen::Vector3d x, v = Eigen::Vector3d::Zero();
  Eigen::Vector3d projected, normal;              // P'_a and the surface normal there
  double fit_radius = 0;                          // +inf for a plane
  int neighbors = 0;
  // This step: 0 inside, 1 at an open edge (put back onto it, or just inside it), 2 held in
  // place by the edge (put back, and its last move took it less than half as far as it went);
  // the edge's inward tangent when ≥ 1.
  int edge = 0;
  Eigen::Vector3d inward = Eigen::Vector3d::Zero();
  // When at an edge: the gap without neighbours, counterclockwise about the normal from
  // gap_ray1 to gap_ray2 (unit tangents), gap wide (π on a straight edge, more at a corner).
  Eigen::Vector3d gap_ray1 = Eigen::Vector3d::Zero(), gap_ray2 = Eigen::Vector3d::Zero();
  double gap = 0;
  // The tangent frame the gradient is taken in: the published one (Tangent::published), else
  // tangent_frame(projected, normal).
  bool own_frame = false;
  Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();
  int level = -1;         // multiscale: the scale that steered the last move
  int goal = -1;          // multiscale: the region the last move travelled to (−1: covering locally)
  bool escaping = false;  // the stall watch's escape is on
  bool transit = false;   // in the air (or gliding across a gap) between two parts: covers nothing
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
  long edge_stops = 0;      // agent-steps held in place by an open edge (put back, and moved less than half as far as it went)
  long edge_contacts = 0;   // agent-steps put back from beyond an open edge at all (tec 0.1's "edge_stops")
  long crease_steps = 0;    // agent-steps whose footprint spanned a crease (the fit then the agent's face alone)
  long stalls = 0;          // stalls the stall watch found (agent-windows without progress)
  std::vector<long> stall_steps;  // the step of each, in order (at most 100 kept)
  std::vector<double> scale_taus;  // multiscale: τ of each level
  std::vector<long> scale_steps;   // multiscale: agent-steps steered by each level
  long goal_steps = 0;             // multiscale: agent-steps travelling to a goal region
  long exact_steps = 0;            // multiscale: agent-steps steered by the heat at τ₀ summed over the points near
  double smc_metric = -1;  // SMC: Σ_k Λ_k (c_k − p_k)² at the end (−1: another controller)
  double setup_s = 0;      // before the first step: the k-d tree, the projected source, the starts
  double factorize_s = 0;  // --heat implicit: time spent factorizing M + τC (once per α)
  long factorizations = 0;
  // Parts and transits. part: per point, the part an agent slides within (numbered largest
  // first); piece: per point, the piece at the tool's scale (points closer than 2 r_a joined).
  std::vector<std::int32_t> part, piece;
  std::vector<std::uint8_t> part_reachable;  // per part
  long transits = 0, glides = 0;   // flights (lifted) and glides (across a gap the tool spans)
  long shortcuts = 0;              // of the flights, those within a part (toward a journey's goal)
  long transit_steps = 0;          // agent-steps in a transit
  double transit_length = 0;       // m, all transits
  double transit_min_clearance = std::numeric_limits<double>::infinity();  // m, of any flight's path
  double unreachable_mass = 0;     // target mass on unreachable parts (share of Σp)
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

// The stall watch's window in steps for these options (resolving −1, the automatic one).
long stall_window_of(const Options& o, double radius, double v_max);

// The alpha in force at step t.
double alpha_at(const std::vector<AlphaStep>& schedule, long t);
// "100", "0:100,200:10" (from step 0 α = 100, from step 200 α = 10), or "auto" (empty);
// Exit::usage if malformed.
std::vector<AlphaStep> parse_alpha(const std::string& spec);

}  // namespace tec::coverage
