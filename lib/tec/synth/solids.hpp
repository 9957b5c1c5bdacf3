#pragma once
// Machined solids for tec-synth: closed surfaces made of flat and cylindrical patches that meet
// at sharp creases — a box (twelve 90° convex edges), a stepped block (convex edges and one
// concave one, where the riser meets the lower top), a can (a cylinder with its two caps: two
// circular 90° convex edges) — sampled as clouds or meshed with triangles of uneven sizes, as
// a CAD export is.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tec/io/cloud.hpp"

namespace tec::synth {

// One patch of a solid's surface: a rectangle o + a·U + b·V, a disk of `radius` about o (a cap),
// a cylinder's side of `radius` about the z axis from z = o.z() to o.z() + height, a quarter
// tube (a fillet along an edge: axis o + b·V, radius `radius`, from direction U to direction
// n), or an eighth of a ball (a rounded corner: centre o, the octant of the signs in U);
// (a, b) ∈ [0, 1]².
struct Patch {
  enum Kind { rect, cap, side, tube, ball } kind = rect;
  Eigen::Vector3d o = Eigen::Vector3d::Zero(), U = Eigen::Vector3d::Zero(), V = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  // outward (rect, cap)
  double radius = 0, height = 0;
  double area() const;
  // The point at (a, b) and the outward normal there; uniform in area for uniform (a, b).
  void at(double a, double b, Eigen::Vector3d& p, Eigen::Vector3d& normal) const;
};

// rounded: the box with every edge a fillet of `radius` (and every corner a ball's eighth);
// channel: an open U profile of sheet metal — a floor `width` wide and two walls `height` high,
// `size` long along y, normals into the channel (the side a tool works on).
enum class SolidKind { box, step, can, rounded, channel };

// The patches of a solid of side `size` (box, step, rounded; the can's diameter is 2 radius)
// and `height`, z from 0. The stepped block's half x > 0 is lowered to height / 2.
std::vector<Patch> solid_patches(SolidKind kind, double size, double height, double radius, double width = 0);
double solid_area(const std::vector<Patch>& patches);

// A patch drawn in proportion to its area, from a uniform r ∈ [0, 1).
std::size_t pick_patch(const std::vector<Patch>& patches, double r);

// A lattice on every patch at one spacing (the regular sampling).
void solid_lattice(const std::vector<Patch>& patches, std::size_t n, std::vector<Eigen::Vector3d>& points,
                   std::vector<Eigen::Vector3d>& normals);

// A closed triangle mesh of the solid with about n vertices, its patches meeting in shared
// vertices along the creases. The node spacing along every axis (and the can's angle and
// radius) grows geometrically by `grading` from one end to the other, so triangles differ in
// size by up to grading² in area and in shape by up to grading in aspect ratio (1: even).
// Vertex normals: the mean of the adjacent faces' (a crease vertex's lies between its faces).
void solid_mesh(SolidKind kind, double size, double height, double radius, std::size_t n, double grading, Points& points,
                Points& normals, Faces& faces);

}  // namespace tec::synth
