#include "p3p_poses.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "geometry.hpp"
#include "p3p_depth_ratio.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit::p3p {

namespace {

// What solve() accepts with default options: the (2.1) residual, and the geometric equalities.
const double kTolerance = Options{}.tolerance;
// From a closed-form root Newton needs 1 or 2 steps; one that needs more is near trouble.
constexpr int kPolishSteps = 3;
// Two solutions closer than this (relative) are near a double one: solve_distances decides.
constexpr double kCoincident = 1e-7;
// (m3.u)^2 / |u|^2 above this: the angle between ray 3 and u is at least 6 degrees from 90, well
// away from (C1)'s 0/0 at case (ii); what digits the quotient loses, the polish on (2.1) restores.
constexpr double kFarFromCaseII = 1e-2;
// |N| / |u|^2 at the shared y2 below this (and above the tolerance) is near case (ii).
constexpr double kNearCaseII = 1e-5;
// c13 and c23 both below this are near cases (iii) and (iv) (E near N^2).
constexpr double kNearCaseIII = 1e-5;
// How far from a rotation the fast pose may be (relative): beyond it, Gram-Schmidt frames.
constexpr double kOrthonormal = 1e-14, kOrthonormal2 = kOrthonormal * kOrthonormal;

// Gathers the candidates of one problem; every add returns false when the fast route should give
// the problem up.
class FastCollector {
 public:
  FastCollector(const TripleData& data, const Elimination& e, FastDistances& out) : q_(data), e_(e), out_(out) {}

  // y2 = 1 + z, y3 = 1 + w: x1 from (5.2), polished on (2.1).
  bool add(double z, double w) {
    if (!(z > -1) || !(w > -1)) return true;  // a depth not positive: no solution here
    const double x1 = q_.d12 / std::sqrt(e_.u2(z));
    return add_polished(Eigen::Vector3d(x1, x1 + z * x1, x1 + w * x1));
  }

  bool add_polished(Eigen::Vector3d X) {
    if (!newton_polish(q_, X, kPolishSteps, kTolerance)) return false;
    if (!(X.minCoeff() > kTolerance * X.maxCoeff())) return true;  // X_i > 0 to the tolerance, as solve_distances
    for (int i = 0; i < out_.count; ++i)
      if ((X - out_.X[i]).cwiseAbs().maxCoeff() <= kCoincident * X.cwiseAbs().maxCoeff()) return false;
    if (out_.count == 4) return false;
    out_.X[out_.count++] = X;
    return true;
  }

  // Case (ii): both roots y3 of (C2) at a y2 they share (w^2 + q13 w + q13 - k|u|^2 = 0).
  bool add_shared_ratio(double z) {
    std::array<double, 2> w{};
    const int n = c2_roots(z, w);
    for (int i = 0; i < n; ++i)
      if (!add(z, w[i])) return false;
    return true;
  }

  // Case (i): the root of (C2) that satisfies the first equation of (5.5), y3 (m3.u) = N ((C1)); the
  // other only when it nearly does too (near case (ii), where the polish and the coincidence test
  // decide).
  bool add_case_i(double z) {
    const double S = e_.S()[0] + e_.S()[1] * z;
    const double u2 = e_.u2(z);
    if (S * S >= kFarFromCaseII * u2) {
      // Far from case (ii), (C1) is well conditioned and costs no square root: y3 = N / (m3.u). With
      // x1 = d12 / |u| (5.2), X = d12 / (|u| S) (S, y2 S, N): one division where x1 and y3 took
      // two in a row. The other root of (C2) (in w = y3 - 1 their sum is -q13) only when it nearly
      // satisfies (C1) too, as below; D = N - m3.u = S w0 has cancellation-free coefficients, and
      // with it the test |(w1 - w0) S| <= 1e-6 (|S (1 + w1)| + |N|) needs no division either.
      const double N = e_.N(z);
      if (z > -1 && N * S > 0) {  // else a depth is not positive: no solution here
        const double scale = q_.d12 / (std::sqrt(u2) * S);
        if (!add_polished(Eigen::Vector3d(scale * S, scale * ((1 + z) * S), scale * N))) return false;
      }
      const auto d = e_.D_coefficients();
      const double D = (d[2] * z + d[1]) * z + d[0];
      if (std::abs(q_.q13 * S + 2 * D) <= 1e-6 * (std::abs((1 - q_.q13) * S - D) + std::abs(N)))
        return add(z, -q_.q13 - D / S);
      return true;
    }
    std::array<double, 2> w{};
    const int n = c2_roots(z, w);
    if (n == 0) return false;  // a real root of E has a real y3 = N / (m3.u): rounding lost it
    const double N = e_.N(z);
    const auto first_equation = [&](double wi) { return std::abs((1 + wi) * S - N); };
    if (n == 2 && first_equation(w[1]) < first_equation(w[0])) std::swap(w[0], w[1]);
    if (!add(z, w[0])) return false;
    if (n == 2 && first_equation(w[1]) <= 1e-6 * (std::abs(S) * std::abs(1 + w[1]) + std::abs(N))) return add(z, w[1]);
    return true;
  }

