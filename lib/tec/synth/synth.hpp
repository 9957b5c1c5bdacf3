#pragma once
// Surfaces with known geometry for tests and demos: exact normals, known area, and (for the
// closed forms that exist) the Laplace–Beltrami spectrum, optionally degraded the way an
// RGB-D capture is (single view, depth noise, uneven density, outliers) and painted with a
// red target like the paper's marker.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

#include "tec/io/cloud.hpp"

namespace tec::synth {

// corner: the inside of a box's corner (three square faces of side `size` meeting at the
// origin); saddle: z = (x² − y²) / (2 radius) over a square of side `size`; strip: a `size` ×
// `width` rectangle; box: a closed block `size` × `size` × `height` (z from 0), its twelve edges
// 90° convex creases (a machined part); step: the box with its half x > 0 lowered to height / 2
// (convex creases and a concave one); can: a cylinder with its two caps; rounded: the box with
// every edge a fillet of `radius`; channel: an open U profile, a floor `width` wide between two
// walls `height` high, `size` long (solids.hpp).
enum class Shape { sphere, hemisphere, cylinder, square, disk, torus, corner, saddle, strip, box, step, can, rounded, channel };
enum class Sampling { uniform, uneven, regular };
enum class Target { none, x, disk, stripes };

struct Options {
  Shape shape = Shape::sphere;
  std::size_t n = 2000;
  double radius = 0.05;        // sphere, hemisphere, cylinder, disk; torus: tube centre circle
  double height = 0.1;         // cylinder
  double size = 0.2;           // square side
  double tube_radius = 0.02;   // torus
  double width = 0.03;         // strip
  Sampling sampling = Sampling::uniform;
  double uneven_ratio = 4.0;   // uneven: density ratio between the two ends along x
  double noise = 0.0;          // std of the offset along the normal (m)
  std::optional<Eigen::Vector3d> view;  // partial capture: keep points facing a camera looking along view
  double outliers = 0.0;       // outliers added, as a fraction of n, uniform in the enlarged bounding box
  int holes = 0;               // holes cut into the surface: balls of hole_radius around seeded surface points
  double hole_radius = 0.01;
  // Captures in pieces. cut: a slab this wide removed across x at the middle of the surface's
  // x range (an object in two pieces `cut` apart); dropouts: bands `dropout_width` wide
  // removed where a depth camera loses returns (slabs through seeded surface points, across
  // seeded directions); occluder: a ball (x, y, z, radius) between the camera (--view) and the
  // surface, whose shadow is removed.
  double cut = 0;
  int dropouts = 0;
  double dropout_width = 0.01;
  std::optional<Eigen::Vector4d> occluder;
  Target target = Target::none;
  std::optional<Eigen::Vector3d> target_at;  // centre of the target (projected onto the surface)
  double target_size = 0.0;    // half-extent of the target (m); 0: half the shape's scale
  std::uint64_t seed = 1;
  // The solids (box, step, can) as a closed triangle mesh instead of a cloud: about n vertices,
  // shared along the creases; --sampling uneven grades the triangles by uneven_ratio along
  // every axis (a CAD export's uneven triangles), otherwise they are even.
  bool mesh = false;
};

std::optional<Shape> parse_shape(const std::string& s);
std::optional<Sampling> parse_sampling(const std::string& s);
std::optional<Target> parse_target(const std::string& s);
const char* shape_name(Shape s);

// Points, exact normals (zero for outliers), colours (target red 255,0,0, surface grey
// 160,160,160, outliers black), and fields "target" (painted mask) and "outlier".
Cloud generate(const Options& o);

// Known geometry: area, and the first k Laplace–Beltrami eigenvalues with Neumann boundary
// conditions where a closed form exists (not for a partial view or the torus). They are those
// of the clean surface: noise and outliers are what a Laplacian has to be robust to.
nlohmann::json analytic(const Options& o, int k);
std::vector<double> analytic_eigenvalues(const Options& o, int k);  // empty if none
double area(const Options& o);

}  // namespace tec::synth
