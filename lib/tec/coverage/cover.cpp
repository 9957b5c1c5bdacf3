#include "tec/coverage/cover.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "tec/core/error.hpp"
#include "tec/core/lengths.hpp"
#include "tec/core/strings.hpp"
#include "tec/coverage/tangent_sphere.hpp"
#include "tec/coverage/poly.hpp"
#include "tec/coverage/steer.hpp"
#include "tec/coverage/transit.hpp"
#include "tec/geometry/kdtree.hpp"

namespace tec::coverage {
namespace {

using Local = Neighbourhood;

// Those within r_a (nearest first), or the min_count nearest when fewer (published: when no
// more than min_count, as the authors' `if k <= 20`).
void neighbours(const KdTree& tree, const Eigen::Vector3d& x, double radius, int min_count, Local& out,
                std::vector<std::pair<std::uint32_t, double>>& scratch, std::vector<double>& d2, bool published = false) {
  tree.radius(x, radius, scratch);
  out.idx.clear();
  if (int(scratch.size()) > min_count - (published ? 0 : 1)) {
    for (const auto& [i, d] : scratch) out.idx.push_back(i);
  } else {
    tree.knn(x, std::size_t(min_count), out.idx, d2);
  }
}

// Tangent fit at x, the projection, the normal oriented consistently: with the cloud's
// normals where it has them, else with the agent's previous normal.
// The authors' tangent: the plane z = ax + by + c through the first `count` neighbours.
void locate_published(const Points& P, const Local& nb, int count, AgentState& a, TangentFit& fit) {
  const auto m = Eigen::Index(std::min<std::size_t>(nb.idx.size(), std::size_t(count)));
  Eigen::MatrixXd A(m, 3);
  Eigen::VectorXd z(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const auto p = P.row(nb.idx[std::size_t(k)]);
    A.row(k) << p(0), p(1), 1.0;
    z[k] = p(2);
  }
  const Eigen::Vector3d co = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(z);
  const Eigen::Vector3d n = Eigen::Vector3d(co[0], co[1], -1.0).normalized();
  const Eigen::Vector3d t1 = Eigen::Vector3d(-co[1], co[0], 0.0).normalized();
  const Eigen::Vector3d t2 = Eigen::Vector3d(co[0], co[1], -1.0).cross(Eigen::Vector3d(-co[1], co[0], 0.0)).normalized();
  const Eigen::Vector3d p0(0, 0, co[2]);
  a.projected = a.x - (a.x - p0).dot(n) * n;
  a.normal = n;
  a.own_frame = true;
  a.e1 = t1;
  a.e2 = t2;
  a.fit_radius = std::numeric_limits<double>::infinity();
  a.neighbors = int(nb.idx.size());
  fit.plane = true;
  fit.normal = n;
  fit.offset = n.dot(p0);
  fit.radius = std::numeric_limits<double>::infinity();
}

// The neighbours on the agent's face, when its neighbourhood spans a crease: marks the others
// in nb.off_face and returns the face's (empty: one face). A face: the normals within 20° of
// the normal of the nearest neighbour that has a fifth of the neighbourhood that close to it (a
// mesh's crease vertices, and a cloud's normals estimated across a crease, lie between the
// faces and have few), and those up to 50° from it (points on the crease lie on its plane).
// A crease: a fifth of the neighbours more than 50° off, their own face as tight. A smooth
// surface turns less across the footprint (the corpus's tightest, a torus tube of 1.3 r_a, 44°
// from the middle); a corner of three faces has two others, of which the larger counts. Which
// face is the agent's: the one whose plane it lies farther beyond, each plane's normal turned
// away from the other face — near a crease the surface is where the larger of the two signed
// distances is zero (at a convex crease with outward normals, at a concave one with inward:
// both turn so), so an agent that stepped past a face's end into the air, or past a concave
// edge into the other face, belongs to the other.
std::vector<std::uint32_t> face_of(const Points& P, const Points* normals, const Eigen::Vector3d& x, Local& nb) {
  nb.off_face.clear();
  nb.across.setZero();
  nb.face_normal.setZero();
  const std::size_t m = nb.idx.size();
  if (!normals || normals->rows() == 0 || m < 16) return {};
  std::vector<Eigen::Vector3d> n(m);
  for (std::size_t k = 0; k < m; ++k) {
    n[k] = normals->row(nb.idx[k]).transpose();
    if (!(n[k].squaredNorm() > 0)) return {};
    n[k].normalize();
  }
  const double tight = std::cos(20.0 * M_PI / 180.0);
  const std::size_t fifth = std::max<std::size_t>(4, m / 5);
  // The face around the first of `candidates` (nearest first) with a fifth of them within 20°.
  const auto face_around = [&](const std::vector<std::size_t>& candidates) -> std::ptrdiff_t {
    for (std::size_t c = 0; c < std::min<std::size_t>(candidates.size(), 8); ++c) {
      std::size_t close = 0;
      for (std::size_t k : candidates) close += std::abs(n[k].dot(n[candidates[c]])) >= tight;
      if (close >= fifth) return std::ptrdiff_t(candidates[c]);
    }
    return -1;
  };
  std::vector<std::size_t> all(m);
  for (std::size_t k = 0; k < m; ++k) all[k] = k;
  const std::ptrdiff_t ra = face_around(all);
  if (ra < 0) return {};
  std::vector<std::size_t> off;
  for (std::size_t k = 0; k < m; ++k)
    if (!on_face(n[k], n[std::size_t(ra)])) off.push_back(k);
  if (off.size() < fifth) return {};
  const std::ptrdiff_t rb = face_around(off);
  if (rb < 0) return {};
  // Face a: within 50° of a's normal; face b: within 20° of b's (a third face of a corner is
  // neither, and counts for neither).
  std::vector<std::uint8_t> kind(m, 2);
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero(), na = n[std::size_t(ra)], nbv = n[std::size_t(rb)];
  std::size_t count_a = 0, count_b = 0;
  for (std::size_t k = 0; k < m; ++k) {
    if (on_face(n[k], na)) kind[k] = 0, ca += P.row(nb.idx[k]).transpose(), ++count_a;
    else if (std::abs(n[k].dot(nbv)) >= tight) kind[k] = 1, cb += P.row(nb.idx[k]).transpose(), ++count_b;
  }
  if (count_b < fifth) return {};
  ca /= double(count_a), cb /= double(count_b);
  const auto away = [](const Eigen::Vector3d& normal, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    return (to - from).dot(normal) > 0 ? Eigen::Vector3d(-normal) : normal;
  };
  const bool agent_on_b = (x - cb).dot(away(nbv, cb, ca)) > (x - ca).dot(away(na, ca, cb));
  std::vector<std::uint32_t> face;
  nb.off_face.assign(m, 1);
  for (std::size_t k = 0; k < m; ++k) {
    const bool mine = agent_on_b ? (kind[k] == 1 || on_face(n[k], nbv)) : kind[k] == 0;
    if (mine) nb.off_face[k] = 0, face.push_back(nb.idx[k]);
  }
  nb.face_normal = agent_on_b ? nbv : na;
  return face;
}

// Over the crease: in the tangent plane (normal n) along the other face's normal, turned toward
// the side its points lie on, away from the agent's own face's points.
void find_across(const Points& P, const Points& normals, Local& nb, const Eigen::Vector3d& n) {
  Eigen::Vector3d other_normal = Eigen::Vector3d::Zero(), other = Eigen::Vector3d::Zero(), own = Eigen::Vector3d::Zero();
  double n_other = 0, n_own = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < nb.idx.size(); ++k) {
    const Eigen::Vector3d p = P.row(nb.idx[k]).transpose();
    if (!nb.off_face[k]) {
      own += p, ++n_own;
      continue;
    }
    Eigen::Vector3d m = normals.row(nb.idx[k]).transpose();
    if (first.squaredNorm() == 0) first = m;
    other_normal += m.dot(first) < 0 ? Eigen::Vector3d(-m) : m;  // the other face's normals, oriented alike
    other += p, ++n_other;
  }
  Eigen::Vector3d c = other_normal - other_normal.dot(n) * n;
  const Eigen::Vector3d side = other / n_other - own / n_own;
  if (!(c.squaredNorm() > 0)) c = side - side.dot(n) * n;
  if (!(c.squaredNorm() > 0)) return nb.off_face.clear();
  c.normalize();
  nb.across = c.dot(side) < 0 ? Eigen::Vector3d(-c) : c;
  nb.across_side = (other / n_other - own / n_own).dot(n) < 0 ? -1.0 : 1.0;
}

void locate(const Points& P, const Points* normals, Local& nb, double radius, AgentState& a, bool first,
            TangentFit& fit) {
  // At a crease the fit is the agent's face alone: a sphere through two faces rounds the edge
  // off, bulges past the faces' ends, and an agent projected onto it leaves the surface.
  const std::vector<std::uint32_t> face = face_of(P, normals, a.x, nb);
  const std::vector<std::uint32_t>& fitted = face.empty() ? nb.idx : face;
  // Centred on the neighbours, not the agent: an agent far off the surface must not spoil the
  // conditioning of the fit.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::uint32_t i : fitted) centroid += P.row(i).transpose();
  centroid /= double(fitted.size());
  fit = fit_tangent(P, fitted, centroid, radius);
  const Projected pr = project_onto(fit, a.x);
  Eigen::Vector3d n = pr.normal;
  if (normals && normals->rows() > 0) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t i : nb.idx) mean += normals->row(i).transpose();
    if (n.dot(mean) < 0) n = -n;
  } else if (!first && n.dot(a.normal) < 0) {
    n = -n;
  }
  a.projected = pr.point;
  a.normal = n;
  a.fit_radius = fit.radius;
  if (nb.at_crease()) find_across(P, *normals, nb, n);
  a.neighbors = int(nb.idx.size());
  a.own_frame = false;
}

