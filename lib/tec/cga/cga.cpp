#include "tec/cga/cga.hpp"

#include <bitset>
#include <cmath>

#include "tec/core/error.hpp"

namespace tec::cga {
namespace {

constexpr int kMinus = 1 << 4;  // e₋, the basis vector that squares to −1
constexpr int kPlus = 1 << 3;

// Sign of the product of basis blades a and b: reordering into canonical order, times the
// metric of the shared vectors.
struct Table {
  std::array<std::array<double, 32>, 32> sign{};
  Table() {
    for (int a = 0; a < 32; ++a)
      for (int b = 0; b < 32; ++b) {
        int swaps = 0;
        for (int x = a >> 1; x; x >>= 1) swaps += int(std::bitset<5>(unsigned(x & b)).count());
        double s = (swaps & 1) ? -1 : 1;
        if (a & b & kMinus) s = -s;
        sign[std::size_t(a)][std::size_t(b)] = s;
      }
  }
};
const Table& table() {
  static const Table t;
  return t;
}

}  // namespace

int grade_of(int bits) { return int(std::bitset<5>(unsigned(bits)).count()); }

Multivector Multivector::scalar(double s) { return basis(0, s); }
Multivector Multivector::basis(int bits, double coefficient) {
  Multivector m;
  m[bits] = coefficient;
  return m;
}
Multivector Multivector::vector(const Eigen::Vector3d& x) {
  Multivector m;
  m[1] = x[0], m[2] = x[1], m[4] = x[2];
  return m;
}
Multivector Multivector::e0() { return (basis(kMinus) - basis(kPlus)) * 0.5; }
Multivector Multivector::einf() { return basis(kMinus) + basis(kPlus); }
Multivector Multivector::pseudoscalar() { return basis(31); }

Multivector Multivector::operator+(const Multivector& o) const {
  Multivector r;
  for (int i = 0; i < 32; ++i) r.c_[std::size_t(i)] = c_[std::size_t(i)] + o.c_[std::size_t(i)];
  return r;
}
Multivector Multivector::operator-(const Multivector& o) const { return *this + (-o); }
Multivector Multivector::operator-() const { return *this * -1.0; }
Multivector Multivector::operator*(double s) const {
  Multivector r;
  for (int i = 0; i < 32; ++i) r.c_[std::size_t(i)] = c_[std::size_t(i)] * s;
  return r;
}

namespace {

// Sum over the pairs of non-zero blades (a, b) that `keep` accepts of sign(a, b) x_a y_b on blade
// a ^ b: the geometric product keeps every pair, the outer product disjoint blades (where
// a ^ b = a | b), the left contraction a ⊆ b. Motors have 8 of the 32 blades, points 5.
template <class Keep>
Multivector blade_product(const Multivector& x, const Multivector& y, Keep keep) {
  const Table& t = table();
  int ia[32], ib[32], na = 0, nb = 0;
  for (int i = 0; i < 32; ++i) {
    if (x[i] != 0) ia[na++] = i;
    if (y[i] != 0) ib[nb++] = i;
  }
  Multivector r;
  for (int u = 0; u < na; ++u) {
    const int a = ia[u];
    const auto& row = t.sign[std::size_t(a)];
    for (int v = 0; v < nb; ++v) {
      const int b = ib[v];
      if (keep(a, b)) r[a ^ b] += row[std::size_t(b)] * x[a] * y[b];
    }
  }
  return r;
}

}  // namespace

Multivector Multivector::operator*(const Multivector& o) const {
  return blade_product(*this, o, [](int, int) { return true; });
}

Multivector Multivector::operator^(const Multivector& o) const {
  return blade_product(*this, o, [](int a, int b) { return (a & b) == 0; });
}

Multivector Multivector::operator|(const Multivector& o) const {
  // Left contraction: for orthogonal basis blades, the geometric product when a ⊆ b, else 0.
  return blade_product(*this, o, [](int a, int b) { return (a & b) == a; });
}

Multivector Multivector::reverse() const {
  Multivector r = *this;
  for (int i = 0; i < 32; ++i) {
    const int k = grade_of(i);
    if ((k * (k - 1) / 2) & 1) r.c_[std::size_t(i)] = -r.c_[std::size_t(i)];
  }
  return r;
}

Multivector Multivector::grade(int k) const {
  Multivector r;
  for (int i = 0; i < 32; ++i)
    if (grade_of(i) == k) r.c_[std::size_t(i)] = c_[std::size_t(i)];
  return r;
}

Multivector Multivector::dual() const {
  const Multivector I = pseudoscalar();
  const double I2 = (I * I).scalar_part();  // ±1
  return *this * (I.reverse() * (1.0 / (I * I.reverse()).scalar_part())) * (I2 * I2);
}

double Multivector::norm() const { return std::sqrt(std::abs((*this * reverse()).scalar_part())); }

double Multivector::max_abs() const {
  double m = 0;
  for (double x : c_) m = std::max(m, std::abs(x));
  return m;
}

Multivector point(const Eigen::Vector3d& x) {
  return Multivector::vector(x) + Multivector::einf() * (0.5 * x.squaredNorm()) + Multivector::e0();
}

Eigen::Vector3d euclidean(const Multivector& P) {
  const double w = -(P | Multivector::einf()).scalar_part();
  if (std::abs(w) < 1e-300) fail(Exit::internal, "", "not a finite conformal point");
  return Eigen::Vector3d(P[1], P[2], P[4]) / w;
}

Multivector line(const Eigen::Vector3d& through, const Eigen::Vector3d& direction) {
  const Multivector L = point(through) ^ point(through + direction.normalized()) ^ Multivector::einf();
  return L * (1.0 / L.norm());
}

void line_parts(const Multivector& L, Eigen::Vector3d& p, Eigen::Vector3d& d) {
  // L = e₀∧d∧e∞ + (x∧d)∧e∞ for a point x on it: linear in d and in the moment x × d
  // (a∧b = (a×b)·(e₂₃, e₃₁, e₁₂)). Solve for both on those six trivectors.
  static const Eigen::Matrix<double, 32, 6> basis = [] {
    Eigen::Matrix<double, 32, 6> B;
    const Multivector e0 = Multivector::e0(), ei = Multivector::einf();
    const Multivector e[3] = {Multivector::basis(1), Multivector::basis(2), Multivector::basis(4)};
    const Multivector col[6] = {e0 ^ e[0] ^ ei, e0 ^ e[1] ^ ei, e0 ^ e[2] ^ ei,
                                e[1] ^ e[2] ^ ei, e[2] ^ e[0] ^ ei, e[0] ^ e[1] ^ ei};
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 32; ++i) B(i, j) = col[j][i];
    return B;
  }();
  Eigen::Matrix<double, 32, 1> l;
  for (int i = 0; i < 32; ++i) l[i] = L[i];
  const Eigen::Matrix<double, 6, 1> x = basis.colPivHouseholderQr().solve(l);
  d = x.head<3>();
  const Eigen::Vector3d m = x.tail<3>();
  const double len2 = d.squaredNorm();
  if (len2 < 1e-300) fail(Exit::internal, "", "not a line");
  p = d.cross(m) / len2;
  d /= std::sqrt(len2);
}

