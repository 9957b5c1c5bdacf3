#include "tec/eval/run.hpp"

#include <cstring>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <utility>

#include "tec/core/error.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/h5.hpp"
#include "tec/core/limits.hpp"

namespace tec::eval {
namespace {

std::vector<Eigen::Vector3d> triples(const h5::File& f, const std::string& path, long steps, std::size_t agents) {
  std::vector<std::uint64_t> shape;
  const std::vector<double> v = f.read_flat(path, shape);
  if (v.size() != std::size_t(steps) * agents * 3)
    fail(Exit::data, f.name(), path + " does not hold " + std::to_string(steps) + " steps of " + std::to_string(agents) + " agents");
  std::vector<Eigen::Vector3d> out(std::size_t(steps) * agents);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

std::uint64_t fnv1a(const void* data, std::size_t bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
  return h;
}

}  // namespace

Run load_run(const std::string& path, bool need_basis) {
  const h5::File f = h5::File::open(path);
  Run r;
  r.path = path;
  const std::string hint = "is it a tec-cover output?";
  if (!f.has("/cover/x")) fail(Exit::data, path, "no /cover/x: not a coverage run (make it with tec-cover)");
  const Cloud c = io::read_cloud_h5(f);
  r.points = c.points;
  r.colors = c.colors;
  r.cloud_id = fnv1a(r.points.data(), sizeof(double) * std::size_t(r.points.size()));
  r.p = f.read_vector("/target/p", "make it with tec-target");
  if (r.p.size() != r.points.rows()) fail(Exit::data, path, "/target/p does not have one value per point");
  r.p /= r.p.sum();
  if (f.has("/laplacian/M")) r.M = f.read_vector("/laplacian/M");
  if (need_basis) {
    if (!f.has("/eigs/vectors")) fail(Exit::data, path, "no /eigs: the spectral metric needs the eigenbasis (make it with tec-eigs)");
    if (r.M.size() != r.points.rows()) fail(Exit::data, path, "no /laplacian/M for the spectral metric");
    r.lambda = f.read_vector("/eigs/values");
    r.phi = f.read_matrix("/eigs/vectors");
  }
  for (const std::string& a : f.attr_names("/cover")) r.attrs[a] = f.attr("/cover", a);
  const std::vector<std::uint64_t> shape = f.info("/cover/x").shape;
  if (shape.size() != 3 || shape[2] != 3) fail(Exit::data, path, "/cover/x is not (T, A, 3)");
  // Every metric reads the first and the last step of the first agent.
  if (shape[0] == 0 || shape[1] == 0) fail(Exit::data, path, "/cover/x has no steps or no agents");
  r.steps = long(shape[0]);
  r.agents = std::size_t(shape[1]);
  r.x = triples(f, "/cover/x", r.steps, r.agents);
  r.projected = triples(f, "/cover/projected", r.steps, r.agents);
  r.v = triples(f, "/cover/v", r.steps, r.agents);
  r.epsilon = f.read_vector("/cover/epsilon", hint);
  if (f.has("/cover/edge")) {
    const h5::RowMatrixXd e = f.read_matrix("/cover/edge");
    if (e.rows() != r.steps || e.cols() != Eigen::Index(r.agents)) fail(Exit::data, path, "/cover/edge is not (T, A) as /cover/x");
    for (long t = 0; t < r.steps; ++t)
      for (std::size_t a = 0; a < r.agents; ++a) r.edge.push_back(e(t, Eigen::Index(a)));
  }
  if (r.epsilon.size() != r.steps) fail(Exit::data, path, "/cover/epsilon and /cover/x differ in steps");
  r.c = f.read_vector("/cover/c", hint);
  r.u = f.read_vector("/cover/u", hint);
  r.remaining = f.read_vector("/cover/remaining", hint);
  // Per-point fields, indexed by point in the metrics and the render.
  for (const auto& [v, what] : {std::pair{&r.c, "/cover/c"}, std::pair{&r.u, "/cover/u"}, std::pair{&r.remaining, "/cover/remaining"}})
    if (v->size() != r.points.rows()) fail(Exit::data, path, std::string(what) + " does not have one value per point");
  if (need_basis && (r.phi.rows() != r.points.rows() || r.lambda.size() != r.phi.cols()))
    fail(Exit::data, path, "/eigs/vectors is not one row per point and one column per value of /eigs/values");
  return r;
}

std::string parameter(const Run& r, const std::string& key) {
  const auto attr = [&](const char* name) -> std::string {
    if (!r.attrs.contains(name)) fail(Exit::data, r.path, "has no /cover attribute '" + std::string(name) + "' to group by");
    const auto& v = r.attrs[name];
    if (v.is_number()) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.10g", v.get<double>());  // readable; distinct runs stay distinct
      return std::string(buf);
    }
    return v.is_string() ? v.get<std::string>() : limits::json_text(v);
  };
  if (key == "n_M" || key == "modes") return attr("modes");
  if (key == "alpha") return attr("alpha_at_start");
  if (key == "r_a" || key == "radius") return attr("agent_radius");
  if (key == "object") {
    std::ostringstream s;
    s << std::hex << std::setw(16) << std::setfill('0') << r.cloud_id;
    return s.str();
  }
  if (key == "dir") {  // the folder holding the run: a study's layout names the object
    const std::filesystem::path parent = std::filesystem::path(r.path).parent_path();
    return parent.empty() ? std::string(".") : parent.filename().string();
  }
  if (key == "start") {
    const Eigen::Vector3d& x = r.x.front();
    return format_double(x[0]) + "," + format_double(x[1]) + "," + format_double(x[2]);
  }
  return attr(key.c_str());
}

}  // namespace tec::eval