// Where the agent stands against the captured surface's open edges.
struct EdgeCheck {
  bool outside = false;  // beyond the hull: `back` (tangent) puts it on the hull
  bool at_edge = false;  // on or just inside the hull's boundary (or outside)
  Eigen::Vector3d back = Eigen::Vector3d::Zero(), inward = Eigen::Vector3d::Zero();  // inward: unit tangent
  // The gap without neighbours, counterclockwise about the normal from ray1 to ray2 (unit
  // tangents toward the neighbours that bound it), `gap` wide.
  Eigen::Vector3d ray1 = Eigen::Vector3d::Zero(), ray2 = Eigen::Vector3d::Zero();
  double gap = 0;
};

// The captured surface ends where the agent lies outside its neighbours' convex hull in the
// tangent plane (a plate's rim, the side of a cup the camera did not see, a hole wider than
// the footprint): there the fits would extrapolate and an agent that overshot would wander
// off the cloud. The hull test: the neighbours' directions around the agent leave a gap wider
// than half a turn; then `back` puts it on the segment between the two neighbours that bound
// the gap. A gap wider than 0.9 of a half turn marks an agent at the edge (on the boundary, or
// within a sixth of r_a of a straight one), whose inward direction is away from the gap's middle.
// The point of the convex hull of `q` (tangent coordinates around the agent, the origin)
// nearest the origin, for an origin outside it (Andrew's monotone chain, then each edge).
Eigen::Vector2d nearest_on_hull(std::vector<Eigen::Vector2d> q) {
  std::sort(q.begin(), q.end(), [](const auto& l, const auto& r) { return l.x() != r.x() ? l.x() < r.x() : l.y() < r.y(); });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  for (std::size_t i = q.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  Eigen::Vector2d best = hull.front();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()], e = b - a;
    const double t = e.squaredNorm() > 0 ? std::clamp(-a.dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    const Eigen::Vector2d c = a + t * e;
    if (c.squaredNorm() < best.squaredNorm()) best = c;
  }
  return best;
}

