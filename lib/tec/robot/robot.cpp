#include "tec/robot/robot.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>

#include "tec/cga/cga.hpp"
#include "tec/core/error.hpp"
#include "tec/core/paths.hpp"
#include "tec/core/limits.hpp"
#include "tec/core/strings.hpp"
#include "tec/io/bytes.hpp"
#include "tec/io/cloud_io.hpp"
#include "tec/target/build.hpp"

namespace tec::robot {
namespace {

Eigen::Isometry3d rpy_pose(double x, double y, double z, double r, double p, double yw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // URDF: fixed-axis roll about x, then pitch about y, then yaw about z: R = Rz(yaw) Ry(pitch) Rx(roll).
  T.linear() = (Eigen::AngleAxisd(yw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Eigen::Isometry3d pose_of(const urdf::Pose& p) {
  double r, pi, y;
  p.rotation.getRPY(r, pi, y);
  return rpy_pose(p.position.x, p.position.y, p.position.z, r, pi, y);
}

// A URDF's mesh file name as a path: package://PKG/REST in a folder PKG on $ROS_PACKAGE_PATH or
// above the URDF (a description checked out as PKG/urdf/arm.urdf), file://PATH, or relative to
// the URDF's folder. Empty when not found.
std::string mesh_path(const std::string& uri, const std::string& urdf) {
  namespace fs = std::filesystem;
  const fs::path here = fs::absolute(fs::path(urdf)).parent_path();
  if (starts_with(uri, "file://")) return fs::exists(uri.substr(7)) ? uri.substr(7) : "";
  if (!starts_with(uri, "package://")) {
    const fs::path p = fs::path(uri).is_absolute() ? fs::path(uri) : here / uri;
    return fs::exists(p) ? p.string() : "";
  }
  const std::string rest = uri.substr(10);
  const std::string pkg = rest.substr(0, rest.find('/')), inside = rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/') + 1);
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH"))
    for (std::string_view d : split_tokens(env, ":")) roots.emplace_back(std::string(d));
  for (fs::path up = here; !up.empty(); up = up.parent_path()) {
    if (up.filename() == pkg && fs::exists(up / inside)) return (up / inside).string();
    roots.push_back(up);
    if (up == up.parent_path()) break;
  }
  for (const fs::path& r : roots)
    if (fs::exists(r / pkg / inside)) return (r / pkg / inside).string();
  return "";
}

// A mesh's collision geometry as the box that holds it along its principal axes (its vertices,
// scaled): conservative, and what the checks' shapes can hold. False (with why) when its file
// cannot be found or read.
bool mesh_box(const urdf::Mesh& m, const std::string& urdf, CollisionShape& s, std::string& why) {
  const std::string path = mesh_path(m.filename, urdf);
  if (path.empty()) return why = "its file " + m.filename + " is not found (package:// is looked for on $ROS_PACKAGE_PATH and above the URDF)", false;
  Points v;
  try {
    v = io::read_cloud(path).points;
  } catch (const Error& e) {
    return why = "its file cannot be read as a mesh (" + std::string(e.what()) + ")", false;
  }
  if (v.rows() < 4) return why = "its file " + path + " has fewer than 4 vertices", false;
  for (Eigen::Index i = 0; i < v.rows(); ++i) v.row(i) = v.row(i).cwiseProduct(Eigen::RowVector3d(m.scale.x, m.scale.y, m.scale.z));
  const Eigen::RowVector3d mean = v.colwise().mean();
  const Eigen::Matrix3d cov = (v.rowwise() - mean).transpose() * (v.rowwise() - mean);
  Eigen::Matrix3d R = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
  if (R.determinant() < 0) R.col(0) = -R.col(0);
  const Points local = (v.rowwise() - mean) * R;
  const Eigen::RowVector3d lo = local.colwise().minCoeff(), hi = local.colwise().maxCoeff();
  Eigen::Isometry3d box = Eigen::Isometry3d::Identity();
  box.linear() = R;
  box.translation() = mean.transpose() + R * (0.5 * (lo + hi)).transpose();
  s.kind = CollisionShape::box, s.pose = s.pose * box, s.half = 0.5 * (hi - lo).transpose();
  return true;
}

// Link l's collision geometry placed at `at` in the body's frame; a mesh as the box that holds
// it (noted), or skipped with a note when its file cannot be had.
void add_collision(const urdf::LinkConstSharedPtr& l, const Eigen::Isometry3d& at, std::vector<CollisionShape>& out,
                   std::vector<std::string>& notes, const std::string& name) {
  for (const urdf::CollisionSharedPtr& c : l->collision_array) {
    if (!c || !c->geometry) continue;
    CollisionShape s;
    s.link = l->name;
    s.pose = at * pose_of(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE: s.kind = CollisionShape::sphere, s.half.x() = static_cast<const urdf::Sphere&>(*c->geometry).radius; break;
      case urdf::Geometry::BOX: {
        const urdf::Vector3& d = static_cast<const urdf::Box&>(*c->geometry).dim;
        s.kind = CollisionShape::box, s.half = Eigen::Vector3d(d.x, d.y, d.z) / 2;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.kind = CollisionShape::cylinder, s.half = Eigen::Vector3d(y.radius, y.radius, y.length / 2);
        break;
      }
      case urdf::Geometry::MESH: {
        std::string why;
        if (!mesh_box(static_cast<const urdf::Mesh&>(*c->geometry), name, s, why)) {
          notes.push_back(name + ": link '" + l->name + "': a mesh's collision geometry is skipped: " + why + ": that part of the link is not checked");
          continue;
        }
        s.mesh = static_cast<const urdf::Mesh&>(*c->geometry).filename;
        break;
      }
      default: continue;
    }
    if (!(s.half.array() >= 0).all() || !s.half.allFinite() || !s.pose.matrix().allFinite())
      fail(Exit::data, name, "link '" + l->name + "': collision geometry with a negative or non-finite size");
    out.push_back(s);
  }
}

// The motor of joint j at q: a rotor about (or translator along) its axis.
Eigen::Isometry3d joint_motion(const Joint& j, double q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (j.prismatic) T.translation() = q * j.axis;
  else T.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  return T;
}

void check_q(const Chain& c, const Eigen::VectorXd& q) {
  if (q.size() != c.dof())
    fail(Exit::data, "", std::to_string(q.size()) + " joint values for a chain of " + std::to_string(c.dof()) + " joints");
}

// Motors along the chain: M_i is the pose of joint i's frame after its own motion.
std::vector<cga::Multivector> joint_motors(const Chain& c, const Eigen::VectorXd& q, cga::Multivector& flange) {
  std::vector<cga::Multivector> frames;
  cga::Multivector M = cga::Multivector::scalar(1);
  for (int i = 0; i < c.dof(); ++i) {
    M = M * cga::motor(c.joints[std::size_t(i)].origin);
    frames.push_back(M);  // the joint's frame, before its motion: the axis lives here
    M = M * cga::motor(joint_motion(c.joints[std::size_t(i)], q[i]));
  }
  flange = M * cga::motor(c.tip_offset);
  return frames;
}

// Refuses joints that form a cycle: follows each link's parent joints, iteratively (a chain
// may be as long as the file), marking links on the current walk and links known to reach
// the root.
void check_tree(const urdf::ModelInterface& model, const std::string& name) {
  enum State : char { walking = 1, rooted = 2 };
  std::map<std::string, char> state;
  std::vector<std::string> walk;
  for (const auto& [start, unused] : model.links_) {
    walk.clear();
    std::string at = start;
    for (;;) {
      char& s = state[at];
      if (s == rooted) break;
      if (s == walking) {
        // The links from `at` to the end of the walk form the cycle: name their parent joints.
        std::string joints;
        const auto first = std::find(walk.begin(), walk.end(), at);
        for (auto w = first; w != walk.end(); ++w) {
          if (w - first == 8) {
            joints += ", …";
            break;
          }
          joints += (w == first ? "'" : ", '") + model.getLink(*w)->parent_joint->name + "'";
        }
        fail(Exit::data, name, "the joints form a cycle: link '" + at + "' is its own ancestor through joints " + joints);
      }
      s = walking;
      walk.push_back(at);
      const urdf::LinkConstSharedPtr l = model.getLink(at);
      if (!l || !l->parent_joint || !model.getLink(l->parent_joint->parent_link_name)) break;
      at = l->parent_joint->parent_link_name;
    }
    for (const std::string& w : walk) state[w] = rooted;
  }
}

}  // namespace

double CollisionShape::bound() const {
  switch (kind) {
    case sphere: return half.x();
    case box: return half.norm();
    case cylinder: return std::hypot(half.x(), half.z());
  }
  return 0;
}

bool CollisionShape::contains(const Eigen::Vector3d& x, double inflate) const {
  const Eigen::Vector3d y = pose.inverse() * x;
  switch (kind) {
    case sphere: return y.norm() <= half.x() + inflate;
    case box: return (y.cwiseAbs() - half).cwiseMax(0.0).norm() <= inflate;
    case cylinder: {
      const double radial = std::max(0.0, y.head<2>().norm() - half.x()), along = std::max(0.0, std::abs(y.z()) - half.z());
      return std::hypot(radial, along) <= inflate;
    }
  }
  return false;
}

Eigen::VectorXd Chain::effort_limits() const {
  Eigen::VectorXd e(dof());
  for (int i = 0; i < dof(); ++i) e[i] = joints[std::size_t(i)].effort;
  return e;
}

// Long because every field a chain needs from the URDF (joints base to tip, their axes, limits,
// origins and inertias, the fixed links between) is read and checked in one walk of the model.
Chain parse_urdf(const std::string& xml, const std::string& name, const std::string& base, const std::string& tip) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // our errors are one line, naming the file
  // urdfdom's XML walk recurses once per nesting level: a deep document would exhaust the stack.
  limits::check_xml_depth(xml, name);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) fail(Exit::data, name, "not a valid URDF robot description");
  // urdfdom links each joint's child to its parent without checking that the joints form a
  // tree (a cycle away from the root still leaves one root link): a cycle would make any walk
  // up the parents endless, so the whole description is refused.
  try {
    check_tree(*model, name);
  } catch (const Error&) {
    // urdfdom's links own their children by shared_ptr: a cycle would outlive the model.
    for (auto& entry : model->links_) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
    }
    throw;
  }
  if (!model->getLink(base)) fail(Exit::data, name, "has no link '" + base + "'");
  if (!model->getLink(tip)) fail(Exit::data, name, "has no link '" + tip + "'");
  // Walk up from the tip to the base; check_tree bounds it by the number of links.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = model->getLink(tip); l->name != base;) {
    const urdf::JointConstSharedPtr j = l->parent_joint;
    if (!j) fail(Exit::data, name, "link '" + base + "' is not an ancestor of '" + tip + "'");
    path.push_back(j);
    l = model->getLink(j->parent_link_name);
    if (!l || path.size() > model->links_.size())
      fail(Exit::data, name, "joint '" + j->name + "': the chain from '" + tip + "' does not reach a root link");
  }
  Chain c;
  c.base = base;
  c.tip = tip;
  add_collision(model->getLink(base), Eigen::Isometry3d::Identity(), c.base_collision, c.notes, name);
  Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
  // Adds link l's inertial, placed at `at` in the current joint's frame, to that joint's body.
  const auto add_body = [&](const urdf::LinkConstSharedPtr& l, const Eigen::Isometry3d& at) {
    if (c.joints.empty() || !l->inertial) return;
    Joint& j = c.joints.back();
    const urdf::Inertial& in = *l->inertial;
    const Eigen::Isometry3d T = at * pose_of(in.origin);
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    I = T.linear() * I * T.linear().transpose();
    const double m = j.mass + in.mass;
    if (m <= 0) return;
    const Eigen::Vector3d com = (j.mass * j.com + in.mass * T.translation()) / m;
    // Parallel axis: both bodies' inertias moved to the common centre of mass.
    const auto shift = [](double mass, const Eigen::Vector3d& d) {
      return Eigen::Matrix3d(mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    j.inertia = j.inertia + shift(j.mass, j.com - com) + I + shift(in.mass, T.translation() - com);
    j.mass = m;
    j.com = com;
  };
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Joint& j = **it;
    pending = pending * pose_of(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) {
      add_body(model->getLink(j.child_link_name), pending);  // rigidly on the last movable joint's body
      add_collision(model->getLink(j.child_link_name), pending, c.joints.empty() ? c.base_collision : c.joints.back().collision, c.notes, name);
      continue;
    }
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC)
      fail(Exit::data, name, "joint '" + j.name + "': only revolute, continuous, prismatic and fixed joints are supported");
    Joint out;
    out.name = j.name;
    out.origin = pending;
    pending = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    // A zero or non-finite axis or origin would turn every torque into NaN.
    if (!(axis.norm() > 0) || !axis.allFinite() || !out.origin.matrix().allFinite())
      fail(Exit::data, name, "joint '" + j.name + "': the axis must be a non-zero vector and the origin finite");
    out.axis = axis.normalized();
    out.prismatic = j.type == urdf::Joint::PRISMATIC;
    if (j.limits) {
      if (j.type != urdf::Joint::CONTINUOUS) out.lower = j.limits->lower, out.upper = j.limits->upper;
      out.velocity = j.limits->velocity;
      out.effort = j.limits->effort;
    }
    c.joints.push_back(out);
    add_body(model->getLink(j.child_link_name), Eigen::Isometry3d::Identity());
    add_collision(model->getLink(j.child_link_name), Eigen::Isometry3d::Identity(), c.joints.back().collision, c.notes, name);
    if (!j.limits || j.type == urdf::Joint::CONTINUOUS || !(out.velocity > 0))
      c.notes.push_back(name + ": joint '" + j.name + "' has " +
                        (j.limits && j.type != urdf::Joint::CONTINUOUS ? "no velocity limit" : "no position limits"));
  }
  c.tip_offset = pending;
  if (c.joints.empty()) fail(Exit::data, name, "no movable joint between '" + base + "' and '" + tip + "'");
  bool any = !c.base_collision.empty();
  for (const Joint& jt : c.joints) any = any || !jt.collision.empty();
  if (!any) c.notes.push_back(name + ": no collision geometry: the arm's links are not checked against the cloud or the table");
  std::size_t meshes = 0;
  for (const CollisionShape& s : c.base_collision) meshes += !s.mesh.empty();
  for (const Joint& jt : c.joints)
    for (const CollisionShape& s : jt.collision) meshes += !s.mesh.empty();
  if (meshes > 0)
    c.notes.push_back(name + ": " + std::to_string(meshes) + " collision mesh" + (meshes > 1 ? "es" : "") +
                      " checked as the boxes that hold them along their principal axes (larger than the links: conservative)");
  return c;
}

