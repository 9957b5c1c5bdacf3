#include "tec/eval/plot.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <functional>
#include <cmath>
#include <numeric>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/eval/aggregate.hpp"
#include "tec/geometry/axes.hpp"
#include "tec/geometry/kdtree.hpp"

#include <Eigen/Eigenvalues>
#include <limits>
#include "tec/io/atomic.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/format.hpp"
#include "tec/target/build.hpp"

namespace tec::eval {

FigureStyle FigureStyle::parse(const std::string& size, double font_pt, double dpi) {
  FigureStyle s;
  if (!(font_pt > 0 && font_pt < 200)) fail(Exit::usage, "", "--font-size must be between 0 and 200 points");
  if (!(dpi >= 10 && dpi <= 2400)) fail(Exit::usage, "", "--dpi must be between 10 and 2400");
  s.font_pt = font_pt;
  s.dpi = dpi;
  if (size.empty()) return s;
  std::string spec = size, unit = "in";
  for (const char* u : {"in", "cm", "mm", "pt"}) {
    const std::size_t n = std::char_traits<char>::length(u);
    if (spec.size() > n && spec.compare(spec.size() - n, n, u) == 0) {
      unit = u;
      spec = spec.substr(0, spec.size() - n);
    }
  }
  const double per = unit == "in" ? 72 : unit == "cm" ? 72 / 2.54 : unit == "mm" ? 72 / 25.4 : 1;
  double w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(spec.c_str(), "%lf,%lf%c", &w, &h, &extra) != 2 || !(w > 0) || !(h > 0))
    fail(Exit::usage, "", "--size '" + size + "': want W,H with a unit in, cm, mm or pt (3.5,2.5in)");
  s.width_pt = w * per;
  s.height_pt = h * per;
  if (s.width_pt < 36 || s.height_pt < 36 || s.width_pt > 14400 || s.height_pt > 14400)
    fail(Exit::usage, "", "--size '" + size + "': a figure is 0.5 to 200 inches a side");
  return s;
}

nlohmann::json FigureStyle::to_json() const {
  return {{"width_in", width_pt / 72}, {"height_in", height_pt / 72}, {"font_pt", font_pt}, {"dpi", dpi}};
}

nlohmann::json FigureLayout::to_json() const {
  nlohmann::json j = {{"width_pt", width_pt}, {"height_pt", height_pt},
                      {"plot", {plot.x, plot.y, plot.w, plot.h}}};
  if (legend.w > 0) j["legend"] = {{"place", legend_place}, {"box", {legend.x, legend.y, legend.w, legend.h}}};
  return j;
}

std::string display_label(const std::string& raw) {
  const std::string& s = raw;
  // A group's label "k=v,k2=v2" (tec-eval --group-by; tec-collect's "k=v k2=v2"):
  // "k = v, k2 = v2", a tag by its value.
  const auto is_key = [](const std::string& k) {
    return !k.empty() && std::all_of(k.begin(), k.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; });
  };
  if (s.find('=') != std::string::npos) {
    std::string out;
    bool all_pairs = true;
    for (std::string_view part : split_tokens(s, ", ")) {
      const std::size_t eq = part.find('=');
      if (eq == std::string_view::npos || !is_key(std::string(part.substr(0, eq)))) {
        all_pairs = false;
        break;
      }
      const std::string k(part.substr(0, eq)), v(part.substr(eq + 1));
      out += (out.empty() ? "" : ", ") + (k == "tag" ? v : display_label(k) + " = " + v);
    }
    if (all_pairs) return out;
  }
  // Whole words only: "us" in "status" stays.
  static const std::pair<const char*, const char*> words[] = {
      {"epsilon_p", "ε\x01p"}, {"epsilon", "ε"}, {"alpha", "α"},   {"tau", "τ"},     {"lambda", "λ"},
      {"sigma", "σ"},         {"us", "µs"},    {"r_a", "r\x01" "a"}, {"n_M", "n\x01M"}, {"n_P", "n\x01P"}};
  std::string out;
  std::size_t i = 0;
  const auto word_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  while (i < s.size()) {
    if (!word_char(s[i])) {
      out += s[i++];
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && word_char(s[j])) ++j;
    const std::string w = s.substr(i, j - i);
    std::string r = w;
    for (const auto& [from, to] : words)
      if (w == from) r = to;
    out += r;
    i = j;
  }
  return out;
}

namespace {

// Cairo's SVG surface draws text as glyph outlines. An SVG canvas collects the text instead,
// as <text> elements (a reader can search, select and edit them) added before </svg>.
struct SvgText {
  double x, y, angle_deg, size;
  std::string s;
};
thread_local std::vector<SvgText>* svg_text_sink = nullptr;

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// A drawing surface in points that ends as PNG, PDF or SVG bytes, written to `out`
// (committed by its owner).
class Canvas {
 public:
  Canvas(io::AtomicOutput& out, const FigureStyle& style) : out_(out), path_(out.path()), style_(style) {
    const std::string ext = to_lower(path_.substr(path_.find_last_of('.') + 1));
    const double w = style.width_pt, h = style.height_pt;
    if (ext == "svg") {
      surface_ = cairo_svg_surface_create_for_stream(append, &bytes_, w, h);
      svg_ = true;
      svg_text_sink = &texts_;
    } else if (ext == "pdf") {
      surface_ = cairo_pdf_surface_create_for_stream(append, &bytes_, w, h);
      // Same inputs, same bytes: no creation date in the file.
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "tec");
    } else if (ext == "png") {
      png_ = true;
      const double k = style.dpi / 72;
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, int(std::lround(w * k)), int(std::lround(h * k)));
    } else {
      fail(Exit::usage, path_, "figures are .png, .pdf or .svg");
    }
    cr_ = cairo_create(surface_);
    if (png_) cairo_scale(cr_, style.dpi / 72, style.dpi / 72);
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_paint(cr_);
    // DejaVu Sans has ε, α, µ, ², ₚ (Debian's fonts-dejavu-core); fontconfig falls back otherwise.
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, style.font_pt);
  }
  ~Canvas() {
    if (svg_text_sink == &texts_) svg_text_sink = nullptr;
    if (cr_) cairo_destroy(cr_);
    if (surface_) cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;
  cairo_t* cr() { return cr_; }
  const FigureStyle& style() const { return style_; }
  void finish() {
    cairo_destroy(cr_);
    cr_ = nullptr;
    if (png_ && cairo_surface_write_to_png_stream(surface_, append, &bytes_) != CAIRO_STATUS_SUCCESS)
      fail(Exit::io, path_, "cannot encode the PNG");
    cairo_surface_finish(surface_);
    if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) fail(Exit::io, path_, "cannot draw the figure");
    cairo_surface_destroy(surface_);
    surface_ = nullptr;
    if (svg_) {
      svg_text_sink = nullptr;
      std::string t = "<g font-family=\"DejaVu Sans, sans-serif\" fill=\"#000\">\n";
      char buf[160];
      for (const SvgText& x : texts_) {
        std::snprintf(buf, sizeof buf, "<text x=\"%.3f\" y=\"%.3f\" font-size=\"%.3f\"", x.x, x.y, x.size);
        t += buf;
        if (x.angle_deg != 0) {
          std::snprintf(buf, sizeof buf, " transform=\"rotate(%.3f %.3f %.3f)\"", x.angle_deg, x.x, x.y);
          t += buf;
        }
        t += ">" + xml_escape(x.s) + "</text>\n";
      }
      t += "</g>\n";
      const std::size_t end = bytes_.rfind("</svg>");
      if (end == std::string::npos) fail(Exit::io, path_, "cannot draw the figure (no </svg> from cairo)");
      bytes_.insert(end, t);
    }
    out_.write(bytes_);
  }

 private:
  io::AtomicOutput& out_;
  std::string path_, bytes_;
  FigureStyle style_;
  bool png_ = false, svg_ = false;
  std::vector<SvgText> texts_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

