#pragma once
// The local stages of the robust point-cloud Laplacian (Sharp & Crane 2020, as in the
// robust_laplacian package): k nearest neighbours, PCA normals, tangent-plane coordinates
// and the Delaunay fan of triangles around each point. Their union is the triangle soup
// the tufted Laplacian is built on.
#include <array>
#include <cstdint>
#include <vector>

#include "tec/io/cloud.hpp"

namespace tec::laplace {

// Which behaviour to follow where the reference implementation is flawed.
enum class Compat {
  none,              // correct: translation-invariant normals, wrap-around boundary gap detected
  robust_laplacian,  // robust_laplacian 1.1.0 bit for bit: centroid divided by k+1, wrap gap missed
};

using Triangle = std::array<std::uint32_t, 3>;

// k nearest neighbours of every point, the point itself excluded (when more than k+1 points
// coincide and it is not among them, the farthest is dropped instead): row i of the N×k
// table, nearest first. Requires k+1 <= N.
std::vector<std::uint32_t> nearest_neighbors(const Points& p, int k);

// Unit normal per point: the direction of least spread of its neighbours around their centroid.
Points neighbor_normals(const Points& p, const std::vector<std::uint32_t>& nbr, int k, Compat compat);

struct FanResult {
  std::vector<Triangle> triangles;   // (point, leg s, leg e) in emission order, point by point
  std::vector<std::uint8_t> boundary;  // 1 where the fan does not close (an angular gap ≥ π)
};

// Delaunay fans around each point in its tangent plane.
FanResult delaunay_fans(const Points& p, const Points& normals, const std::vector<std::uint32_t>& nbr, int k,
                        Compat compat);

}  // namespace tec::laplace
