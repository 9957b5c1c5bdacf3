#include "tec/synth/synth.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "tec/core/error.hpp"
#include "tec/core/random.hpp"
#include "tec/synth/solids.hpp"

namespace tec::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kGoldenAngle = kPi * (3.0 - std::sqrt(5.0));

struct Sample {
  Eigen::Vector3d p, n;
};

double wrap(double a) {  // to (-π, π]
  a = std::fmod(a + kPi, 2 * kPi);
  if (a < 0) a += 2 * kPi;
  return a - kPi;
}

double scale_of(const Options& o) {
  switch (o.shape) {
    case Shape::square:
    case Shape::corner:
    case Shape::saddle:
    case Shape::strip: return o.size / 2;
    case Shape::box:
    case Shape::step: return std::max(o.size, o.height) / 2;
    case Shape::can: return std::max(o.radius, o.height / 2);
    case Shape::rounded: return std::max(o.size, o.height) / 2;
    case Shape::channel: return std::max(o.size, o.height + o.width) / 2;
    case Shape::torus: return 2 * o.tube_radius;
    default: return o.radius;
  }
}

double x_extent(const Options& o) {
  switch (o.shape) {
    case Shape::square:
    case Shape::saddle:
    case Shape::strip:
    case Shape::box:
    case Shape::step:
    case Shape::rounded: return o.size / 2;
    case Shape::channel: return o.width / 2;
    case Shape::corner: return o.size;  // x from 0 to size: the density ramp spans [−size, size]
    case Shape::torus: return o.radius + o.tube_radius;
    default: return o.radius;
  }
}

Sample sphere_at(double R, const Eigen::Vector3d& u, bool bowl) {
  return {R * u, bowl ? Eigen::Vector3d(-u) : u};  // the bowl is seen from inside
}
Sample cylinder_at(const Options& o, double phi, double z) {
  const Eigen::Vector3d n(std::cos(phi), std::sin(phi), 0);
  return {Eigen::Vector3d(o.radius * n.x(), o.radius * n.y(), z), n};
}
Sample torus_at(const Options& o, double phi, double theta) {
  const double R = o.radius, r = o.tube_radius, w = R + r * std::cos(theta);
  return {Eigen::Vector3d(w * std::cos(phi), w * std::sin(phi), r * std::sin(theta)),
          Eigen::Vector3d(std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi), std::sin(theta))};
}
const Eigen::Vector3d kUp(0, 0, 1);
// The corner's faces: 0 the floor z = 0, 1 the wall x = 0, 2 the wall y = 0; (a, b) in [0, size]².
Sample corner_at(int face, double a, double b) {
  switch (face) {
    case 0: return {Eigen::Vector3d(a, b, 0), kUp};
    case 1: return {Eigen::Vector3d(0, a, b), Eigen::Vector3d(1, 0, 0)};
    default: return {Eigen::Vector3d(a, 0, b), Eigen::Vector3d(0, 1, 0)};
  }
}
Sample saddle_at(const Options& o, double x, double y) {
  const double R = o.radius;
  return {Eigen::Vector3d(x, y, (x * x - y * y) / (2 * R)), Eigen::Vector3d(-x / R, y / R, 1).normalized()};
}
// The shapes made of patches (solids.hpp); the first three are also meshed.
bool solid(Shape s) { return s == Shape::box || s == Shape::step || s == Shape::can || s == Shape::rounded || s == Shape::channel; }
bool meshable(Shape s) { return s == Shape::box || s == Shape::step || s == Shape::can; }
SolidKind solid_kind(Shape s) {
  switch (s) {
    case Shape::box: return SolidKind::box;
    case Shape::step: return SolidKind::step;
    case Shape::rounded: return SolidKind::rounded;
    case Shape::channel: return SolidKind::channel;
    default: return SolidKind::can;
  }
}
std::vector<Patch> patches_of(const Options& o) { return solid_patches(solid_kind(o.shape), o.size, o.height, o.radius, o.width); }

// The saddle's area element √(1 + |∇z|²), largest at the square's corners.
double saddle_area_element(const Options& o, double x, double y) { return std::sqrt(1 + (x * x + y * y) / (o.radius * o.radius)); }

