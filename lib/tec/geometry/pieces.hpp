#pragma once
// The pieces of a captured surface as a tool sees them. A single-view capture falls apart into
// islands (occlusion, depth dropouts, self-shadowing) though the object is whole; a tool spans
// a gap narrower than its footprint and slides across it, so two points closer than the
// footprint's width (2 r_a) are in one piece, and a wider gap separates two pieces.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "tec/io/cloud.hpp"

namespace tec {

struct Pieces {
  double join = 0;                   // points closer than this are in one piece (m)
  std::vector<std::int32_t> of;      // per point: its piece, 0 the largest
  std::vector<std::size_t> points;   // per piece: how many points
  std::vector<double> extent;        // per piece: its bounding box's diagonal (m)
  int count() const { return int(points.size()); }
};

// Points closer than `join` joined, transitively. Pieces are numbered by size, largest first
// (ties: the one holding the lowest point index first), so the numbering is deterministic.
// O(N) cells of side join/√3 (any two points in one cell are joined) and a pair test between
// neighbouring cells only while they are still apart.
Pieces pieces_at(const Points& P, double join);

// The connected components of a symmetric sparse matrix's graph (its off-diagonal nonzeros),
// numbered as pieces_at numbers pieces: what a Laplacian's heat can reach. With max_length > 0
// only the edges shorter than it: what an agent sliding on the surface can reach (the heat
// crosses a gap wider than the footprint on a long edge; the tool cannot).
Pieces graph_components(const Eigen::SparseMatrix<double>& C, const Points& P, double max_length = 0);

// The target mass on each piece (Σ p over its points).
std::vector<double> mass_per_piece(const Pieces& pieces, const Eigen::VectorXd& p);

}  // namespace tec