 private:
  int c2_roots(double z, std::array<double, 2>& w) const {
    return poly::quadratic_roots(1.0, q_.q13, q_.q13 - e_.k * e_.u2(z), w);
  }

  const TripleData& q_;
  const Elimination& e_;
  FastDistances& out_;
};

bool lexicographic_less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

}  // namespace

bool fast_distances(const TripleData& q, FastDistances& out) {
  out.count = 0;
  // Cases (iii) and (iv): E = N^2, every root double; near them, every root nearly double.
  if (std::abs(q.c13) <= kNearCaseIII && std::abs(q.c23) <= kNearCaseIII) return false;
  const Elimination e(q);
  FastCollector collector(q, e, out);
  const poly::Quartic E = e.E();
  if (std::abs(q.c23) > kTolerance) {
    // Case (ii) as solve_distances decides it: N and m3.u vanish together at y2 = c13 / c23.
    const double z_shared = -(q.q13 - q.q23) / (2 * q.c23);
    const double N_shared = std::abs(e.N(z_shared)), u2_shared = e.u2(z_shared);
    // Near case (ii) E's double root splits into a close pair, real or complex to rounding, which
    // the closed form cannot call: solve_distances takes both.
    if (z_shared > -1 && N_shared > kTolerance * u2_shared && N_shared <= kNearCaseII * u2_shared) return false;
    if (z_shared > -1 && N_shared <= kTolerance * u2_shared) {
      if (!collector.add_shared_ratio(z_shared)) return false;
      const std::array<double, 3> rest = poly::deflate_double_root(E, z_shared);
      std::array<double, 2> z{};
      const int n = poly::quadratic_roots(rest[2], rest[1], rest[0], z);
      for (int i = 0; i < n; ++i)
        if (!collector.add_case_i(z[i])) return false;
      return true;
    }
  }
  std::array<double, 4> z{};
  const int n = poly::ferrari_real_roots(E, z);
  if (n < 0) return false;
  for (int i = 0; i < n; ++i)
    if (!collector.add_case_i(z[i])) return false;
  return true;
}

}  // namespace pnpkit::p3p

namespace pnpkit {

namespace {

// (3.5) with the normalizations moved to the object side. With orthonormal frames [e1 e2 e3] built
// from the vectors a = M2 - M1, c = M3 - M1 (Fig. 1), R = F_camera F_object^T is also
//     R = sum_k P_k O_k^T / |O_k|^2,  O = (a, c_perp, a x c),
// with P_k the camera triangle's same vectors: the triangles are congruent, so |P_k| = |O_k|.
// Precomputing G = diag(1 / |O_k|^2) O^T once per problem leaves each pose 3 products and a 3x3
// multiply: no square root and no division, which is where Gram-Schmidt per pose spent its time.
// R is a rotation only as far as P's columns have O's lengths and stay orthogonal; where the
// distances are less precise than that (a thin triangle, the danger cylinder, a distant triangle),
// the pose is built from Gram-Schmidt frames instead, which are orthonormal whatever the error.
struct ObjectFrame {
  const std::array<Vec3, 3>* M = nullptr;
  Mat3 G;
  double inverse_d12_squared = 0, inverse_c_perp_squared = 0;

