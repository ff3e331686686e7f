// Geometry the P3P tests compute for themselves, independently of the code under test:
// residuals, orthocentres, the P3P case at a solution, and configurations built on purpose.
#ifndef PNPKIT_TESTS_CONFIGURATIONS_HPP
#define PNPKIT_TESTS_CONFIGURATIONS_HPP

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit::testing {

// The angle between two vectors (radians), accurate near 0 and pi.
inline double angle_of(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// Largest angle between m_i and R M_i + t, recomputed from the input (any n).
template <class Points, class Rays>
double max_ray_angle(const Points& M, const Rays& m, const Mat3& R, const Vec3& t) {
  double worst = 0;
  for (size_t i = 0; i < std::size(M); ++i) {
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

// --- The numerical stress suite (tests/test_stress.cpp, bench/stress_report.cpp) ------------------
// Families of configurations, each at a chosen distance from a degeneracy, with their truth.

// A problem of any n with its truth: the camera X_cam = R M + t, and the bearings R M_i + t, each
// scaled by a random positive factor.
struct StressScene {
  std::vector<Vec3> M;
  Pose truth;
  std::vector<Vec3> bearings;
};

// The orientation of a camera at O whose optical axis (z) points at target, with a random roll.
inline Mat3 looking_at(Rng& rng, const Vec3& O, const Vec3& target) {
  const Vec3 z = (target - O).normalized();
  Vec3 x;
  do { x = rng.unit_vector(); } while (std::abs(x.dot(z)) > 0.9);
  x = (x - x.dot(z) * z).normalized();
  Mat3 R;  // rows: the camera axes in the object frame
  R.row(0) = x;
  R.row(1) = z.cross(x);
  R.row(2) = z;
  return R;
}

inline StressScene scene_at(Rng& rng, std::vector<Vec3> M, const Mat3& R, const Vec3& O) {
  StressScene s{std::move(M), {R, -R * O}, {}};
  for (const Vec3& p : s.M) s.bearings.push_back(rng.uniform(0.2, 5) * (R * (p - O)));
  return s;
}

inline Vec3 centroid(const std::vector<Vec3>& M) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : M) c += p;
  return c / static_cast<double>(M.size());
}

// The scene as pnpkit's input: bearings, which may point backwards.
inline Problem bearing_problem(const StressScene& s) {
  Problem p;
  p.image_kind = ImageKind::bearings;
  p.object_points = s.M;
  p.bearings = s.bearings;
  return p;
}

// Every point in front of the camera: the scene also has normalized image points (x/z, y/z).
inline bool in_front(const StressScene& s) {
  for (const Vec3& b : s.bearings)
    if (!(b.z() > 0)) return false;
  return true;
}

inline std::vector<Vec2> normalized_image_points(const StressScene& s) {
  std::vector<Vec2> u;
  for (const Vec3& b : s.bearings) u.emplace_back(b.x() / b.z(), b.y() / b.z());
  return u;
}

inline std::string describe_scene(const StressScene& s) {
  std::ostringstream os;
  for (size_t i = 0; i < s.M.size(); ++i) os << "M" << i + 1 << " = " << describe(s.M[i]) << ", m" << i + 1 << " = " << describe(s.bearings[i]) << "\n";
  os.precision(17);
  os << "true R =\n" << s.truth.R << "\ntrue t = " << describe(s.truth.t);
  return os.str();
}

// A unit vector orthogonal to the unit vector d, at random.
inline Vec3 random_orthogonal(Rng& rng, const Vec3& d) {
  Vec3 w;
  do { w = rng.unit_vector(); w -= w.dot(d) * d; } while (w.norm() < 0.1);
  return w.normalized();
}

enum class Stress {
  danger_cylinder,   // O at relative distance p from the cylinder through the circumcircle (p 0: on it)
  case_ii,           // tan of the angle between ray OM3 and the plane perpendicular to M1M2
  case_iii,          // angle between ray OM3 and the normal of OM1, OM2
  case_iv,           // on case (iii); angle between M1M2 and the plane perpendicular to OM1
  collinear,         // P3P: 2 area / longest side^2 of the triangle
  collinear_n,       // n = 5: distance of each point from a line, over the points' extent
  coplanar_fourth,   // P4P: height of M4 over the plane M1M2M3, over the longest side
  field_of_view,     // the largest angle between two rays (degrees), every point in front
  both_hemispheres,  // the same, the rays on both sides of the image plane
  scale,             // P3P: every coordinate (object and camera) multiplied by p
  scale_n,           // n = 6: the same
  distance,          // P3P: the camera's distance from the object, over the object's size
  distance_n,        // n = 6: the same
  right_angle,       // opencv#4854: the square ABCD, right angle at B, D lifted off the plane by p
};

struct StressFamily {
  Stress kind;
  const char* name;
  int n;
  const char* parameter;
  std::vector<double> parameters;  // from far to near the degeneracy, where there is one
  bool ill_conditioned_limit;      // the problem's conditioning degrades towards the last parameter
};

inline const std::vector<StressFamily>& stress_families() {
  const std::vector<double> near{1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 0};
  const std::vector<double> near_positive{1e-2, 1e-4, 1e-6, 1e-8, 1e-10};
  static const std::vector<StressFamily> families{
      {Stress::danger_cylinder, "danger cylinder", 3, "relative distance", near, true},
      {Stress::case_ii, "case (ii)", 3, "angle off", near, false},
      {Stress::case_iii, "case (iii)", 3, "angle off", near, false},
      {Stress::case_iv, "case (iv)", 3, "angle off", near, false},
      {Stress::collinear, "nearly collinear", 3, "collinearity", near_positive, true},
      {Stress::collinear_n, "nearly collinear n=5", 5, "collinearity", near_positive, true},
      {Stress::coplanar_fourth, "nearly coplanar M4", 4, "height", near, true},
      {Stress::field_of_view, "field of view", 3, "degrees", {60, 120, 150, 170, 179}, false},
      {Stress::both_hemispheres, "both hemispheres", 3, "degrees", {90, 120, 150, 170, 179}, false},
      {Stress::scale, "scale", 3, "scale", {1e-6, 1e-3, 1, 1e3, 1e6}, false},
      {Stress::scale_n, "scale n=6", 6, "scale", {1e-6, 1e-3, 1, 1e3, 1e6}, false},
      {Stress::distance, "distance", 3, "distance/size", {1, 1e2, 1e4, 1e6}, true},
      {Stress::distance_n, "distance n=6", 6, "distance/size", {1, 1e2, 1e4, 1e6}, true},
      {Stress::right_angle, "right angle (cv#4854)", 4, "height of D", {0.5, 1e-3, 1e-6, 0}, true},
  };
  return families;
}

namespace detail {

// Three rays, two of them at angle spread apart and the third between, at distances in [1, 10]
// from O; around the camera's z axis, or its x axis when behind: then the first is in front of
// the image plane and the second behind it.
inline std::vector<Vec3> spread_points(Rng& rng, double spread, bool behind, const Mat3& R, const Vec3& O) {
  const double half = spread / 2, azimuth = rng.uniform(0.25, 0.75) * M_PI;
  const auto ray = [&](double polar, double phi) {
    const Vec3 v(std::sin(polar) * std::cos(phi), std::sin(polar) * std::sin(phi), std::cos(polar));
    return behind ? Vec3(v.z(), v.x(), v.y()) : v;  // the axis on x: v.y() is then the z component
  };
  const std::array<Vec3, 3> b{ray(half, azimuth), ray(half, azimuth + M_PI), ray(rng.uniform(0, half), rng.uniform(0, 2 * M_PI))};
  std::vector<Vec3> M;
  for (const Vec3& v : b) M.push_back(O + R.transpose() * (rng.uniform(1, 10) * v));
  return M;
}

inline std::vector<Vec3> random_points(Rng& rng, int n) {
  std::vector<Vec3> M(n);
  for (Vec3& p : M) p = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  return M;
}

// The largest distance between two of the points.
inline double extent(const std::vector<Vec3>& M) {
  double e = 0;
  for (const Vec3& a : M)
    for (const Vec3& b : M) e = std::max(e, (a - b).norm());
  return e;
}

// A camera at distance in [lo, hi] times the points' extent from their centroid, in a random
// direction at least 17 degrees off the unit vector avoid (the points' line or plane normal, or 0).
inline StressScene distant_camera(Rng& rng, std::vector<Vec3> M, double lo, double hi, const Vec3& avoid, bool off_plane) {
  const Vec3 c = centroid(M);
  Vec3 k;
  do { k = rng.unit_vector(); } while (off_plane ? std::abs(k.dot(avoid)) < 0.3 : std::abs(k.dot(avoid)) > 0.95);
  const Vec3 O = c + rng.uniform(lo, hi) * extent(M) * k;
  const Mat3 R = looking_at(rng, O, c);
  return scene_at(rng, std::move(M), R, O);
}

inline StressScene stress_candidate(Rng& rng, Stress kind, double p) {
  switch (kind) {
    case Stress::danger_cylinder: {
      const std::array<Vec3, 3> T = random_triangle(rng, rng.uniform(0, 1) < 0.5);
      const Vec3 C = circumcentre(T), n = unit_normal(T), u = (T[0] - C).normalized(), v = n.cross(u);
      const double rho = (T[0] - C).norm(), phi = rng.uniform(0, 2 * M_PI);
      const Vec3 O = C + rho * (1 + p) * (std::cos(phi) * u + std::sin(phi) * v) + rho * rng.uniform(0.5, 2) * n;
      std::vector<Vec3> M(T.begin(), T.end());
      return scene_at(rng, M, looking_at(rng, O, centroid(M)), O);
    }
    case Stress::case_ii: {
      const std::array<Vec3, 3> T = random_triangle(rng, rng.uniform(0, 1) < 0.5);
      const Vec3 e = (T[1] - T[0]).normalized(), a = random_orthogonal(rng, e), b = e.cross(a);
      Vec3 O;
      do { O = T[2] + rng.uniform(-4, 4) * a + rng.uniform(-4, 4) * b; } while (std::abs(unit_normal(T).dot(O - T[0])) < 0.3);
      O += p * (T[2] - O).norm() * e;
      std::vector<Vec3> M(T.begin(), T.end());
      return scene_at(rng, M, looking_at(rng, O, centroid(M)), O);
    }
    case Stress::case_iii:
    case Stress::case_iv: {
      const Vec3 O(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
      const Vec3 u1 = rng.unit_vector();
      std::vector<Vec3> M(3);
      M[0] = O + rng.uniform(0.5, 4) * u1;
      if (kind == Stress::case_iv) {
        const Vec3 v = random_orthogonal(rng, u1);
        M[1] = M[0] + rng.uniform(0.5, 4) * (std::cos(p) * v + std::sin(p) * u1);
      } else {
        do { M[1] = O + rng.uniform(0.5, 4) * rng.unit_vector(); } while (std::sin(angle_of(M[0] - O, M[1] - O)) < 0.2);
      }
      const Vec3 n = (M[0] - O).cross(M[1] - O).normalized();
      const Vec3 dir = kind == Stress::case_iii ? Vec3(std::cos(p) * n + std::sin(p) * random_orthogonal(rng, n)) : n;
      M[2] = O + rng.uniform(0.5, 4) * dir;
      return scene_at(rng, M, looking_at(rng, O, centroid(M)), O);
    }
    case Stress::collinear:
    case Stress::collinear_n: {
      const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)), d = rng.unit_vector();
      const double L = rng.uniform(1, 2);
      std::vector<Vec3> M{c - L * d, c + L * d};
      for (int i = 2; i < (kind == Stress::collinear ? 3 : 5); ++i)
        M.push_back(c + rng.uniform(-0.6, 0.6) * L * d + p * 2 * L * random_orthogonal(rng, d));
      if (kind == Stress::collinear_n)
        for (int i = 0; i < 2; ++i) M[i] += p * 2 * L * random_orthogonal(rng, d);
      return distant_camera(rng, M, 1.5, 4, d, false);
    }
    case Stress::coplanar_fourth: {
      const std::array<Vec3, 3> T = random_triangle(rng, rng.uniform(0, 1) < 0.5);
      const Vec3 w(rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(0.2, 1));
      std::vector<Vec3> M(T.begin(), T.end());
      M.push_back((w[0] * T[0] + w[1] * T[1] + w[2] * T[2]) / w.sum() + p * extent(M) * unit_normal(T));
      return distant_camera(rng, M, 1.5, 4, unit_normal(T), true);
    }
    case Stress::field_of_view:
    case Stress::both_hemispheres: {
      const Mat3 R = rng.rotation();
      const Vec3 O(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      return scene_at(rng, spread_points(rng, p * M_PI / 180, kind == Stress::both_hemispheres, R, O), R, O);
    }
    case Stress::scale:
    case Stress::scale_n: {
      StressScene s = distant_camera(rng, random_points(rng, kind == Stress::scale ? 3 : 6), 1, 3, Vec3::Zero(), false);
      for (Vec3& m : s.M) m *= p;
      s.truth.t *= p;
      for (Vec3& b : s.bearings) b *= p;
      return s;
    }
    case Stress::distance:
    case Stress::distance_n:
      return distant_camera(rng, random_points(rng, kind == Stress::distance ? 3 : 6), p, p, Vec3::Zero(), false);
    case Stress::right_angle:
      return distant_camera(rng, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, p)}, 1.5, 4, Vec3::UnitZ(), true);
  }
  return {};
}

}  // namespace detail