Sample random_sample(const Options& o, Rng& rng) {
  switch (o.shape) {
    case Shape::sphere:
    case Shape::hemisphere: {
      const double z = o.shape == Shape::sphere ? rng.uniform(-1, 1) : rng.uniform(-1, 0);
      const double phi = rng.uniform(0, 2 * kPi), s = std::sqrt(std::max(0.0, 1 - z * z));
      return sphere_at(o.radius, Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z), o.shape == Shape::hemisphere);
    }
    case Shape::cylinder: {
      const double phi = rng.uniform(0, 2 * kPi);
      return cylinder_at(o, phi, rng.uniform(0, o.height));
    }
    case Shape::square:
      return {Eigen::Vector3d(rng.uniform(-o.size / 2, o.size / 2), rng.uniform(-o.size / 2, o.size / 2), 0), kUp};
    case Shape::disk: {
      const double r = o.radius * std::sqrt(rng.uniform()), phi = rng.uniform(0, 2 * kPi);
      return {Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0), kUp};
    }
    case Shape::corner: {
      const int face = std::min(2, int(rng.uniform() * 3));
      const double a = rng.uniform(0, o.size), b = rng.uniform(0, o.size);
      return corner_at(face, a, b);
    }
    case Shape::saddle: {
      const double top = saddle_area_element(o, o.size / 2, o.size / 2);
      for (;;) {  // rejection on the area element: uniform on the surface, not in (x, y)
        const double x = rng.uniform(-o.size / 2, o.size / 2), y = rng.uniform(-o.size / 2, o.size / 2);
        if (rng.uniform() * top <= saddle_area_element(o, x, y)) return saddle_at(o, x, y);
      }
    }
    case Shape::strip:
      return {Eigen::Vector3d(rng.uniform(-o.size / 2, o.size / 2), rng.uniform(-o.width / 2, o.width / 2), 0), kUp};
    case Shape::box:
    case Shape::step:
    case Shape::can:
    case Shape::rounded:
    case Shape::channel: {  // a patch in proportion to its area, then uniform on it
      const std::vector<Patch> patches = patches_of(o);
      const Patch& f = patches[pick_patch(patches, rng.uniform())];
      const double a = rng.uniform(), b = rng.uniform();
      Sample s;
      f.at(a, b, s.p, s.n);
      return s;
    }
    case Shape::torus: {
      const double phi = rng.uniform(0, 2 * kPi);
      // Area element ∝ R + r cos θ: rejection keeps the density uniform.
      for (;;) {
        const double theta = rng.uniform(0, 2 * kPi);
        if (rng.uniform() * (o.radius + o.tube_radius) <= o.radius + o.tube_radius * std::cos(theta))
          return torus_at(o, phi, theta);
      }
    }
  }
  return {};
}

