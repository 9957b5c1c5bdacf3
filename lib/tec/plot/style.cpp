#include "tec/plot/style.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec::plot {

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

}  // namespace tec::plot
