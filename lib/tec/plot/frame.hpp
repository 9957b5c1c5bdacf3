#pragma once
// The plot frame of a figure with axes: maps data to the page inside margins sized from the
// text; draws the axes, their ticks and labels, and the title.
#include <cairo.h>

#include <string>
#include <vector>

#include "tec/plot/style.hpp"

namespace tec::plot {

// The plot frame: maps data to the page inside margins sized from the text; draws axes,
// ticks, labels.
struct Frame {
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // data range (log10 of it on a log axis)
  double W = 0, H = 0, font = 8;
  double left = 0, right = 0, top = 0, bottom = 0;
  double below = 0;  // room under the x label (a legend there)
  bool log_x = false, log_y = false, x_ticks = true;
  std::string xlabel, ylabel, title;

  // Margins from the widest tick label and the labels present.
  void layout(cairo_t* cr, double extra_right = 0);
  std::vector<std::string> y_labels() const;
  Box2 area() const { return {left, top, W - left - right, H - top - bottom}; }
  void clip(cairo_t* cr) const {
    cairo_save(cr);
    cairo_rectangle(cr, left, top, W - left - right, H - top - bottom);
    cairo_clip(cr);
  }
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (W - left - right); }
  double py(double y) const { return H - bottom - (y - y0) / (y1 - y0) * (H - top - bottom); }
  void axes(cairo_t* cr) const;
};

}  // namespace tec::plot