// `hull`: put back onto the nearest point of the neighbours' hull (the slide rule); else onto
// the segment between the two neighbours that bound the gap (tec 0.1's rule, which at a corner
// cuts the corner off).
EdgeCheck check_edge(const Points& P, const Local& nb, double radius, const AgentState& a, bool hull) {
  EdgeCheck e;
  if (nb.idx.empty()) return e;
  const TangentFrame f = tangent_frame(a.projected, a.normal);
  // Only neighbours within 2 r_a: the k-nearest fallback off the cloud reaches far, and stray
  // points of a capture must not make a hull that bridges to them.
  // A neighbour on another face (across a crease) is unfolded into the tangent plane, at its
  // distance in its direction there: the surface goes on beyond the crease, it does not end at
  // it (projected, a face at 90° would fall onto the crease line, and the line would look like
  // an open edge the agent cannot pass).
  std::size_t at = 0;  // the neighbour `tangent` is asked for
  const auto tangent = [&](std::uint32_t i, Eigen::Vector2d& q) {
    Eigen::Vector3d d = P.row(i).transpose() - a.projected;
    const bool far = d.squaredNorm() > 4 * radius * radius;
    if (nb.at_crease() && nb.off_face[at]) d = unfold(d, f.normal, nb.across);
    q = Eigen::Vector2d(d.dot(f.e1), d.dot(f.e2));
    return q.squaredNorm() > 0 && !far;
  };
  // The common case, inside, without angles or a sort: a neighbour in each open quadrant
  // leaves no gap of half a turn.
  unsigned quadrants = 0;
  Eigen::Vector2d q;
  for (at = 0; at < nb.idx.size(); ++at)
    if (tangent(nb.idx[at], q) && q.x() != 0 && q.y() != 0) quadrants |= 1u << ((q.x() > 0 ? 0 : 1) + (q.y() > 0 ? 0 : 2));
  if (quadrants == 15) return e;
  std::vector<std::pair<double, Eigen::Vector2d>> around;  // angle, tangent coordinates
  around.reserve(nb.idx.size());
  for (at = 0; at < nb.idx.size(); ++at)
    if (tangent(nb.idx[at], q)) around.emplace_back(std::atan2(q.y(), q.x()), q);
  const auto to3 = [&](const Eigen::Vector2d& v) { return Eigen::Vector3d(v.x() * f.e1 + v.y() * f.e2); };
  if (around.size() < 3) {  // nothing near: back to the nearest point (the list is nearest first)
    const Eigen::Vector3d d = P.row(nb.idx[0]).transpose() - a.projected;
    const Eigen::Vector3d back = d - d.dot(f.normal) * f.normal;
    if (back.norm() > 0) {
      e.outside = e.at_edge = true, e.back = back, e.inward = back.normalized();
      // A straight edge across the way back.
      e.ray1 = f.normal.cross(e.inward).normalized(), e.ray2 = -e.ray1, e.gap = M_PI;
    }
    return e;
  }
  // Ties (points in one direction) by distance: the same order with any sort implementation.
  std::sort(around.begin(), around.end(), [](const auto& l, const auto& r) {
    return l.first != r.first ? l.first < r.first : l.second.squaredNorm() < r.second.squaredNorm();
  });
  std::size_t widest = around.size() - 1;  // the gap from around[widest] to the next (cyclically)
  double gap = around.front().first + 2 * M_PI - around.back().first;
  for (std::size_t k = 0; k + 1 < around.size(); ++k) {
    const double g = around[k + 1].first - around[k].first;
    if (g > gap) gap = g, widest = k;
  }
  if (gap <= 0.9 * M_PI) return e;
  e.at_edge = true;
  const double middle = around[widest].first + gap / 2;  // the gap's middle direction
  e.inward = -to3(Eigen::Vector2d(std::cos(middle), std::sin(middle)));
  e.ray1 = to3(around[widest].second.normalized());
  e.ray2 = to3(around[(widest + 1) % around.size()].second.normalized());
  e.gap = gap;
  // Surrounded: inside. The slack keeps an agent the last pass put on a straight edge (a gap
  // of π to rounding) from being "corrected" along a direction that is rounding noise.
  if (gap <= M_PI + 1e-9) return e;
  const Eigen::Vector2d q1 = around[widest].second, q2 = around[(widest + 1) % around.size()].second;
  const Eigen::Vector2d edge = q2 - q1;
  const double along = edge.squaredNorm() > 0 ? std::clamp(-q1.dot(edge) / edge.squaredNorm(), 0.0, 1.0) : 0.0;
  Eigen::Vector2d back = q1 + along * edge;  // the agent (the origin) onto the segment
  if (hull) {
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(around.size());
    for (const auto& [angle, p] : around) pts.push_back(p);
    back = nearest_on_hull(std::move(pts));
  }
  if (back.norm() > 1e-9 * radius) e.outside = true, e.back = to3(back), e.inward = e.back.normalized();
  return e;
}

// The last open edge an agent met: where, and its gap (as EdgeCheck).
struct EdgeMemory {
  bool valid = false;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero(), inward = Eigen::Vector3d::Zero(), ray1 = Eigen::Vector3d::Zero(),
                  ray2 = Eigen::Vector3d::Zero();
  double gap = 0;
};

