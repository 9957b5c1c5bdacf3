#pragma once
// The tufted Laplacian of a triangle soup (Sharp & Crane 2020): intrinsic mollification, the
// tufted cover (every face doubled, faces around each edge glued front to back in angular
// order), intrinsic Delaunay flips, then the cotan weak Laplacian C and lumped mass M.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/SparseCore>

#include "tec/io/cloud.hpp"
#include "tec/laplace/fans.hpp"

namespace tec::laplace {

struct TuftedOptions {
  double mollify_factor = 1e-5;  // δ = factor × mean edge length
  double scale = 0.5;            // ½ for the two sheets; clouds add ⅓ for the triple soup
  double delaunay_eps = 1e-6;    // flip while the cotan weight sum < −eps
  bool flip = true;              // false: the plain cotan Laplacian of the cover
  bool keep_faces = false;       // also return the intrinsic triangulation (Operator::faces)
};

// The cover's faces after the flips: intrinsic triangles, known by their vertices and edge
// lengths only (edge k from vertex k to vertex k+1). What gradients and divergences consistent
// with C are taken on (the heat method's geodesics).
struct IntrinsicFaces {
  std::vector<std::array<std::uint32_t, 3>> vertices;
  std::vector<std::array<double, 3>> lengths;
  double scale = 1;  // the factor C and M carry (the sheets, and a cloud's triple soup)
};

struct TuftedStats {
  std::size_t faces = 0, soup_edges = 0, cover_edges = 0, flips = 0;
  double mean_edge_length = 0, mollify_epsilon = 0;
  double seconds_cover = 0, seconds_flips = 0, seconds_assembly = 0;
};

struct Operator {
  Eigen::SparseMatrix<double> C;  // weak Laplacian, symmetric positive semidefinite
  Eigen::VectorXd M;              // lumped mass (diagonal)
  std::vector<std::uint8_t> unreferenced;  // 1 for points in no triangle (C_ii = 1, M_ii = 1e-3 min M)
  std::size_t unreferenced_count = 0;
  int components = 0;             // connected components of the referenced points
  TuftedStats stats;
  IntrinsicFaces faces;  // with TuftedOptions::keep_faces
};

Operator tufted_laplacian(const Points& positions, const std::vector<Triangle>& soup, const TuftedOptions& opt);

}  // namespace tec::laplace
