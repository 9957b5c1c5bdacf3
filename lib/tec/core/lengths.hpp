#pragma once
// Every length a user types, checked against the cloud it applies to, both ways: a value in
// millimetres where metres are meant (--radius 7.5 on a 12 cm cup) is larger than the cloud; a
// cloud in millimetres given metre parameters (--radius 0.01 on points 3 units apart) makes it
// smaller than one spacing. Both run silently wrong unless someone says so.
//
// What is an error and what a warning (tec-formats(5), LENGTHS): a length that leaves the run
// nothing to work with is an error (exit 64, before any output): larger than the whole cloud, or
// a footprint a tenth of the spacing that touches no point but the nearest. A length that is
// merely unusual (a footprint under one spacing, over half the cloud; a step under a hundredth of
// a spacing) warns and runs.
#include <string>
#include <vector>

namespace tec {

// The cloud a length is checked against: its mean point spacing h and its bounding-box diagonal.
struct CloudScale {
  double spacing = 0;
  double extent = 0;
};

// Bounds of one kind of length, in spacings (below) and in extents (above); 0 = unchecked.
struct LengthRule {
  double error_below = 0;  // × spacing
  double warn_below = 0;   // × spacing
  double warn_above = 0;   // × extent
  double error_above = 0;  // × extent
  const char* error_small = "";  // what goes wrong below error_below, e.g. "the footprint holds no point but the nearest"
  const char* warn_small = "";   // and below warn_below
};

// An agent's or a target's footprint: it must hold points and leave the cloud room.
inline constexpr LengthRule kFootprintLength{0.1, 1.0, 0.5, 1.0, "the footprint holds no point but the nearest",
                                               "the footprint holds a point or two"};
// A step (--v-max) or its change (--a-max): no step may cross the cloud.
inline constexpr LengthRule kStepLength{0, 0.01, 0.5, 1.0, "", "crossing one spacing takes more than 100 steps"};
// A voxel edge: beyond a tenth of the cloud little is left (the preprocessing says whether any
// points merged, which is the check below the spacing).
inline constexpr LengthRule kVoxelLength{0, 0, 0.1, 1.0, "", ""};

// "0.0075 m (7.5 mm)": three significant digits, and the millimetres below a metre.
std::string metres_text(double metres);

// Checks `value` (metres) of `option` against the cloud: throws Error(usage) naming the option,
// the value, the cloud's spacing or extent and the reading in the other unit; appends warnings.
// An unknown scale (0) skips that side.
void check_length(const std::string& option, double value, const CloudScale& cloud, const LengthRule& rule,
                  std::vector<std::string>& warnings);

// A point given on the command line (a start, a disk centre) `distance` metres from the nearest
// point of the cloud: warns beyond `tolerance` (saying what is done instead, `instead`), fails
// (usage) beyond the cloud's extent, where it is in another frame or unit rather than a little off.
void check_position(const std::string& what, double distance, double tolerance, const CloudScale& cloud, const std::string& instead,
                    std::vector<std::string>& warnings);

// A cloud tens of metres across with points metres apart was most likely captured in
// millimetres: the warning, or empty.
std::string millimetre_cloud_warning(const CloudScale& cloud);

}  // namespace tec
