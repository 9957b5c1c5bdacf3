#pragma once
// A serial robot chain from URDF (urdfdom): forward kinematics as a product of motors
// (eq. 15), the geometric Jacobian in the base frame (eq. 16–17) and in the end-effector frame
// (eq. 51–54). Twists and wrenches as 6-vectors (rotation, translation) = (ω, v) and (τ, f).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tec::robot {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// One piece of a link's collision geometry, in the frame of the body it moves with (the joint's
// frame; the base's for the base link): a sphere, a box, or a cylinder along the z of `pose`
// (URDF has no capsule: a capsule is a cylinder and two spheres).
struct CollisionShape {
  enum Kind { sphere, box, cylinder } kind = sphere;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box: half sizes; cylinder: (radius, radius, half length); sphere: radius in x
  std::string link;
  std::string mesh;  // the URDF's mesh this box holds (empty: the URDF's own box, cylinder or sphere)
  // The radius of a sphere about the pose's origin that holds the shape.
  double bound() const;
  // Whether point x (in the body's frame) lies within `inflate` of the shape.
  bool contains(const Eigen::Vector3d& x, double inflate) const;
};

struct Joint {
  std::string name;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // from the previous joint's frame (fixed joints folded in)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  bool prismatic = false;
  double lower = -1e9, upper = 1e9, velocity = 0, effort = 0;  // limits (0: none given)
  // The body this joint moves (its child link and fixed links after it on the chain), in the
  // joint's frame: mass, centre of mass, inertia about the centre of mass.
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  std::vector<CollisionShape> collision;  // of that body, in the joint's frame
};

struct Chain {
  std::string base, tip;
  std::vector<Joint> joints;                              // movable, base to tip
  Eigen::Isometry3d tip_offset = Eigen::Isometry3d::Identity();  // last joint to the tip link (fixed joints)
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();       // tip link to the tool point (sensor + tool)
  double torque_rate_limit = 0;                            // N·m/s (0: none)
  std::vector<CollisionShape> base_collision;              // the base link's (and fixed links before the first joint)
  // What the description lacks that a command falls back on (limits, collision geometry, a
  // mesh that was skipped): one line each, for the commands to warn.
  std::vector<std::string> notes;
  int dof() const { return int(joints.size()); }
  Eigen::VectorXd effort_limits() const;
};

// The chain from `base` to `tip` of a URDF file; errors name the file and the links.
// The shipped Panda, found relative to the executable (tec/core/paths).
std::string default_robot();
// The flange-to-tool offset every command takes when none is given (simulate, replay, tec-bag
// log): the centre of a sponge 10 cm below the flange, along its z.
inline constexpr const char* kDefaultToolOffset = "0,0,0.1";

Chain load_urdf(const std::string& path, const std::string& base, const std::string& tip);
// The same from URDF text (name for errors).
Chain parse_urdf(const std::string& xml, const std::string& name, const std::string& base, const std::string& tip);

// Pose of the flange (tip link) and of the tool point, from motors.
Eigen::Isometry3d flange_pose(const Chain& c, const Eigen::VectorXd& q);
Eigen::Isometry3d tool_pose(const Chain& c, const Eigen::VectorXd& q);
// Columns (ω; v) of joint i: the velocity of the tool point, in the base frame.
Jacobian jacobian_base(const Chain& c, const Eigen::VectorXd& q);
// The same in the tool frame (reference point and axes of the tool).
Jacobian jacobian_tool(const Chain& c, const Eigen::VectorXd& q);

// All of the above from one pass along the chain (the controller's and the simulator's step).
struct Kinematics {
  Eigen::Isometry3d flange, tool;
  Jacobian base, tool_frame;  // jacobian_base, jacobian_tool
};
Kinematics kinematics(const Chain& c, const Eigen::VectorXd& q);

// Adjoint maps of twists (ω; v) under a rigid motion T: Ad_T ξ.
Eigen::Matrix<double, 6, 6> adjoint(const Eigen::Isometry3d& T);
// A wrench (τ; f) given in frame A, expressed in frame B, T the pose of B in A.
Vector6 wrench_to(const Eigen::Isometry3d& T_ab, const Vector6& w_a);

// "X,Y,Z" or "X,Y,Z,R,P,Y" (metres, radians, URDF's roll-pitch-yaw) or a JSON file
// {"translation": [x, y, z], "rpy": [r, p, y]}.
Eigen::Isometry3d parse_offset(const std::string& spec);

}  // namespace tec::robot
