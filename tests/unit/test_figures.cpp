// Figures for print: page size and text size in points, Unicode text a PDF reader can extract,
// legends off the data, log ticks as powers of ten, byte-identical output.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <filesystem>
#include <cstdio>
#include <regex>
#include <string>
#include <vector>

#include "tec/plot/figures.hpp"
#include "tec/io/bytes.hpp"
#include "test_util.hpp"

using namespace tec;

namespace {

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  ::pclose(p);
  return out;
}

bool have_pdftotext() { return run("command -v pdftotext").find("pdftotext") != std::string::npos; }

struct Word {
  double x0, y0, x1, y1;
  std::string text;
};
// The words of a PDF's first page with their boxes in points (poppler's pdftotext -bbox).
std::vector<Word> pdf_words(const std::string& pdf) {
  std::vector<Word> words;
  const std::string html = run("pdftotext -bbox '" + pdf + "' - 2>/dev/null");
  const std::regex re(R"re(<word xMin="([0-9.]+)" yMin="([0-9.]+)" xMax="([0-9.]+)" yMax="([0-9.]+)">([^<]*)</word>)re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it)
    words.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4]), (*it)[5]});
  return words;
}
// The page's words in reading order, each followed by a space.
std::string pdf_text(const std::string& pdf) {
  std::string all;
  for (const Word& w : pdf_words(pdf)) all += w.text + " ";
  return all;
}

plot::LineSet line(const std::string& label, const std::function<double(int)>& f, int n = 100) {
  Eigen::VectorXd v(n);
  for (int t = 0; t < n; ++t) v[t] = f(t);
  return {label, {}, v, Eigen::VectorXd::Zero(n)};
}

}  // namespace

TEST(Figures, SizeParsesUnitsAndRefusesNonsense) {
  const plot::FigureStyle a = plot::FigureStyle::parse("8.8,6cm", 9, 600);
  EXPECT_NEAR(a.width_pt, 8.8 / 2.54 * 72, 1e-9);
  EXPECT_NEAR(a.height_pt, 6 / 2.54 * 72, 1e-9);
  EXPECT_EQ(a.font_pt, 9);
  EXPECT_EQ(plot::FigureStyle::parse("3.5,2", 8, 300).width_pt, 252);  // inches by default
  EXPECT_EQ(plot::FigureStyle::parse("", 8, 300).width_pt, 252);
  expect_error([] { plot::FigureStyle::parse("3.5", 8, 300); }, Exit::usage, "want W,H with a unit");
  expect_error([] { plot::FigureStyle::parse("3.5,2ft", 8, 300); }, Exit::usage, "want W,H");
  expect_error([] { plot::FigureStyle::parse("0.1,2in", 8, 300); }, Exit::usage, "0.5 to 200 inches");
  expect_error([] { plot::FigureStyle::parse("3,2in", -1, 300); }, Exit::usage, "--font-size");
}

TEST(Figures, LabelsAreShownInTheirNotation) {
  const std::string sub(1, plot::kSub);
  EXPECT_EQ(plot::display_label("epsilon_p"), "ε" + sub + "p");
  EXPECT_EQ(plot::display_label("epsilon_p over time"), "ε" + sub + "p over time");
  EXPECT_EQ(plot::display_label("force_error_n.rms"), "force_error_n.rms");  // a key's own underscores
  EXPECT_EQ(plot::display_label("time (us)"), "time (µs)");
  EXPECT_EQ(plot::display_label("status"), "status");  // whole words only
  EXPECT_EQ(plot::display_label("tag=diffusion"), "diffusion");
  EXPECT_EQ(plot::display_label("alpha=0.5,n_M=100"), "α = 0.5, n" + sub + "M = 100");
  EXPECT_EQ(plot::display_label("all (n = 3)"), "all (n = 3)");
  EXPECT_EQ(plot::display_label("r_a = 0.0075 m"), "r" + sub + "a = 0.0075 m");  // not "\x01a", one hex escape
  EXPECT_EQ(plot::display_label("heat=spectral modes=25"), "heat = spectral, modes = 25");  // tec-collect's series
}

