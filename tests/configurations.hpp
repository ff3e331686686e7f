// Geometry the P3P tests compute for themselves, independently of the code under test:
// residuals, orthocentres, the P3P case at a solution, and configurations built on purpose.
#ifndef PNPKIT_TESTS_CONFIGURATIONS_HPP
#define PNPKIT_TESTS_CONFIGURATIONS_HPP

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit::testing {

// The angle between two vectors (radians), accurate near 0 and pi.
inline double angle_of(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// Largest angle between m_i and R M_i + t, recomputed from the input.
template <class Points, class Rays>
double max_ray_angle(const Points& M, const Rays& m, const Mat3& R, const Vec3& t) {
  double worst = 0;
  for (size_t i = 0; i < 3; ++i) {
    const double a = angle_of(m[i], R * M[i] + t);
    if (std::isnan(a)) return a;
    worst = std::max(worst, a);
  }
  return worst;
}

// |a - b| / max(|b|, tiny): relative difference of two vectors or numbers.
template <class A, class B>
double rel_diff(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}
inline double rel_diff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

inline Vec3 to_vec(const std::vector<double>& v) { return Vec3(v.at(0), v.at(1), v.at(2)); }
inline Vec3 to_vec(const std::array<double, 3>& v) { return Vec3(v[0], v[1], v[2]); }

// The circumcentre of a triangle in space.
inline Vec3 circumcentre(const std::array<Vec3, 3>& M) {
  const Vec3 a = M[0] - M[2], b = M[1] - M[2];
  const Vec3 axb = a.cross(b);
  return M[2] + (a.squaredNorm() * b - b.squaredNorm() * a).cross(axb) / (2 * axb.squaredNorm());
}

// The orthocentre by the Euler line: H = M1 + M2 + M3 - 2 circumcentre.
inline Vec3 orthocentre_of(const std::array<Vec3, 3>& M) { return M[0] + M[1] + M[2] - 2 * circumcentre(M); }

// The foot of p on the line through a and b.
inline Vec3 foot_of(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = (b - a).normalized();
  return a + d * d.dot(p - a);
}

inline Vec3 unit_normal(const std::array<Vec3, 3>& M) { return (M[1] - M[0]).cross(M[2] - M[0]).normalized(); }

// Cosine of the interior angle at vertex i.
inline double vertex_cosine(const std::array<Vec3, 3>& M, int i) {
  const Vec3 a = M[(i + 1) % 3] - M[i], b = M[(i + 2) % 3] - M[i];
  return a.dot(b) / (a.norm() * b.norm());
}

// Twice the area over the longest side squared (0 for collinear points).
inline double flatness(const std::array<Vec3, 3>& M) {
  const double l2 = std::max({(M[1] - M[0]).squaredNorm(), (M[2] - M[0]).squaredNorm(), (M[2] - M[1]).squaredNorm()});
  return (M[1] - M[0]).cross(M[2] - M[0]).norm() / l2;
}

// Theorem 3, Case 1, from math-notes: with O = G + h n over the orthocentre G, all four
// solutions are positive iff h^2 > max_i (r_i^2 - |G - C_i|^2). Returns that max (may be < 0).
inline double theorem3_hmin2(const std::array<Vec3, 3>& M) {
  const Vec3 G = orthocentre_of(M);
  double worst = -INFINITY;
  for (int i = 0; i < 3; ++i) {
    const Vec3 C = foot_of(M[i], M[(i + 1) % 3], M[(i + 2) % 3]);
    worst = std::max(worst, (M[i] - C).squaredNorm() - (G - C).squaredNorm());
  }
  return worst;
}

// The distances of the swing solution for vertex i seen from O: X_j = |M_j - O| for j != i,
// and X_i = s' |M_i - O| with s' = (|O - C|^2 - r^2) / |M_i - O|^2 (math-notes, Theorem 3).
inline Vec3 swing_distances(const std::array<Vec3, 3>& M, const Vec3& O, int i) {
  Vec3 X((M[0] - O).norm(), (M[1] - O).norm(), (M[2] - O).norm());
  const Vec3 C = foot_of(M[i], M[(i + 1) % 3], M[(i + 2) % 3]);
  const double r2 = (M[i] - C).squaredNorm();
  const double s = ((O - C).squaredNorm() - r2) / (M[i] - O).squaredNorm();
  X[i] *= s;
  return X;
}

// Cosine of the angle between ray O M3 and M1 M2 at a distance solution X along unit rays b:
// the camera-frame points are X_i b_i. Near 0 means case (ii) (or (iii)/(iv)).
template <class Rays>
double cos_ray3_side12(const Rays& b, const Vec3& X) {
  const Vec3 b1 = b[0].normalized(), b2 = b[1].normalized(), b3 = b[2].normalized();
  const Vec3 side = X[1] * b2 - X[0] * b1;
  return b3.dot(side) / side.norm();
}

// The largest relative violation of (2.1) by X, for unit rays b and the points M.
template <class Points, class Rays>
double distance_equation_residual(const Points& M, const Rays& b, const Vec3& X) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      const double c = b[i].normalized().dot(b[j].normalized());
      const double d2 = (M[i] - M[j]).squaredNorm();
      worst = std::max(worst, std::abs(X[i] * X[i] + X[j] * X[j] - 2 * X[i] * X[j] * c - d2) / d2);
    }
  return worst;
}

