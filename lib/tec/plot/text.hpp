#pragma once
// Text on a figure: markup with sub- and superscripts (style.hpp's kSub, kSup), measured,
// drawn aligned and turned, shrunk to fit.
#include <cairo.h>

#include <string>
#include <vector>

namespace tec::plot {

// Text with kSub / kSup before a word (or a {group}) as sub- and superscripts: pieces at
// their sizes and rises.
struct Piece {
  std::string s;
  int level = 0;  // -1 sub, 0 base, 1 super
};
std::vector<Piece> pieces(const std::string& markup);

struct TextSize {
  double width = 0, ascent = 0, descent = 0;
};
TextSize measure(cairo_t* cr, const std::string& markup, double size);

// Draws markup with its box aligned at (x, y): align 0 left/top, 0.5 centre, 1 right/bottom
// (vertically by ascent + descent); `angle` turns it about (x, y).
void text(cairo_t* cr, double x, double y, const std::string& markup, double size, double align_x = 0,
          double align_y = 0, double angle = 0);

// A number in four significant digits.
std::string short_number(double v);

// The size at which markup fits `room` (down to 60 % of `size`; past that it overflows, which
// the figure's size or a shorter label fixes).
double fit(cairo_t* cr, const std::string& markup, double size, double room);

}  // namespace tec::plot