TEST(Figures, PdfHasExtractableUnicodeTextAtTheRequestedSize) {
  if (!have_pdftotext()) GTEST_SKIP() << "pdftotext (poppler-utils) not installed";
  TempDir d;
  plot::FigureStyle style = plot::FigureStyle::parse("3.5,2.5in", 10, 300);
  plot::plot_metric(d / "m.pdf", {line("alpha=0.5", [](int t) { return 1.0 / (1 + 0.1 * t); })}, 1.0, "epsilon_p",
                    "coverage", style);
  const std::vector<Word> words = pdf_words(d / "m.pdf");
  ASSERT_FALSE(words.empty());
  bool epsilon = false, alpha = false;
  int sized = 0;
  for (const Word& w : words) {
    epsilon = epsilon || w.text.find("ε") != std::string::npos;
    alpha = alpha || w.text.find("α") != std::string::npos;
    // Tick labels: a word box is ascent + descent of DejaVu Sans, 1.164 em.
    if (w.text == "0.5" || w.text == "1.0" || w.text == "0.0" || w.text == "20" || w.text == "40") {
      EXPECT_NEAR((w.y1 - w.y0) / 1.164, 10.0, 0.3) << w.text;
      ++sized;
    }
  }
  EXPECT_TRUE(epsilon) << "no ε in the PDF's text";
  EXPECT_TRUE(alpha) << "no α in the legend";
  EXPECT_GE(sized, 3);
  // The page is the size asked for.
  const std::string html = run("pdftotext -bbox '" + d / "m.pdf" + "' - 2>/dev/null");
  EXPECT_NE(html.find("<page width=\"252.000000\" height=\"180.000000\">"), std::string::npos) << html.substr(0, 600);
  // And the same bytes every time (no creation date).
  plot::plot_metric(d / "n.pdf", {line("alpha=0.5", [](int t) { return 1.0 / (1 + 0.1 * t); })}, 1.0, "epsilon_p",
                    "coverage", style);
  EXPECT_EQ(io::read_all(d / "m.pdf"), io::read_all(d / "n.pdf"));
}

