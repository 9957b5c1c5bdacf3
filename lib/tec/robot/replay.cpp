#include "tec/robot/replay.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>

#include "tec/core/error.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/io/format.hpp"

namespace tec::robot {
namespace {

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  for (char ch : line) {
    if (ch == ',') out.emplace_back();
    else if (ch != ' ' && ch != '\t' && ch != '\r') out.back() += ch;
  }
  return out;
}

// Long because each column of a log (t, q, dq, wrench, tau, lines) is checked in its place,
// with the row and the column every error names.
Log read_csv(const std::string& path, int dof) {
  io::ReadLimits lim;  // a long log may be large, but it has lines
  lim.max_line = limits::kMaxLine;
  lim.what = "a replay log";
  std::istringstream in(io::read_all(path, lim));
  std::string line;
  std::size_t row = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    header = cells(line);
  }
  if (header.empty()) fail(Exit::data, path, "empty log");
  const auto column = [&](const std::string& name, bool required) -> long {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return long(i);
    if (required)
      fail(Exit::data, path, "no column '" + name + "' (the header names t, q1..q" + std::to_string(dof) + ", dq1..dq" +
                                 std::to_string(dof) + ", tx ty tz fx fy fz)");
    return -1;
  };
  int joints = 0;
  while (column("q" + std::to_string(joints + 1), false) >= 0) ++joints;
  if (joints != dof)
    fail(Exit::data, path, std::to_string(joints) + " joint columns (q1..q" + std::to_string(joints) + ") for a robot of " +
                               std::to_string(dof) + " joints");
  std::vector<long> cols = {column("t", true)};
  for (int i = 1; i <= dof; ++i) cols.push_back(column("q" + std::to_string(i), true));
  for (int i = 1; i <= dof; ++i) cols.push_back(column("dq" + std::to_string(i), true));
  for (const char* n : {"tx", "ty", "tz", "fx", "fy", "fz"}) cols.push_back(column(n, true));
  const bool has_tau = column("tau1", false) >= 0;
  if (has_tau)
    for (int i = 1; i <= dof; ++i) cols.push_back(column("tau" + std::to_string(i), true));
  const bool has_line = column("px", false) >= 0;
  if (has_line)
    for (const char* n : {"px", "py", "pz", "nx", "ny", "nz"}) cols.push_back(column(n, true));
  std::vector<std::vector<double>> rows;
  std::vector<long double> times;  // a ROS stamp in ns needs 61 bits: more than a double holds
  while (std::getline(in, line)) {
    ++row;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const std::vector<std::string> c = cells(line);
    std::vector<double> v;
    for (long k : cols) {
      const std::string cell = std::size_t(k) < c.size() ? c[std::size_t(k)] : "";
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end || !std::isfinite(x))
        fail(Exit::data, path, "row " + std::to_string(row) + ", column " + header[std::size_t(k)] + ": '" + cell +
                                   "' is not a finite number");
      v.push_back(x);
      if (k == cols[0]) times.push_back(std::strtold(cell.c_str(), nullptr));
    }
    rows.push_back(std::move(v));
  }
  if (rows.empty()) fail(Exit::data, path, "the log has a header but no samples");
  Log L;
  L.raw_t = std::move(times);
  const auto T = Eigen::Index(rows.size());
  L.t.resize(T);
  L.q.resize(T, dof);
  L.dq.resize(T, dof);
  L.wrench.resize(T, 6);
  if (has_tau) L.tau_applied.resize(T, dof);
  if (has_line) L.line_point.resize(T, 3), L.line_normal.resize(T, 3);
  for (Eigen::Index r = 0; r < T; ++r) {
    const std::vector<double>& v = rows[std::size_t(r)];
    std::size_t k = 0;
    L.t[r] = v[k++];
    for (int i = 0; i < dof; ++i) L.q(r, i) = v[k++];
    for (int i = 0; i < dof; ++i) L.dq(r, i) = v[k++];
    for (int i = 0; i < 6; ++i) L.wrench(r, i) = v[k++];
    if (has_tau)
      for (int i = 0; i < dof; ++i) L.tau_applied(r, i) = v[k++];
    if (has_line) {
      for (int i = 0; i < 3; ++i) L.line_point(r, i) = v[k++];
      for (int i = 0; i < 3; ++i) L.line_normal(r, i) = v[k++];
    }
  }
  return L;
}