// Moves the agent by the tangent vector `back` and drops its velocity away from it.
void put_back(AgentState& a, const Eigen::Vector3d& back) {
  a.x = a.projected + back;
  const Eigen::Vector3d inward = back.normalized();
  const double out = a.v.dot(inward);
  if (out < 0) a.v -= out * inward;
}

void footprint(const Points& P, const TangentFit& fit, const AgentState& a, const Options& o, double radius, Local& nb) {
  nb.weight.assign(nb.idx.size(), 1.0);
  if (o.footprint == Footprint::disk) return;
  if (o.footprint == Footprint::rbf) {
    for (std::size_t k = 0; k < nb.idx.size(); ++k) {
      const double d2 = (P.row(nb.idx[k]).transpose() - a.x).squaredNorm();
      nb.weight[k] = std::exp(-d2 * d2 / radius);
    }
    return;
  }
  if (o.footprint == Footprint::gaussian) {
    const double sigma = radius / 2;
    for (std::size_t k = 0; k < nb.idx.size(); ++k)
      nb.weight[k] = std::exp(-(P.row(nb.idx[k]).transpose() - a.projected).squaredNorm() / (2 * sigma * sigma));
    return;
  }
  const std::vector<double> e = fit_residuals(fit, P, nb.idx);
  // Eq. 37 scales by the largest residual; at a crease by the largest on the agent's face, at
  // least r_a/4, so the other face weighs by how near the tool's face it comes: a compliant
  // tool over an edge touches the other face along it (at a 90° crease its points within r_a/4
  // of the edge weigh e^(−1) or more). r_a/4 was the one value tried (bench/crease_study.py:
  // on a can's rim the agent no longer lingers to finish a disk's residue just below the edge,
  // 14 % of steps held there before; the other solids within ±0.01 of ε_p).
  double top = 0;
  for (std::size_t k = 0; k < e.size(); ++k)
    if (nb.off_face.empty() || !nb.off_face[k]) top = std::max(top, e[k]);
  if (!nb.off_face.empty()) top = std::max(top, 0.25 * radius);
  for (std::size_t k = 0; k < e.size(); ++k) {
    const double r = top > 0 ? e[k] / top : 0.0;
    nb.weight[k] = std::exp(-o.falloff * o.falloff * r * r);
  }
}

// At an open edge the slide rule keeps the pull within the directions the cloud continues in
// (outside the gap of the agent's neighbours): a pull into the gap becomes its part along the
// nearer boundary of the gap — along a straight edge, or along one side of a corner — so an
// agent pulled across an edge slides along it instead of being held. A pull straight across a
// straight edge slides to the side of the agent's velocity (else a fixed side); one straight
// into a corner is no pull.
Eigen::Vector3d along_edge(const Eigen::Vector3d& pull, const AgentState& a, bool straight_across_slides = true) {
  if (!(pull.squaredNorm() > 0)) return pull;
  double from_ray1 = std::atan2(a.gap_ray1.cross(pull).dot(a.normal), a.gap_ray1.dot(pull));
  if (from_ray1 < 0) from_ray1 += 2 * M_PI;
  if (!(from_ray1 > 0 && from_ray1 < a.gap)) return pull;  // not into the gap
  const double along1 = pull.dot(a.gap_ray1), along2 = pull.dot(a.gap_ray2);
  const double best = std::max(along1, along2);
  if (best > 0.1 * pull.norm()) return best * (along1 >= along2 ? a.gap_ray1 : a.gap_ray2);
  if (straight_across_slides && a.gap < 1.1 * M_PI) {  // a straight edge, pulled straight across it
    const double side = a.v.dot(a.gap_ray1) - a.v.dot(a.gap_ray2);
    return pull.norm() * (side < 0 ? a.gap_ray2 : a.gap_ray1);
  }
  return Eigen::Vector3d::Zero();
}

void move(AgentState& a, const Eigen::Vector3d& grad, double u_nearest, const Options& o, double v_max, double a_max) {
  const double len = grad.norm();
  Eigen::Vector3d dir = len > 0 ? Eigen::Vector3d(grad / len) : Eigen::Vector3d::Zero();
  const auto limit = [](Eigen::Vector3d& v, double max) {
    if (v.norm() > max) v *= max / v.norm();
  };
  if (o.step_rule == StepRule::published) {  // the authors' update, as they wrote it
    if (o.second_order) {
      Eigen::Vector3d acc = o.drive == Drive::unit   ? Eigen::Vector3d(a_max * dir)
                            : o.drive == Drive::heat ? Eigen::Vector3d(u_nearest * dir)
                                                     : Eigen::Vector3d(o.gain * grad);
      limit(acc, a_max);
      a.x = a.projected + o.dt * a.v + 0.5 * o.dt * o.dt * acc;
      a.v += o.dt * acc;
    } else {
      a.v = o.drive == Drive::unit   ? Eigen::Vector3d(v_max * dir)
            : o.drive == Drive::heat ? Eigen::Vector3d(u_nearest * dir)
                                     : Eigen::Vector3d(o.gain * grad);
      limit(a.v, v_max);
      a.x = a.projected + o.dt * a.v;
    }
    limit(a.v, v_max);
    return;
  }
  // Per step: velocity v (m/step), acceleration (m/step²); the step itself no longer than v_max.
  if (o.second_order) {
    Eigen::Vector3d acc = o.drive == Drive::unit   ? Eigen::Vector3d(a_max * dir)
                          : o.drive == Drive::heat ? Eigen::Vector3d(u_nearest * dir)
                                                   : Eigen::Vector3d(o.gain * grad);
    limit(acc, a_max);
    Eigen::Vector3d step = a.v + 0.5 * acc;
    limit(step, v_max);
    a.x = a.projected + step;
    a.v += acc;
  } else {
    a.v = o.drive == Drive::unit   ? Eigen::Vector3d(v_max * dir)
          : o.drive == Drive::heat ? Eigen::Vector3d(u_nearest * dir)
                                   : Eigen::Vector3d(o.gain * grad);
    limit(a.v, v_max);
    a.x = a.projected + a.v;
  }
  limit(a.v, v_max);
}

