#pragma once
// The principal axes of a cloud: the eigenvectors of its scatter about the centroid, columns
// in ascending order of spread (col(0) the least: a view direction; col(2) the most: up).
#include <Eigen/Eigenvalues>

#include "tec/io/cloud.hpp"

namespace tec {

inline Eigen::Matrix3d principal_axes(const Points& points) {
  const Eigen::RowVector3d mean = points.colwise().mean();
  const Eigen::Matrix3d scatter = (points.rowwise() - mean).transpose() * (points.rowwise() - mean);
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors();
}

}  // namespace tec
