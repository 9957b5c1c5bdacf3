#pragma once
// One coverage run as tec-eval reads it back from a tec-cover file.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "tec/coverage/cover.hpp"
#include "tec/io/cloud.hpp"

namespace tec::eval {

struct Run {
  std::string path;
  Points points;
  Colors colors;
  Eigen::VectorXd p;   // target, Σ = 1
  Eigen::VectorXd M;   // lumped mass (may be empty)
  Eigen::VectorXd lambda;
  coverage::RowMatrixXd phi;  // N × n_M (may be empty)
  long steps = 0;
  std::size_t agents = 0;
  std::vector<Eigen::Vector3d> x, projected, v;  // [t * agents + a]
  Eigen::VectorXd epsilon;                       // as tec-cover stored it
  std::vector<double> edge;                      // /cover/edge [t * agents + a] (empty in files before it)
  Eigen::VectorXd c, u, remaining;               // final fields
  nlohmann::json attrs;                          // /cover attributes
  std::uint64_t cloud_id = 0;                    // a hash of the points: the same cloud, the same id
  double dt() const { return attrs.value("dt", 1.0); }
  double radius() const { return attrs.value("agent_radius", 0.0); }
};

// Reads a tec-cover output; errors name the file and what is missing.
Run load_run(const std::string& path, bool need_basis);

// A parameter of the run by name, as text: n_M (modes), alpha, r_a (agent_radius), heat,
// footprint, object (the cloud: its id), dir (the name of the folder holding the file), start
// (the first agent's start), or any /cover attribute.
std::string parameter(const Run& r, const std::string& key);

}  // namespace tec::eval