Multivector plane(const Eigen::Vector3d& normal, double offset) {
  return Multivector::vector(normal.normalized()) + Multivector::einf() * offset;
}

Multivector sphere(const Eigen::Vector3d& center, double radius) {
  return point(center) - Multivector::einf() * (0.5 * radius * radius);
}

Multivector translator(const Eigen::Vector3d& t) {
  return Multivector::scalar(1) - (Multivector::vector(t) * Multivector::einf()) * 0.5;
}

Multivector rotor(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  // R = w − (x e₂₃ + y e₃₁ + z e₁₂): rotates by the quaternion's angle about its axis.
  Multivector r = Multivector::scalar(q.w());
  r[2 | 4] = -q.x();
  r[1 | 4] = q.y();  // e₃₁ = −e₁₃
  r[1 | 2] = -q.z();
  return r;
}

Multivector motor(const Eigen::Isometry3d& T) { return translator(T.translation()) * rotor(T.linear()); }

Eigen::Isometry3d transform(const Multivector& M) {
  Multivector R;  // the rotor: the components free of e₊ and e₋
  for (int i = 0; i < 32; ++i)
    if (!(i & (kPlus | kMinus))) R[i] = M[i];
  const double n = R.norm();
  R = R * (1.0 / n);
  const Multivector T = (M * (1.0 / n)) * R.reverse();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(R[0], -R[2 | 4], R[1 | 4], -R[1 | 2]);
  out.linear() = q.normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(T[1 | kPlus], T[2 | kPlus], T[4 | kPlus]) * -2.0;
  return out;
}

