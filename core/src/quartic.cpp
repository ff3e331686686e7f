#include "quartic.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace pnpkit::poly {

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
// A complex pair counts as a perturbed double real root when its imaginary part is within this
// factor of sqrt(eps) of the root's magnitude: the perturbation of a double root under relative
// coefficient errors eps is O(sqrt(eps)) (Wilkinson).
const double kNearRealImag = 1e3 * std::sqrt(kEps);

// Parlett-Reinsch balancing: a diagonal similarity, by powers of 2 (so exact), that makes each
// row and column of the same size. EigenSolver does not balance, and an unbalanced companion
// matrix loses its small roots: those of a distant triangle (1e-5, next to a nearly nilpotent
// matrix whose eigenvalues move by O(eps^(1/4))) or those beside a huge root (a vanishing
// leading coefficient).
template <class M>
void balance(M& m) {
  const int n = static_cast<int>(m.rows());
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      double row = 0, col = 0;
      for (int j = 0; j < n; ++j)
        if (j != i) {
          row += std::abs(m(i, j));
          col += std::abs(m(j, i));
        }
      if (row == 0 || col == 0) continue;
      // The scale f = 2^k that brings col f and row / f closest (compared through c = col f^2).
      double f = 1, c = col;
      const double sum = col + row;
      while (c < row / 2) { f *= 2; c *= 4; }
      while (c > row * 2) { f /= 2; c /= 4; }
      if ((c + row) / f < 0.95 * sum) {
        changed = true;
        m.row(i) /= f;
        m.col(i) *= f;
      }
    }
  }
}

double derivative(const Quartic& c, double y) {
  return ((4 * c[4] * y + 3 * c[3]) * y + 2 * c[2]) * y + c[1];
}

// Newton's method on the polynomial c itself from y; a step is kept only when it lowers |c(y)|.
// Each accepted step's c(next) is the next step's c(y): one evaluation per step, not two.
void polish_root(const Quartic& c, double& y, int iterations) {
  double f = evaluate(c, y);
  for (int it = 0; it < iterations; ++it) {
    const double df = derivative(c, y);
    if (df == 0) break;
    const double next = y - f / df;
    const double f_next = evaluate(c, next);
    if (!std::isfinite(next) || std::abs(f_next) >= std::abs(f)) break;
    y = next;
    f = f_next;
  }
}
}  // namespace

double evaluate(const Quartic& c, double y) { return (((c[4] * y + c[3]) * y + c[2]) * y + c[1]) * y + c[0]; }