// The stall watch of one agent: no progress over a window — it moved less than `distance`
// and its footprint touched no point with source left (p_i > c_i) — starts an escape of one
// window. An agent covering a small target moves little but touches source; one dithering in
// a flat potential or held at an edge touches none.
class StallWatch {
 public:
  StallWatch(long window, double distance)
      : window_(window), distance_(distance), x_(std::size_t(std::max(window, 0L) + 1)) {}
  // Step t's position, and whether its footprint touched source; true when a stall is found.
  bool observe(long t, const Eigen::Vector3d& x, bool touched_source) {
    if (window_ <= 0) return false;
    x_[std::size_t(t % (window_ + 1))] = x;
    if (touched_source) last_touch_ = t;
    if (++seen_ <= window_) return false;
    if (last_touch_ > t - window_ || (x - x_[std::size_t((t - window_) % (window_ + 1))]).norm() >= distance_) return false;
    escape_until_ = t + window_;
    seen_ = 0;  // a new window before the next finding
    return true;
  }
  bool escaping(long t) const { return t < escape_until_; }

 private:
  long window_;
  double distance_;
  std::vector<Eigen::Vector3d> x_;
  long seen_ = 0, escape_until_ = -1, last_touch_ = -1;
};

// One agent of the loop: its state, what it covers this step, and what the loop remembers
// of it between steps.
struct Agent {
  Agent(long stall_window, double radius) : watch(stall_window, radius) {}
  AgentState state;
  Local local;             // this step's neighbours and footprint weights
  TangentFit fit;
  Eigen::Vector3d from = Eigen::Vector3d::Zero();  // where its last move started
  StallWatch watch;
  long stalls = 0, first_stall = -1;
  bool touched = false;    // this step's footprint touched source left
  EdgeMemory memory;       // the last open edge it met
  bool edge_remembered = false;  // this step's edge is the memory's, not the hull test's
  std::optional<Flight> flight;  // in a transit
  // The journey it is on (the controller's last steer): its goal point and the distance there
  // along the surface; −1 when not on one.
  std::int64_t goal_point = -1;
  double goal_distance = std::numeric_limits<double>::infinity();
};

// The coverage loop as named steps over its agents: each step every agent is located on the
// surface (fit), kept on it at open edges (edge) and covers its footprint (footprint, field);
// then the field settles, the controller prepares, the stall watch looks, the step is recorded,
// and every agent steers and moves; the closed loop re-measures at its pauses.
class Loop {
 public:
  Loop(const Problem& pr, const std::vector<Eigen::Vector3d>& starts, const Options& o)
      : pr_(pr), P_(*pr.points), o_(o), n_(P_.rows()) {
    check(starts);
    radius_ = o.radius > 0 ? o.radius : 5 * pr.h;
    v_max_ = o.v_max > 0 ? o.v_max : pr.h;
    a_max_ = o.a_max > 0 ? o.a_max : pr.h;
    refresh_every_ = o.refresh_every > 0 ? o.refresh_every : std::max<long>(1000, long(n_ / 10));
    stall_window_ = stall_window_of(o, radius_, v_max_);
    published_ = o.tangent == Tangent::published;
    select_modes();
    field_ = std::make_unique<CoverageField>(*phi_, pr.M, pr.p, o.incremental && o.heat != Heat::implicit);
    dirt_ = pr.dirt.size() == n_ ? pr.dirt : pr.p;
    tree_ = std::make_unique<KdTree>(P_);
    transits_ = std::make_unique<Transits>(P_, pr.normals, *tree_, pr.C, o, radius_, v_max_);
    transits_->remeasured(*field_);
    transit_every_ = std::max(1L, stall_window_of(o, radius_, v_max_) / 10);
    place(starts);
    res_.epsilon0 = std::sqrt(field_->source_sum()) / field_->target_sum();
    Options automatic = o;
    automatic.stall_window = -1;
    ctx_ = std::make_unique<SteerContext>(SteerContext{P_, *tree_, *phi_, lambda_, pr.M, pr.C, o, radius_, pr.h,
                                                       stall_window_ > 0 ? stall_window_ : stall_window_of(automatic, radius_, v_max_)});
    if (pr.normals && pr.normals->rows() == n_) ctx_->normals = pr.normals;
    // With transits the controller's journeys stay on the agent's part: the loop flies between parts.
    if (transiting()) ctx_->part = &transits_->part().of;
    steering_ = make_steering(*ctx_, *field_);
  }

  Result run(const std::function<void(const StepRecord&)>& on_step,
             const std::function<void(long, const Eigen::VectorXd&, const Eigen::VectorXd&)>& on_snapshot, long snapshot_every) {
    for (long t = 0; t < o_.steps; ++t) {
      for (std::size_t i = 0; i < agents_.size(); ++i) {
        Agent& a = agents_[i];
        if (a.flight && fly(i)) continue;
        if (t > 0) locate(a, t), keep_to_speed(a, t);
        keep_on_surface(a, t);
        cover(a);
      }
      settle(t);
      const double eps = std::sqrt(field_->source_sum()) / field_->target_sum();
      steering_->prepare(t, *field_, res_);
      watch_stalls(t);
      record(t, eps, on_step, on_snapshot, snapshot_every);
      if (o_.until_epsilon > 0 && eps <= o_.until_epsilon) break;
      if (transiting() && t % transit_every_ == 0) transits_->refresh(*field_);
      for (std::size_t i = 0; i < agents_.size(); ++i)
        if (!agents_[i].flight && !take_off(i, t)) steer_and_move(i);
      if (!remeasure(t)) break;
    }
    return finish();
  }