// Text with kSub / kSup before a word (or a {group}) as sub- and superscripts: pieces at
// their sizes and rises.
struct Piece {
  std::string s;
  int level = 0;  // -1 sub, 0 base, 1 super
};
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

struct TextSize {
  double width = 0, ascent = 0, descent = 0;
};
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

// Draws markup with its box aligned at (x, y): align 0 left/top, 0.5 centre, 1 right/bottom
// (vertically by ascent + descent); `angle` turns it about (x, y).
void text(cairo_t* cr, double x, double y, const std::string& markup, double size, double align_x = 0,
          double align_y = 0, double angle = 0) {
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

// The size at which markup fits `room` (down to 60 % of `size`; past that it overflows, which
// the figure's size or a shorter label fixes).
double fit(cairo_t* cr, const std::string& markup, double size, double room) {
  const double w = measure(cr, markup, size).width;
  return w <= room ? size : std::max(0.6 * size, size * room / w);
}

// "Nice" tick values covering [lo, hi], and the step between them.
std::vector<double> ticks(double lo, double hi, double* step_out = nullptr, int target = 5) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target, mag = std::pow(10, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3 ? 2 * mag : raw / mag < 7 ? 5 * mag : 10 * mag;
  if (step_out) *step_out = step;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0 : v);
  return t;
}

// v as m×10^k (k the decade of v), "10^k" alone when m is 1: the one form of a number too
// large or too small for plain digits on any axis.
std::string times_power_of_ten(double v) {
  const int k = int(std::floor(std::log10(std::abs(v))));
  const std::string m = format_significant(v / std::pow(10.0, k), 3);
  return (m == "1" ? "" : m + "×") + "10" + std::string(1, kSup) + "{" + std::to_string(k) + "}";
}

// Labels of linear ticks: one number of decimals for the whole axis (0.5, 1.0, 1.5), plain up
// to 10⁵, then mantissa × 10^k.
std::string tick_label(double v, double step) {
  if (v != 0 && (std::abs(v) >= 1e5 || std::abs(step) < 1e-4)) return times_power_of_ten(v);
  const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
  const std::string s = format_fixed(v, decimals);
  return s.find_first_not_of("-0.") == std::string::npos ? s.substr(s[0] == '-' ? 1 : 0) : s;
}

// Ticks of a log10 axis: labelled decades (10^k), unlabelled 2 and 5 between them when the
// range spans fewer than three; at least the two ends when it spans less than one decade.
struct LogTick {
  double at;  // log10 of the value
  bool major;
  bool plain = false;  // labelled with the 2s and 5s: every label a plain number (50, 100, 200)
};
std::vector<LogTick> log_ticks(double lo, double hi) {
  std::vector<LogTick> t;
  const bool fine = hi - lo < 3;
  for (double d = std::floor(lo); d <= hi + 1e-9; d += 1)
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double v = d + std::log10(m);
      if (v >= lo - 1e-9 && v <= hi + 1e-9) t.push_back({v, m == 1});
    }
  if (std::count_if(t.begin(), t.end(), [](const LogTick& k) { return k.major; }) < 2) {
    // Fewer than two decades labelled: the 2s and 5s carry their values too.
    for (LogTick& k : t) k.major = k.plain = true;
    if (t.empty()) t = {{lo, true, true}, {hi, true, true}};
  }
  return t;
}
std::string log_label(double at, bool plain = false) {
  const double r = std::round(at);
  if (std::abs(at - r) < 1e-9 && !(plain && r >= -3 && r < 5))
    return "10" + std::string(1, kSup) + "{" + std::to_string(int(r)) + "}";
  // 2 and 5 between decades: plain from 0.001 to 50000 (no "5e+03"), else m×10^k.
  const double v = std::pow(10.0, at);
  const int k = int(std::floor(at + 1e-9));
  if (k >= 0 && k < 5) return format_fixed(v, 0);
  if (k >= -3 && k < 0) return format_significant(v, 3);
  return times_power_of_ten(v);
}

// Okabe & Ito's colour-blind-safe palette, and a dash and a marker per series so curves that
// lie on each other stay apart in grey print too.
const Eigen::Vector3d kPalette[] = {{0.0, 0.447, 0.698}, {0.835, 0.369, 0.0},   {0.0, 0.620, 0.451},
                                    {0.800, 0.475, 0.655}, {0.902, 0.624, 0.0}, {0.337, 0.706, 0.914},
                                    {0.0, 0.0, 0.0},       {0.941, 0.894, 0.259}};
const std::vector<double> kDashes[] = {{}, {4, 2}, {1, 1.6}, {5, 1.6, 1, 1.6}, {8, 2.5}, {2.5, 2.5}};
enum class Marker { circle, square, triangle, diamond, cross, plus };