std::vector<Sample> regular_samples(const Options& o) {
  std::vector<Sample> out;
  const std::size_t n = o.n;
  switch (o.shape) {
    case Shape::sphere:
    case Shape::hemisphere:
      for (std::size_t i = 0; i < n; ++i) {  // Fibonacci lattice: equal-area rows in z
        const double t = (double(i) + 0.5) / double(n);
        const double z = o.shape == Shape::sphere ? 1 - 2 * t : -t, s = std::sqrt(std::max(0.0, 1 - z * z));
        const double phi = double(i) * kGoldenAngle;
        out.push_back(sphere_at(o.radius, Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z), o.shape == Shape::hemisphere));
      }
      break;
    case Shape::cylinder:
      for (std::size_t i = 0; i < n; ++i)
        out.push_back(cylinder_at(o, double(i) * kGoldenAngle, (double(i) + 0.5) / double(n) * o.height));
      break;
    case Shape::square: {
      const auto m = std::size_t(std::max(2.0, std::round(std::sqrt(double(n)))));
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j)
          out.push_back({Eigen::Vector3d(o.size * ((double(j) + 0.5) / double(m) - 0.5),
                                         o.size * ((double(i) + 0.5) / double(m) - 0.5), 0),
                         kUp});
      break;
    }
    case Shape::corner: {
      const auto m = std::size_t(std::max(2.0, std::round(std::sqrt(double(n) / 3))));
      for (int face = 0; face < 3; ++face)
        for (std::size_t i = 0; i < m; ++i)
          for (std::size_t j = 0; j < m; ++j)
            out.push_back(corner_at(face, o.size * (double(j) + 0.5) / double(m), o.size * (double(i) + 0.5) / double(m)));
      break;
    }
    case Shape::saddle: {  // a lattice in (x, y): denser in area where the saddle is flat
      const auto m = std::size_t(std::max(2.0, std::round(std::sqrt(double(n)))));
      for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j)
          out.push_back(saddle_at(o, o.size * ((double(j) + 0.5) / double(m) - 0.5), o.size * ((double(i) + 0.5) / double(m) - 0.5)));
      break;
    }
    case Shape::box:
    case Shape::step:
    case Shape::can:
    case Shape::rounded:
    case Shape::channel: {  // a lattice on each face at one spacing
      std::vector<Eigen::Vector3d> p, nn;
      solid_lattice(patches_of(o), n, p, nn);
      for (std::size_t i = 0; i < p.size(); ++i) out.push_back({p[i], nn[i]});
      break;
    }
    case Shape::strip: {
      const double spacing = std::sqrt(o.size * o.width / double(n));
      const auto mx = std::size_t(std::max(2.0, std::round(o.size / spacing))), my = std::size_t(std::max(1.0, std::round(o.width / spacing)));
      for (std::size_t i = 0; i < my; ++i)
        for (std::size_t j = 0; j < mx; ++j)
          out.push_back({Eigen::Vector3d(o.size * ((double(j) + 0.5) / double(mx) - 0.5), o.width * ((double(i) + 0.5) / double(my) - 0.5), 0), kUp});
      break;
    }
    case Shape::disk:
      for (std::size_t i = 0; i < n; ++i) {  // Vogel's sunflower spiral
        const double r = o.radius * std::sqrt((double(i) + 0.5) / double(n)), phi = double(i) * kGoldenAngle;
        out.push_back({Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), 0), kUp});
      }
      break;
    case Shape::torus: {
      const auto nphi = std::size_t(std::max(3.0, std::round(std::sqrt(double(n) * o.radius / o.tube_radius))));
      const auto ntheta = std::size_t(std::max(3.0, std::round(double(n) / double(nphi))));
      for (std::size_t i = 0; i < nphi; ++i)
        for (std::size_t j = 0; j < ntheta; ++j)
          out.push_back(torus_at(o, 2 * kPi * double(i) / double(nphi), 2 * kPi * double(j) / double(ntheta)));
      break;
    }
  }
  return out;
}

// The corner's faces unfolded into the plane around the floor: the wall x = 0 to x < 0, the
// wall y = 0 to y < 0 (lengths kept within each face). A point belongs to the face it is
// nearest (the smallest coordinate is the one that is 0 on its face).
Eigen::Vector2d corner_unfold(const Eigen::Vector3d& p) {
  if (p.x() <= p.y() && p.x() < p.z()) return {-p.z(), p.y()};
  if (p.y() < p.x() && p.y() < p.z()) return {p.x(), -p.z()};
  return {p.x(), p.y()};
}

// Where the target is centred, as the shape's own coordinates.
struct Centre {
  Eigen::Vector3d dir;  // sphere/hemisphere: unit direction
  double a = 0, b = 0;  // cylinder: φ, z; square/disk: x, y; torus: φ, θ
};

