#include "tec/plot/ticks.hpp"

#include <algorithm>
#include <cmath>

#include "tec/core/strings.hpp"
#include "tec/plot/style.hpp"

namespace tec::plot {

std::vector<double> ticks(double lo, double hi, double* step_out, int target) {
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target, mag = std::pow(10, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3 ? 2 * mag : raw / mag < 7 ? 5 * mag : 10 * mag;
  if (step_out) *step_out = step;
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 * step ? 0 : v);
  return t;
}

std::string times_power_of_ten(double v) {
  const int k = int(std::floor(std::log10(std::abs(v))));
  const std::string m = format_significant(v / std::pow(10.0, k), 3);
  return (m == "1" ? "" : m + "×") + "10" + std::string(1, kSup) + "{" + std::to_string(k) + "}";
}

std::string tick_label(double v, double step) {
  if (v != 0 && (std::abs(v) >= 1e5 || std::abs(step) < 1e-4)) return times_power_of_ten(v);
  const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
  const std::string s = format_fixed(v, decimals);
  return s.find_first_not_of("-0.") == std::string::npos ? s.substr(s[0] == '-' ? 1 : 0) : s;
}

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
std::string log_label(double at, bool plain) {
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

}  // namespace tec::plot