struct Series {
  Eigen::Vector3d color;
  std::vector<double> dash;
  Marker marker;
};
Series series(std::size_t g) {
  return {kPalette[g % 8], kDashes[g % 6], Marker(g % 6)};
}

void set_color(cairo_t* cr, const Eigen::Vector3d& c, double alpha = 1) { cairo_set_source_rgba(cr, c[0], c[1], c[2], alpha); }
void set_dash(cairo_t* cr, const std::vector<double>& d, double scale) {
  std::vector<double> s;
  for (double v : d) s.push_back(v * scale);
  cairo_set_dash(cr, s.data(), int(s.size()), 0);
}

void marker(cairo_t* cr, Marker m, double x, double y, double r) {
  switch (m) {
    case Marker::circle: cairo_new_sub_path(cr); cairo_arc(cr, x, y, r, 0, 2 * M_PI); cairo_fill(cr); break;
    case Marker::square: cairo_rectangle(cr, x - 0.85 * r, y - 0.85 * r, 1.7 * r, 1.7 * r); cairo_fill(cr); break;
    case Marker::triangle:
      cairo_move_to(cr, x, y - 1.15 * r);
      cairo_line_to(cr, x + r, y + 0.7 * r);
      cairo_line_to(cr, x - r, y + 0.7 * r);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Marker::diamond:
      cairo_move_to(cr, x, y - 1.2 * r);
      cairo_line_to(cr, x + r, y);
      cairo_line_to(cr, x, y + 1.2 * r);
      cairo_line_to(cr, x - r, y);
      cairo_close_path(cr);
      cairo_fill(cr);
      break;
    case Marker::cross:
    case Marker::plus: {
      const double a = m == Marker::cross ? M_PI / 4 : 0;
      cairo_save(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      for (double k : {0.0, M_PI / 2}) {
        cairo_move_to(cr, x + 1.2 * r * std::cos(a + k), y + 1.2 * r * std::sin(a + k));
        cairo_line_to(cr, x - 1.2 * r * std::cos(a + k), y - 1.2 * r * std::sin(a + k));
      }
      cairo_set_line_width(cr, 0.45 * r);
      cairo_stroke(cr);
      cairo_restore(cr);
      break;
    }
  }
}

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
  void layout(cairo_t* cr, double extra_right = 0) {
    double widest = 0;
    for (const std::string& l : y_labels()) widest = std::max(widest, measure(cr, l, font).width);
    left = widest + 0.6 * font + (ylabel.empty() ? 0.4 * font : 1.9 * font);
    bottom = (x_ticks ? 1.6 * font : 0.6 * font) + (xlabel.empty() ? 0.4 * font : 1.5 * font) + below;
    top = title.empty() ? 0.8 * font : 2.0 * font;
    right = 0.9 * font + extra_right;
  }
  std::vector<std::string> y_labels() const {
    std::vector<std::string> out;
    if (log_y) {
      for (const LogTick& t : log_ticks(y0, y1))
        if (t.major) out.push_back(log_label(t.at, t.plain));
    } else {
      double step = 1;
      for (double t : ticks(y0, y1, &step)) out.push_back(tick_label(t, step));
    }
    return out;
  }
  Box2 area() const { return {left, top, W - left - right, H - top - bottom}; }
  void clip(cairo_t* cr) const {
    cairo_save(cr);
    cairo_rectangle(cr, left, top, W - left - right, H - top - bottom);
    cairo_clip(cr);
  }
  double px(double x) const { return left + (x - x0) / (x1 - x0) * (W - left - right); }
  double py(double y) const { return H - bottom - (y - y0) / (y1 - y0) * (H - top - bottom); }
  void axes(cairo_t* cr) const {
    const double tick = 0.35 * font, lw = std::max(0.4, font / 16);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_width(cr, lw);
    cairo_rectangle(cr, left, top, W - left - right, H - top - bottom);
    cairo_stroke(cr);
    const auto ytick = [&](double at, bool major, const std::string& label) {
      cairo_move_to(cr, left - (major ? tick : 0.6 * tick), py(at));
      cairo_line_to(cr, left, py(at));
      cairo_stroke(cr);
      if (!label.empty()) text(cr, left - tick - 0.25 * font, py(at), label, font, 1, 0.5);
    };
    const auto xtick = [&](double at, bool major, const std::string& label) {
      cairo_move_to(cr, px(at), H - bottom);
      cairo_line_to(cr, px(at), H - bottom + (major ? tick : 0.6 * tick));
      cairo_stroke(cr);
      if (!label.empty()) text(cr, px(at), H - bottom + tick + 0.15 * font, label, font, 0.5, 0);
    };
    if (log_y) {
      for (const LogTick& t : log_ticks(y0, y1)) ytick(t.at, t.major, t.major ? log_label(t.at, t.plain) : "");
    } else {
      double step = 1;
      for (double t : ticks(y0, y1, &step)) ytick(t, true, tick_label(t, step));
    }
    if (x_ticks) {
      if (log_x) {
        for (const LogTick& t : log_ticks(x0, x1)) xtick(t.at, t.major, t.major ? log_label(t.at, t.plain) : "");
      } else {
        // As many as fit: labels at least 1.5 font apart on a narrow plot.
        double step = 1;
        std::vector<double> at;
        for (int target = 5; target >= 2; --target) {
          at = ticks(x0, x1, &step, target);
          double widths = 0;
          for (double t : at) widths += measure(cr, tick_label(t, step), font).width + 1.5 * font;
          if (widths <= W - left - right) break;
        }
        for (double t : at) xtick(t, true, tick_label(t, step));
      }
    }
    const double aw = W - left - right, ah = H - top - bottom;
    if (!xlabel.empty()) text(cr, (left + W - right) / 2, H - below - 0.25 * font, display_label(xlabel), fit(cr, display_label(xlabel), font, aw), 0.5, 1);
    if (!ylabel.empty())
      text(cr, 0.3 * font, (top + H - bottom) / 2, display_label(ylabel), fit(cr, display_label(ylabel), font, ah), 0.5, 0, -M_PI / 2);
    if (!title.empty()) text(cr, W / 2, 0.35 * font, display_label(title), fit(cr, display_label(title), 1.1 * font, W - font), 0.5, 0);
  }
};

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
  double width(cairo_t* cr) const {
    double w = 0;
    for (const LegendEntry& e : entries) w = std::max(w, measure(cr, display_label(e.label), font).width);
    return swatch() + 0.5 * font + w + 0.8 * font;
  }
  std::size_t rows() const { return (entries.size() + std::size_t(columns) - 1) / std::size_t(columns); }
  double height() const { return double(rows()) * row() + 0.5 * font; }
  void draw(cairo_t* cr, const Box2& b) const {
    cairo_save(cr);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.92);
    cairo_rectangle(cr, b.x, b.y, b.w, b.h);
    cairo_fill(cr);
    const double column_w = b.w / double(columns);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const LegendEntry& e = entries[i];
      const std::size_t r = i / std::size_t(columns), c = i % std::size_t(columns);
      const double y = b.y + 0.25 * font + (double(r) + 0.5) * row(), x = b.x + 0.4 * font + double(c) * column_w;
      set_color(cr, e.style.color);
      if (e.line) {
        cairo_set_line_width(cr, font / 7);
        set_dash(cr, e.style.dash, font / 8);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x + swatch(), y);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
      if (e.dot) marker(cr, e.style.marker, x + swatch() / 2, y, 0.28 * font);
      cairo_set_source_rgb(cr, 0, 0, 0);
      text(cr, x + swatch() + 0.5 * font, y, display_label(e.label), font, 0, 0.5);
    }
    cairo_restore(cr);
  }
};