 private:
  void check(const std::vector<Eigen::Vector3d>& starts) const {
    if (n_ < o_.min_neighbors) fail(Exit::data, "", "the cloud has fewer points than --min-neighbors");
    if (pr_.p.size() != n_)
      fail(Exit::data, "", "the target has " + std::to_string(pr_.p.size()) + " values for " + std::to_string(n_) + " points");
    if (starts.empty()) fail(Exit::usage, "", "no start position (--start X,Y,Z or --starts FILE)");
  }

  // The first n_M modes, rows contiguous.
  void select_modes() {
    const RowMatrixXd& all = *pr_.phi;
    if (o_.modes > all.cols())
      fail(Exit::usage, "", "--modes " + std::to_string(o_.modes) + ": the file has only " + std::to_string(all.cols()) + " eigenpairs");
    const Eigen::Index k = o_.modes > 0 ? std::min<Eigen::Index>(o_.modes, all.cols()) : all.cols();
    if (k < all.cols()) truncated_ = std::make_unique<RowMatrixXd>(all.leftCols(k));
    phi_ = truncated_ ? truncated_.get() : &all;
    lambda_ = pr_.lambda.head(k);
  }

  // Agents at their starts, on the surface.
  void place(const std::vector<Eigen::Vector3d>& starts) {
    const double max_start = o_.max_start_distance > 0 ? o_.max_start_distance : 10 * radius_;
    agents_.reserve(starts.size());
    for (std::size_t i = 0; i < starts.size(); ++i) {
      Agent& a = agents_.emplace_back(stall_window_, radius_);
      a.state.x = starts[i];
      locate(a, 0);
      a.from = a.state.x;
      const double off = (starts[i] - a.state.projected).norm();
      if (off > max_start)
        fail(Exit::data, "", "start " + std::to_string(i) + " lies " + metres_text(off) + " from the surface (more than " +
                                 format_significant(max_start, 3) + " m): is it in the cloud's frame and in metres?");
      if (off > radius_)
        res_.warnings.push_back("start " + std::to_string(i) + " lies " + metres_text(off) + " from the surface: projected onto it");
    }
    states_.resize(agents_.size());
  }

  // fit: the agent's neighbours, the tangent fit there and its projection onto it.
  void locate(Agent& a, long t) {
    neighbours(*tree_, a.state.x, radius_, o_.min_neighbors, a.local, scratch_, d2_, published_);
    if (published_) locate_published(P_, a.local, o_.min_neighbors, a.state, a.fit);
    else ::tec::coverage::locate(P_, pr_.normals, a.local, radius_, a.state, t == 0, a.fit);
  }

  // speed: onto the surface's fit a step can come out a little longer than the move (the fit
  // turns under it): shortened and located again until no step is longer than v_max.
  void keep_to_speed(Agent& a, long t) {
    if (o_.step_rule == StepRule::published) return;  // the authors' loop has no such rule
    for (int pass = 0; pass < 3; ++pass) {
      const double len = (a.state.projected - a.from).norm();
      if (!(len > v_max_)) return;
      // Aimed a millionth inside the limit: the fit moves under the shortened step too.
      a.state.x = a.from + (a.state.x - a.from) * (v_max_ * (1 - 1e-6) / len);
      locate(a, t);
    }
  }

  // edge: at an open edge the agent is put back onto the captured surface (a few passes: at a
  // corner one correction can leave it beyond the other edge), held-in-place steps counted,
  // the edge remembered while it stays near, and its velocity kept tangent and off the gap.
  void keep_on_surface(Agent& a, long t) {
    AgentState& ag = a.state;
    res_.crease_steps += a.local.at_crease();
    ag.edge = 0;
    ag.inward.setZero();
    if (o_.edge != Edge::none) {
      const long contacts_before = res_.edge_contacts;
      double intended = 0;  // how far the last move took the agent before it was put back
      for (int pass = 0; pass < 5; ++pass) {
        const EdgeCheck e = check_edge(P_, a.local, radius_, ag, o_.edge == Edge::slide);
        if (e.at_edge) {  // where the agent ends up: the last pass's
          ag.edge = std::max(ag.edge, 1);
          ag.inward = e.inward, ag.gap_ray1 = e.ray1, ag.gap_ray2 = e.ray2, ag.gap = e.gap;
        }
        if (!e.outside || pass == 4) break;
        if (pass == 0) ++res_.edge_contacts, intended = (ag.x - a.from).norm();
        put_back(ag, e.back);
        locate(a, t);
      }
      // Held in place: put back, the step took the agent less than half as far as it went.
      if (t > 0 && res_.edge_contacts > contacts_before && intended > 0 && (ag.projected - a.from).norm() < 0.5 * intended)
        ag.edge = 2, ++res_.edge_stops;
      remember_edge(a);
    }
    if (!published_) ag.v -= ag.v.dot(ag.normal) * ag.normal;  // stays tangent (the authors' loop does not)
    // Sliding: no velocity into the gap either (at a corner, put back, it would carry the
    // agent across the other edge next step).
    if (o_.edge == Edge::slide && ag.edge > 0) ag.v = along_edge(ag.v, ag, false);
  }

  // The slide rule remembers an edge while the agent stays within a quarter r_a of where it
  // met it: just inside, the hull test no longer sees it, and a pull into a corner would carry
  // the agent out and back every other step.
  void remember_edge(Agent& a) const {
    AgentState& ag = a.state;
    EdgeMemory& m = a.memory;
    a.edge_remembered = false;
    if (ag.edge > 0) {
      m = {true, ag.projected, ag.inward, ag.gap_ray1, ag.gap_ray2, ag.gap};
    } else if (o_.edge == Edge::slide && m.valid && (ag.projected - m.anchor).norm() < 0.25 * radius_) {
      ag.edge = 1;
      a.edge_remembered = true;
      ag.inward = m.inward, ag.gap_ray1 = m.ray1, ag.gap_ray2 = m.ray2, ag.gap = m.gap;
    } else {
      m.valid = false;
    }
  }

