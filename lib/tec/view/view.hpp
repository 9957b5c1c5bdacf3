#pragma once
// One self-contained HTML page of a tec file: the cloud coloured by its fields, a coverage
// run's path with a time slider replaying the coverage, L⊥, the metric curve, parameters and
// history. The viewer's script (three.js bundled at build time) and the data (binary,
// base64) are embedded: the page loads nothing.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "tec/io/h5.hpp"

namespace tec::view {

struct Options {
  std::size_t max_points = 200000;  // above this, every k-th point is shown (stated on the page)
  std::string field;                // the field shown first (default: target, else the first)
  std::string title;                // default: the file's name
  int agent = 0;                    // which agent's path
};

// RFC 4648 base64 with padding.
std::string base64(const void* data, std::size_t bytes);

// The data the page embeds (#tec-data), from a tec HDF5 file: points, colours, target,
// coverage, potential, source, remaining dirt, /fields/*, and of a coverage run its path,
// normals, footprint touches per step and ε. `name` is what the page and errors call it.
// With `track` (a tec-track simulate log of that run): the sponge's true contact points too,
// mapped back onto the cloud by the log's object pose.
nlohmann::json page_data(const h5::File& f, const std::string& name, const Options& o, const h5::File* track = nullptr);

// The whole page: `script` is the viewer bundle, `notices` the bundled libraries' licences.
std::string page(const nlohmann::json& data, const std::string& script, const std::string& notices, const std::string& title);

}  // namespace tec::view
