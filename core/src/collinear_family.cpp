// Theorem 6 (Section 6.2): all control points on one line (n >= 3), the optical centre off it.
// The distances X_i = |O M_i| are unique; the poses form a one-parameter family whose optical
// centres fill a circle around the line.
//
// Equation. Let u be the line's unit direction (the leading right singular vector of the centred
// points, oriented so the point farthest from M_1 has a positive coordinate) and s_i = (M_i - M_1).u
// the points' known coordinates along it. In the camera frame the points are X_i b_i (b_i the unit
// bearings) and lie on a line P(s) = P0 + s d with |d| = 1, P0 the camera-frame M_1:
//     X_i b_i = P0 + s_i d.
// Eliminating X_i leaves b_i x (P0 + s_i d) = 0: three rows (rank two) per point, linear and
// homogeneous in the six unknowns (P0, d). With s centred and scaled (s'_i = (s_i - mean) / rms,
// unknowns C = P(mean) and D = rms d) the system is well scaled, and (C, D) is its null vector
// (SVD); the scale is fixed by |d| = 1 and the sign by positive X_i (the majority of b_i.P(s_i) > 0).
// Then X_i = |P0 + s_i d|, which is the distance the theorem says is unique: for n >= 3 distinct
// points the null space is one-dimensional (the rays span a plane through O that holds P0 and d;
// there (P0, d) has four homogeneous unknowns, three up to scale, and each point gives one equation
// once X_i is eliminated; the rows out of that plane force P0 and d into it).
//
// The circle. The foot of the optical centre (the camera-frame origin) on the line is at
// s_F = -P0.d, at distance rho = |P0 + s_F d|. In the object frame: line_point = M_1,
// line_direction = u, circle_center = M_1 + s_F u, circle_radius = rho.
//
// The members (family_pose). With (e1, e2) the fixed orthonormal basis of the plane orthogonal to u,
//     e1 = normalized(u x a),  a = the coordinate axis least aligned with u (smallest |u_k|,
//          the first such k on a tie),
//     e2 = u x e1,
// the member at angle a has its optical centre at O(a) = circle_center + rho w_o, w_o =
// cos a e1 + sin a e2. Its rotation carries the object frame (u, w_o, u x w_o) onto the camera
// frame (d, w_c, d x w_c), where the camera-frame line through X_i b_i (fitted to s_i by least
// squares) has direction d and foot F_c, and w_c = -F_c / |F_c| points from the foot to the optical
// centre; t = -R O(a). Since M_i - O(a) = (s_i - s_F) u - rho w_o maps to (s_i - s_F) d - rho w_c =
// X_i b_i, every angle reproduces every ray exactly; the rotation about the line is the free
// parameter, and the true pose is the member at the angle of the true centre. The camera-frame line
// comes from the family's distances when it carries one per point, else it is solved from the rays
// as in collinear_family. Input that defines no pose (no object points, a zero or non-finite
// line_direction, a non-finite radius or angle, rays that fix no line) gives a pose of NaNs.
//
// Assumptions. The points are collinear (spread off the best line within 1e-3 of their extent;
// deciding collinearity to the caller's tolerance is classify's job), at least three of them are
// distinct, and the optical centre is off the line (else all rays coincide and the distances are
// not determined). On exact data the distances are exact to about 1e-13 relative.
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "linear_algebra.hpp"
#include "linear_pose.hpp"

