#pragma once
// Where an axis gets its ticks and what they say: nice steps on a linear axis, decades (with
// 2s and 5s) on a log axis, numbers that stay readable at any magnitude.
#include <string>
#include <vector>

namespace tec::plot {

// "Nice" tick values covering [lo, hi], and the step between them.
std::vector<double> ticks(double lo, double hi, double* step_out = nullptr, int target = 5);

// v as m×10^k (k the decade of v), "10^k" alone when m is 1: the one form of a number too
// large or too small for plain digits on any axis.
std::string times_power_of_ten(double v);

// Labels of linear ticks: one number of decimals for the whole axis (0.5, 1.0, 1.5), plain up
// to 10⁵, then mantissa × 10^k.
std::string tick_label(double v, double step);

// Ticks of a log10 axis: labelled decades (10^k), unlabelled 2 and 5 between them when the
// range spans fewer than three; at least the two ends when it spans less than one decade.
struct LogTick {
  double at;  // log10 of the value
  bool major;
  bool plain = false;  // labelled with the 2s and 5s: every label a plain number (50, 100, 200)
};
std::vector<LogTick> log_ticks(double lo, double hi);
std::string log_label(double at, bool plain = false);

}  // namespace tec::plot