TEST(Figures, LogAxesAreLabelledInPowersOfTen) {
  if (!have_pdftotext()) GTEST_SKIP() << "pdftotext (poppler-utils) not installed";
  TempDir d;
  plot::XYLine l{"eigs", {1e3, 1e4, 1e5, 1e6}, {0.01, 0.3, 4, 90}};
  plot::plot_xy(d / "x.pdf", {l}, {"n_P", "time (s)", "", true, true});
  const std::string all = pdf_text(d / "x.pdf");
  EXPECT_EQ(all.find("e+"), std::string::npos) << all;
  EXPECT_EQ(all.find("1000 "), std::string::npos) << all;
  // "10" with a raised exponent: pdftotext gives the two as one word "103" or as "10" "3".
  EXPECT_TRUE(all.find("103") != std::string::npos || all.find("10 3") != std::string::npos) << all;
  EXPECT_NE(all.find("n"), std::string::npos);
  // Within about a decade (one power of ten or none inside): the 2s and 5s are labelled, as
  // plain numbers, never "5e+03".
  plot::XYLine p{"plate", {2429, 6228, 7235, 7672}, {60, 300, 450, 700}};
  plot::plot_xy(d / "p.pdf", {p}, {"n_P", "time (us)", "", true, true});
  const std::string narrow = pdf_text(d / "p.pdf");
  EXPECT_EQ(narrow.find("e+"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("5000 "), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("200 "), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("500 "), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("100 "), std::string::npos) << narrow;  // the decade among them plain too
}

// The legend goes where no curve is: drawn without it (its place kept), the box is blank.
TEST(Figures, TheLegendCoversNoCurve) {
  TempDir d;
  plot::FigureStyle style;
  style.legend = false;
  // Falling curves fill the upper left and lower right; one rises into the upper right.
  const std::vector<plot::LineSet> sets = {line("falling", [](int t) { return 1.0 - 0.01 * t; }),
                                           line("rising", [](int t) { return 0.2 + 0.008 * t; }),
                                           line("flat", [](int) { return 0.05; })};
  const plot::FigureLayout L = plot::plot_metric(d / "m.png", sets, 1.0, "y", "", style);
  ASSERT_GT(L.legend.w, 0);
  EXPECT_NE(L.legend_place, "upper right");  // that corner has the rising curve's end
  cairo_surface_t* img = cairo_image_surface_create_from_png((d / "m.png").c_str());
  ASSERT_EQ(cairo_surface_status(img), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(img);
  const unsigned char* px = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  const double k = style.dpi / 72;
  int coloured = 0;
  for (int y = int(L.legend.y * k); y < int((L.legend.y + L.legend.h) * k); ++y)
    for (int x = int(L.legend.x * k); x < int((L.legend.x + L.legend.w) * k); ++x)
      coloured += (*reinterpret_cast<const std::uint32_t*>(px + y * stride + 4 * x) & 0xffffff) != 0xffffff;
  cairo_surface_destroy(img);
  EXPECT_EQ(coloured, 0) << "the legend's box at " << L.legend.x << "," << L.legend.y << " (" << L.legend_place << ")";
  // Curves in every corner: the legend moves out of the plot, to the right of it.
  const std::vector<plot::LineSet> busy = {line("a", [](int t) { return std::abs(std::sin(0.3 * t)); }),
                                           line("b", [](int t) { return std::abs(std::cos(0.3 * t)); })};
  const plot::FigureLayout B = plot::plot_metric(d / "b.png", busy, 1.0, "y", "", style);
  EXPECT_EQ(B.legend_place, "outside right");
  EXPECT_GE(B.legend.x, B.plot.x + B.plot.w);
  // Long labels on a narrow page: at the right the plot would keep under 55 % of the width, so
  // the legend goes under the x label, in columns, and the plot keeps the width.
  plot::FigureStyle narrow = plot::FigureStyle::parse("2.5,2.5in", 8, 150);
  narrow.legend = false;
  std::vector<plot::LineSet> many;
  for (int j = 0; j < 5; ++j)
    many.push_back(line("heat=spectral modes=" + std::to_string(25 << j), [j](int t) { return std::abs(std::sin(0.3 * t + j)); }));
  const plot::FigureLayout N = plot::plot_metric(d / "n.png", many, 1.0, "y", "", narrow);
  EXPECT_EQ(N.legend_place, "below");
  EXPECT_GT(N.plot.w, 0.55 * 180);
  EXPECT_GT(N.legend.y, N.plot.y + N.plot.h + 8);  // under the tick labels and the x label
  EXPECT_LE(N.legend.y + N.legend.h, 180.0);
  EXPECT_GE(N.legend.x, 0.0);
  EXPECT_LE(N.legend.x + N.legend.w, 180.0);
}

namespace {

// A sphere of radius 5 cm, seen from +z: the near side is z > 0.
Points sphere(int n) {
  Points p(n, 3);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), a = golden * i;
    p.row(i) << 0.05 * r * std::cos(a), 0.05 * r * std::sin(a), 0.05 * z;
  }
  return p;
}

// A ring of radius 2 cm about the view axis on one side of the sphere.
std::vector<Eigen::Vector3d> ring(double side) {
  std::vector<Eigen::Vector3d> t;
  for (int k = 0; k <= 120; ++k) {
    const double a = 2 * M_PI * k / 120;
    t.push_back({0.02 * std::cos(a), 0.02 * std::sin(a), side * std::sqrt(0.05 * 0.05 - 0.02 * 0.02)});
  }
  return t;
}

// The darkest pixel along the ring's projection (0 black … 255 white).
int darkest_on_ring(const std::string& png, const plot::Render& r) {
  cairo_surface_t* img = cairo_image_surface_create_from_png(png.c_str());
  cairo_surface_flush(img);
  const unsigned char* px = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  // The sphere's disk: the page left of the colour bar, centred; 1 m on the page = scale points.
  const plot::FigureStyle& st = r.style;
  const double font = st.font_pt, bar = 6.5 * font, margin = 1.2 * font, top = margin;
  const double scale = std::min((st.width_pt - bar - 2 * margin) / 0.1, (st.height_pt - top - margin) / 0.1);
  const double cx = (st.width_pt - bar) / 2, cy = top + (st.height_pt - top - margin) / 2, k = st.dpi / 72;
  int darkest = 255;
  for (int a = 0; a < 360; a += 3) {
    const double x = (cx + 0.02 * scale * std::cos(a * M_PI / 180)) * k, y = (cy - 0.02 * scale * std::sin(a * M_PI / 180)) * k;
    const std::uint32_t v = *reinterpret_cast<const std::uint32_t*>(px + int(y) * stride + 4 * int(x));
    darkest = std::min(darkest, int((v >> 8) & 255));
  }
  cairo_surface_destroy(img);
  return darkest;
}

}  // namespace

