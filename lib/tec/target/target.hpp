#pragma once
// Coverage targets: a non-negative value per point saying how much each needs covering,
// from what the camera saw (colour), from data, from a mask image projected onto the
// surface, or from shapes; then combined, thresholded, smoothed and normalized to Σp = 1.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tec/io/cloud.hpp"

namespace tec::target {

// ---- from colour (RGB 0–255) ----
// The paper's rule: red channel full (after voxel averaging, a voxel all of whose points were red).
Eigen::VectorXd red_full(const Colors& c);
struct HsvRange {
  double h0 = 0, h1 = 360;  // degrees; h0 > h1 wraps through 0 (reds: 340:20)
  double s0 = 0, s1 = 1, v0 = 0, v1 = 1;
};
HsvRange parse_hsv(const std::string& spec);  // "H0:H1,S0:S1,V0:V1"; Exit::usage if malformed
Eigen::VectorXd hsv_select(const Colors& c, const HsvRange& r);
Eigen::Vector3d rgb_to_hsv(const Eigen::Vector3d& rgb);  // rgb 0–255 → h° [0,360), s, v in [0,1]
// 1 within `tolerance` (Euclidean RGB distance) of `rgb`, else 0; soft: exp(−d²/2σ²).
Eigen::VectorXd color_within(const Colors& c, const Eigen::Vector3d& rgb, double tolerance);
Eigen::VectorXd color_soft(const Colors& c, const Eigen::Vector3d& rgb, double sigma);

// ---- from a mask image projected onto the surface ----
struct Image {
  int width = 0, height = 0;
  std::vector<float> value;  // row-major from the top row, in [0, 1]
  float at(int col, int row) const { return value[std::size_t(row) * std::size_t(width) + std::size_t(col)]; }
};
// PNG, PGM/PPM (and whatever else stb_image reads); colour is reduced to luminance, an alpha
// channel multiplies it. Errors name the file.
Image read_image(const std::string& path);

struct Orthographic {
  Eigen::Vector3d direction{0, 0, -1};  // the camera looks along this
  Eigen::Vector3d up{0, 1, 0};          // image up, projected perpendicular to direction
  Eigen::Vector3d center{0, 0, 0};      // the image centre lies on the line through here
  double width = 0;                     // metres spanned by the image's columns
};
struct Pinhole {  // OpenCV convention: camera looks along +z, x right, y down
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
};
struct Projection {
  int visible = 0, in_image = 0;  // points facing the camera and not occluded; of those, inside the image
  Eigen::VectorXd values;
};
// The image value at each point that faces the camera: its normal (when the cloud has normals)
// points toward the camera and nothing nearer covers it (a depth buffer each point splats into
// within 4 spacings, so sampling gaps do not let hidden points through; tolerance 3 spacings plus what the surface's slope adds: normals from
// the cloud, else from its neighbours). Others get 0. Fails when every point is behind a pinhole.
Projection project(const Cloud& c, const Image& img, const Orthographic& o, double spacing);
Projection project(const Cloud& c, const Image& img, const Pinhole& p, double spacing);

// ---- shapes ----
// Shortest-path distance along the k-nearest-neighbour graph from the point nearest to
// `from`: a geodesic distance from above (paths zig-zag), infinite where unreachable.
Eigen::VectorXd graph_distance(const Points& p, const Eigen::Vector3d& from, int k = 16);
Eigen::VectorXd disk(const Points& p, const Eigen::Vector3d& center, double radius);     // 1 within radius
Eigen::VectorXd gaussian(const Points& p, const Eigen::Vector3d& center, double sigma);  // exp(−d²/2σ²)
// The same from distances already measured (graph_distance, or the heat method's).
Eigen::VectorXd disk_of(const Eigen::VectorXd& distance, double radius);
Eigen::VectorXd gaussian_of(const Eigen::VectorXd& distance, double sigma);

// ---- operations ----
enum class Combine { sum, max };
Eigen::VectorXd combine(const std::vector<Eigen::VectorXd>& terms, const std::vector<double>& weights, Combine how);
// Values below t become 0.
Eigen::VectorXd threshold(Eigen::VectorXd p, double t);
// Heat diffusion for time τ in the eigenbasis: Φ e^(−λτ) Φᵀ M p (negative ringing clipped to 0).
Eigen::VectorXd smooth(const Eigen::VectorXd& p, const Eigen::VectorXd& M, const Eigen::VectorXd& values,
                       const Eigen::MatrixXd& vectors, double tau);
// p / Σp (a plain sum over points, not mass weighted: ε_t divides by the same Σp). A zero or
// non-finite total fails with Exit::data and `why` in the message.
Eigen::VectorXd normalize(const Eigen::VectorXd& p, const std::string& why);

// ---- closed loop ----
struct Transfer {
  Eigen::VectorXd values;
  Eigen::Index seen = 0;  // reference points with a measured point within the radius
};
// Each reference point seen in the new capture (a measured point within `radius`) takes the
// mean measured value of those points; unseen points keep `previous`.
Transfer transfer(const Points& reference, const Eigen::VectorXd& previous, const Points& measured,
                  const Eigen::VectorXd& measured_values, double radius);

}  // namespace tec::target
