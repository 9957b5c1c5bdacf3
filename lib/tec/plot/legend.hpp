#pragma once
// The legend of a figure: one row per series (its line, dash and marker, then its label),
// placed where no drawn point falls.
#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tec/plot/frame.hpp"
#include "tec/plot/series.hpp"
#include "tec/plot/style.hpp"

namespace tec::plot {

// Legend: one row per series (its line, dash and marker, then its label), in the corner of
// the plot where no drawn point falls, else outside on the right.
struct LegendEntry {
  std::string label;
  Series style;
  bool line = true, dot = true;
};
struct Legend {
  std::vector<LegendEntry> entries;
  double font = 8;
  int columns = 1;  // more under the plot
  double row() const { return 1.35 * font; }
  double swatch() const { return 2.4 * font; }
  // One entry's width (the widest), a column's.
  double width(cairo_t* cr) const;
  std::size_t rows() const { return (entries.size() + std::size_t(columns) - 1) / std::size_t(columns); }
  double height() const { return double(rows()) * row() + 0.5 * font; }
  void draw(cairo_t* cr, const Box2& b) const;
};

using Curves = std::vector<std::vector<Eigen::Vector2d>>;  // what is drawn, in points on the page

// How many drawn points (segments sampled every half point) fall in b grown by `pad`.
std::size_t hits(const Curves& curves, const Box2& b, double pad);

// Places the legend: the first free corner (upper right, upper left, lower right, lower left),
// else outside on the right (the frame narrows; `curves` gives what is drawn for a frame), or
// below the plot in columns when the right would leave the plot under 55 % of the page.
FigureLayout place_legend(cairo_t* cr, Frame& f, Legend& legend, const std::function<Curves(const Frame&)>& curves,
                          double pad);

}  // namespace tec::plot