TEST(Figures, APathBehindTheSurfaceIsNotDrawnOverIt) {
  TempDir d;
  const Points p = sphere(4000);
  const Eigen::VectorXd value = Eigen::VectorXd::Zero(p.rows());
  plot::Render r;
  r.view = Eigen::Vector3d(0, 0, -1);
  r.up = Eigen::Vector3d(0, 1, 0);
  r.colormap = "grey-red";
  plot::render_cloud(d / "near.png", p, value, ring(+1), r);
  plot::render_cloud(d / "far.png", p, value, ring(-1), r);
  EXPECT_LT(darkest_on_ring(d / "near.png", r), 40);  // the front ring: a dark line
  // The back ring (and its start and end markers): the grey surface, at most a faint trace.
  EXPECT_GT(darkest_on_ring(d / "far.png", r), 70);
}

TEST(Figures, TheColourBarHasItsLabelAndTicks) {
  if (!have_pdftotext()) GTEST_SKIP() << "pdftotext (poppler-utils) not installed";
  TempDir d;
  const Points p = sphere(800);
  Eigen::VectorXd value(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) value[i] = p(i, 0) * 20;  // -1 … 1
  plot::Render r;
  r.label = "potential u";
  r.colormap = "coolwarm";
  plot::render_cloud(d / "r.pdf", p, value, {}, r);
  const std::string all = pdf_text(d / "r.pdf");
  EXPECT_NE(all.find("potential u"), std::string::npos) << all;
  EXPECT_NE(all.find("0.0 "), std::string::npos) << all;   // centred at 0: a tick there
  EXPECT_NE(all.find("-0.5 "), std::string::npos) << all;  // symmetric about it
  EXPECT_NE(all.find(" 0.5 "), std::string::npos) << all;
}