  // footprint and field: the agent's footprint weights, added to the coverage (and taken off
  // the dirt in the closed loop).
  void cover(Agent& a) {
    footprint(P_, a.fit, a.state, o_, radius_, a.local);
    steering_->visited(a.local);
    a.touched = false;
    for (std::uint32_t i : a.local.idx) a.touched = a.touched || field_->source(i) > 0;
    for (std::size_t j = 0; j < a.local.idx.size(); ++j) {
      field_->add(a.local.idx[j], a.local.weight[j]);
      if (o_.dirt_removal > 0) dirt_[a.local.idx[j]] *= 1 - o_.dirt_removal * a.local.weight[j];
    }
  }

  // The step's coverage in the field; every refresh_every steps the incremental projection is
  // recomputed in full, and how far it had drifted recorded.
  void settle(long t) {
    field_->settle();
    if (!field_->incremental() || (t + 1) % refresh_every_ != 0) return;
    const Eigen::VectorXd before = field_->source_coefficients();
    const Eigen::VectorXd full = phi_->transpose() * pr_.M.cwiseProduct(field_->source_vector());
    const double scale = std::max(full.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
    res_.max_incremental_drift = std::max(res_.max_incremental_drift, (before - full).cwiseAbs().maxCoeff() / scale);
    field_->refresh();
    ++res_.refreshes;
  }

  void watch_stalls(long t) {
    for (Agent& a : agents_) {
      if (a.watch.observe(t, a.state.projected, a.touched)) {
        ++res_.stalls;
        ++a.stalls;
        if (a.first_stall < 0) a.first_stall = t;
        if (res_.stall_steps.size() < 100) res_.stall_steps.push_back(t);
      }
      a.state.escaping = steering_->can_escape() && a.watch.escaping(t);
    }
  }

  // record: the step for whoever streams it, and a snapshot of c and u every so often.
  void record(long t, double eps, const std::function<void(const StepRecord&)>& on_step,
              const std::function<void(long, const Eigen::VectorXd&, const Eigen::VectorXd&)>& on_snapshot, long every) {
    // Velocities in m/s (the published update's are already).
    const double per_second = o_.step_rule == StepRule::published ? 1.0 : 1.0 / o_.dt;
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      states_[i] = agents_[i].state;
      states_[i].v *= per_second;
    }
    if (on_step) on_step(StepRecord{t, eps, &states_});
    if (on_snapshot && every > 0 && t % every == 0) on_snapshot(t, field_->coverage_vector(), potential());
    res_.steps = t + 1;
    res_.epsilon = eps;
  }

  // steer and move: the controller's direction (along the edge when sliding), then the
  // agent's dynamics within its limits.
  void steer_and_move(std::size_t i) {
    Agent& a = agents_[i];
    AgentState& ag = a.state;
    const Steer st = steering_->steer(i, ag, a.local, ag.escaping);
    ag.level = st.level;
    ag.goal = st.goal;
    a.goal_point = st.goal_point, a.goal_distance = st.goal_distance;
    Eigen::Vector3d pull = o_.edge == Edge::slide && ag.edge > 0 ? along_edge(st.direction, ag) : st.direction;
    // A remembered edge that leaves no pull at all held an agent that no longer moves for ever
    // (it stays near the anchor, so the memory stays): forgotten, the hull test decides again.
    if (a.edge_remembered && !(pull.squaredNorm() > 0) && st.direction.squaredNorm() > 0) pull = st.direction, a.memory.valid = false;
    a.from = ag.projected;
    move(ag, pull, st.u_nearest, o_, v_max_, a_max_);
  }

  bool transiting() const { return o_.transit == Transit::on && transits_->parts() > 1; }

  // transit: every few steps an agent whose part holds little of what another still holds
  // takes off for it; one on a journey whose goal is much quicker to reach through the air
  // takes a shortcut.
  bool take_off(std::size_t i, long t) {
    Agent& a = agents_[i];
    if (o_.transit != Transit::on || t % transit_every_ != 0 || a.local.idx.empty()) return false;
    if (transiting()) a.flight = transits_->leave(a.state, a.local.idx[0], *field_);
    if (!a.flight && a.goal_point >= 0) {
      a.flight = transits_->shortcut(a.state, std::uint32_t(a.goal_point), a.goal_distance);
      if (a.flight) ++res_.shortcuts;
    }
    if (!a.flight) return false;
    a.goal_point = -1;
    res_.transit_min_clearance = std::min(res_.transit_min_clearance, a.flight->min_clearance);
    a.state.v.setZero();
    return true;
  }

  // One step of a flight: true while in the air; on landing the agent is on the surface again
  // and the step goes on as any other (fit, edge, footprint).
  bool fly(std::size_t i) {
    Agent& a = agents_[i];
    AgentState& ag = a.state;
    const bool landed = a.flight->advance(transits_->speed(), ag.x, ag.normal);
    if (!landed) {
      ++res_.transit_steps;
      ag.projected = ag.x, ag.v.setZero(), ag.edge = 0, ag.transit = true, ag.level = -1, ag.goal = -1;
      a.touched = false;
      return true;
    }
    ++(a.flight->lifted ? res_.transits : res_.glides);
    res_.transit_length += a.flight->length;
    a.flight.reset();
    a.from = ag.x;
    a.memory.valid = false;
    ag.transit = false;
    steering_->landed(i);
    return false;
  }