namespace {
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}
}  // namespace

Multivector exp(const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d w = xi.head<3>(), v = xi.tail<3>();
  const double th = w.norm();
  const Eigen::Matrix3d W = hat(w);
  Eigen::Matrix3d R, V;
  if (th < 1e-9) {
    R = Eigen::Matrix3d::Identity() + W + 0.5 * W * W;
    V = Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6;
  } else {
    R = Eigen::AngleAxisd(th, w / th).toRotationMatrix();
    V = Eigen::Matrix3d::Identity() + (1 - std::cos(th)) / (th * th) * W + (th - std::sin(th)) / (th * th * th) * W * W;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = V * v;
  return motor(T);
}

Eigen::Matrix<double, 6, 1> log(const Multivector& M) {
  const Eigen::Isometry3d T = transform(M);
  const Eigen::AngleAxisd aa(T.linear());
  const double th = aa.angle();
  const Eigen::Vector3d w = th * aa.axis();
  const Eigen::Matrix3d W = hat(w);
  Eigen::Matrix3d Vinv;
  if (th < 1e-9) {
    Vinv = Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12;
  } else {
    Vinv = Eigen::Matrix3d::Identity() - 0.5 * W +
           (1 - th * std::sin(th) / (2 * (1 - std::cos(th)))) / (th * th) * W * W;
  }
  Eigen::Matrix<double, 6, 1> xi;
  xi << w, Vinv * T.translation();
  return xi;
}

Multivector line_motor(const Multivector& L1, const Multivector& L2, const Eigen::Vector3d* pivot) {
  const Multivector Y = Multivector::scalar(1) + L2 * L1;
  const Multivector K = Y * Y.reverse();
  const double k0 = K.scalar_part();
  if (k0 < 1e-12) {
    // Anti-parallel: half a turn of L1 about an axis through the pivot (by default the point of
    // L1 nearest L2), perpendicular to L1 and to the offset w between the lines; the
    // translation by w that follows makes the whole a half turn about the axis through the
    // pivot + w/2, the limit of the general case. (A pivot far from the lines, such as the
    // point nearest the origin, would swing the line through metres.)
    Eigen::Vector3d p1, d1, p2, d2;
    line_parts(L1, p1, d1);
    line_parts(L2, p2, d2);
    const Eigen::Vector3d on1 = pivot ? p1 + d1 * (*pivot - p1).dot(d1) : p1 + d1 * (p2 - p1).dot(d1);
    Eigen::Vector3d w = p2 - on1;
    w -= d1 * w.dot(d1);
    const Eigen::Vector3d across = d1.cross(w);
    const Eigen::Vector3d axis = across.norm() > 1e-12 * (1 + w.norm()) ? across.normalized() : d1.unitOrthogonal();
    Eigen::Isometry3d half = Eigen::Isometry3d::Identity();
    half.linear() = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
    half.translation() = on1 - half.linear() * on1;
    const Multivector H = motor(half);
    return line_motor(H.sandwich(L1), L2) * H;
  }
  const Multivector k4 = K.grade(4);
  return Y * (Multivector::scalar(1) - k4 * (0.5 / k0)) * (1.0 / std::sqrt(k0));
}

}  // namespace tec::cga
