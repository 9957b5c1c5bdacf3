#include "tec/core/lengths.hpp"

#include <cmath>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"

namespace tec {
namespace {

std::string num(double v) { return format_significant(v, 3); }

// "1/300" or "0.4" or "12": a ratio read at a glance.
std::string ratio_text(double r) {
  if (r > 0 && r < 0.1) return "1/" + std::to_string(std::lround(1 / r));
  if (r > 0 && r < 0.5) return "1/" + num(1 / r);
  return num(r);
}

bool within(double value, const CloudScale& c, const LengthRule& r) {
  return !(c.spacing > 0 && r.warn_below > 0 && value < r.warn_below * c.spacing) &&
         !(c.extent > 0 && r.warn_above > 0 && value > r.warn_above * c.extent);
}

std::string share_text(double share) {
  return share >= 1 ? "the whole cloud" : share == 0.5 ? "half the cloud" : share == 0.1 ? "a tenth of the cloud" : num(share) + " of the cloud";
}

// Larger than the whole cloud: the value read as millimetres, when that fits.
std::string large_hint(const std::string& option, double value, const CloudScale& c, const LengthRule& r) {
  if (value > c.extent && within(value / 1000, c, r)) return "; lengths are in metres: " + num(value) + " mm is " + option + " " + num(value / 1000);
  return "; lengths are in metres";
}

// Smaller than a spacing: the cloud is perhaps in millimetres.
std::string small_hint(const std::string& option, double value, const CloudScale& c) {
  if (c.extent > 20)
    return "; is the cloud in millimetres (" + num(c.extent) + " units across)? then it is " + option + " " + num(value * 1000) +
           ", or rescale the cloud with tec-laplace --scale 0.001";
  return "";
}

}  // namespace

std::string metres_text(double metres) {
  if (std::abs(metres) >= 1 || metres == 0) return num(metres) + " m";
  return num(metres) + " m (" + num(metres * 1000) + " mm)";
}

void check_length(const std::string& option, double value, const CloudScale& c, const LengthRule& r, std::vector<std::string>& warnings) {
  if (!(value > 0) || !std::isfinite(value)) return;  // the options' own checks say "must be positive"
  const std::string head = option + " " + metres_text(value);
  if (c.extent > 0 && r.error_above > 0 && value > r.error_above * c.extent)
    fail(Exit::usage, "", head + " is more than " + share_text(r.error_above) + " (" + num(c.extent) + " m across)" +
                              large_hint(option, value, c, r));
  if (c.spacing > 0 && r.error_below > 0 && value < r.error_below * c.spacing)
    fail(Exit::usage, "", head + " is " + ratio_text(value / c.spacing) + " of the point spacing (" + num(c.spacing) + " m" +
                              "): " + r.error_small + small_hint(option, value, c));
  if (c.extent > 0 && r.warn_above > 0 && value > r.warn_above * c.extent)
    warnings.push_back(head + " is more than " + share_text(r.warn_above) + " (" + num(c.extent) + " m across)" +
                       large_hint(option, value, c, r));
  else if (c.spacing > 0 && r.warn_below > 0 && value < r.warn_below * c.spacing)
    warnings.push_back(head + " is " + ratio_text(value / c.spacing) + " of the point spacing (" + num(c.spacing) + " m" + ")" +
                       (*r.warn_small ? std::string(": ") + r.warn_small : std::string()) + small_hint(option, value, c));
}

void check_position(const std::string& what, double distance, double tolerance, const CloudScale& c, const std::string& instead,
                    std::vector<std::string>& warnings) {
  if (!(distance > tolerance)) return;
  const std::string head = what + " lies " + metres_text(distance) + " from the nearest point of the cloud";
  if (c.extent > 0 && distance > c.extent)
    fail(Exit::usage, "", head + ", farther than the cloud is across (" + num(c.extent) +
                              " m): is it in the cloud's frame and in metres?");
  warnings.push_back(head + ": " + instead);
}

std::string millimetre_cloud_warning(const CloudScale& c) {
  if (!(c.extent > 20 && c.spacing > 0.2)) return "";
  return "the cloud is " + num(c.extent) + " m across with points " + num(c.spacing) +
         " m apart: if its coordinates are millimetres, give --scale 0.001 (every length tec takes is in metres)";
}

}  // namespace tec