Centre centre_of(const Options& o) {
  Centre c;
  const double R = o.radius;
  Eigen::Vector3d q;
  if (o.target_at) {
    q = *o.target_at;
  } else if (o.view) {
    // The point facing the camera most squarely.
    const Eigen::Vector3d v = o.view->normalized();
    switch (o.shape) {
      case Shape::sphere: q = -v; break;
      case Shape::hemisphere: q = v; break;
      case Shape::cylinder: q = Eigen::Vector3d(-v.x(), -v.y(), o.height / 2); break;
      case Shape::torus: {
        const double phi = std::atan2(-v.y(), -v.x()), th = std::atan2(-v.z(), std::hypot(v.x(), v.y()));
        q = torus_at(o, phi, th).p;
        break;
      }
      default: q = Eigen::Vector3d::Zero();
    }
  } else {
    switch (o.shape) {
      case Shape::sphere: q = Eigen::Vector3d(0, 0, R); break;
      case Shape::hemisphere: q = Eigen::Vector3d(0, 0, -R); break;
      case Shape::cylinder: q = Eigen::Vector3d(R, 0, o.height / 2); break;
      case Shape::torus: q = Eigen::Vector3d(R + o.tube_radius, 0, 0); break;
      case Shape::corner: q = Eigen::Vector3d(o.size / 2, o.size / 2, 0); break;
      case Shape::box:
      case Shape::rounded:
      case Shape::can: q = Eigen::Vector3d(0, 0, o.height); break;
      case Shape::channel: q = Eigen::Vector3d(0, 0, 0); break;
      case Shape::step: q = Eigen::Vector3d(-o.size / 4, 0, o.height); break;
      default: q = Eigen::Vector3d::Zero();
    }
  }
  switch (o.shape) {
    case Shape::box:
    case Shape::step:
    case Shape::can:
    case Shape::rounded:
    case Shape::channel:  // the point itself: the chart is the straight distance from it
      c.dir = q;
      break;
    case Shape::sphere:
    case Shape::hemisphere: {
      if (o.shape == Shape::hemisphere) q.z() = std::min(q.z(), 0.0);
      if (q.norm() == 0) q = Eigen::Vector3d(0, 0, o.shape == Shape::sphere ? 1 : -1);
      c.dir = q.normalized();
      break;
    }
    case Shape::cylinder:
      c.a = std::atan2(q.y(), q.x());
      c.b = std::clamp(q.z(), 0.0, o.height);
      break;
    case Shape::square:
    case Shape::disk:
    case Shape::saddle:
    case Shape::strip:
      c.a = q.x();
      c.b = q.y();
      break;
    case Shape::corner: {  // the centre in the corner's unfolding
      const Eigen::Vector2d f = corner_unfold(q);
      c.a = f.x();
      c.b = f.y();
      break;
    }
    case Shape::torus:
      c.a = std::atan2(q.y(), q.x());
      c.b = std::atan2(q.z(), std::hypot(q.x(), q.y()) - R);
      break;
  }
  return c;
}

// Surface coordinates (u, v) in metres around the centre: geodesic polar (azimuthal
// equidistant) on the sphere, the unrolled plane on the cylinder, arc lengths on the torus.
Eigen::Vector2d chart(const Options& o, const Centre& c, const Eigen::Vector3d& p) {
  switch (o.shape) {
    case Shape::box:
    case Shape::step:
    case Shape::can:
    case Shape::rounded:
    case Shape::channel: return {(p - c.dir).norm(), 0};  // across an edge: the chord (disks only)
    case Shape::sphere:
    case Shape::hemisphere: {
      const Eigen::Vector3d u = p.normalized();
      const Eigen::Vector3d t = std::abs(c.dir.z()) < 0.9 ? kUp : Eigen::Vector3d(1, 0, 0);
      const Eigen::Vector3d e1 = t.cross(c.dir).normalized(), e2 = c.dir.cross(e1);
      const double rho = o.radius * std::acos(std::clamp(u.dot(c.dir), -1.0, 1.0));
      const Eigen::Vector2d d(u.dot(e1), u.dot(e2));
      return d.norm() > 0 ? Eigen::Vector2d(rho * d.normalized()) : Eigen::Vector2d(rho, 0);
    }
    case Shape::cylinder: return {o.radius * wrap(std::atan2(p.y(), p.x()) - c.a), p.z() - c.b};
    case Shape::square:
    case Shape::disk:
    case Shape::strip: return {p.x() - c.a, p.y() - c.b};
    case Shape::saddle: return {p.x() - c.a, p.y() - c.b};  // the plan view: lengths within the slope's stretch
    case Shape::corner: {
      const Eigen::Vector2d f = corner_unfold(p);
      return {f.x() - c.a, f.y() - c.b};
    }
    case Shape::torus: {
      const double phi = std::atan2(p.y(), p.x()), th = std::atan2(p.z(), std::hypot(p.x(), p.y()) - o.radius);
      return {(o.radius + o.tube_radius * std::cos(c.b)) * wrap(phi - c.a), o.tube_radius * wrap(th - c.b)};
    }
  }
  return {0, 0};
}

bool painted(Target t, const Eigen::Vector2d& uv, double L) {
  const double u = uv.x(), v = uv.y();
  switch (t) {
    case Target::none: return false;
    case Target::x: {
      const double w = L / 4;  // stroke width
      if (std::max(std::abs(u), std::abs(v)) > L) return false;
      return std::abs(u - v) / std::sqrt(2.0) < w / 2 || std::abs(u + v) / std::sqrt(2.0) < w / 2;
    }
    case Target::disk: return uv.norm() <= L;
    case Target::stripes: {
      if (std::abs(u) > L || std::abs(v) > L) return false;
      const double period = L / 2.5;
      return std::fmod(u + L, period) < period / 2;
    }
  }
  return false;
}

