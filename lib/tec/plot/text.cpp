#include "tec/plot/text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "tec/core/strings.hpp"
#include "tec/plot/canvas.hpp"
#include "tec/plot/style.hpp"

namespace tec::plot {

std::vector<Piece> pieces(const std::string& markup) {
  std::vector<Piece> out{{"", 0}};
  for (std::size_t i = 0; i < markup.size();) {
    const char c = markup[i];
    if ((c == kSub || c == kSup) && i + 1 < markup.size() && markup[i + 1] != ' ') {
      std::string inner;
      std::size_t j = i + 1;
      if (markup[j] == '{') {
        const std::size_t close = markup.find('}', j);
        inner = markup.substr(j + 1, close == std::string::npos ? std::string::npos : close - j - 1);
        j = close == std::string::npos ? markup.size() : close + 1;
      } else {
        // One word (a UTF-8 sequence counts as a letter) or a signed number.
        while (j < markup.size() && (std::isalnum(static_cast<unsigned char>(markup[j])) || (markup[j] & 0x80) ||
                                     (j == i + 1 && markup[j] == '-')))
          ++j;
        inner = markup.substr(i + 1, j - i - 1);
      }
      out.push_back({inner, c == kSub ? -1 : 1});
      out.push_back({"", 0});
      i = j;
      continue;
    }
    out.back().s += c;
    ++i;
  }
  return out;
}

TextSize measure(cairo_t* cr, const std::string& markup, double size) {
  TextSize t;
  cairo_font_extents_t fe;
  for (const Piece& p : pieces(markup)) {
    const double ps = p.level ? 0.7 * size : size;
    cairo_set_font_size(cr, ps);
    cairo_text_extents_t e;
    cairo_text_extents(cr, p.s.c_str(), &e);
    t.width += e.x_advance;
  }
  cairo_set_font_size(cr, size);
  cairo_font_extents(cr, &fe);
  t.ascent = fe.ascent;
  t.descent = fe.descent;
  return t;
}

void text(cairo_t* cr, double x, double y, const std::string& markup, double size, double align_x,
          double align_y, double angle) {
  const TextSize t = measure(cr, markup, size);
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  double pen = -align_x * t.width;
  const double baseline = -align_y * (t.ascent + t.descent) + t.ascent;
  for (const Piece& p : pieces(markup)) {
    const double ps = p.level ? 0.7 * size : size;
    const double rise = p.level < 0 ? 0.22 * size : p.level > 0 ? -0.38 * size : 0;
    cairo_set_font_size(cr, ps);
    if (svg_text_sink) {
      double dx = pen, dy = baseline + rise;
      cairo_user_to_device(cr, &dx, &dy);
      if (!p.s.empty()) svg_text_sink->push_back({dx, dy, angle * 180 / M_PI, ps, p.s});
    } else {
      cairo_move_to(cr, pen, baseline + rise);
      cairo_show_text(cr, p.s.c_str());
    }
    cairo_text_extents_t e;
    cairo_text_extents(cr, p.s.c_str(), &e);
    pen += e.x_advance;
  }
  cairo_restore(cr);
  cairo_set_font_size(cr, size);
}

std::string short_number(double v) { return format_significant(v, 4); }

double fit(cairo_t* cr, const std::string& markup, double size, double room) {
  const double w = measure(cr, markup, size).width;
  return w <= room ? size : std::max(0.6 * size, size * room / w);
}

}  // namespace tec::plot