using Curves = std::vector<std::vector<Eigen::Vector2d>>;  // what is drawn, in points on the page

// How many drawn points (segments sampled every half point) fall in b grown by `pad`.
std::size_t hits(const Curves& curves, const Box2& b, double pad) {
  std::size_t n = 0;
  const auto in = [&](const Eigen::Vector2d& p) {
    return p.x() >= b.x - pad && p.x() <= b.x + b.w + pad && p.y() >= b.y - pad && p.y() <= b.y + b.h + pad;
  };
  for (const auto& c : curves)
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (in(c[i])) ++n;
      if (i + 1 < c.size()) {
        const Eigen::Vector2d d = c[i + 1] - c[i];
        const int k = int(std::min(4000.0, std::ceil(d.norm() / 0.5)));
        for (int s = 1; s < k; ++s) n += in(c[i] + d * (double(s) / k));
      }
    }
  return n;
}

// Places the legend: the first free corner (upper right, upper left, lower right, lower left),
// else outside on the right (the frame narrows; `curves` gives what is drawn for a frame), or
// below the plot in columns when the right would leave the plot under 55 % of the page.
FigureLayout place_legend(cairo_t* cr, Frame& f, Legend& legend, const std::function<Curves(const Frame&)>& curves,
                          double pad) {
  FigureLayout L;
  L.width_pt = f.W;
  L.height_pt = f.H;
  f.layout(cr);
  L.plot = f.area();
  if (legend.entries.empty()) return L;
  const double w = legend.width(cr), h = legend.height(), inset = 0.4 * f.font;
  const Box2 a = f.area();
  const std::pair<const char*, Box2> corners[] = {
      {"upper right", {a.x + a.w - w - inset, a.y + inset, w, h}},
      {"upper left", {a.x + inset, a.y + inset, w, h}},
      {"lower right", {a.x + a.w - w - inset, a.y + a.h - h - inset, w, h}},
      {"lower left", {a.x + inset, a.y + a.h - h - inset, w, h}}};
  if (w + 2 * inset < a.w && h + 2 * inset < a.h) {
    const Curves drawn = curves(f);
    for (const auto& [name, b] : corners)
      if (hits(drawn, b, pad) == 0) {
        L.legend = b;
        L.legend_place = name;
        return L;
      }
  }
  if (a.w - (w + 0.6 * f.font) >= 0.55 * f.W) {
    f.layout(cr, w + 0.6 * f.font);
    L.plot = f.area();
    L.legend = {f.W - w - 0.3 * f.font, f.top, w, h};
    L.legend_place = "outside right";
    return L;
  }
  legend.columns = int(std::clamp(std::floor((f.W - f.font) / w), 1.0, double(legend.entries.size())));
  const double hb = legend.height();
  f.below = hb + 0.2 * f.font;
  f.layout(cr);
  L.plot = f.area();
  L.legend = {(f.W - w * legend.columns) / 2, f.H - hb - 0.1 * f.font, w * legend.columns, hb};
  L.legend_place = "below";
  return L;
}

}  // namespace

Eigen::Vector3d colormap(const std::string& name, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  // Piecewise-linear through a few anchor colours of each map.
  std::vector<Eigen::Vector3d> anchors;
  if (name == "coolwarm") anchors = {{0.23, 0.30, 0.75}, {0.87, 0.87, 0.87}, {0.86, 0.0, 0.0}};
  else if (name == "viridis") anchors = {{0.27, 0.00, 0.33}, {0.23, 0.32, 0.55}, {0.13, 0.57, 0.55}, {0.37, 0.79, 0.38}, {0.99, 0.91, 0.14}};
  else if (name == "grey-red") anchors = {{0.75, 0.75, 0.75}, {1.0, 0.0, 0.0}};
  else fail(Exit::usage, "", "unknown colour map '" + name + "' (coolwarm, viridis, grey-red)");
  const double pos = t * double(anchors.size() - 1);
  const auto i = std::min<std::size_t>(std::size_t(pos), anchors.size() - 2);
  return anchors[i] + (pos - double(i)) * (anchors[i + 1] - anchors[i]);
}

namespace {
// The largest finite value (NaN marks a gap: a sample out of contact, say).
double finite_max(const Eigen::VectorXd& v) {
  double m = -INFINITY;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) m = std::max(m, v[i]);
  return m;
}
// A line through (t dt, v[t]), broken where v is not finite.
void polyline(cairo_t* cr, const Frame& f, const Eigen::VectorXd& v, double dt) {
  bool open = false;
  for (Eigen::Index t = 0; t < v.size(); ++t) {
    if (!std::isfinite(v[t])) {
      open = false;
      continue;
    }
    (open ? cairo_line_to : cairo_move_to)(cr, f.px(double(t) * dt), f.py(v[t]));
    open = true;
  }
  cairo_stroke(cr);
}
}  // namespace

