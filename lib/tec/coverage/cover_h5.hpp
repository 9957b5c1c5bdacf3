#pragma once
// The coverage loop's files: its inputs from one tec HDF5 file (points, /laplacian, /eigs,
// /target), and its output, streamed into /cover as the steps run.
#include <memory>
#include <string>

#include "tec/coverage/cover.hpp"
#include "tec/io/h5.hpp"

namespace tec::coverage {

struct Loaded {
  Points points, normals;
  RowMatrixXd phi;
  Eigen::SparseMatrix<double> C;
  Problem problem;  // points into this struct: do not copy or move a Loaded
  // The target's --reach (tec-target): the share of its mass left out and the ε achievable;
  // −1 when the target was not masked.
  double reach_left_out = -1, epsilon_achievable = -1;
};

// Reads what the loop needs; `target` (may be null) supplies /target/p instead of `f`.
// Missing groups say which tool makes them.
std::unique_ptr<Loaded> load_problem(const h5::File& f, const h5::File* target);

// Streams per-step records into /cover (chunked, extended as steps come).
class CoverWriter {
 public:
  // `levels`: also /cover/scale and /cover/goal, the multiscale level that steered each agent's
  // move to its position and the region it was travelling to (−1: none).
  // `dt`: seconds per step, what /cover/t and /cover/snapshots/t hold (step × dt).
  CoverWriter(h5::File& f, std::size_t agents, std::size_t points, bool snapshots, bool levels = false, double dt = 1);
  void step(const StepRecord& r, double epsilon0);
  void snapshot(long t, const Eigen::VectorXd& c, const Eigen::VectorXd& u);
  // Final fields and attributes; flushes every series.
  void finish(const Result& r, const nlohmann::json& attrs);

 private:
  h5::File& f_;
  std::size_t agents_;
  double dt_ = 1;
  h5::Series t_, x_, v_, projected_, normal_, radius_, edge_, transit_, eps_, eps_norm_;
  std::unique_ptr<h5::Series> snap_t_, snap_c_, snap_u_, level_, goal_;
  std::vector<double> row_;
};

}  // namespace tec::coverage