int quadratic_roots(double a, double b, double c, std::array<double, 2>& roots) {
  const double scale = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (scale == 0) return 0;
  if (std::abs(a) <= kEps * scale) {
    if (b == 0) return 0;
    roots[0] = -c / b;
    return 1;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) {
    // Near-real pair: |imag| = sqrt(-disc) / 2|a| relative to |real| = |b| / 2|a|.
    if (std::sqrt(-disc) <= kNearRealImag * std::max(std::abs(b), std::abs(a))) {
      roots[0] = -b / (2 * a);
      return 1;
    }
    return 0;
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  roots[0] = q / a;
  if (q == 0) return 1;  // b = c = 0: the double root 0
  roots[1] = c / q;
  return 2;
}

namespace {

// The real parts of the eigenvalues of the balanced companion matrix of c (degree <= 4), one
// per conjugate pair, each polished by Newton on c itself.
template <class Companion>
int companion_roots(const Quartic& c, int degree, std::array<double, 4>& roots) {
  Companion m = Companion::Zero(degree, degree);
  for (int i = 1; i < degree; ++i) m(i, i - 1) = 1.0;
  for (int i = 0; i < degree; ++i) m(i, degree - 1) = -c[i] / c[degree];
  balance(m);
  Eigen::EigenSolver<Companion> solver(m, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return 0;

  int count = 0;
  const auto& ev = solver.eigenvalues();
  for (int i = 0; i < degree; ++i) {
    // EigenSolver returns complex eigenvalues of a real matrix as conjugate pairs: keep one.
    if (ev[i].imag() < 0) continue;
    double y = ev[i].real();
    polish_root(c, y, 3);
    roots[count++] = y;
  }
  return count;
}

}  // namespace

int root_candidates(const Quartic& c, std::array<double, 4>& roots) {
  double scale = 0;
  for (double v : c) scale = std::max(scale, std::abs(v));
  if (scale == 0 || !std::isfinite(scale)) return 0;
  int degree = 4;
  while (degree > 0 && std::abs(c[degree]) <= kEps * scale) --degree;
  if (degree == 0) return 0;

  // The common case, a true quartic, gets a fixed 4x4 matrix, whose eigenvalue code Eigen unrolls;
  // a vanishing leading coefficient gets fixed-capacity storage of the lower degree.
  if (degree == 4) return companion_roots<Eigen::Matrix4d>(c, degree, roots);
  return companion_roots<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>>(c, degree, roots);
}

namespace {

// The cube root by Halley's iteration from the exponent divided by 3: that start is at most 3.2% off,
// and each step y <- y (y^3 + 2a) / (2 y^3 + a) triples the digits (2e-5, then 6e-15, measured over
// 10^7 magnitudes). Two dependent divisions where libm's cbrt or Newton's method take several, and
// only IEEE basic operations, so native and wasm agree. Zero, non-finite and extreme magnitudes go
// to std::cbrt.
double cube_root(double x) {
  const double a = std::abs(x);
  if (!(a > 1e-300 && a < 1e300)) return std::cbrt(x);
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  bits = bits / 3 + 0x2A9F7893782DA1CEULL;
  double y;
  std::memcpy(&y, &bits, sizeof y);
  for (int i = 0; i < 2; ++i) {
    const double y3 = y * y * y;
    y *= (y3 + 2 * a) / (2 * y3 + a);
  }
  return std::copysign(y, x);
}

// The largest real root of m^3 + a m^2 + b m + c, by Cardano's formula (one real root) or the
// trigonometric form (three). Not polished: the fast P3P's Newton steps on (2.1) took as few steps
// without it (1.004 per root, measured over 10^5 problems) and it was a division on the critical path.
double largest_cubic_root(double a, double b, double c) {
  // Products with 1/3 and 1/27, not divisions: the compiler may not turn one into the other, and
  // these sit on the fast P3P's critical path.
  constexpr double kThird = 1.0 / 3, kTwentySeventh = 1.0 / 27;
  const double P = b - a * a * kThird, Q = (2 * a * a * kTwentySeventh - b * kThird) * a + c;
  const double disc = Q * Q / 4 + P * P * P * kTwentySeventh;
  double t;
  if (disc >= 0) {
    // u^3 = -Q/2 - sign(Q) sqrt(disc) has no cancellation; t = u - P / (3u).
    const double u = cube_root(-Q / 2 - std::copysign(std::sqrt(disc), Q));
    t = u == 0 ? 0 : u - P / (3 * u);
  } else {
    const double r = std::sqrt(-P * kThird);
    t = 2 * r * std::cos(std::acos(std::clamp(-Q / (2 * r * r * r), -1.0, 1.0)) * kThird);
  }
  double m = t - a * kThird;
  return m;
}

}  // namespace

// Where the closed form hands over to the companion matrix: a quadratic factor's discriminant this
// small against its terms, or two real roots this close (relative). Tuned on the stress families
// near case (ii) and the danger cylinder, which lost no truth with these; they send about 0.3% of
// random problems (Lambda Twist's distribution) to the exact route, 0.17% before.
constexpr double kClosePair = 1e-7, kCloseRoots = 1e-4;

int ferrari_real_roots(const Quartic& c, std::array<double, 4>& roots) {
  const double scale = std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2]), std::abs(c[3]), std::abs(c[4])});
  if (!(std::abs(c[4]) > 1e-10 * scale) || !std::isfinite(scale)) return -1;
  // Monic, then depressed by y = x - s: x^4 + p x^2 + q x + r.
  const double inverse_leading = 1 / c[4];  // one division on the critical path, not four
  const double a = c[3] * inverse_leading, b = c[2] * inverse_leading, cc = c[1] * inverse_leading,
               d = c[0] * inverse_leading;
  const double s = a / 4, s2 = s * s;
  const double p = b - 6 * s2, q = cc - 2 * b * s + 8 * s2 * s, r = d - cc * s + b * s2 - 3 * s2 * s2;
  // How many real roots there are, from the discriminant's sign: 4 when it is positive with p < 0
  // and 4 r < p^2, 2 when it is negative, else 0. Ferrari's count must agree: near two close roots
  // an error in the resolvent root turns a real pair complex (solutions near case (ii) and the
  // danger cylinder, with well-conditioned distances, were lost that way). Where the two disagree,
  // whichever is wrong, the companion matrix decides.
  const double p2 = p * p, q2 = q * q;
  const double discriminant = 256 * r * r * r - 128 * p2 * r * r + 144 * p * q2 * r - 27 * q2 * q2 +
                              16 * p2 * p2 * r - 4 * p2 * p * q2;
  const int expected = discriminant < 0 ? 2 : (p < 0 && 4 * r < p2) ? 4 : 0;
  // (x^2 + p/2 + m)^2 - (sqrt(2m) x - q / (2 sqrt(2m)))^2 is the quartic when m solves the resolvent
  // m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0, whose largest root is positive when q != 0.
  const double m = largest_cubic_root(p, p * p / 4 - r, -q * q / 8);
  if (!(m > 1e-8 * (std::abs(p) + std::sqrt(std::abs(r)))) || !std::isfinite(m)) return -1;
  // h = q / (2w) as q w / (4m): its division runs beside the square root, not after it.
  const double w = std::sqrt(2 * m), h = q * w * (1 / (4 * m));
  int count = 0;
  for (const double sign : {1.0, -1.0}) {
    // x^2 + sign w x + (p/2 + m - sign h) = 0
    const double B = sign * w, C = p / 2 + m - sign * h;
    const double disc = B * B - 4 * C;
    // A pair of roots too close to call real or complex.
    if (std::abs(disc) <= kClosePair * (B * B + 4 * std::abs(C))) return -1;
    if (disc < 0) continue;
    const double k = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    roots[count++] = k - s;
    roots[count++] = C / k - s;
  }
  if (count != expected) return -1;
  for (int i = 0; i < count; ++i)
    for (int j = i + 1; j < count; ++j)
      if (std::abs(roots[i] - roots[j]) <= kCloseRoots * (1 + std::abs(roots[i]))) return -1;
  // No Newton on c here: the caller's Newton on (2.1) takes as few steps from these roots as from
  // polished ones (measured), so polishing them would be paid twice.
  return count;
}

std::array<double, 3> deflate_double_root(const Quartic& c, double r) {
  // Synthetic division by (y - r), twice; the remainders are dropped.
  std::array<double, 4> q1{};
  q1[3] = c[4];
  for (int i = 3; i >= 1; --i) q1[i - 1] = c[i] + r * q1[i];
  std::array<double, 3> q2{};
  q2[2] = q1[3];
  for (int i = 2; i >= 1; --i) q2[i - 1] = q1[i] + r * q2[i];
  return q2;
}

}  // namespace pnpkit::poly