// The capture in pieces: the cut, the dropout bands and the occluder's shadow removed.
void cut_into_pieces(const Options& o, std::vector<Sample>& surface) {
  if (surface.empty()) return;
  std::vector<std::pair<Eigen::Vector3d, double>> slabs;  // unit normal, offset: |n·p − d| < half width removed
  std::vector<double> half;
  if (o.cut > 0) {
    double lo = surface.front().p.x(), hi = lo;
    for (const Sample& s : surface) lo = std::min(lo, s.p.x()), hi = std::max(hi, s.p.x());
    slabs.emplace_back(Eigen::Vector3d::UnitX(), (lo + hi) / 2), half.push_back(o.cut / 2);
  }
  // Each band through a surface point of its own stream, across a direction of it too.
  Rng band_rng(o.seed ^ 0x5bd1e9955bd1e995ull);
  for (int k = 0; k < o.dropouts; ++k) {
    const Eigen::Vector3d through = random_sample(o, band_rng).p;
    Eigen::Vector3d n(band_rng.normal(), band_rng.normal(), band_rng.normal());
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitX();
    slabs.emplace_back(n, n.dot(through)), half.push_back(o.dropout_width / 2);
  }
  const Eigen::Vector3d to_camera = o.view ? Eigen::Vector3d(-o.view->normalized()) : Eigen::Vector3d::Zero();
  const auto removed = [&](const Sample& s) {
    for (std::size_t k = 0; k < slabs.size(); ++k)
      if (std::abs(slabs[k].first.dot(s.p) - slabs[k].second) < half[k]) return true;
    if (o.occluder) {  // the ray from the point toward the camera passes through the ball
      const Eigen::Vector3d c = o.occluder->head<3>() - s.p;
      const double along = c.dot(to_camera);
      if (along > 0 && (c - along * to_camera).norm() < (*o.occluder)[3]) return true;
    }
    return false;
  };
  surface.erase(std::remove_if(surface.begin(), surface.end(), removed), surface.end());
}

void check_options(const Options& o) {
  auto bad = [](const std::string& what) { fail(Exit::usage, "", what); };
  // "inf" and "nan" parse as numbers: lengths must be finite as well as positive.
  const auto positive = [](double v) { return v > 0 && std::isfinite(v); };
  if (o.n < 1) bad("--points must be at least 1");
  if (o.n > 200000000) bad("--points must be at most 200,000,000 (the Laplacian of 10⁸ points needs more memory than a node has)");
  const bool block = o.shape == Shape::box || o.shape == Shape::step || o.shape == Shape::rounded || o.shape == Shape::channel;
  if (o.shape != Shape::square && o.shape != Shape::corner && o.shape != Shape::strip && !block && !positive(o.radius))
    bad("--radius must be positive and finite");
  if ((o.shape == Shape::cylinder || solid(o.shape)) && !positive(o.height)) bad("--height must be positive and finite");
  if ((o.shape == Shape::square || o.shape == Shape::corner || o.shape == Shape::saddle || o.shape == Shape::strip || block) &&
      !positive(o.size))
    bad("--size must be positive and finite");
  if ((o.shape == Shape::strip || o.shape == Shape::channel) && !positive(o.width)) bad("--width must be positive and finite");
  if (o.shape == Shape::rounded && !(positive(o.radius) && 2 * o.radius < std::min(o.size, o.height)))
    bad("rounded: --radius (the fillet's) must be positive and less than half of --size and of --height");
  if (o.holes < 0 || o.holes > 1000) bad("--holes must be between 0 and 1000");
  if (o.holes > 0 && !positive(o.hole_radius)) bad("--hole-radius must be positive and finite");
  if (o.shape == Shape::torus && !positive(o.tube_radius)) bad("--tube-radius must be positive and finite");
  if (o.shape == Shape::torus && !(o.tube_radius < o.radius)) bad("torus: --tube-radius must be smaller than --radius");
  if (!(o.noise >= 0 && std::isfinite(o.noise))) bad("--noise must be non-negative");
  if (!(o.outliers >= 0 && o.outliers <= 10)) bad("--outliers must be a fraction between 0 and 10");
  if (!(o.uneven_ratio >= 1 && std::isfinite(o.uneven_ratio))) bad("--uneven-ratio must be at least 1");
  if (o.view && !positive(o.view->norm())) bad("--view must be a non-zero direction");
  if (!(o.cut >= 0 && std::isfinite(o.cut))) bad("--cut must be non-negative and finite");
  if (o.dropouts < 0 || o.dropouts > 1000) bad("--dropouts must be between 0 and 1000");
  if (o.dropouts > 0 && !positive(o.dropout_width)) bad("--dropout-width must be positive and finite");
  if (o.occluder && !o.view) bad("--occluder needs --view: its shadow is cast away from the camera");
  if (o.occluder && (!positive((*o.occluder)[3]) || !o.occluder->allFinite())) bad("--occluder X,Y,Z,R: R must be positive and all finite");
  if (!(o.target_size >= 0 && std::isfinite(o.target_size))) bad("--target-size must be non-negative");
  if (o.mesh && !meshable(o.shape)) bad("--mesh: only the solids box, step and can are meshed");
  if (o.mesh && (o.view || o.holes > 0 || o.cut > 0 || o.dropouts > 0 || o.outliers > 0 || o.noise > 0))
    bad("--mesh: a mesh is the clean solid (no --view, --holes, --cut, --dropouts, --outliers or --noise)");
}

