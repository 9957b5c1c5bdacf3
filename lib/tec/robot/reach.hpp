#pragma once
// What an arm can reach on a surface: for each point, a joint configuration that puts the tool
// point on it with the tool axis along the inward normal (tilted by at most a tolerance,
// rotation about the axis free), inside the joint limits with a margin, away from
// singularities, and with no link in the cloud or below the table. IK by damped least squares
// on the five constrained directions, the redundancy spent on joint margin; seeded from a
// neighbouring point's solution, so a cloud is swept as a path is.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tec/io/cloud.hpp"
#include "tec/robot/robot.hpp"

namespace tec {
class KdTree;
}

namespace tec::robot {

struct ReachOptions {
  double tilt = 0.5235987755982988;  // rad: the tool axis may lean this far from the normal (30°)
  double margin = 0.05;              // rad (m for a prismatic joint) kept from every joint limit
  // Least manipulability sqrt(det(J Jᵀ)) (Yoshikawa's; J the 6 × n Jacobian), as a share of the
  // best the arm reaches (`best_manipulability`: its units mix metres and radians, so an
  // absolute threshold would mean something else on every arm).
  double manipulability = 0.02;
  double best = 0;  // the arm's best manipulability; 0: reach_cloud measures it
  double clearance = 0.005;          // m: a link nearer a cloud point than this collides
  double contact_zone = 0.02;        // m: points this close to the tool point are the contact, not a collision
  double table_z = 0;                // the table's height in the base frame; links below it collide
  bool table = true;
  bool cloud = true;                 // links are checked against the cloud's points
  int restarts = 8;                  // seeds tried where a neighbour's solution does not carry over
  // > 0: an independent check — every point from this many other seeded random
  // configurations and the middle of the ranges, no neighbour's solution.
  int brute_force = 0;
  std::uint64_t seed = 1;
};

// One pose of the tool: its point on the surface and its axis pointing into it.
struct ToolTarget {
  Eigen::Vector3d point, axis;
};

// The kinematic pieces the sweep needs, from one pass along the chain: every body's frame (the
// joint frames after their motion), the tool pose and the base-frame Jacobian (ω; v).
struct Frames {
  std::vector<Eigen::Isometry3d> body;  // body[i]: joint i's frame after its motion
  Eigen::Isometry3d tool;
  Jacobian J;
};
void forward(const Chain& c, const Eigen::VectorXd& q, Frames& f);

// Damped least squares to the target from q (updated); true when the tool point is within
// 0.1 mm and the axis within 0.2° of it. Joints stay within their limits less `margin`.
// `miss`, when given, is the tool point's distance from the target where it stopped.
// cone > 0: the axis may lean up to that angle (rad) from t.axis.
bool solve_ik(const Chain& c, const ToolTarget& t, Eigen::VectorXd& q, Frames& f, double margin = 0, double* miss = nullptr,
              double cone = 0);

// The world the arm moves in: the cloud (in the base frame) and the table.
class Obstacles {
 public:
  Obstacles(const Points& base_frame_points, const ReachOptions& o);
  ~Obstacles();
  // Whether any link's collision shape (at the frames of f) holds a cloud point farther than
  // contact_zone from `contact`, or reaches below the table (the base and the first body,
  // which stand on it, excepted).
  bool hit(const Chain& c, const Frames& f, const Eigen::Vector3d& contact) const;