  // false when the triangle is collinear to rounding (the frame would be noise).
  bool set(const std::array<Vec3, 3>& points, const Vec3& a, const Vec3& c) {
    const double a2 = a.squaredNorm();
    inverse_d12_squared = 1 / a2;
    Vec3 c_perp = c - (a.dot(c) * inverse_d12_squared) * a;
    c_perp -= (a.dot(c_perp) * inverse_d12_squared) * a;  // twice, as in geometry::triangle_frame
    const Vec3 n = a.cross(c);
    const double c_perp2 = c_perp.squaredNorm(), n2 = n.squaredNorm();
    if (!(n2 > 0) || !std::isfinite(n2)) return false;
    M = &points;
    inverse_c_perp_squared = 1 / c_perp2;
    G.row(0) = a.transpose() * inverse_d12_squared;
    G.row(1) = c_perp.transpose() * inverse_c_perp_squared;
    G.row(2) = n.transpose() * (1 / n2);
    return true;
  }

  // The pose that carries M_i to X_i b_i; false when the camera triangle is collinear to rounding.
  bool motion(const std::array<Vec3, 3>& b, const Eigen::Vector3d& X, Mat3& R, Vec3& t) const {
    const std::array<Vec3, 3>& m = *M;
    const Vec3 p1 = X[0] * b[0], p2 = X[1] * b[1], p3 = X[2] * b[2], a = p2 - p1, c = p3 - p1;
    Mat3 P;
    P.col(0) = a;
    P.col(1) = c - (a.dot(c) * inverse_d12_squared) * a;
    const double a2 = a.squaredNorm(), c_perp2 = P.col(1).squaredNorm(), ac = a.dot(P.col(1));
    using p3p::kOrthonormal, p3p::kOrthonormal2;
    if (std::abs(a2 * inverse_d12_squared - 1) <= kOrthonormal &&
        std::abs(c_perp2 * inverse_c_perp_squared - 1) <= kOrthonormal && ac * ac <= kOrthonormal2 * a2 * c_perp2) {
      P.col(2) = a.cross(c);
      R.noalias() = P * G;
      t = p1 - R * m[0];
      return true;
    }
    Mat3 object_frame;
    return geometry::triangle_frame(m[0], m[1], m[2], object_frame) &&
           geometry::triangle_motion(object_frame, m[0], p1, p2, p3, R, t);
  }
};

// Every ray fits its point within the tolerance solve() holds its poses to (the ray-angle residual),
// as sines, without a root: |b x v| <= tol |v| with v in front of the camera.
bool fits_rays(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& b, const Mat3& R, const Vec3& t) {
  const double tol2 = p3p::kTolerance * p3p::kTolerance;
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = R * M[i] + t;
    if (!(b[i].dot(v) > 0) || !(b[i].cross(v).squaredNorm() <= tol2 * v.squaredNorm())) return false;
  }
  return true;
}

// The poses of X, sorted as solve() sorts them, that fit the rays.
void poses_from_distances(const ObjectFrame& object, const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& b,
                          p3p::FastDistances& X, P3PPoses& poses) {
  // solve()'s order: by X1, then X2, then X3 (insertion sort: at most 4).
  for (int i = 1; i < X.count; ++i)
    for (int j = i; j > 0 && p3p::lexicographic_less(X.X[j], X.X[j - 1]); --j) std::swap(X.X[j], X.X[j - 1]);
  poses.count = 0;
  for (int i = 0; i < X.count; ++i) {
    Mat3& R = poses.R[poses.count];
    Vec3& t = poses.t[poses.count];
    if (object.motion(b, X.X[i], R, t) && fits_rays(M, b, R, t)) ++poses.count;
  }
}

// Coordinates this far from 1 could overflow or underflow the squared checks (up to fourth powers).
bool well_scaled(double magnitude) { return magnitude > 1e-60 && magnitude < 1e60; }

// The rays at unit length; false for a zero ray. Overflow-safe: a ray whose squared length leaves
// the range of double is scaled by its largest coordinate first.
bool unit_bearings(const std::array<Vec3, 3>& m, std::array<Vec3, 3>& b) {
  for (int i = 0; i < 3; ++i) {
    double length2 = m[i].squaredNorm();
    b[i] = m[i];
    if (!well_scaled(length2)) {
      const double largest = m[i].cwiseAbs().maxCoeff();
      if (!(largest > 0)) return false;
      b[i] = m[i] / largest;
      length2 = b[i].squaredNorm();
    }
    b[i] *= 1 / std::sqrt(length2);
  }
  return true;
}

Status solve_well_scaled(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& b, P3PPoses& poses) noexcept;

}  // namespace