  // The closed loop's pause: what dirt is left becomes the target, coverage starts over.
  // False when no dirt is left (the run ends).
  bool remeasure(long t) {
    if (!(o_.pause > 0 && (t + 1) % o_.pause == 0 && t + 1 < o_.steps)) return true;
    const double left = dirt_.sum();
    if (!(left > 0)) return false;
    field_->reset(dirt_ / left);
    steering_->remeasured(*field_);
    transits_->remeasured(*field_);
    ++res_.remeasures;
    return true;
  }

  Eigen::VectorXd potential() const {
    Eigen::VectorXd u(n_);
    for (Eigen::Index i = 0; i < n_; ++i) u[i] = steering_->potential(std::uint32_t(i));
    return u;
  }

  Result finish() {
    steering_->finish(res_);
    for (std::size_t i = 0; i < agents_.size(); ++i) {
      const Agent& a = agents_[i];
      if (a.stalls == 0) continue;
      res_.warnings.push_back("agent " + std::to_string(i) + " stalled " + std::to_string(a.stalls) +
                              (a.stalls == 1 ? " time" : " times") + " (moved less than r_a in " + std::to_string(stall_window_) +
                              " steps without touching source left; first at step " + std::to_string(a.first_stall) + ")" +
                              (steering_->can_escape() ? ": escaped along the coarsest diffusion scale"
                                                       : ": this controller has no escape (--controller multiscale has)"));
    }
    res_.part = transits_->part().of;
    res_.piece = transits_->piece().of;
    res_.part_reachable = transits_->reachable();
    res_.unreachable_mass = transits_->unreachable_mass(pr_.p);
    res_.c = field_->coverage_vector();
    res_.s = field_->source_vector();
    res_.u = potential();
    res_.remaining = o_.dirt_removal > 0 ? dirt_ : (field_->target() - res_.c).cwiseMax(0.0);
    return std::move(res_);
  }

  const Problem& pr_;
  const Points& P_;
  const Options& o_;
  const Eigen::Index n_;
  double radius_ = 0, v_max_ = 0, a_max_ = 0;
  long refresh_every_ = 0, stall_window_ = 0;
  bool published_ = false;
  std::unique_ptr<RowMatrixXd> truncated_;
  const RowMatrixXd* phi_ = nullptr;
  Eigen::VectorXd lambda_, dirt_;
  std::unique_ptr<CoverageField> field_;
  std::unique_ptr<KdTree> tree_;
  std::unique_ptr<SteerContext> ctx_;
  std::unique_ptr<Steering> steering_;
  std::unique_ptr<Transits> transits_;
  long transit_every_ = 1;
  std::vector<Agent> agents_;
  std::vector<AgentState> states_;  // the agents' states as a step record shows them
  std::vector<std::pair<std::uint32_t, double>> scratch_;
  std::vector<double> d2_;
  Result res_;
};

}  // namespace

Touch touch_at(const Points& P, const KdTree& tree, const Eigen::Vector3d& x, const Options& o, double radius) {
  std::vector<std::pair<std::uint32_t, double>> scratch;
  std::vector<double> d2;
  Local nb;
  neighbours(tree, x, radius, o.min_neighbors, nb, scratch, d2);
  AgentState a;
  a.x = x;
  TangentFit fit;
  locate(P, nullptr, nb, radius, a, true, fit);
  footprint(P, fit, a, o, radius, nb);
  return {nb.idx, nb.weight, a.projected};
}

double alpha_at(const std::vector<AlphaStep>& schedule, long t) {
  double a = schedule.empty() ? 10 : schedule.front().alpha;
  for (const AlphaStep& s : schedule)
    if (t >= s.from_step) a = s.alpha;
  return a;
}

std::vector<AlphaStep> parse_alpha(const std::string& spec) {
  std::vector<AlphaStep> out;
  if (spec == "auto") return out;
  std::string item;
  const auto bad = [&] { fail(Exit::usage, "", "--alpha '" + spec + "': want ALPHA or STEP:ALPHA,STEP:ALPHA,... (alpha > 0)"); };
  const auto flush = [&] {
    if (item.empty()) bad();
    const auto colon = item.find(':');
    AlphaStep s;
    char* end = nullptr;
    if (colon == std::string::npos) {
      s.alpha = std::strtod(item.c_str(), &end);
      if (*end) bad();
    } else {
      const std::string step = item.substr(0, colon);  // named: `end` points into it
      s.from_step = std::strtol(step.c_str(), &end, 10);
      if (*end || colon == 0) bad();
      const std::string v = item.substr(colon + 1);
      s.alpha = std::strtod(v.c_str(), &end);
      if (*end || v.empty()) bad();
    }
    if (!(s.alpha > 0) || s.from_step < 0 || (!out.empty() && s.from_step <= out.back().from_step)) bad();
    out.push_back(s);
    item.clear();
  };
  for (char ch : spec) {
    if (ch == ',') flush();
    else item += ch;
  }
  flush();
  out.front().from_step = 0;  // the first α holds from the start
  return out;
}

Result run_coverage(const Problem& pr, const std::vector<Eigen::Vector3d>& starts, const Options& o,
                    const std::function<void(const StepRecord&)>& on_step,
                    const std::function<void(long, const Eigen::VectorXd&, const Eigen::VectorXd&)>& on_snapshot,
                    long snapshot_every) {
  const auto setup_start = std::chrono::steady_clock::now();
  Loop loop(pr, starts, o);
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
  Result r = loop.run(on_step, on_snapshot, snapshot_every);
  r.setup_s = setup_s;
  return r;
}

long stall_window_of(const Options& o, double radius, double v_max) {
  if (o.stall_window >= 0) return o.stall_window;
  return std::max(50L, long(std::ceil(10 * radius / v_max)));
}

}  // namespace tec::coverage
