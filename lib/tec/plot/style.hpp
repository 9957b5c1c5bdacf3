#pragma once
// What every figure shares: the page it is made for (size, font, resolution), where it put
// things, and how keys become display text (ε, α, subscripts).
#include <string>

#include <nlohmann/json.hpp>

namespace tec::plot {

// The page a figure is made for: its size and text in points (1/72 in), as a journal asks
// ("3.5 in wide, 8-pt text"); PNG pixels are points × dpi / 72. The layout scales with the font.
struct FigureStyle {
  double width_pt = 252, height_pt = 180;  // 3.5 × 2.5 in: one column of a two-column paper
  double font_pt = 8;
  double dpi = 300;     // PNG only
  bool legend = true;   // false: the legend's place is kept but not drawn (tests)
  // "W,H" with a unit suffix in|cm|mm|pt (default in): "3.5,2.5in", "8.8,6cm".
  static FigureStyle parse(const std::string& size, double font_pt, double dpi);
  nlohmann::json to_json() const;
};

// Where a figure put things (points from the top left), for the summary and for tests.
struct Box2 {
  double x = 0, y = 0, w = 0, h = 0;
};
struct FigureLayout {
  double width_pt = 0, height_pt = 0;
  Box2 plot, legend;  // legend.w == 0: none
  std::string legend_place;  // "upper right", ..., "outside right", or "" (none)
  nlohmann::json to_json() const;
};

// Display text of a key or label: epsilon_p → "ε" kSub "p", alpha → "α", us → "µs",
// "tag=x" → "x", "k=v" → "k = v". kSub / kSup before a word (or a {group}) draw it as a sub- or
// superscript; a raw key's own underscores stay as they are (force_error_n).
inline constexpr char kSub = '\x01', kSup = '\x02';
std::string display_label(const std::string& raw);

}  // namespace tec::plot