// A configuration of the family at parameter p. Every point is in front of the camera except in
// both_hemispheres, so that image-point solvers get the same problems; degenerate triangles that
// the random draw can give (flatter than 0.05 where the family does not ask for it) are redrawn.
inline StressScene stress_scene(Rng& rng, Stress kind, double p) {
  const bool flat_allowed = kind == Stress::collinear || kind == Stress::collinear_n;
  for (;;) {
    StressScene s = detail::stress_candidate(rng, kind, p);
    if (kind != Stress::both_hemispheres && !in_front(s)) continue;
    if (!flat_allowed && flatness({s.M[0], s.M[1], s.M[2]}) < 0.05) continue;
    return s;
  }
}

// The rounding in recomputing the ray angles of (R, t): R M_i + t carries an absolute error of a few
// eps (|M_i| + |t|), which turns its direction by that over |R M_i + t|, a lot where the optical
// centre nearly coincides with a point.
template <class Points>
double ray_angle_rounding(const Points& M, const Mat3& R, const Vec3& t) {
  double worst = 0;
  for (const Vec3& p : M) worst = std::max(worst, (p.norm() + t.norm()) / (R * p + t).norm());
  return 8 * std::numeric_limits<double>::epsilon() * worst;
}

// How one solver's poses for a scene compare with its truth. A pose is incorrect when its largest
// ray angle exceeds bound (beyond the rounding in recomputing it) or its R is not a rotation to
// bound; the truth is found when a pose is within found_bound of its rotation (p3p_speed's
// measures).
struct PoseTally {
  static constexpr double found_bound = 1e-6;
  int count = 0;
  int incorrect = 0;
  double best_rotation_error = INFINITY;
  double worst_residual = 0;
  double worst_orthogonality = 0;  // the largest entry of R^T R - I

  void add(const StressScene& s, const Mat3& R, const Vec3& t, double bound) {
    ++count;
    const double residual = max_ray_angle(s.M, s.bearings, R, t);
    const double orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
    worst_residual = std::isnan(residual) ? residual : std::max(worst_residual, residual);
    worst_orthogonality = std::isnan(orthogonality) ? orthogonality : std::max(worst_orthogonality, orthogonality);
    incorrect += !(residual <= bound + ray_angle_rounding(s.M, R, t)) || !(orthogonality <= bound) || !(R.determinant() > 0);
    best_rotation_error = std::min(best_rotation_error, rotation_error(R, s.truth.R));
  }
  bool found() const { return best_rotation_error < found_bound; }
};

}  // namespace pnpkit::testing

#endif
