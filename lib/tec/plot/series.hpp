#pragma once
// What tells the series of a figure apart: Okabe & Ito's colour-blind-safe palette, and a dash
// and a marker per series so curves that lie on each other stay apart in grey print too.
#include <cairo.h>

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace tec::plot {

enum class Marker { circle, square, triangle, diamond, cross, plus };

struct Series {
  Eigen::Vector3d color;
  std::vector<double> dash;
  Marker marker;
};
// The g-th series' colour, dash and marker.
Series series(std::size_t g);

// A filled (or, for cross and plus, stroked) marker of radius r at (x, y).
void marker(cairo_t* cr, Marker m, double x, double y, double r);

}  // namespace tec::plot