Log read_h5(const std::string& path, int dof) {
  const h5::File f = h5::File::open(path);
  const std::string hint = "a tec-track log has /track/t, q, dq, wrench_measured";
  Log L;
  L.t = f.read_vector("/track/t", hint);
  const Eigen::Index T = L.t.size();
  // Checked before any other dataset is looked at: an empty log has nothing to replay, and
  // every later step indexes sample 0 and T - 1.
  if (T == 0) fail(Exit::data, path, "the log has no samples (/track/t is empty)");
  L.q = f.read_matrix("/track/q", hint);
  L.dq = f.read_matrix("/track/dq", hint);
  L.wrench = f.read_matrix("/track/wrench_measured", hint);
  if (f.has("/track/tau_applied")) L.tau_applied = f.read_matrix("/track/tau_applied");
  if (f.has("/track/line_point") || f.has("/track/line_normal")) {
    const std::string both = "the target line needs both /track/line_point and /track/line_normal";
    L.line_point = f.read_matrix("/track/line_point", both);
    L.line_normal = f.read_matrix("/track/line_normal", both);
  }
  if (f.has("/track/line_free")) {
    L.line_free = f.read_u8("/track/line_free");
    if (Eigen::Index(L.line_free.size()) != T)
      fail(Exit::data, path, "/track/line_free has " + std::to_string(L.line_free.size()) + " samples, /track/t " + std::to_string(T));
  }
  if (f.has_attr("/track", "free_offset_m")) {
    const nlohmann::json v = f.attr("/track", "free_offset_m");
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
      fail(Exit::data, path, "/track attribute free_offset_m is not a length");
    L.free_offset_m = v.get<double>();
  }
  if (f.has_attr("/track", "following_from_s")) {
    const nlohmann::json v = f.attr("/track", "following_from_s");
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(Exit::data, path, "/track attribute following_from_s is not a number of seconds");
    L.following_from_s = v.get<double>();
  }
  if (f.has_attr("/track", "object_pose")) {
    const nlohmann::json m = f.attr("/track", "object_pose");
    bool ok = m.is_array() && m.size() == 16;
    Eigen::Matrix4d pm;
    for (int i = 0; ok && i < 16; ++i) {
      ok = m[std::size_t(i)].is_number() && std::isfinite(m[std::size_t(i)].get<double>());
      if (ok) pm.data()[i] = m[std::size_t(i)].get<double>();
    }
    Eigen::Isometry3d P;
    P.matrix() = pm;
    // A rigid motion: orthonormal rotation, last row 0 0 0 1.
    ok = ok && (P.linear() * P.linear().transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         P.linear().determinant() > 0 && (pm.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() < 1e-12;
    if (!ok) fail(Exit::data, path, "/track attribute object_pose is not a rigid 4 × 4 matrix (16 numbers, column-major)");
    L.object_pose = P;
  }
  if (L.q.cols() != dof)
    fail(Exit::data, path, "/track/q has " + std::to_string(L.q.cols()) + " joints for a robot of " + std::to_string(dof));
  // Every per-sample dataset must have exactly T rows: the replay indexes them all by sample.
  std::vector<std::tuple<const Eigen::MatrixXd*, const char*, Eigen::Index>> shapes = {
      {&L.q, "/track/q", dof}, {&L.dq, "/track/dq", dof}, {&L.wrench, "/track/wrench_measured", 6}};
  if (f.has("/track/tau_applied")) shapes.emplace_back(&L.tau_applied, "/track/tau_applied", dof);
  if (f.has("/track/line_point") || f.has("/track/line_normal")) {
    shapes.emplace_back(&L.line_point, "/track/line_point", 3);
    shapes.emplace_back(&L.line_normal, "/track/line_normal", 3);
  }
  for (const auto& [m, what, cols] : shapes)
    if (m->rows() != T || m->cols() != cols)
      fail(Exit::data, path, std::string(what) + " is " + std::to_string(m->rows()) + " × " + std::to_string(m->cols()) +
                                 ", not " + std::to_string(T) + " × " + std::to_string(cols) + " (one row per sample of /track/t)");
  for (Eigen::Index r = 0; r < T; ++r) {
    bool finite = std::isfinite(L.t[r]);
    for (const auto& [m, what, cols] : shapes) finite = finite && m->row(r).allFinite();
    if (!finite) fail(Exit::data, path, "sample " + std::to_string(r) + ": a value is not finite");
  }
  return L;
}

}  // namespace

void check_sample_period(const Log& log, double seconds_per_unit) {
  const Eigen::Index T = log.t.size();
  if (T < 2) return;
  std::vector<double> dt(std::size_t(T - 1));
  for (Eigen::Index r = 1; r < T; ++r) dt[std::size_t(r - 1)] = log.t[r] - log.t[r - 1];
  std::nth_element(dt.begin(), dt.begin() + std::ptrdiff_t(dt.size() / 2), dt.end());
  const double period = dt[dt.size() / 2];
  if (period >= 1e-5 && period <= 1) return;
  // What unit the numbers look like: the one that puts the period nearest 1 ms.
  std::string guess;
  double best = 1e300;
  for (const auto& [name, per] : {std::pair{"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}}) {
    const double p = period / seconds_per_unit * per;
    if (p >= 1e-5 && p <= 1 && std::abs(std::log10(p) + 3) < best) best = std::abs(std::log10(p) + 3), guess = name;
  }
  fail(Exit::data, log.name,
       "the median sample period is " + format_double(period) + " s, outside 1e-5 … 1 s" +
           (guess.empty() ? std::string(": the time column is not in a known unit")
                          : ": the times look like " + guess + " (--time-unit " + guess + ")"));
}

Log read_log(const std::string& path, int dof, double seconds_per_unit) {
  const io::Format f = io::detect_input_format(path, io::read_head(path, 512));
  Log L = f == io::Format::hdf5 ? read_h5(path, dof) : read_csv(path, dof);
  L.name = path;
  if (seconds_per_unit != 1) {
    // Relative to the first sample, subtracted before rounding to double (see read_log).
    const long double t0 = L.raw_t.empty() ? L.t[0] : L.raw_t[0];
    for (Eigen::Index r = 0; r < L.t.size(); ++r)
      L.t[r] = double(((L.raw_t.empty() ? (long double)L.t[r] : L.raw_t[std::size_t(r)]) - t0) * (long double)seconds_per_unit);
  }
  L.raw_t.clear();
  for (Eigen::Index r = 1; r < L.t.size(); ++r)
    if (!(L.t[r] > L.t[r - 1]))
      fail(Exit::data, path, "sample " + std::to_string(r) + ": time " + format_double(L.t[r]) + " does not follow " +
                                 format_double(L.t[r - 1]));
  check_sample_period(L, seconds_per_unit);
  return L;
}

CoverLines read_cover_lines(const h5::File& f, int agent) {
  CoverLines c;
  std::vector<std::uint64_t> shape;
  const std::vector<double> p = f.read_flat("/cover/projected", shape);
  std::vector<std::uint64_t> nshape;
  const std::vector<double> n = f.read_flat("/cover/normal", nshape);
  if (shape.size() != 3 || shape[2] != 3 || nshape != shape) fail(Exit::data, f.name(), "/cover/projected is not (T, A, 3)");
  if (agent < 0 || std::uint64_t(agent) >= shape[1])
    fail(Exit::usage, f.name(), "has " + std::to_string(shape[1]) + " agents, no agent " + std::to_string(agent));
  if (shape[0] == 0) fail(Exit::data, f.name(), "/cover/projected has no steps");
  const auto T = Eigen::Index(shape[0]), A = Eigen::Index(shape[1]);
  c.point.resize(T, 3);
  c.normal.resize(T, 3);
  for (Eigen::Index t = 0; t < T; ++t)
    for (int k = 0; k < 3; ++k) {
      c.point(t, k) = p[std::size_t((t * A + agent) * 3 + k)];
      c.normal(t, k) = n[std::size_t((t * A + agent) * 3 + k)];
    }
  if (f.has("/cover/transit")) {
    std::vector<std::uint64_t> tshape;
    const std::vector<double> tr = f.read_flat("/cover/transit", tshape);
    if (tshape != std::vector<std::uint64_t>{shape[0], shape[1]}) fail(Exit::data, f.name(), "/cover/transit is not (T, A)");
    c.transit.resize(std::size_t(T));
    for (Eigen::Index t = 0; t < T; ++t) c.transit[std::size_t(t)] = tr[std::size_t(t * A + agent)] != 0;
  }
  if (f.has_attr("/cover", "dt")) {
    const nlohmann::json dt = f.attr("/cover", "dt");
    // --line-by time divides by it.
    if (!dt.is_number() || !(dt.get<double>() > 0) || !std::isfinite(dt.get<double>()))
      fail(Exit::data, f.name(), "/cover attribute dt is not a positive number of seconds");
    c.dt = dt.get<double>();
  }
  if (f.has_attr("/cover", "agent_radius")) {
    const nlohmann::json r = f.attr("/cover", "agent_radius");
    if (r.is_number() && r.get<double>() > 0 && std::isfinite(r.get<double>())) c.agent_radius = r.get<double>();
  }
  return c;
}

namespace {

// Where each sample's target line comes from: the mode in effect and, following, from when.
struct Alignment {
  LineBy by = LineBy::time;
  double follow_from = 0;  // s on the log's clock
  std::string why;
  nlohmann::json report;
};

}  // namespace

std::pair<double, std::string> following_from(const Log& log, double contact_threshold, double settle) {
  const Eigen::Index T = log.t.size();
  if (log.following_from_s) return {*log.following_from_s, "the log (/track attribute following_from_s)"};
  Eigen::Index first = 0;
  while (first < T && !(log.wrench.row(first).tail<3>().norm() > contact_threshold)) ++first;
  if (first == T) return {T ? log.t[0] : 0.0, "no contact in the log (no force above --contact-threshold): its first sample"};
  return {log.t[first] + settle, "the first contact (" + format_double(log.t[first] - log.t[0]) + " s into the log) plus --settle " +
                                     format_double(settle) + " s"};
}

namespace {

Alignment align(const Log& log, const ReplayOptions& o) {
  const Eigen::Index T = log.t.size();
  const bool has_lines = log.line_point.rows() == T && log.line_normal.rows() == T && log.line_point.cols() == 3;
  Alignment a;
  a.by = o.by == LineBy::automatic ? (has_lines ? LineBy::log : LineBy::follow) : o.by;
  static const char* const names[] = {"automatic", "follow", "time", "index", "log"};
  a.report = {{"line_by", names[int(a.by)]}};
  if (o.by == LineBy::automatic)
    a.report["line_by_from"] = has_lines ? "the log's own target lines (px..nz, or /track/line_point)" : "no lines in the log: the coverage run, following";
  if (a.by != LineBy::follow) return a;
  std::tie(a.follow_from, a.why) = following_from(log, o.contact_threshold, o.settle);
  a.report["following_from"] = a.why;
  a.report["following_from_s"] = a.follow_from - log.t[0];
  return a;
}

// Sample s's target line: the log's, or the coverage run's step by the alignment.
TargetLine line_at(const Log& log, const CoverLines* lines, const Alignment& a, Eigen::Index s) {
  TargetLine line;
  if (a.by == LineBy::log) {
    line.point = log.line_point.row(s).transpose();
    line.normal = log.line_normal.row(s).transpose();
    line.free = std::size_t(s) < log.line_free.size() && log.line_free[std::size_t(s)];
    return line;
  }
  const Eigen::Index steps = lines->point.rows();
  if (a.by == LineBy::follow) {
    // As tec-track simulate moves its target: the first step until following, then the agent
    // in time, interpolated between steps (the normal renormalized), the last step after.
    if (log.t[s] < a.follow_from) {
      line.point = lines->point.row(0).transpose();
      line.normal = lines->normal.row(0).normalized().transpose();
      return line;
    }
    const double u = (log.t[s] - a.follow_from) / lines->dt;
    const auto k = u < double(steps - 1) ? Eigen::Index(std::floor(u)) : steps - 1;
    if (k >= steps - 1) {
      line.point = lines->point.row(steps - 1).transpose();
      line.normal = lines->normal.row(steps - 1).normalized().transpose();
      return line;
    }
    const double w = u - double(k);
    line.point = (1 - w) * lines->point.row(k).transpose() + w * lines->point.row(k + 1).transpose();
    line.normal = ((1 - w) * lines->normal.row(k) + w * lines->normal.row(k + 1)).normalized().transpose();
    // A transit, as simulate flies it: the tool point held above the flight path.
    if (lines->in_transit(k) || lines->in_transit(k + 1)) line.free = true, line.point += log.free_offset_m.value_or(0.0) * line.normal;
    return line;
  }
  // Clamped as a double: a long log over a short dt must not overflow the integer.
  const double at = a.by == LineBy::index ? double(s) : std::floor((log.t[s] - log.t[0]) / lines->dt);
  const Eigen::Index k = at >= double(steps - 1) ? steps - 1 : at > 0 ? Eigen::Index(at) : 0;
  line.point = lines->point.row(k).transpose();
  line.normal = lines->normal.row(k).transpose();
  return line;
}

}  // namespace

ReplayResult replay(const Log& log, ContactController& c, const CoverLines* lines, const ReplayOptions& opt) {
  const Eigen::Index T = log.t.size();
  const int N = c.chain().dof();
  // read_log guarantees these for its logs; a Log built in memory is checked here, since the
  // loop below indexes every sample of every series.
  if (T == 0) fail(Exit::data, log.name, "the log has no samples");
  const auto per_sample = [&](const Eigen::MatrixXd& m, Eigen::Index cols) { return m.rows() == T && m.cols() == cols; };
  if (!per_sample(log.q, N) || !per_sample(log.dq, N) || !per_sample(log.wrench, 6) ||
      (log.tau_applied.size() && !per_sample(log.tau_applied, N)))
    fail(Exit::data, log.name, "the log's series do not all have one row per sample");
  const Alignment a = align(log, opt);
  if (a.by == LineBy::log && !(per_sample(log.line_point, 3) && per_sample(log.line_normal, 3)))
    fail(Exit::data, log.name, "the log has no px py pz nx ny nz columns for the target line");
  if (a.by != LineBy::log && !lines) fail(Exit::usage, "", "give the target lines: --cover FILE, or --line-by log");
  if (a.by != LineBy::log && (lines->point.rows() == 0 || lines->normal.rows() != lines->point.rows() || !(lines->dt > 0)))
    fail(Exit::data, "", "the coverage run has no target lines");
  ReplayResult r;
  for (Eigen::MatrixXd* m : {&r.w_line, &r.w_damping, &r.w_force}) m->resize(T, 6);
  r.tau.resize(T, N);
  r.target_point.resize(T, 3);
  r.target_normal.resize(T, 3);
  r.angle_error.resize(T);
  r.distance_error.resize(T);
  r.force_error.resize(T);
  r.saturated.assign(std::size_t(T * N), 0);
  c.reset();
  double contact = 0, saturated_samples = 0, applied_sq = 0;
  for (Eigen::Index s = 0; s < T; ++s) {
    const TargetLine line = line_at(log, lines, a, s);
    const ControlOutput o = with_file(log.name, [&] {
      return c.step(log.t[s], log.q.row(s).transpose(), log.dq.row(s).transpose(), log.wrench.row(s).transpose(), line);
    });
    r.tau.row(s) = o.tau.transpose();
    r.w_line.row(s) = o.w_line.transpose();
    r.w_damping.row(s) = o.w_damping.transpose();
    r.w_force.row(s) = o.w_force.transpose();
    r.target_point.row(s) = line.point.transpose();
    r.target_normal.row(s) = line.normal.transpose();
    r.angle_error[s] = o.angle_error;
    r.distance_error[s] = o.distance_error;
    r.force_error[s] = o.force_error;
    bool any = false;
    for (int i = 0; i < N; ++i) {
      r.saturated[std::size_t(s * N + i)] = o.saturated[std::size_t(i)];
      any = any || o.saturated[std::size_t(i)];
    }
    saturated_samples += any;
    const double dt = s + 1 < T ? log.t[s + 1] - log.t[s] : 0;
    if (log.wrench.row(s).tail<3>().norm() > opt.contact_threshold) contact += dt;  // in contact: a measured force
    if (log.tau_applied.size()) applied_sq += (o.tau - log.tau_applied.row(s).transpose()).squaredNorm();
  }
  const auto rms = [](const Eigen::VectorXd& v) { return std::sqrt(v.squaredNorm() / double(v.size())); };
  r.summary = {{"samples", T},
               {"duration_s", log.t[T - 1] - log.t[0]},
               {"angle_error_rad", {{"rms", rms(r.angle_error)}, {"max", r.angle_error.cwiseAbs().maxCoeff()}}},
               {"distance_error_m", {{"rms", rms(r.distance_error)}, {"max", r.distance_error.cwiseAbs().maxCoeff()}}},
               {"force_error_n", {{"rms", rms(r.force_error)}, {"max", r.force_error.cwiseAbs().maxCoeff()}}},
               {"time_in_contact_s", contact},
               {"saturation_share", saturated_samples / double(T)},
               {"max_torque_nm", r.tau.cwiseAbs().maxCoeff()},
               {"alignment", a.report}};
  if (log.tau_applied.size()) r.summary["rms_difference_to_applied_nm"] = std::sqrt(applied_sq / double(T * N));
  return r;
}

void write_log(h5::File& f, const Log& log) {
  f.write_vector("/track/t", log.t);
  f.write_matrix("/track/q", log.q);
  f.write_matrix("/track/dq", log.dq);
  f.write_matrix("/track/wrench_measured", log.wrench);
  if (log.tau_applied.rows()) f.write_matrix("/track/tau_applied", log.tau_applied);
  if (log.object_pose) write_object_pose(f, *log.object_pose);
  if (log.following_from_s) f.set_attr("/track", "following_from_s", *log.following_from_s);
  if (log.free_offset_m) f.set_attr("/track", "free_offset_m", *log.free_offset_m);
  if (!log.line_free.empty()) f.write_u8("/track/line_free", log.line_free.data(), std::uint64_t(log.line_free.size()), 0);
}

void write_object_pose(h5::File& f, const Eigen::Isometry3d& P) {
  const Eigen::Matrix4d pm = P.matrix();
  f.set_attr("/track", "object_pose", std::vector<double>(pm.data(), pm.data() + 16));
}

void write_replay(h5::File& f, const Log& log, const ReplayResult& r) {
  write_log(f, log);
  f.write_matrix("/track/tau", r.tau);
  f.write_matrix("/track/w_line", r.w_line);
  f.write_matrix("/track/w_damping", r.w_damping);
  f.write_matrix("/track/w_force", r.w_force);
  f.write_matrix("/track/target_point", r.target_point);
  f.write_matrix("/track/target_normal", r.target_normal);
  f.write_vector("/track/line_angle", r.angle_error);
  f.write_vector("/track/line_distance", r.distance_error);
  f.write_vector("/track/force_error", r.force_error);
  f.write_u8("/track/saturated", r.saturated.data(), std::uint64_t(log.t.size()), std::uint64_t(r.tau.cols()));
  f.set_attr("/track", "wrench_frame", std::string("sensor (flange) for wrench_measured; tool for w_*; (torque, force)"));
}

double CoverLines::step_at(double s) const {
  if (time.empty()) return s / dt;
  if (s <= 0) return s / dt;
  const auto at = std::upper_bound(time.begin(), time.end(), s);
  if (at == time.end()) return double(time.size() - 1) + (s - time.back()) / dt;
  const auto k = std::size_t(at - time.begin()) - 1;
  return double(k) + (s - time[k]) / (time[k + 1] - time[k]);
}

double CoverLines::time_of(double step) const {
  if (time.empty() || step <= 0) return step * dt;
  const auto k = std::size_t(std::floor(step));
  if (k + 1 >= time.size()) return time.back() + (step - double(time.size() - 1)) * dt;
  return time[k] + (step - double(k)) * (time[k + 1] - time[k]);
}

void place_lines(CoverLines& lines, const Eigen::Isometry3d& P) {
  for (Eigen::Index k = 0; k < lines.point.rows(); ++k) {
    lines.point.row(k) = (P * Eigen::Vector3d(lines.point.row(k).transpose())).transpose();
    lines.normal.row(k) = (P.linear() * lines.normal.row(k).transpose()).transpose();
  }
}

}  // namespace tec::robot
