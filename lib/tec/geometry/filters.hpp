#pragma once
// Clean-up before an operator is built: voxel averaging (as the paper's capture pipeline
// does), exact duplicates, non-finite points, statistical outliers. Each returns a new cloud
// and leaves every per-point attribute aligned with the points kept.
#include <cstdint>
#include <vector>

#include "tec/io/cloud.hpp"

namespace tec {

// The points listed, in that order, with their colours, normals and fields. Faces are dropped.
Cloud subset(const Cloud& c, const std::vector<std::uint32_t>& keep);

// One point per occupied voxel of edge `voxel`: the mean position, normal, colour (rounded)
// and field values of its points. The grid is anchored as Open3D's voxel_down_sample anchors
// it (at the bounding box minimum less half a voxel), so the paper's 3 mm clouds come out
// as the same set of points; output ordered by voxel index (x, then y, then z), where
// Open3D's order is that of a hash table.
Cloud voxel_average(const Cloud& c, double voxel);

// Drops every point that repeats an earlier point's exact coordinates.
Cloud remove_duplicates(const Cloud& c, std::size_t& removed);

// Drops points with a NaN or infinite coordinate.
Cloud remove_nonfinite(const Cloud& c, std::size_t& removed);

// Drops points whose mean distance to their k nearest neighbours exceeds the mean of that
// quantity by more than std_ratio standard deviations (PCL's StatisticalOutlierRemoval rule).
Cloud remove_statistical_outliers(const Cloud& c, int k, double std_ratio, std::size_t& removed);

}  // namespace tec
