#pragma once
// A cloud file's per-point data beyond the cloud itself: what tec-convert carries from an
// HDF5 file into a cloud format as fields, and what it names as not carried.
#include <string>
#include <vector>

#include "tec/io/cloud.hpp"
#include "tec/io/h5.hpp"

namespace tec::io {

struct Carried {
  std::vector<std::string> fields;   // the fields made, in order
  std::vector<std::string> dropped;  // "PATH (shape)": not per point, so not carried
};

// The per-point datasets of `f` outside the cloud's own (/points, /normals, /colors, /faces,
// /fields): any numeric dataset whose first dimension is the number of points, as fields named
// by path (/target/p → target_p; an (N,k) dataset → k fields NAME_0 … NAME_{k-1}). Datasets
// under a path in `drop` are skipped silently; the rest are reported in `dropped`. Exit::data
// if a made name is already a field.
Carried carry_per_point(const h5::File& f, Cloud& c, const std::vector<std::string>& drop);

// The cloud's own datasets (/points, /normals, /colors, /faces, /fields and below), which
// read_cloud_h5 turns into the Cloud.
bool is_cloud_dataset(const std::string& path);

}  // namespace tec::io