FigureLayout plot_metric(io::AtomicOutput& out, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                         const std::string& title, const FigureStyle& style) {
  Canvas c(out, style);
  cairo_t* cr = c.cr();
  double ymax = 0, tmax = 0;
  for (const LineSet& s : sets) {
    for (const auto& r : s.runs) {
      if (r.size()) ymax = std::max(ymax, finite_max(r));
      tmax = std::max(tmax, double(r.size() - 1) * dt);
    }
    if (s.mean.size()) {
      ymax = std::max(ymax, finite_max(s.mean + s.std));
      tmax = std::max(tmax, double(s.mean.size() - 1) * dt);
    }
  }
  Frame f;
  f.W = style.width_pt, f.H = style.height_pt, f.font = style.font_pt;
  f.x0 = 0, f.x1 = std::max(tmax, dt), f.y0 = 0, f.y1 = ymax > 0 ? 1.05 * ymax : 1;
  f.xlabel = "time (s)", f.ylabel = ylabel, f.title = title;
  const auto band = [](const LineSet& s) { return s.std.size() == s.mean.size() && s.mean.size() && s.std.cwiseAbs().maxCoeff() > 0; };
  // Everything drawn, on the page: thin runs, band edges and its inside, the mean.
  const auto curves = [&](const Frame& fr) {
    Curves drawn;
    const auto line = [&](const Eigen::VectorXd& v) {
      std::vector<Eigen::Vector2d> l;
      for (Eigen::Index t = 0; t < v.size(); ++t) {
        if (!std::isfinite(v[t])) {
          if (!l.empty()) drawn.push_back(std::move(l)), l.clear();
          continue;
        }
        l.push_back({fr.px(double(t) * dt), fr.py(v[t])});
      }
      if (!l.empty()) drawn.push_back(std::move(l));
    };
    for (const LineSet& s : sets) {
      for (const auto& r : s.runs) line(r);
      if (s.mean.size()) line(s.mean);
      if (band(s)) {
        line(s.mean + s.std);
        line((s.mean - s.std).cwiseMax(0.0));
        for (Eigen::Index t = 0; t < s.mean.size(); t += std::max<Eigen::Index>(1, s.mean.size() / 200))
          drawn.push_back({{fr.px(double(t) * dt), fr.py(s.mean[t] + s.std[t])},
                         {fr.px(double(t) * dt), fr.py(std::max(0.0, s.mean[t] - s.std[t]))}});
      }
    }
    return drawn;
  };
  Legend legend{{}, style.font_pt};
  for (std::size_t g = 0; g < sets.size(); ++g)
    legend.entries.push_back({display_label(sets[g].label) + (sets[g].runs.empty() ? "" : " (n = " + std::to_string(sets[g].runs.size()) + ")"),
                              series(g), true, true});
  const double lw = style.font_pt / 6;
  FigureLayout L = place_legend(cr, f, legend, curves, lw);
  f.clip(cr);
  for (std::size_t g = 0; g < sets.size(); ++g) {
    const LineSet& s = sets[g];
    const Series st = series(g);
    set_color(cr, st.color, 0.35);
    cairo_set_line_width(cr, 0.35 * lw);
    for (const auto& r : s.runs) polyline(cr, f, r, dt);
    if (s.mean.size() == 0) continue;
    if (band(s)) {
      set_color(cr, st.color, 0.18);
      for (Eigen::Index t = 0; t < s.mean.size(); ++t)
        (t ? cairo_line_to : cairo_move_to)(cr, f.px(double(t) * dt), f.py(s.mean[t] + s.std[t]));
      for (Eigen::Index t = s.mean.size() - 1; t >= 0; --t) cairo_line_to(cr, f.px(double(t) * dt), f.py(std::max(0.0, s.mean[t] - s.std[t])));
      cairo_close_path(cr);
      cairo_fill(cr);
    }
    set_color(cr, st.color);
    cairo_set_line_width(cr, lw);
    set_dash(cr, st.dash, lw * 1.2);
    polyline(cr, f, s.mean, dt);
    cairo_set_dash(cr, nullptr, 0, 0);
    // Markers at staggered samples: curves on top of each other still show each series.
    const Eigen::Index n = s.mean.size(), every = std::max<Eigen::Index>(1, n / 8);
    for (Eigen::Index t = (every * Eigen::Index(g)) / Eigen::Index(std::max<std::size_t>(1, sets.size())); t < n; t += every)
      if (std::isfinite(s.mean[t])) marker(cr, st.marker, f.px(double(t) * dt), f.py(s.mean[t]), 0.28 * style.font_pt);
  }
  cairo_restore(cr);
  if (style.legend) legend.draw(cr, L.legend);
  f.axes(cr);
  c.finish();
  return L;
}

