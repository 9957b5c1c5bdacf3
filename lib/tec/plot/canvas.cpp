#include "tec/plot/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <cmath>
#include <cstdio>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::plot {

thread_local std::vector<SvgText>* svg_text_sink = nullptr;

namespace {

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Canvas::Canvas(io::AtomicOutput& out, const FigureStyle& style) : out_(out), path_(out.path()), style_(style) {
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

Canvas::~Canvas() {
  if (svg_text_sink == &texts_) svg_text_sink = nullptr;
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void Canvas::finish() {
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

void set_color(cairo_t* cr, const Eigen::Vector3d& c, double alpha) { cairo_set_source_rgba(cr, c[0], c[1], c[2], alpha); }
void set_dash(cairo_t* cr, const std::vector<double>& d, double scale) {
  std::vector<double> s;
  for (double v : d) s.push_back(v * scale);
  cairo_set_dash(cr, s.data(), int(s.size()), 0);
}

}  // namespace tec::plot