 private:
  const Points& P_;
  const ReachOptions& o_;
  std::unique_ptr<KdTree> tree_;
};

struct PointReach {
  bool reachable = false;
  double tilt = 0, manipulability = 0, margin = 0;  // of the configuration found (NaN when none)
  Eigen::VectorXd q;
  int failed_on = 0;  // when unreachable, what the best attempt failed on (Reason)
  int seed = -1;      // which seed the configuration came from
};
enum Reason : int { none = 0, no_ik = 1, limits = 2, singular = 3, collision = 4 };
const char* reason_name(int r);

// Tries the normal from each seed, then the cone of o.tilt about it from each seed.
PointReach reach_point(const Chain& c, const Obstacles& obs, const ToolTarget& t, const std::vector<Eigen::VectorXd>& seeds,
                       const ReachOptions& o);

struct ReachResult {
  std::vector<PointReach> points;
  long from_neighbour = 0;  // reachable points solved from a neighbour's configuration
};
// Every point of the cloud (in the base frame; normals pointing out of the surface, toward
// the tool), in a breadth-first order over the 8-nearest-neighbour graph from the point
// nearest the arm's base, each seeded from the solution of the point it was reached from.
// `obstacles`, when given, is what the links are checked against instead of P (the whole
// object while only some of its points are asked about).
ReachResult reach_cloud(const Chain& c, const Points& P, const Points& N, const ReachOptions& o,
                        const std::function<void(double)>& progress = {}, const Points* obstacles = nullptr);

// Where to put the object: poses on the table — its centre moved to (x, y) at the height it
// has, turned by a yaw about the vertical through it — searched on a grid for the one whose
// reachable share of the target's mass is largest, and the fewest poses (setups) that together
// reach all of it that any pose reaches (greedy set cover: each setup the pose that adds most).
struct PlaceOptions {
  double x0 = 0.3, x1 = 0.8, y0 = -0.4, y1 = 0.4, step = 0.1;  // m
  int yaws = 8;                                               // over a full turn
  int max_points = 400;                                       // target points evaluated (a stride through them)
  double cover = 0.99;                                        // setups stop when they reach this share of what any pose reaches
};
struct Placement {
  Eigen::Isometry3d pose;  // of the cloud in the base frame
  double share = 0;        // of the target's mass in reach
  double dexterity = 0;    // the mean manipulability (share of the arm's best) where in reach: breaks ties
};
struct PlaceResult {
  std::vector<Placement> tried;        // every pose of the grid, in grid order
  std::size_t best = 0;                // into tried
  std::vector<std::size_t> setups;     // into tried, in the order chosen
  std::vector<double> setup_adds;      // the share of the mass each setup added
  double any = 0, by_setups = 0;       // share reached by some pose of the grid; by the setups
  std::vector<std::uint32_t> evaluated;  // the points evaluated (indices into the cloud)
  std::vector<std::vector<std::uint8_t>> reach;  // per pose tried, per evaluated point
};
// `base` places the cloud (object frame) in the base frame at the grid's origin pose (its
// orientation kept; its centre then moved onto each grid point); p: the target's mass per point
// (empty: every point alike).
PlaceResult place_object(const Chain& c, const Points& cloud, const Points& normals, const Eigen::VectorXd& p,
                         const Eigen::Isometry3d& base, const ReachOptions& ro, const PlaceOptions& po,
                         const std::function<void(double)>& progress = {});

// Points moved by a pose, and directions (normals) turned by it: a cloud into the base frame.
Points placed(const Points& points, const Eigen::Isometry3d& pose);
Points turned(const Points& directions, const Eigen::Isometry3d& pose);

// Where a cloud goes in front of the arm when no pose is given (tec-track simulate and reach
// alike): turned so that `up` (its mean normal) points up, its centre at (0.5, 0, 0.2) m.
Eigen::Isometry3d object_in_front(const Points& cloud, const Eigen::Vector3d& up);

// The shipped arms: name → URDF file, base link, tip link; false for another name.
bool shipped_arm(const std::string& name, std::string& urdf, std::string& base, std::string& tip);

// Yoshikawa's manipulability sqrt(det(J Jᵀ)), and the least distance of q to a limit.
double manipulability(const Jacobian& J);
// An upper bound of how far the tool point gets from the first joint: the links' lengths and
// the tool's, end to end (a point farther away is out of reach without IK).
double arm_reach(const Chain& c);
// The largest manipulability of 4,096 seeded random configurations within the limits.
double best_manipulability(const Chain& c, std::uint64_t seed = 1);
double limit_margin(const Chain& c, const Eigen::VectorXd& q);
// Joint limits as the sweep uses them: the URDF's, or ±π where it gives none.
double lower_limit(const Joint& j);
double upper_limit(const Joint& j);

}  // namespace tec::robot