FigureLayout plot_boxes(io::AtomicOutput& out, const std::vector<Box>& boxes, const std::string& xlabel,
                        const std::string& ylabel, const std::string& title, const FigureStyle& style) {
  const std::string& path = out.path();
  if (boxes.empty()) fail(Exit::usage, path, "no groups to draw");
  Canvas c(out, style);
  cairo_t* cr = c.cr();
  double ymax = 0;
  for (const Box& b : boxes)
    for (double v : b.values) ymax = std::max(ymax, v);
  Frame f;
  f.W = style.width_pt, f.H = style.height_pt, f.font = style.font_pt;
  f.x0 = 0, f.x1 = double(boxes.size()), f.y0 = 0, f.y1 = ymax > 0 ? 1.05 * ymax : 1;
  f.xlabel = xlabel, f.ylabel = ylabel, f.title = title, f.x_ticks = false;
  f.layout(cr);
  // Group labels wider than their slot are turned 40° (ending under their box) and get the
  // room they need below the plot, shrunk (to 60 % at most) so they take under 40 % of it.
  double widest = 0;
  for (const Box& b : boxes) widest = std::max(widest, measure(cr, display_label(b.label), f.font).width);
  const double slot = (f.W - f.left - f.right) / double(boxes.size());
  const bool turn = widest > 0.92 * slot;
  const double turn_angle = 40 * M_PI / 180;
  double label_font = f.font;
  if (turn) {
    label_font = std::max(0.6 * f.font, std::min(f.font, f.font * 0.4 * f.H / (widest * std::sin(turn_angle) + f.font)));
    f.bottom += (widest * label_font / f.font) * std::sin(turn_angle) + label_font * std::cos(turn_angle);
  } else {
    f.bottom += 1.3 * f.font;  // the group labels' row, above the x label
  }
  FigureLayout L;
  L.width_pt = f.W, L.height_pt = f.H, L.plot = f.area();
  const double lw = std::max(0.4, style.font_pt / 12);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::vector<double> v = boxes[i].values;
    std::sort(v.begin(), v.end());
    const double q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75), iqr = q3 - q1;
    double lo = q1, hi = q3;
    for (double x : v) {
      if (x >= q1 - 1.5 * iqr) lo = std::min(lo, x);
      if (x <= q3 + 1.5 * iqr) hi = std::max(hi, x);
    }
    const double cx = f.px(double(i) + 0.5), half = 0.3 * (f.px(1) - f.px(0));
    set_color(cr, series(i).color, 0.45);
    cairo_rectangle(cr, cx - half, f.py(q3), 2 * half, f.py(q1) - f.py(q3));
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, lw);
    cairo_stroke(cr);
    cairo_set_line_width(cr, 2 * lw);
    cairo_move_to(cr, cx - half, f.py(q2));
    cairo_line_to(cr, cx + half, f.py(q2));
    cairo_stroke(cr);
    cairo_set_line_width(cr, lw);
    for (auto [a, b] : {std::pair{q3, hi}, std::pair{q1, lo}}) {
      cairo_move_to(cr, cx, f.py(a));
      cairo_line_to(cr, cx, f.py(b));
      cairo_move_to(cr, cx - half / 2, f.py(b));
      cairo_line_to(cr, cx + half / 2, f.py(b));
      cairo_stroke(cr);
    }
    for (double x : v)
      if (x < lo || x > hi) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, cx, f.py(x), 0.22 * style.font_pt, 0, 2 * M_PI);
        cairo_fill(cr);
      }
    if (turn)
      text(cr, cx, f.H - f.bottom + 0.4 * f.font, display_label(boxes[i].label), label_font, 1, 0, -turn_angle);
    else
      text(cr, cx, f.H - f.bottom + 0.4 * f.font, display_label(boxes[i].label), f.font, 0.5, 0);
  }
  f.axes(cr);
  c.finish();
  return L;
}

