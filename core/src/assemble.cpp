#include "assemble.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "classify.hpp"

namespace pnpkit::detail {

p3p::TripleData triple_data(const Normalized& p, const std::array<int, 3>& k) {
  // The matrix where normalize() built it; the same numbers from the points where it did not.
  const auto d = [&](int a, int b) {
    return p.distances.size() ? p.distances(a, b) : (p.object_points[a] - p.object_points[b]).norm();
  };
  const double d01 = d(k[0], k[1]), d02 = d(k[0], k[2]), d12 = d(k[1], k[2]);
  if (p.bearings.empty())
    return p3p::triple_from_cosines(p.cosines(k[0], k[1]), p.cosines(k[0], k[2]), p.cosines(k[1], k[2]), d01, d02, d12);
  return p3p::triple_from_bearings({p.bearings[k[0]], p.bearings[k[1]], p.bearings[k[2]]}, d01, d02, d12);
}

namespace {
double ray_length(const Normalized& p, int i) { return p.rays.empty() ? 1.0 : p.rays[i].norm(); }

P3PCase case_of(const Normalized& p, const std::vector<double>& X, double tolerance) {
  return p3p::solution_case(triple_data(p, {0, 1, 2}), Eigen::Vector3d(X[0], X[1], X[2]), tolerance);
}
}  // namespace

PoseSolution make_pose(const Normalized& p, const Pose& pose, int det, double tolerance) {
  PoseSolution s;
  s.R = pose.R;
  s.t = pose.t;
  s.center = -pose.R.transpose() * pose.t;
  s.depths = depths_from_pose(p.object_points, p.rays, pose.R, pose.t);
  s.distances = distances_from_depths(p.rays, s.depths);
  s.y2 = s.depths[1] / s.depths[0];
  s.y3 = s.depths[2] / s.depths[0];
  s.residual = ray_angle_residual(p.object_points, p.rays, pose.R, pose.t);
  s.det = det;
  s.p3p_case = case_of(p, s.distances, tolerance);
  return s;
}

double distance_residual(const Normalized& p, const std::vector<double>& X) {
  double worst = 0;
  for (int i = 0; i < p.n; ++i)
    for (int j = i + 1; j < p.n; ++j) {
      // (X_i - X_j)^2 + q_ij X_i X_j - d_ij^2 keeps its digits when the rays are close.
      const double q = p.bearings.empty() ? 2 * (1 - p.cosines(i, j)) : (p.bearings[i] - p.bearings[j]).squaredNorm();
      const double d2 = p.distances(i, j) * p.distances(i, j);
      const double f = (X[i] - X[j]) * (X[i] - X[j]) + q * X[i] * X[j] - d2;
      worst = std::max(worst, std::abs(f) / d2);
    }
  return worst;
}

DistanceSolution make_distance(const Normalized& p, const std::vector<double>& X, double tolerance) {
  DistanceSolution s;
  s.distances = X;
  const double x1 = X[0] / ray_length(p, 0);
  s.y2 = X[1] / ray_length(p, 1) / x1;
  s.y3 = X[2] / ray_length(p, 2) / x1;
  s.residual = distance_residual(p, X);
  s.p3p_case = case_of(p, X, tolerance);
  return s;
}

Error coincidence_error(const Normalized& p, double tolerance) {
  if (const auto pair = coincident_points(p, tolerance)) {
    const std::string a = std::to_string(pair->first), b = std::to_string(pair->second);
    return {Status::coincident_points,
            p.has_points ? "object_points[" + a + "] and object_points[" + b + "] coincide"
                         : "distances[" + a + "][" + b + "] is zero: control points " + a + " and " + b + " coincide"};
  }
  // With n >= 4 two points may share a ray (Result 3's images coincide); P3P has no points to spare.
  if (p.n == 3)
    if (const auto pair = coincident_rays(p, tolerance)) {
      const std::string a = std::to_string(pair->first), b = std::to_string(pair->second);
      const bool opposite = p.cosines(pair->first, pair->second) < 0;
      const std::string what = opposite ? " are antipodal" : " coincide";
      if (!p.has_points)
        return {Status::coincident_rays, "ray_angles[" + a + "][" + b + "] is " + (opposite ? "pi" : "0") +
                                             ": the rays of points " + a + " and " + b + what};
      const std::string field = p.image_kind == ImageKind::bearings ? "bearings" : "image_points";
      return {Status::coincident_rays,
              "the rays of " + field + "[" + a + "] and " + field + "[" + b + "]" + what};
    }
  return {};
}

}  // namespace pnpkit::detail
