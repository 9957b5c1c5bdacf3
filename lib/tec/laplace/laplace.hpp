#pragma once
// The discrete Laplacian L = M⁻¹C of a captured surface: the robust point-cloud Laplacian of
// Sharp & Crane (2020) — the operator of the robust_laplacian package — for clouds, and the
// tufted or plain cotan Laplacian for meshes.
#include <string>

#include "tec/laplace/fans.hpp"
#include "tec/laplace/tufted.hpp"
#include "tec/core/progress.hpp"

namespace tec::laplace {

struct Options {
  int n_neighbors = 30;
  double mollify_factor = 1e-5;
  Compat compat = Compat::none;
  // Work in a spatially coherent order internally (results in input order). Several times
  // faster on large unordered clouds; off in compat mode, whose processing order is the
  // reference's so that ties resolve the same way.
  bool reorder = true;
  ProgressFn progress;  // told each stage as it starts (knn, normals, fans, operator)
  bool keep_faces = false;  // also the intrinsic triangulation (Result::op.faces), in input order
};

struct Timings {
  double reorder = 0, knn = 0, normals = 0, fans = 0, cover = 0, flips = 0, assembly = 0;
};

struct Result {
  Operator op;                           // C, M, unreferenced points, components
  std::vector<std::uint8_t> boundary;    // clouds: the fan around the point does not close
  std::size_t boundary_count = 0;
  std::size_t duplicates = 0;            // clouds: further copies of a coincident point, unreferenced
  Points normals;                        // clouds: the PCA normals used (sign arbitrary)
  std::vector<Triangle> soup;            // the triangles the operator was built on
  Timings seconds;
};

// Below kParallelPoints points the operator is built on one thread whatever --threads says:
// its loops then last a millisecond or less, and on a shared machine (or a VM whose other vCPU
// the host has taken) every barrier can wait a whole time slice for the second thread: the
// cup's 20 ms Laplacian took 30–45 ms with two threads in such runs, 23 ms with one.
inline constexpr Eigen::Index kParallelPoints = 20000;
// The threads point_cloud_laplacian and mesh_laplacian use for n points.
int construction_threads(Eigen::Index n);

// Default mode treats exact duplicates as unreferenced copies of the first (compat keeps them,
// as the reference does).
Result point_cloud_laplacian(const Points& points, const Options& opt = {});
// Tufted Laplacian on the mesh's own faces (no ⅓: the faces are not a triple soup).
Result mesh_laplacian(const Points& points, const Faces& faces, const Options& opt = {});
// The textbook cotan Laplacian of a mesh (no cover, no flips); wrong on nonmanifold meshes.
Result cotan_laplacian(const Points& points, const Faces& faces);

// Mean distance from each point to its 3 nearest neighbours: the spacing h of τ = α h².
double neighbor_spacing(const Points& points, int k = 3);

}  // namespace tec::laplace
