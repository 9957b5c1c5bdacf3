#pragma once
// A target from a list of sources as tec-target's command line gives them: each source is
// evaluated on the cloud, the terms combined, thresholded, smoothed and normalized.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tec/io/h5.hpp"
#include "tec/target/target.hpp"

namespace tec::target {

struct Source {
  std::string kind;   // red-full hsv color field dataset column image disk gaussian remaining measured
  std::string value;  // the option's argument ("" for red-full)
};

struct BuildOptions {
  std::vector<Source> sources;  // in command-line order
  std::vector<double> weights;  // one per term, or empty (all 1)
  Combine how = Combine::sum;
  double threshold = 0;      // after combining
  double smooth_alpha = 0;   // > 0: diffuse for τ = α h² in the file's eigenbasis
  double color_tolerance = 60;  // --color: RGB distance
  double color_sigma = 0;       // --color: > 0 gives soft weights exp(−d²/2σ²) instead
  std::optional<Orthographic> ortho;
  std::optional<Pinhole> pinhole;
  double radius = 0;  // closed loop: 0 means 2h
  double measured_voxel = 0;  // closed loop: voxel-average the capture first (as the reference was), 0: no
  // --disk and --gaussian measure distance along the surface by: heat — the heat method on the
  // robust Laplacian's intrinsic triangulation (tec-geodesic's; the Laplacian is built again,
  // with its faces: ≤ 1 % mean error at 10k points); graph — shortest paths on the
  // 16-nearest-neighbour graph (quicker, but from above: paths zig-zag, a disk 5–15 % small).
  std::string distance = "heat";
  // A tec-track reach output for the same points: the target is kept where the arm reaches
  // (its field `reachable`), after combining, thresholding and smoothing.
  std::string reach;
};

// What --reach left out: the points in reach, the share of the target's mass out of reach,
// and the ε (eq. 57) a run would end at if it covered everything in reach fully — that mass's
// ‖·‖₂ over the whole target's Σ.
struct ReachMask {
  bool applied = false;
  Eigen::Index reachable = 0;
  double left_out = 0, epsilon_achievable = 0;
};

struct Built {
  Eigen::VectorXd p, raw;
  nlohmann::json report = nlohmann::json::array();  // per term: kind, value, selected, mass, …
  double h = 0;
  std::string description;  // the sources, as stored in /target's attribute
  ReachMask reach;
};

// `file` is the HDF5 the cloud came from (for /eigs, /laplacian, /target), or null; `name`
// is the input's name in errors.
Built build_target(const Cloud& c, const h5::File* file, const BuildOptions& o, const std::string& name);

// "X,Y,Z" and the like: exactly n comma-separated finite numbers, else Exit::usage naming `option`.
std::vector<double> parse_numbers(const std::string& spec, std::size_t n, const std::string& option);

}  // namespace tec::target
