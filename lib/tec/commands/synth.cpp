#include "tec/commands/synth.hpp"

#include <nlohmann/json.hpp>

#include "tec/commands/context.hpp"
#include "tec/core/strings.hpp"
#include "tec/core/error.hpp"
#include "tec/io/cloud_io.hpp"

namespace tec::commands {
using namespace synth;

namespace {

Eigen::Vector3d vec3(const std::vector<double>& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

template <class T>
T parsed(std::optional<T> value, const std::string& option, const std::string& given) {
  if (!value) fail(Exit::usage, "", "unknown " + option + " '" + given + "'");
  return *value;
}

}  // namespace

void run_synth_command(SynthCommand& c, RunContext& ctx) {
  Options& o = c.o;
  o.shape = parsed(parse_shape(c.shape), "--shape", c.shape);
  o.sampling = parsed(parse_sampling(c.sampling), "--sampling", c.sampling);
  o.target = parsed(parse_target(c.target), "--target", c.target);
  if (!c.view.empty()) o.view = vec3(c.view);
  if (!c.target_at.empty()) o.target_at = vec3(c.target_at);
  if (!c.occluder.empty()) o.occluder = Eigen::Vector4d(c.occluder[0], c.occluder[1], c.occluder[2], c.occluder[3]);
  o.seed = ctx.seed();
  io::WriteOptions wo;
  wo.ascii = c.ascii;
  if (!c.format.empty()) {
    wo.format = io::format_from_name(c.format);
    if (wo.format == io::Format::unknown) fail(Exit::usage, "", "unknown --format '" + c.format + "'");
  }
  Cloud cloud = generate(o);
  ctx.mark("generate");
  ctx.stamp(cloud);
  io::write_cloud(c.output, cloud, wo);
  ctx.mark("write");
  auto& s = ctx.summary();
  s["output"] = c.output;
  s["points"] = cloud.size();
  s["target_points"] = int((cloud.field("target")->values.array() > 0).count());
  s["analytic"] = analytic(o, c.eigenvalues);
  if (o.mesh) s["faces"] = cloud.faces.rows();
  ctx.done(display_output(c.output) + ": " + std::to_string(cloud.size()) + (o.mesh ? " vertices of a mesh of " + std::to_string(cloud.faces.rows()) + " triangles" : " points") + " on a " + c.shape + ", " +
           std::to_string(s["target_points"].get<int>()) + " in the target");
}

}  // namespace tec::commands
