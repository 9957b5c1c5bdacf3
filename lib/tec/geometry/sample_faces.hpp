#pragma once
// A mesh's faces sampled into a cloud of even density. Coverage counts points: on a mesh whose
// vertices crowd in places (a CAD export's fans of slivers, fine fillets beside coarse faces) a
// footprint over a crowded spot counts for many times its area, and the vertices alone leave
// large triangles nearly empty. Sampled faces hold points in proportion to area.
#include <cstdint>

#include "tec/io/cloud.hpp"

namespace tec::geometry {

// About one point per spacing² of area on every triangle (its count rounded up or down at
// random, so the expected count is exact), uniform on it; normals the face's, turned to agree
// with the mesh's vertex normals where it has them; colours and per-vertex fields interpolated.
// The same mesh, spacing and seed give the same cloud.
Cloud sample_faces(const Cloud& mesh, double spacing, std::uint64_t seed);

// How unevenly a mesh's vertices are spread: the 99th over the 1st percentile of the vertices'
// lumped areas (a third of each adjacent triangle's; percentiles, so that a few odd vertices
// do not decide). 1 for an even mesh; 0 without faces.
double vertex_area_spread(const Cloud& mesh);

}  // namespace tec::geometry
