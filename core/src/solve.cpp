// Steps 4 and 5 of the pipeline: pick the route, then assemble the solutions under Def 1, 2 and 3.
// This version routes P3P (n = 3) through the depth-ratio solver of Section 5.1.
#include <algorithm>
#include <cmath>
#include <string>

#include "classify.hpp"
#include "p3p_depth_ratio.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

namespace {

// The paper's P3P bounds (Section 4): 4 under Defs 1 and 2, 8 under Def 3.
constexpr int kP3PBoundDistance = 4, kP3PBoundRotation = 4, kP3PBoundOrthogonal = 8;

std::string point_label(int i) { return std::to_string(i); }

Error coincidence_error(const Normalized& p, double tolerance) {
  if (const auto pair = detail::coincident_points(p, tolerance)) {
    const std::string a = point_label(pair->first), b = point_label(pair->second);
    return {Status::coincident_points,
            p.has_points ? "object_points[" + a + "] and object_points[" + b + "] coincide"
                         : "distances[" + a + "][" + b + "] is zero: control points " + a + " and " + b + " coincide"};
  }
  if (const auto pair = detail::coincident_rays(p, tolerance)) {
    const std::string a = point_label(pair->first), b = point_label(pair->second);
    const bool opposite = p.cosines(pair->first, pair->second) < 0;
    return {Status::coincident_rays,
            "the image rays of points " + a + " and " + b + (opposite ? " are antipodal" : " coincide")};
  }
  return {};
}

PoseSolution make_pose(const Normalized& p, const Pose& pose, int det, const PoseSolution& ratios) {
  PoseSolution s;
  s.R = pose.R;
  s.t = pose.t;
  s.center = -pose.R.transpose() * pose.t;
  s.depths = depths_from_pose(p.object_points, p.rays, pose.R, pose.t);
  s.distances = distances_from_depths(p.rays, s.depths);
  s.y2 = ratios.y2;
  s.y3 = ratios.y3;
  s.residual = ray_angle_residual(p.object_points, p.rays, pose.R, pose.t);
  s.det = det;
  s.p3p_case = ratios.p3p_case;
  return s;
}

}  // namespace

Outcome<Result> solve(const Normalized& p, const Options& options) {
  using O = Outcome<Result>;
  if (p.n != 3)
    return O::failure(Status::invalid_count,
                      "this version of pnpkit solves P3P only: n must be 3, got " + std::to_string(p.n));
  Result result;
  result.configuration = classify(p, options);
  if (Error e = coincidence_error(p, options.tolerance); e.status != Status::ok)
    return O::failure(e.status, e.message);

  const p3p::TripleData q =
      p.bearings.empty()
          ? p3p::triple_from_cosines(p.cosines(0, 1), p.cosines(0, 2), p.cosines(1, 2), p.distances(0, 1),
                                     p.distances(0, 2), p.distances(1, 2))
          : p3p::triple_from_bearings({p.bearings[0], p.bearings[1], p.bearings[2]}, p.distances(0, 1),
                                      p.distances(0, 2), p.distances(1, 2));
  const p3p::DistanceSolutions distances = p3p::solve_distances(q, options.tolerance);
  // A deterministic order: by X1, then X2, then X3.
  std::vector<Eigen::Vector3d> found(distances.X.begin(), distances.X.begin() + distances.count);
  std::sort(found.begin(), found.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });

  // Ratios y_i = x_i / x_1 are for the user's rays m_i, whose lengths need not be 1.
  const auto ray_length = [&](int i) { return p.rays.empty() ? 1.0 : p.rays[i].norm(); };

  // Poses need object points that span a plane: a distance problem (Def 1 posed directly) has no
  // poses, and collinear points have infinitely many (Theorem 6).
  const bool poses = p.has_points && result.configuration.points != PointConfiguration::collinear;
  result.distance.requested = options.distance;
  result.distance.upper_bound = kP3PBoundDistance;
  result.rotation.requested = options.rotation && p.has_points;
  result.orthogonal.requested = options.orthogonal && p.has_points;
  if (poses) {
    result.rotation.upper_bound = kP3PBoundRotation;
    result.orthogonal.upper_bound = kP3PBoundOrthogonal;
  }

  int dropped = 0;
  for (const Eigen::Vector3d& X : found) {
    PoseSolution ratios;
    const double x1 = X[0] / ray_length(0);
    ratios.y2 = X[1] / ray_length(1) / x1;
    ratios.y3 = X[2] / ray_length(2) / x1;
    ratios.p3p_case = p3p::solution_case(q, X, options.tolerance);
    if (poses) {
      const std::vector<double> distances_X(X.data(), X.data() + 3);
      const Outcome<Pose> pose = pose_from_depths(p.object_points, p.rays, depths_from_distances(p.rays, distances_X));
      if (!pose.ok()) return O::failure(Status::internal_error, "pose recovery failed: " + pose.error.message);
      const PoseSolution rotation = make_pose(p, pose.value, +1, ratios);
      // The same solution under every definition: keep it only where its pose fits the rays too.
      if (!(rotation.residual <= options.tolerance)) {
        ++dropped;
        continue;
      }
      if (options.rotation) result.rotation.solutions.push_back(rotation);
      if (options.orthogonal) {
        // Theorem 1: every Def 2 solution has a Def 3 twin, its reflection across M1M2M3.
        const int index = result.orthogonal.count();
        const std::array<Vec3, 3> triangle{p.object_points[0], p.object_points[1], p.object_points[2]};
        PoseSolution original = rotation, twin = make_pose(p, mirror_pose(triangle, pose.value), -1, ratios);
        original.mirror_of = index + 1;
        twin.mirror_of = index;
        result.orthogonal.solutions.push_back(original);
        result.orthogonal.solutions.push_back(twin);
      }
    }
    if (options.distance)
      result.distance.solutions.push_back(
          {{X[0], X[1], X[2]}, ratios.y2, ratios.y3, p3p::relative_residual(q, X), ratios.p3p_case});
  }
  if (dropped > 0)
    result.configuration.notes.push_back(
        std::to_string(dropped) +
        " candidate solution(s) satisfied (2.1) within tolerance but their poses did not fit the rays within "
        "tolerance: the problem is ill-conditioned there, and they are left out.");
  return O{result, {}};
}

Outcome<Result> solve(const Problem& problem, const Options& options) {
  const Outcome<Normalized> p = normalize(problem, options);
  if (!p.ok()) return Outcome<Result>::failure(p.error.status, p.error.message);
  return solve(p.value, options);
}

Outcome<Result> solve(const DistanceProblem& problem, const Options& options) {
  const Outcome<Normalized> p = normalize(problem, options);
  if (!p.ok()) return Outcome<Result>::failure(p.error.status, p.error.message);
  return solve(p.value, options);
}

}  // namespace pnpkit
