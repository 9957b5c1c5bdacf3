#pragma once
// The drawing surface of every figure: points on a page that ends as PNG, PDF or SVG bytes,
// and the colour and dash of the pen.
#include <cairo.h>

#include <string>
#include <vector>

#include <Eigen/Core>

#include "tec/io/atomic.hpp"
#include "tec/plot/style.hpp"

namespace tec::plot {

// Cairo's SVG surface draws text as glyph outlines. An SVG canvas collects the text instead,
// as <text> elements (a reader can search, select and edit them) added before </svg>.
struct SvgText {
  double x, y, angle_deg, size;
  std::string s;
};
// Where text() puts the text of the SVG canvas being drawn on this thread (none: drawn).
extern thread_local std::vector<SvgText>* svg_text_sink;

// A drawing surface in points that ends as PNG, PDF or SVG bytes, written to `out`
// (committed by its owner).
class Canvas {
 public:
  Canvas(io::AtomicOutput& out, const FigureStyle& style);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }
  const FigureStyle& style() const { return style_; }
  // Ends the drawing and writes its bytes to the output.
  void finish();

 private:
  io::AtomicOutput& out_;
  std::string path_, bytes_;
  FigureStyle style_;
  bool png_ = false, svg_ = false;
  std::vector<SvgText> texts_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

void set_color(cairo_t* cr, const Eigen::Vector3d& c, double alpha = 1);
// Dash lengths in units of `scale` points (empty: solid).
void set_dash(cairo_t* cr, const std::vector<double>& d, double scale);

}  // namespace tec::plot
