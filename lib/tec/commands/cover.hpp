#pragma once
// tec-cover as a library function: tools/tec-cover.cpp declares the options into a
// CoverCommand and calls run_cover_command. The presets, the derived defaults and the JSON
// summary live here, next to the Options they resolve, so the summary reports the values in
// effect (a preset's included).
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "tec/coverage/cover.hpp"

namespace tec::commands {

class RunContext;

// The command line as given: names (strings) and numbers, before presets and defaults.
struct CoverCommand {
  std::string input, output, target_file, starts_file, start_index = "0", ply, tag;
  std::string preset = "default", controller = "multiscale", edge = "slide";
  std::string footprint = "cga", heat = "spectral", gradient = "agent", tangent = "cga", dynamics = "second", drive = "unit",
              alpha = "auto", step_rule = "limited", transit = "on";
  std::vector<std::string> start;
  // Lengths as given: metres ("0.0075"), mean spacings ("4h"), agent radii ("0.4r", limits only).
  std::string radius, v_max, a_max, clearance, transit_speed;  // the last two: empty = r_a, v_max
  coverage::Options o;
  double voxel = 0;  // the notebook preset's length unit (0: h)
  long snapshot_every = 0;
  bool naive = false, ascii = false, lean = false;
  bool resolved = false;           // apply_preset has run
  std::vector<std::string> notes;  // what it had to say
};

// What the presets are: default (tec's), tec-0.1 (the defaults before the multiscale
// controller: diffusion at τ = 0.6 r_a², edge stop), notebook (the authors' published loop).
// `paper` is the name tec 0.1 gave its defaults: taken as default, with a warning.
const std::vector<std::string>& preset_names();

// Applies the preset (command-line values win: `given` tells which options were set) and the
// names to `c.o`, once; Exit::usage for an unknown name. Lengths not given become the preset's
// specs (the notebook's in voxels: 2.5, 1, 2; the defaults 5h, 1h, 1h), resolved once h is
// known (resolve_lengths). Returns warnings.
std::vector<std::string> apply_preset(CoverCommand& c, const std::function<bool(const std::string&)>& given);
// The options in effect after the preset, by option name: what the summary's parameters,
// --print-config and a file's provenance report (cli::Tool::resolve_parameters), so a
// recorded run replays.
nlohmann::json effective_parameters(CoverCommand& c, const std::function<bool(const std::string&)>& given);
// The lengths in metres once h is known: --radius, --v-max and --a-max (h and r suffixes).
// Exit::usage for a malformed or non-positive length.
void resolve_lengths(CoverCommand& c, double h);
// "0.0075" (metres), "4h" (× h), "0.4r" (× r, when r > 0 is given): the length in metres.
double parse_length(const std::string& spec, const std::string& option, double h, double r = 0);

// The options in effect, with every derived default resolved (r_a, limits, α at the start,
// the multiscale ladder, the stall window): the summary's "settings".
nlohmann::json settings_json(const CoverCommand& c, const coverage::Problem& pr, const coverage::Result& r);

// The whole tool: reads, runs, writes the outputs and fills ctx.summary().
void run_cover_command(CoverCommand& c, RunContext& ctx, const std::function<bool(const std::string&)>& given);

}  // namespace tec::commands