// A problem in bearings: object points M_i seen from a camera (R, t) as R M_i + t, each bearing
// optionally scaled.
inline Problem bearing_problem(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& bearings) {
  Problem p;
  p.image_kind = ImageKind::bearings;
  for (int i = 0; i < 3; ++i) {
    p.object_points.push_back(M[i]);
    p.bearings.push_back(bearings[i]);
  }
  return p;
}

// The bearings R (M_i - O) of a camera at O with orientation R.
inline std::array<Vec3, 3> bearings_from(const std::array<Vec3, 3>& M, const Mat3& R, const Vec3& O) {
  return {R * (M[0] - O), R * (M[1] - O), R * (M[2] - O)};
}

// A random triangle in [-2, 2]^3, not too flat, with every angle away from 90 degrees.
// acute: all angles acute (cos > 0.02), else exactly one obtuse angle (cos < -0.02).
inline std::array<Vec3, 3> random_triangle(Rng& rng, bool acute) {
  for (;;) {
    std::array<Vec3, 3> M;
    for (auto& p : M) p = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if (flatness(M) < 0.1) continue;
    double lo = 1;
    for (int i = 0; i < 3; ++i) lo = std::min(lo, vertex_cosine(M, i));
    if (acute ? lo > 0.02 : lo < -0.02) return M;
  }
}

// Two orthonormal vectors spanning a random plane.
inline std::pair<Vec3, Vec3> random_orthonormal_pair(Rng& rng) {
  const Vec3 u = rng.unit_vector();
  Vec3 v;
  do { v = rng.unit_vector(); } while (std::abs(u.dot(v)) > 0.9);
  v = (v - u.dot(v) * u).normalized();
  return {u, v};
}

// Index of the solution in list whose distances match X to rel (relative, max-norm); -1 if none,
// -2 if more than one.
template <class List>
int match_distances(const List& list, const Vec3& X, double rel) {
  int found = -1;
  for (size_t k = 0; k < list.size(); ++k) {
    const Vec3 Y = to_vec(list[k].distances);
    if ((Y - X).cwiseAbs().maxCoeff() <= rel * X.cwiseAbs().maxCoeff()) found = found == -1 ? static_cast<int>(k) : -2;
  }
  return found;
}

inline std::string describe(const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
  return os.str();
}

template <class List>
std::string describe_distances(const List& list) {
  std::ostringstream os;
  os << list.size() << " solution(s):";
  for (const auto& s : list) os << " " << describe(to_vec(s.distances)) << "[case " << case_name(s.p3p_case) << "]";
  return os.str();
}

// A camera at O with a random orientation, and bearings scaled by random positive factors.
struct P3PScene {
  std::array<Vec3, 3> M;
  Vec3 O;
  Mat3 R;
  std::array<Vec3, 3> bearings;
  Vec3 X;  // true distances |M_i - O|
};

inline P3PScene make_scene(Rng& rng, const std::array<Vec3, 3>& M, const Vec3& O) {
  P3PScene s{M, O, rng.rotation(), {}, {}};
  s.bearings = bearings_from(M, s.R, O);
  for (int i = 0; i < 3; ++i) {
    s.X[i] = (M[i] - O).norm();
    s.bearings[i] *= rng.uniform(0.2, 5);
  }
  return s;
}

inline std::string describe_scene(const P3PScene& s) {
  std::ostringstream os;
  os << "M = " << describe(s.M[0]) << ", " << describe(s.M[1]) << ", " << describe(s.M[2]) << "; O = " << describe(s.O)
     << "; true X = " << describe(s.X);
  return os.str();
}

}  // namespace pnpkit::testing

#endif
