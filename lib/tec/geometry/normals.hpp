#pragma once
// Normals for a cloud that has none: the principal axis of least spread of each point's k
// nearest neighbours, oriented consistently by a walk over the neighbour graph (each point
// turned to agree with the one it was reached from, Hoppe et al. 1992's propagation without
// the spanning tree), every walk starting at its most level point turned toward `up`.
#include <Eigen/Core>

#include "tec/io/cloud.hpp"

namespace tec {

Points estimate_normals(const Points& points, int k = 16, const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

}  // namespace tec