// The solid as a closed mesh, painted as the cloud would be.
Cloud meshed(const Options& o) {
  Cloud c;
  const double grading = o.sampling == Sampling::uneven ? o.uneven_ratio : 1.0;
  solid_mesh(solid_kind(o.shape), o.size, o.height, o.radius, o.n, grading, c.points, c.normals, c.faces);
  return c;
}

}  // namespace

std::optional<Shape> parse_shape(const std::string& s) {
  if (s == "sphere") return Shape::sphere;
  if (s == "hemisphere" || s == "bowl") return Shape::hemisphere;
  if (s == "cylinder" || s == "cup") return Shape::cylinder;
  if (s == "square" || s == "plate") return Shape::square;
  if (s == "disk") return Shape::disk;
  if (s == "torus") return Shape::torus;
  if (s == "corner") return Shape::corner;
  if (s == "saddle") return Shape::saddle;
  if (s == "strip") return Shape::strip;
  if (s == "box" || s == "block") return Shape::box;
  if (s == "step" || s == "stepped-block") return Shape::step;
  if (s == "can" || s == "capped-cylinder") return Shape::can;
  if (s == "rounded" || s == "rounded-box") return Shape::rounded;
  if (s == "channel" || s == "u-channel") return Shape::channel;
  return std::nullopt;
}
std::optional<Sampling> parse_sampling(const std::string& s) {
  if (s == "uniform") return Sampling::uniform;
  if (s == "uneven") return Sampling::uneven;
  if (s == "regular") return Sampling::regular;
  return std::nullopt;
}
std::optional<Target> parse_target(const std::string& s) {
  if (s == "none") return Target::none;
  if (s == "x" || s == "X") return Target::x;
  if (s == "disk") return Target::disk;
  if (s == "stripes") return Target::stripes;
  return std::nullopt;
}
const char* shape_name(Shape s) {
  switch (s) {
    case Shape::sphere: return "sphere";
    case Shape::hemisphere: return "hemisphere";
    case Shape::cylinder: return "cylinder";
    case Shape::square: return "square";
    case Shape::disk: return "disk";
    case Shape::torus: return "torus";
    case Shape::corner: return "corner";
    case Shape::saddle: return "saddle";
    case Shape::strip: return "strip";
    case Shape::box: return "box";
    case Shape::step: return "step";
    case Shape::can: return "can";
    case Shape::rounded: return "rounded";
    case Shape::channel: return "channel";
  }
  return "?";
}