Status p3p_poses(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& m, P3PPoses& poses) noexcept {
  poses.count = 0;
  for (int i = 0; i < 3; ++i)
    if (!M[i].allFinite() || !m[i].allFinite()) return Status::not_finite;
  std::array<Vec3, 3> b;
  if (!unit_bearings(m, b)) return Status::invalid_input;
  const double size = std::max({(M[1] - M[0]).cwiseAbs().maxCoeff(), (M[2] - M[0]).cwiseAbs().maxCoeff(),
                                (M[2] - M[1]).cwiseAbs().maxCoeff()});
  const double reach = std::max({M[0].cwiseAbs().maxCoeff(), M[1].cwiseAbs().maxCoeff(), M[2].cwiseAbs().maxCoeff()});
  if ((well_scaled(size) && reach < 1e60) || !std::isfinite(size) || size == 0) return solve_well_scaled(M, b, poses);
  // A triangle very large or very small: solved about M1, scaled by a power of 2 (exact) to size 1,
  // then carried back: R M + t = R (M - M1) + (t' / s - R M1) when R (s (M - M1)) + t' fits.
  const double s = std::ldexp(1.0, -std::ilogb(size));
  const std::array<Vec3, 3> local{Vec3::Zero(), s * (M[1] - M[0]), s * (M[2] - M[0])};
  const Status status = solve_well_scaled(local, b, poses);
  int kept = 0;
  for (int i = 0; i < poses.count; ++i) {
    const Vec3 t = poses.t[i] / s - poses.R[i] * M[0];
    if (!t.allFinite()) continue;  // a translation beyond double's range
    poses.R[kept] = poses.R[i];
    poses.t[kept++] = t;
  }
  poses.count = kept;
  return status;
}

namespace {

Status solve_well_scaled(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& b, P3PPoses& poses) noexcept {
  using p3p::kTolerance;
  poses.count = 0;
  // The checks of classify() and solve(), squared: no square roots.
  const double tol2 = kTolerance * kTolerance;
  const Vec3 a = M[1] - M[0], c = M[2] - M[0];
  const double d12s = a.squaredNorm(), d13s = c.squaredNorm(), d23s = (M[2] - M[1]).squaredNorm();
  const double longest2 = std::max({d12s, d13s, d23s});
  if (!std::isfinite(longest2)) return Status::not_finite;  // differences beyond double's range
  if (std::min({d12s, d13s, d23s}) <= tol2 * longest2) return Status::coincident_points;
  if (b[0].cross(b[1]).squaredNorm() <= tol2 || b[0].cross(b[2]).squaredNorm() <= tol2 ||
      b[1].cross(b[2]).squaredNorm() <= tol2)
    return Status::coincident_rays;
  if (a.cross(c).squaredNorm() <= tol2 * longest2 * longest2)
    return Status::degenerate_configuration;  // collinear (geometry::collinearity): Theorem 6's family
  ObjectFrame object;
  if (!object.set(M, a, c)) return Status::degenerate_configuration;

  const p3p::TripleData q = p3p::triple_from_bearings(b, std::sqrt(d12s), std::sqrt(d13s), std::sqrt(d23s));
  p3p::FastDistances X;
  const bool fast = p3p::fast_distances(q, X);
  if (fast) {
    poses_from_distances(object, M, b, X, poses);
    if (poses.count == X.count) return Status::ok;
  }
  // The fast route gave the problem up, or one of its poses does not fit: the exact route decides,
  // and its poses are held to the same fit.
  const p3p::DistanceSolutions exact = p3p::solve_distances(q, kTolerance);
  X.count = exact.count;
  std::copy(exact.X.begin(), exact.X.begin() + exact.count, X.X.begin());
  poses_from_distances(object, M, b, X, poses);
  return Status::ok;
}

}  // namespace

}  // namespace pnpkit