TEST(Figures, ViewFromAzimuthAndElevation) {
  plot::Render r;
  plot::set_view(r, "0,90");  // from straight above: looking down −z
  EXPECT_TRUE(r.view.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  plot::set_view(r, "90,0");  // from +y, level
  EXPECT_TRUE(r.view.isApprox(Eigen::Vector3d(0, -1, 0), 1e-12));
  EXPECT_TRUE(r.up.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  plot::set_view(r, "1,2,3");
  EXPECT_TRUE(r.view.isApprox(Eigen::Vector3d(1, 2, 3), 1e-12));
  expect_error([&] { plot::set_view(r, "10,95"); }, Exit::usage, "elevation must be within [-90, 90]");
  expect_error([&] { plot::set_view(r, "a,b"); }, Exit::usage, "--view 'a,b': 'a' is not a number");
  expect_error([&] { plot::set_view(r, "0,0,0"); }, Exit::usage, "the direction is zero");
  expect_error([&] { plot::set_view(r, "1,2,3,4"); }, Exit::usage, "want X,Y,Z");
  expect_error([&] { plot::set_view(r, "1,,3"); }, Exit::usage, "'' is not a number");
}

TEST(Figures, SvgTextIsText) {
  TempDir d;
  plot::FigureStyle style = plot::FigureStyle::parse("3.5,2.5in", 9, 300);
  plot::plot_metric(d / "m.svg", {line("alpha=0.5", [](int t) { return 1.0 / (1 + 0.1 * t); })}, 1.0, "epsilon_p", "coverage",
                    style);
  const std::string svg = io::read_all(d / "m.svg");
  EXPECT_NE(svg.find(">ε</text>"), std::string::npos);        // the axis label's ε, its p a subscript beside it
  EXPECT_NE(svg.find("font-size=\"9.900\">coverage</text>"), std::string::npos);  // the title at 1.1 × the text
  EXPECT_NE(svg.find("font-size=\"9.000\">0.0</text>"), std::string::npos);     // a tick label at --font-size
  EXPECT_NE(svg.find("font-size=\"6.300\""), std::string::npos);  // the subscript p at 70 %
  EXPECT_NE(svg.find("transform=\"rotate(-90.000"), std::string::npos);    // the y label, turned
  EXPECT_EQ(svg.find("<symbol"), std::string::npos);                       // no glyph outlines
  EXPECT_EQ(svg.rfind("</svg>"), svg.size() - std::string("</svg>\n").size());
}

TEST(Figures, LongBoxLabelsAreTurnedAndDoNotOverlap) {
  TempDir d;
  const plot::FigureStyle style = plot::FigureStyle::parse("3.5,2.5in", 8, 300);
  std::vector<plot::Box> boxes;
  for (const char* l : {"diffusion alpha=100", "multiscale default", "smc k=25", "diffusion alpha=1", "tec-0.1 legacy"})
    boxes.push_back({l, {0.3, 0.4, 0.5, 0.45}});
  const plot::FigureLayout L = plot::plot_boxes(d / "long.svg", boxes, "controller", "epsilon_p", "", style);
  const std::string svg = io::read_all(d / "long.svg");
  // Each label's first piece: <text x= y= font-size= transform="rotate(-40.000 x y)">…
  const std::regex turned("<text x=\"([0-9.]+)\" y=\"([0-9.]+)\" font-size=\"([0-9.]+)\" transform=\"rotate\\(-40\\.000");
  std::vector<double> xs, ys;
  double size = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), turned); it != std::sregex_iterator(); ++it) {
    xs.push_back(std::stod((*it)[1]));
    ys.push_back(std::stod((*it)[2]));
    size = std::stod((*it)[3]);
  }
  ASSERT_GE(xs.size(), boxes.size()) << svg.substr(0, 2000);
  EXPECT_GE(size, 0.6 * 8 - 1e-9);
  // Parallel lines 40° from the axis (through each label's start): the distance between
  // neighbours' lines must exceed the text's height; every label lies below the plot.
  const double c40 = std::cos(40 * M_PI / 180), s40 = std::sin(40 * M_PI / 180);
  for (std::size_t i = 1; i < boxes.size(); ++i)
    EXPECT_GT(std::abs((xs[i] - xs[i - 1]) * s40 + (ys[i] - ys[i - 1]) * c40), size) << i;
  for (double y : ys) EXPECT_GT(y, L.plot.y + L.plot.h);
  EXPECT_LT(L.plot.h, 180.0 - 40);  // the plot gave up room for them
  // Short labels stay level.
  plot::plot_boxes(d / "short.svg", {{"5", {1, 2, 3}}, {"10", {2, 3, 9}}}, "alpha", "eps", "", style);
  const std::string level = io::read_all(d / "short.svg");
  EXPECT_EQ(level.find("rotate(-40"), std::string::npos);
  // The group labels' row and the x label below it do not overlap: baselines a line apart.
  std::smatch group, xlab;
  ASSERT_TRUE(std::regex_search(level, group, std::regex("<text x=\"[0-9.]+\" y=\"([0-9.]+)\" font-size=\"8.000\">10</text>")));
  ASSERT_TRUE(std::regex_search(level, xlab, std::regex("<text x=\"[0-9.]+\" y=\"([0-9.]+)\" font-size=\"8.000\">α</text>")));
  EXPECT_GE(std::stod(xlab[1]) - std::stod(group[1]), 8.0);
}