Cloud generate(const Options& o) {
  check_options(o);
  Rng rng(o.seed);
  const double ext = x_extent(o);
  auto visible = [&](const Sample& s) { return !o.view || s.n.dot(*o.view) < 0; };
  std::vector<Sample> surface;
  Faces faces;
  if (o.mesh) {
    const Cloud m = meshed(o);
    for (Eigen::Index i = 0; i < m.size(); ++i) surface.push_back({m.points.row(i).transpose(), m.normals.row(i).transpose()});
    faces = m.faces;
  } else if (o.sampling == Sampling::regular) {
    for (const Sample& s : regular_samples(o))
      if (visible(s)) surface.push_back(s);
  } else {
    surface.reserve(o.n);
    std::size_t tries = 0;
    while (surface.size() < o.n) {
      if (++tries > 10000 + 1000 * o.n) fail(Exit::usage, "", "--view leaves (almost) no visible surface");
      Sample s = random_sample(o, rng);
      if (o.sampling == Sampling::uneven) {
        // Density grows linearly along x, from 1/ratio at -extent to 1 at +extent.
        const double t = (s.p.x() + ext) / (2 * ext), keep = 1.0 / o.uneven_ratio + (1 - 1.0 / o.uneven_ratio) * t;
        if (rng.uniform() >= keep) continue;
      }
      if (visible(s)) surface.push_back(s);
    }
  }
  if (o.holes > 0) {
    // Hole centres are surface samples of their own stream, so the points that remain are
    // those of the same capture without holes.
    Rng hole_rng(o.seed ^ 0x9e3779b97f4a7c15ull);
    std::vector<Eigen::Vector3d> centres;
    for (int k = 0; k < o.holes; ++k) centres.push_back(random_sample(o, hole_rng).p);
    const double r2 = o.hole_radius * o.hole_radius;
    surface.erase(std::remove_if(surface.begin(), surface.end(),
                                 [&](const Sample& s) {
                                   for (const Eigen::Vector3d& c : centres)
                                     if ((s.p - c).squaredNorm() < r2) return true;
                                   return false;
                                 }),
                  surface.end());
  }
  cut_into_pieces(o, surface);
  if (surface.empty()) fail(Exit::usage, "", "no surface point is visible from --view (or the holes, cut, dropouts or occluder took them all)");
  const Centre centre = centre_of(o);
  const double L = o.target_size > 0 ? o.target_size : 0.5 * scale_of(o);
  const auto ns = Eigen::Index(surface.size());
  const auto no = Eigen::Index(std::llround(o.outliers * double(ns)));
  Cloud c;
  c.points.resize(ns + no, 3);
  c.normals.resize(ns + no, 3);
  c.colors.resize(ns + no, 3);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(ns + no), outlier = Eigen::VectorXd::Zero(ns + no);
  for (Eigen::Index i = 0; i < ns; ++i) {
    const Sample& s = surface[std::size_t(i)];
    const bool red = painted(o.target, chart(o, centre, s.p), L);
    const double off = o.noise > 0 ? o.noise * rng.normal() : 0.0;
    c.points.row(i) = (s.p + off * s.n).transpose();
    c.normals.row(i) = s.n.transpose();
    c.colors.row(i) << (red ? 255 : 160), (red ? 0 : 160), (red ? 0 : 160);
    target[i] = red;
  }
  if (no > 0) {
    const Eigen::Vector3d lo = c.points.topRows(ns).colwise().minCoeff(), hi = c.points.topRows(ns).colwise().maxCoeff();
    const Eigen::Vector3d pad = 0.1 * (hi - lo).cwiseMax(1e-3 * scale_of(o));
    for (Eigen::Index i = ns; i < ns + no; ++i) {
      for (int k = 0; k < 3; ++k) c.points(i, k) = rng.uniform(lo[k] - pad[k], hi[k] + pad[k]);
      c.normals.row(i).setZero();
      c.colors.row(i) << 0, 0, 0;
      outlier[i] = 1;
    }
  }
  c.faces = std::move(faces);
  c.set_field("target", std::move(target));
  if (no > 0) c.set_field("outlier", std::move(outlier));
  return c;
}

double area(const Options& o) {
  switch (o.shape) {
    case Shape::sphere: return 4 * kPi * o.radius * o.radius;
    case Shape::hemisphere: return 2 * kPi * o.radius * o.radius;
    case Shape::cylinder: return 2 * kPi * o.radius * o.height;
    case Shape::square: return o.size * o.size;
    case Shape::disk: return kPi * o.radius * o.radius;
    case Shape::torus: return 4 * kPi * kPi * o.radius * o.tube_radius;
    case Shape::corner: return 3 * o.size * o.size;
    case Shape::strip: return o.size * o.width;
    case Shape::box:
    case Shape::step:
    case Shape::can:
    case Shape::rounded:
    case Shape::channel: return solid_area(patches_of(o));
    case Shape::saddle: {  // ∫∫ √(1 + (x² + y²)/R²) over the square: midpoint rule, 400² cells
      const int m = 400;
      double sum = 0;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          sum += saddle_area_element(o, o.size * ((j + 0.5) / m - 0.5), o.size * ((i + 0.5) / m - 0.5));
      return sum * o.size * o.size / (double(m) * m);
    }
  }
  return 0;
}