void set_view(Render& r, const std::string& spec) {
  const std::string want = "want X,Y,Z (a direction) or AZIMUTH,ELEVATION in degrees (|EL| <= 90)";
  const std::size_t count = std::size_t(std::count(spec.begin(), spec.end(), ',')) + 1;
  if (count != 2 && count != 3) fail(Exit::usage, "", "--view '" + spec + "': " + want);
  const std::vector<double> v = target::parse_numbers(spec, count, "--view");
  if (count == 3) {
    if (Eigen::Vector3d(v[0], v[1], v[2]).norm() == 0) fail(Exit::usage, "", "--view '" + spec + "': the direction is zero");
    r.view = {v[0], v[1], v[2]};
    return;
  }
  if (std::abs(v[1]) > 90) fail(Exit::usage, "", "--view '" + spec + "': the elevation must be within [-90, 90] degrees");
  const double az = v[0] * M_PI / 180, el = v[1] * M_PI / 180;
  const Eigen::Vector3d viewer(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  r.view = -viewer;
  // Straight down or up: "up" on the page is the azimuth's direction.
  r.up = std::abs(v[1]) > 89.9 ? Eigen::Vector3d(std::cos(az), std::sin(az), 0) : Eigen::Vector3d(0, 0, 1);
}

Render render_cloud(io::AtomicOutput& out, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r) {
  const std::string& path = out.path();
  const Eigen::Index n = points.rows();
  if (n == 0) fail(Exit::data, path, "nothing to render: no points");
  const Eigen::RowVector3d mean = points.colwise().mean();
  if (r.view.norm() == 0 || r.up.norm() == 0) {
    // Automatic: look along the direction of least spread, up along the most.
    const Eigen::Matrix3d axes = principal_axes(points);
    if (r.view.norm() == 0) r.view = axes.col(0);
    if (r.up.norm() == 0) r.up = axes.col(2);
  }
  const Eigen::Vector3d d = r.view.normalized();
  Eigen::Vector3d up = r.up - r.up.dot(d) * d;
  if (up.norm() < 1e-9) up = d.unitOrthogonal();
  up.normalize();
  const Eigen::Vector3d right = d.cross(up);
  Eigen::VectorXd u(n), v(n), depth(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d q = (points.row(i) - mean).transpose();
    u[i] = q.dot(right), v[i] = q.dot(up), depth[i] = q.dot(d);
  }
  const FigureStyle& st = r.style;
  const double font = st.font_pt, W = st.width_pt, H = st.height_pt;
  const double bar = 6.5 * font;  // room for the colour bar, its ticks and label
  const double margin = 1.2 * font, top = r.title.empty() ? margin : 2.2 * font;
  const double su = (W - bar - 2 * margin) / std::max(u.maxCoeff() - u.minCoeff(), 1e-12);
  const double sv = (H - top - margin) / std::max(v.maxCoeff() - v.minCoeff(), 1e-12);
  const double s = std::min(su, sv);
  const double cu = (u.maxCoeff() + u.minCoeff()) / 2, cv = (v.maxCoeff() + v.minCoeff()) / 2;
  const auto X = [&](double a) { return (W - bar) / 2 + (a - cu) * s; };
  const auto Y = [&](double b) { return top + (H - top - margin) / 2 - (b - cv) * s; };
  // Per point: a normal (the plane of its 8 nearest neighbours) for Lambert shading, and a splat
  // radius from its own spacing (the 3rd neighbour), so sparse parts are closed, not speckled.
  const KdTree tree(points);
  const double mean_gap = mean_spacing(points);
  Eigen::VectorXd radius_pt(n), shade(n);
  Eigen::MatrixXd slope(n, 2);  // d(depth)/d(page x, page y) of each point's tangent plane
  {
    std::vector<std::uint32_t> idx;
    std::vector<double> d2;
    const std::size_t k = std::size_t(std::min<Eigen::Index>(n, 9));
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d q = points.row(i).transpose();
      tree.knn(q, k, idx, d2);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (std::uint32_t j : idx) c += points.row(j).transpose();
      c /= double(idx.size());
      Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
      for (std::uint32_t j : idx) {
        const Eigen::Vector3d e = points.row(j).transpose() - c;
        C += e * e.transpose();
      }
      const Eigen::Vector3d normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvectors().col(0);
      // Two-sided: a capture's normals need not be oriented; a light from over the viewer's
      // left shoulder gives the surface its shape.
      const Eigen::Vector3d light = (-d + 0.45 * up - 0.35 * right).normalized();
      shade[i] = 0.62 + 0.38 * std::abs(normal.dot(light));
      const double spacing = std::sqrt(d2[std::min<std::size_t>(3, d2.size() - 1)]);
      radius_pt[i] = std::max(0.25, std::min(r.splat * spacing, 3 * mean_gap) * s);
      // Page y grows downwards; edge-on planes (|n·d| small) are capped at 1:1.
      const double nd = std::max(0.3, std::abs(normal.dot(d))) * (normal.dot(d) < 0 ? -1 : 1);
      slope(i, 0) = -normal.dot(right) / nd / s;
      slope(i, 1) = normal.dot(up) / nd / s;
    }
  }
  double lo = value.minCoeff(), hi = value.maxCoeff();
  if (!(hi > lo)) hi = lo + 1;
  // A diverging map is centred at 0 when the values straddle it.
  if (r.colormap == "coolwarm" && lo < 0 && hi > 0) lo = -std::max(-lo, hi), hi = -lo;
  Canvas c(out, st);
  cairo_t* cr = c.cr();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return depth[a] > depth[b]; });
  // A depth buffer at quarter-point cells: what the path is hidden behind.
  const double cell = 0.25;
  const int gw = int(std::ceil(W / cell)) + 1, gh = int(std::ceil(H / cell)) + 1;
  std::vector<float> zbuf(std::size_t(gw) * std::size_t(gh), std::numeric_limits<float>::infinity());
  for (Eigen::Index i : order) {  // far first: nearer points paint over
    const Eigen::Vector3d col = shade[i] * colormap(r.colormap, (value[i] - lo) / (hi - lo));
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_new_sub_path(cr);
    const double x = X(u[i]), y = Y(v[i]), rad = radius_pt[i];
    cairo_arc(cr, x, y, rad, 0, 2 * M_PI);
    cairo_fill(cr);
    for (int gy = std::max(0, int((y - rad) / cell)); gy <= std::min(gh - 1, int((y + rad) / cell)); ++gy)
      for (int gx = std::max(0, int((x - rad) / cell)); gx <= std::min(gw - 1, int((x + rad) / cell)); ++gx) {
        const double ex = gx * cell - x, ey = gy * cell - y;
        if (ex * ex + ey * ey <= rad * rad) {
          float& z = zbuf[std::size_t(gy) * std::size_t(gw) + std::size_t(gx)];
          z = std::min(z, float(depth[i] + slope(i, 0) * ex + slope(i, 1) * ey));
        }
      }
  }
  // The path where it is in front of the surface (within a spacing); behind it, thin and faint.
  const double tolerance = 1.5 * mean_gap;
  const auto visible = [&](double x, double y, double z) {
    const int gx = int(std::lround(x / cell)), gy = int(std::lround(y / cell));
    if (gx < 0 || gy < 0 || gx >= gw || gy >= gh) return true;
    return z <= double(zbuf[std::size_t(gy) * std::size_t(gw) + std::size_t(gx)]) + tolerance;
  };
  if (trajectory.size() > 1) {
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (std::size_t t = 0; t + 1 < trajectory.size(); ++t) {
      const Eigen::Vector3d qa = trajectory[t] - mean.transpose(), qb = trajectory[t + 1] - mean.transpose();
      const double xa = X(qa.dot(right)), ya = Y(qa.dot(up)), xb = X(qb.dot(right)), yb = Y(qb.dot(up));
      const int pieces = std::max(1, int(std::ceil(std::hypot(xb - xa, yb - ya) / cell)));
      for (int k = 0; k < pieces; ++k) {
        const double u0 = double(k) / pieces, u1 = double(k + 1) / pieces, um = (u0 + u1) / 2;
        const double z = (1 - um) * qa.dot(d) + um * qb.dot(d);
        const bool front = visible(xa + um * (xb - xa), ya + um * (yb - ya), z);
        if (front) cairo_set_source_rgb(cr, 0.05, 0.05, 0.05), cairo_set_line_width(cr, font / 7);
        else cairo_set_source_rgba(cr, 0.05, 0.05, 0.05, 0.18), cairo_set_line_width(cr, font / 14);
        cairo_move_to(cr, xa + u0 * (xb - xa), ya + u0 * (yb - ya));
        cairo_line_to(cr, xa + u1 * (xb - xa), ya + u1 * (yb - ya));
        cairo_stroke(cr);
      }
    }
  }
  if (!trajectory.empty()) {
    const Eigen::Vector3d a = trajectory.front() - mean.transpose(), b = trajectory.back() - mean.transpose();
    // Behind the surface, the markers are as faint as the path there.
    const double alpha_a = visible(X(a.dot(right)), Y(a.dot(up)), a.dot(d)) ? 1 : 0.25;
    const double alpha_b = visible(X(b.dot(right)), Y(b.dot(up)), b.dot(d)) ? 1 : 0.25;
    cairo_set_source_rgba(cr, 0.0, 0.62, 0.45, alpha_a);
    marker(cr, Marker::circle, X(a.dot(right)), Y(a.dot(up)), 0.45 * font);
    cairo_set_source_rgba(cr, 0, 0, 0, alpha_b);
    marker(cr, Marker::square, X(b.dot(right)), Y(b.dot(up)), 0.45 * font);
    // Which marker is which, bottom left.
    cairo_set_source_rgb(cr, 0.0, 0.62, 0.45);
    marker(cr, Marker::circle, margin, H - 0.8 * font, 0.35 * font);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, margin + 0.7 * font, H - 0.8 * font, "start", font, 0, 0.5);
    const double x2 = margin + 0.7 * font + measure(cr, "start", font).width + 1.2 * font;
    marker(cr, Marker::square, x2, H - 0.8 * font, 0.35 * font);
    text(cr, x2 + 0.7 * font, H - 0.8 * font, "end", font, 0, 0.5);
  }
  // Colour bar with ticks and its label.
  const double bw = 0.9 * font, bx = W - bar + 0.8 * font, by0 = top + 0.6 * font, by1 = H - margin - 0.6 * font;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d col = colormap(r.colormap, double(k) / 199);
    cairo_set_source_rgb(cr, col[0], col[1], col[2]);
    cairo_rectangle(cr, bx, by1 - (by1 - by0) * (k + 1) / 200.0, bw, (by1 - by0) / 200.0 + 0.2);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, std::max(0.4, font / 16));
  cairo_rectangle(cr, bx, by0, bw, by1 - by0);
  cairo_stroke(cr);
  double step = 1;
  for (double t : ticks(lo, hi, &step, 4)) {
    const double y = by1 - (t - lo) / (hi - lo) * (by1 - by0);
    cairo_move_to(cr, bx + bw, y);
    cairo_line_to(cr, bx + bw + 0.3 * font, y);
    cairo_stroke(cr);
    text(cr, bx + bw + 0.45 * font, y, tick_label(t, step), 0.9 * font, 0, 0.5);
  }
  if (!r.label.empty()) text(cr, W - 0.3 * font, (by0 + by1) / 2, display_label(r.label), font, 0.5, 1, -M_PI / 2);
  // Centred on the page and shrunk to it (a long title centred over the cloud alone would start
  // off the page).
  if (!r.title.empty()) text(cr, W / 2, 0.35 * font, display_label(r.title), fit(cr, display_label(r.title), 1.1 * font, W - font), 0.5, 0);
  c.finish();
  return r;
}