namespace pnpkit {

namespace linear {

namespace {

// Points farther than this share of their extent from the best line are plainly not collinear.
constexpr double kNotCollinear = 1e-3;
// The line is undetermined when the second smallest singular value of the system, relative to the
// largest, falls below this.
constexpr double kRankGap = 1e-10;
// The optical centre is on the line when rho is below this share of the points' extent.
constexpr double kOnLine = 1e-12;

// The camera-frame line P(s) = P0 + s d (|d| = 1) through the points X_i b_i, given their
// coordinates s_i along it: the null vector of b_i x (P0 + s_i d) = 0. False when the rays do
// not determine it.
bool camera_line(const std::vector<Vec3>& bearings, const std::vector<double>& s, Vec3& P0, Vec3& d) {
  const size_t n = std::min(bearings.size(), s.size());
  if (n < 3) return false;
  const double dn = static_cast<double>(n);
  double mean = 0, rms = 0;
  for (size_t i = 0; i < n; ++i) mean += s[i] / dn;
  for (size_t i = 0; i < n; ++i) rms += (s[i] - mean) * (s[i] - mean) / dn;
  rms = std::sqrt(rms);
  if (!(rms > 0)) return false;
  Eigen::Matrix<double, Eigen::Dynamic, 6> A(static_cast<Eigen::Index>(3 * n), 6);
  for (size_t i = 0; i < n; ++i) {
    const Mat3 K = detail::skew(bearings[i]);
    const double si = (s[i] - mean) / rms;
    const Eigen::Index row = static_cast<Eigen::Index>(3 * i);
    A.block<3, 3>(row, 0) = K;
    A.block<3, 3>(row, 3) = si * K;
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 6>> svd(A, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv[4] > kRankGap * sv[0])) return false;
  const Eigen::Matrix<double, 6, 1> y = svd.matrixV().col(5);
  Vec3 C = y.head<3>(), D = y.tail<3>();
  const double scale = rms / D.norm();  // |d| = |D| / rms = 1
  if (!std::isfinite(scale)) return false;
  C *= scale;
  D *= scale;
  detail::DepthSignVote vote;
  for (size_t i = 0; i < n; ++i) vote.add(bearings[i], C + ((s[i] - mean) / rms) * D);
  if (vote.flip()) {
    C = -C;
    D = -D;
  }
  d = D / rms;
  P0 = C - mean * d;
  return P0.allFinite() && d.allFinite();
}

}  // namespace

Outcome<Family> collinear_family(const Normalized& p) {
  using O = Outcome<Family>;
  if (!p.has_points || p.object_points.size() != static_cast<size_t>(p.n) || p.bearings.size() != static_cast<size_t>(p.n))
    return O::failure(Status::invalid_input, "the collinear family needs object points and their image rays");
  if (p.n < 3)
    return O::failure(Status::invalid_count, "the collinear family needs at least 3 points; got " + std::to_string(p.n));
  const size_t n = static_cast<size_t>(p.n);
  const double dn = static_cast<double>(n);
  const std::vector<Vec3>& M = p.object_points;

  Vec3 centroid = Vec3::Zero();
  for (const Vec3& m : M) centroid += m / dn;
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred(static_cast<Eigen::Index>(n), 3);
  for (size_t i = 0; i < n; ++i) centred.row(static_cast<Eigen::Index>(i)) = (M[i] - centroid).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(centred, Eigen::ComputeFullV);
  const Vec3 sv = svd.singularValues();
  if (!(sv[0] > 0)) return O::failure(Status::degenerate_configuration, "all control points coincide");
  if (sv[1] > kNotCollinear * sv[0])
    return O::failure(Status::degenerate_configuration,
                      "the control points are not collinear (their spread off the best line is " +
                          detail::number(sv[1] / sv[0]) + " of their extent): Theorem 6 needs them on one line");

  Vec3 u = svd.matrixV().col(0);
  size_t far = 0;
  for (size_t i = 1; i < n; ++i)
    if ((M[i] - M[0]).squaredNorm() > (M[far] - M[0]).squaredNorm()) far = i;
  if ((M[far] - M[0]).dot(u) < 0) u = -u;
  std::vector<double> s(n);
  for (size_t i = 0; i < n; ++i) s[i] = (M[i] - M[0]).dot(u);

  Vec3 P0, d;
  if (!camera_line(p.bearings, s, P0, d))
    return O::failure(Status::degenerate_configuration,
                      "the rays do not determine the distances: fewer than three distinct points, or the optical "
                      "centre on the line of the points (all rays coincide)");
  const double sF = -P0.dot(d);
  const double rho = (P0 + sF * d).norm();
  double extent = 0;
  for (size_t i = 0; i < n; ++i) extent = std::max(extent, std::abs(s[i]));
  if (!(rho > kOnLine * std::max(extent, P0.norm())))
    return O::failure(Status::degenerate_configuration,
                      "the optical centre is on the line of the control points: the distances are not determined");

  Family f;
  f.line_point = M[0];
  f.line_direction = u;
  f.circle_center = M[0] + sF * u;
  f.circle_radius = rho;
  f.distances.resize(n);
  for (size_t i = 0; i < n; ++i) f.distances[i] = (P0 + s[i] * d).norm();
  return O{f, {}};
}

}  // namespace linear

Pose family_pose(const Normalized& p, const Family& family, double angle) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Pose bad;
  bad.R.setConstant(nan);
  bad.t.setConstant(nan);
  const size_t n = static_cast<size_t>(p.n);
  if (!p.has_points || n < 2 || p.object_points.size() != n || p.bearings.size() != n) return bad;
  if (!(family.line_direction.norm() > 0) || !family.line_direction.allFinite() || !family.line_point.allFinite() ||
      !family.circle_center.allFinite() || !std::isfinite(family.circle_radius) || !std::isfinite(angle))
    return bad;
  const Vec3 u = family.line_direction.normalized();

  // The fixed basis (e1, e2) orthogonal to u, and the centre at the angle.
  Eigen::Index k = 0;
  u.cwiseAbs().minCoeff(&k);
  const Vec3 e1 = u.cross(Vec3::Unit(k)).normalized();
  const Vec3 e2 = u.cross(e1);
  const Vec3 w_o = std::cos(angle) * e1 + std::sin(angle) * e2;
  const Vec3 O = family.circle_center + family.circle_radius * w_o;

  // The camera-frame line: fitted to the points X_i b_i where the family carries the distances,
  // else solved from the rays.
  std::vector<double> s(n);
  for (size_t i = 0; i < n; ++i) s[i] = (p.object_points[i] - family.line_point).dot(u);
  Vec3 A = Vec3::Zero(), D = Vec3::Zero();
  if (family.distances.size() == n) {
    const double dn = static_cast<double>(n);
    double mean = 0;
    Vec3 Pmean = Vec3::Zero();
    for (size_t i = 0; i < n; ++i) {
      mean += s[i] / dn;
      Pmean += family.distances[i] * p.bearings[i] / dn;
    }
    double ss = 0;
    for (size_t i = 0; i < n; ++i) {
      ss += (s[i] - mean) * (s[i] - mean);
      D += (s[i] - mean) * (family.distances[i] * p.bearings[i] - Pmean);
    }
    D /= ss;
    A = Pmean - mean * D;
  } else if (!linear::camera_line(p.bearings, s, A, D)) {
    return bad;
  }
  const Vec3 d = D.normalized();
  const Vec3 foot = A - A.dot(d) * d;
  Vec3 w_c = -foot;
  w_c = (w_c - w_c.dot(d) * d).normalized();

  Mat3 object_frame, camera_frame;
  object_frame << u, w_o, u.cross(w_o);
  camera_frame << d, w_c, d.cross(w_c);
  Pose pose;
  pose.R = camera_frame * object_frame.transpose();
  pose.t = -pose.R * O;
  if (!pose.R.allFinite() || !pose.t.allFinite()) return bad;
  return pose;
}

}  // namespace pnpkit