namespace {

// k-th positive zero of J_m' (Neumann modes of the disk), by bracketing and bisection.
std::vector<double> bessel_derivative_zeros(int m, int count) {
  auto dj = [m](double x) {
    return m == 0 ? -std::cyl_bessel_j(1.0, x) : 0.5 * (std::cyl_bessel_j(m - 1.0, x) - std::cyl_bessel_j(m + 1.0, x));
  };
  std::vector<double> z;
  double a = m == 0 ? 1e-6 : double(m) * 0.5 + 1e-6, fa = dj(a);
  for (double b = a + 0.05; int(z.size()) < count; b += 0.05) {
    const double fb = dj(b);
    if ((fa < 0) != (fb < 0)) {
      double lo = a, hi = b;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        ((dj(lo) < 0) != (dj(mid) < 0) ? hi : lo) = mid;
      }
      z.push_back(0.5 * (lo + hi));
    }
    a = b;
    fa = fb;
  }
  return z;
}

}  // namespace

std::vector<double> analytic_eigenvalues(const Options& o, int k) {
  if (o.view || o.holes > 0 || o.cut > 0 || o.dropouts > 0 || o.shape == Shape::torus || o.shape == Shape::corner || o.shape == Shape::saddle || k <= 0)
    return {};
  std::vector<double> ev;
  const double R = o.radius;
  auto push = [&](double v, int mult) {
    for (int i = 0; i < mult; ++i) ev.push_back(v);
  };
  const int range = 2 * k + 4;  // enough indices that the first k are all generated
  switch (o.shape) {
    case Shape::sphere:
      for (int l = 0; l < range; ++l) push(l * (l + 1) / (R * R), 2 * l + 1);
      break;
    case Shape::hemisphere:  // Neumann at the rim keeps Y_lm with l − m even: l + 1 of them
      for (int l = 0; l < range; ++l) push(l * (l + 1) / (R * R), l + 1);
      break;
    case Shape::cylinder:
      for (int a = 0; a < range; ++a)
        for (int m = 0; m < range; ++m) push(std::pow(a * kPi / o.height, 2) + std::pow(m / R, 2), m == 0 ? 1 : 2);
      break;
    case Shape::square:
      for (int a = 0; a < range; ++a)
        for (int b = 0; b < range; ++b) push(kPi * kPi * (a * a + b * b) / (o.size * o.size), 1);
      break;
    case Shape::disk:
      push(0.0, 1);
      for (int m = 0; m < range / 2 + 2; ++m)
        for (double j : bessel_derivative_zeros(m, range / 2 + 2)) push(j * j / (R * R), m == 0 ? 1 : 2);
      break;
    case Shape::strip:
      for (int a = 0; a < range; ++a)
        for (int b = 0; b < range; ++b) push(kPi * kPi * (a * a / (o.size * o.size) + b * b / (o.width * o.width)), 1);
      break;
    case Shape::torus:
    case Shape::corner:
    case Shape::saddle:
    case Shape::box:
    case Shape::step:
    case Shape::can:
    case Shape::rounded:
    case Shape::channel: break;
  }
  std::sort(ev.begin(), ev.end());
  ev.resize(std::min<std::size_t>(ev.size(), std::size_t(k)));
  return ev;
}

nlohmann::json analytic(const Options& o, int k) {
  nlohmann::json j;
  j["shape"] = shape_name(o.shape);
  j["area"] = o.view || o.holes > 0 || o.cut > 0 || o.dropouts > 0 ? nlohmann::json(nullptr) : nlohmann::json(area(o));
  const auto ev = analytic_eigenvalues(o, k);
  j["eigenvalues"] = ev.empty() ? nlohmann::json(nullptr) : nlohmann::json(ev);
  return j;
}

}  // namespace tec::synth