Chain load_urdf(const std::string& path, const std::string& base, const std::string& tip) {
  return parse_urdf(io::read_text(path, "a URDF"), path, base, tip);
}

Eigen::Isometry3d flange_pose(const Chain& c, const Eigen::VectorXd& q) {
  check_q(c, q);
  cga::Multivector flange;
  joint_motors(c, q, flange);
  return cga::transform(flange);
}

Eigen::Isometry3d tool_pose(const Chain& c, const Eigen::VectorXd& q) { return flange_pose(c, q) * c.tool; }

Jacobian jacobian_base(const Chain& c, const Eigen::VectorXd& q) { return kinematics(c, q).base; }

Jacobian jacobian_tool(const Chain& c, const Eigen::VectorXd& q) { return kinematics(c, q).tool_frame; }

Kinematics kinematics(const Chain& c, const Eigen::VectorXd& q) {
  check_q(c, q);
  cga::Multivector flange;
  const std::vector<cga::Multivector> frames = joint_motors(c, q, flange);
  Kinematics k;
  k.flange = cga::transform(flange);
  k.tool = k.flange * c.tool;
  const Eigen::Vector3d p = k.tool.translation();
  k.base.resize(6, c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    const Eigen::Isometry3d F = cga::transform(frames[std::size_t(i)]);
    const Eigen::Vector3d a = F.linear() * c.joints[std::size_t(i)].axis;
    if (c.joints[std::size_t(i)].prismatic) k.base.col(i) << Eigen::Vector3d::Zero(), a;
    else k.base.col(i) << a, a.cross(p - F.translation());
  }
  const Eigen::Matrix3d Rt = k.tool.linear().transpose();
  k.tool_frame.resize(6, c.dof());
  k.tool_frame.topRows<3>() = Rt * k.base.topRows<3>();
  k.tool_frame.bottomRows<3>() = Rt * k.base.bottomRows<3>();
  return k;
}