FigureLayout plot_xy(io::AtomicOutput& out, const std::vector<XYLine>& lines, const XYAxes& ax, const FigureStyle& style) {
  const std::string& path = out.path();
  if (lines.empty()) fail(Exit::data, path, "nothing to draw: no record has both the x and the y key");
  const auto tx = [&](double v) { return ax.log_x ? std::log10(v) : v; };
  const auto ty = [&](double v) { return ax.log_y ? std::log10(v) : v; };
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const XYLine& l : lines)
    for (std::size_t i = 0; i < l.x.size(); ++i) {
      if ((ax.log_x && !(l.x[i] > 0)) || (ax.log_y && !(l.y[i] > 0)))
        fail(Exit::data, path, "a logarithmic axis needs positive values ('" + l.label + "' has " + short_number(ax.log_y ? l.y[i] : l.x[i]) + ")");
      xmin = std::min(xmin, tx(l.x[i])), xmax = std::max(xmax, tx(l.x[i]));
      ymin = std::min(ymin, ty(l.y[i])), ymax = std::max(ymax, ty(l.y[i]));
    }
  if (!(xmax > xmin)) xmin -= 0.5, xmax += 0.5;
  if (!(ymax > ymin)) ymin -= 0.5, ymax += 0.5;
  const double padx = 0.04 * (xmax - xmin), pady = 0.06 * (ymax - ymin);
  const double ylo = !ax.log_y && ymin >= 0 && ymin - pady < 0 ? 0.0 : ymin - pady;  // non-negative: from 0
  Frame f;
  f.W = style.width_pt, f.H = style.height_pt, f.font = style.font_pt;
  f.x0 = xmin - padx, f.x1 = xmax + padx, f.y0 = ylo, f.y1 = ymax + pady;
  f.log_x = ax.log_x, f.log_y = ax.log_y;
  f.xlabel = ax.xlabel, f.ylabel = ax.ylabel, f.title = ax.title;
  Canvas c(out, style);
  cairo_t* cr = c.cr();
  const auto curves = [&](const Frame& fr) {
    Curves outl;
    for (const XYLine& l : lines) {
      std::vector<Eigen::Vector2d> p;
      for (std::size_t i = 0; i < l.x.size(); ++i) p.push_back({fr.px(tx(l.x[i])), fr.py(ty(l.y[i]))});
      outl.push_back(std::move(p));
    }
    return outl;
  };
  Legend legend{{}, style.font_pt};
  for (std::size_t g = 0; g < lines.size(); ++g) legend.entries.push_back({lines[g].label, series(g), true, true});
  const double lw = style.font_pt / 7;
  FigureLayout L = place_legend(cr, f, legend, curves, 0.35 * style.font_pt);
  f.clip(cr);
  for (std::size_t g = 0; g < lines.size(); ++g) {
    const XYLine& l = lines[g];
    const Series st = series(g);
    set_color(cr, st.color);
    cairo_set_line_width(cr, lw);
    set_dash(cr, st.dash, lw * 1.2);
    for (std::size_t i = 0; i < l.x.size(); ++i) (i ? cairo_line_to : cairo_move_to)(cr, f.px(tx(l.x[i])), f.py(ty(l.y[i])));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    for (std::size_t i = 0; i < l.x.size(); ++i) marker(cr, st.marker, f.px(tx(l.x[i])), f.py(ty(l.y[i])), 0.28 * style.font_pt);
  }
  cairo_restore(cr);
  if (style.legend) legend.draw(cr, L.legend);
  f.axes(cr);
  c.finish();
  return L;
}

// The single-figure forms: the figure alone, committed at once.
FigureLayout plot_metric(const std::string& path, const std::vector<LineSet>& sets, double dt, const std::string& ylabel,
                         const std::string& title, const FigureStyle& style) {
  io::AtomicOutput out(path);
  const FigureLayout L = plot_metric(out, sets, dt, ylabel, title, style);
  out.commit();
  return L;
}

FigureLayout plot_boxes(const std::string& path, const std::vector<Box>& boxes, const std::string& xlabel,
                        const std::string& ylabel, const std::string& title, const FigureStyle& style) {
  io::AtomicOutput out(path);
  const FigureLayout L = plot_boxes(out, boxes, xlabel, ylabel, title, style);
  out.commit();
  return L;
}

Render render_cloud(const std::string& path, const Points& points, const Eigen::VectorXd& value,
                    const std::vector<Eigen::Vector3d>& trajectory, Render r) {
  io::AtomicOutput out(path);
  const Render used = render_cloud(out, points, value, trajectory, std::move(r));
  out.commit();
  return used;
}

FigureLayout plot_xy(const std::string& path, const std::vector<XYLine>& lines, const XYAxes& axes, const FigureStyle& style) {
  io::AtomicOutput out(path);
  const FigureLayout L = plot_xy(out, lines, axes, style);
  out.commit();
  return L;
}

}  // namespace tec::eval
