#pragma once
#include <string>

namespace tec::io {

enum class Format { unknown, ply, hdf5, pcd, xyz, csv, obj, stl, off, gltf, glb };

const char* format_name(Format f);
Format format_from_name(const std::string& name);  // "ply", "h5", "hdf5", "pcd", "obj", …
Format format_from_extension(const std::string& path);
// From the first bytes: PLY, HDF5, PCD, glTF/GLB, OFF, STL and OBJ have recognisable starts.
Format sniff_format(const std::string& head);
bool is_mesh_format(Format f);  // read through assimp

}  // namespace tec::io