Eigen::Matrix<double, 6, 6> adjoint(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d p = T.translation();
  Eigen::Matrix3d P;
  P << 0, -p.z(), p.y(), p.z(), 0, -p.x(), -p.y(), p.x(), 0;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = P * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

Vector6 wrench_to(const Eigen::Isometry3d& T_ab, const Vector6& w_a) {
  const Eigen::Matrix3d Rt = T_ab.linear().transpose();
  const Eigen::Vector3d p = T_ab.translation(), tau = w_a.head<3>(), f = w_a.tail<3>();
  Vector6 w;
  w << Rt * (tau - p.cross(f)), Rt * f;
  return w;
}

Eigen::Isometry3d parse_offset(const std::string& spec) {
  if (spec.empty()) return Eigen::Isometry3d::Identity();
  const bool numeric = spec.find_first_not_of("0123456789.,-+eE ") == std::string::npos;
  if (numeric) {
    const std::size_t count = std::size_t(std::count(spec.begin(), spec.end(), ',')) + 1;
    if (count != 3 && count != 6) fail(Exit::usage, "", "--tool '" + spec + "': want X,Y,Z or X,Y,Z,ROLL,PITCH,YAW");
    const std::vector<double> v = target::parse_numbers(spec, count, "--tool");
    return rpy_pose(v[0], v[1], v[2], count == 6 ? v[3] : 0, count == 6 ? v[4] : 0, count == 6 ? v[5] : 0);
  }
  const nlohmann::json j = limits::parse_json(io::read_text(spec, "a tool description"), spec);
  if (!j.is_object()) fail(Exit::data, spec, "not a JSON object {\"translation\": [x, y, z], \"rpy\": [r, p, y]}");
  const auto get3 = [&](const char* key) {
    if (!j.contains(key)) return Eigen::Vector3d::Zero().eval();
    const nlohmann::json& v = j.at(key);
    const auto number = [](const nlohmann::json& x) { return x.is_number() && std::isfinite(x.get<double>()); };
    if (!v.is_array() || v.size() != 3 || !number(v[0]) || !number(v[1]) || !number(v[2]))
      fail(Exit::data, spec, std::string("'") + key + "' must be 3 numbers");
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  const Eigen::Vector3d t = get3("translation"), r = get3("rpy");
  return rpy_pose(t[0], t[1], t[2], r[0], r[1], r[2]);
}

std::string default_robot() { return data_file("robots/panda.urdf"); }

}  // namespace tec::robot
