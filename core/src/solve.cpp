// Step 4 of the pipeline: pick the route. P3P (n = 3) goes through the depth-ratio solver of
// Section 5.1; n >= 4 through solve_pnp.cpp.
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "assemble.hpp"
#include "linear_pose.hpp"
#include "normalize.hpp"
#include "p3p_depth_ratio.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

namespace {

// The paper's P3P bounds (Section 4): 4 under Defs 1 and 2, 8 under Def 3.
constexpr int kP3PBoundDistance = 4, kP3PBoundRotation = 4, kP3PBoundOrthogonal = 8;

// Section 5.1, with the poses of Section 3.
Outcome<Result> solve_p3p(const Normalized& p, const Options& options, Result result) {
  using O = Outcome<Result>;
  const p3p::TripleData q = detail::triple_data(p, {0, 1, 2});
  const p3p::DistanceSolutions distances = p3p::solve_distances(q, options.tolerance);
  // A deterministic order: by X1, then X2, then X3.
  std::vector<Eigen::Vector3d> found(distances.X.begin(), distances.X.begin() + distances.count);
  std::sort(found.begin(), found.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  for (const Eigen::Vector3d& X : found)
    result.configuration.condition_number = std::max(result.configuration.condition_number, p3p::condition_number(q, X));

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

  // Theorem 6 for three collinear points too: the circle of optical centres. Where the rays do not
  // fit a line of points (or the centre is on it) there is no family, and the sets say what there is.
  if (p.has_points && result.configuration.points == PointConfiguration::collinear)
    if (const Outcome<Family> family = linear::collinear_family(p); family.ok()) result.family = family.value;

  int dropped = 0, twins_dropped = 0;
  const std::array<Vec3, 3> triangle = p.has_points ? std::array<Vec3, 3>{p.object_points[0], p.object_points[1], p.object_points[2]}
                                                    : std::array<Vec3, 3>{};
  for (const Eigen::Vector3d& X : found) {
    const std::vector<double> X_all(X.data(), X.data() + 3);
    if (poses) {
      const Outcome<Pose> pose = pose_from_depths(p.object_points, p.rays, depths_from_distances(p.rays, X_all));
      if (!pose.ok()) return O::failure(Status::internal_error, "pose recovery failed: " + pose.error.message);
      const PoseSolution rotation = detail::make_pose(p, pose.value, +1, options.tolerance);
      // Theorem 1: every Def 2 solution has a Def 3 twin, its reflection across M1M2M3.
      PoseSolution twin = detail::make_pose(p, mirror_pose(triangle, pose.value), -1, options.tolerance);
      // A solution whose pose does not fit the rays is dropped under every definition. Its twin
      // can miss where the rotation fits (the reflection across a thin triangle rounds a pose that
      // just fits past the tolerance): then the Def 3 set leaves out the pair, never half of it,
      // and the rotation stays, as p3p_poses() reports it. Neither depends on what is asked for.
      if (!(rotation.residual <= options.tolerance)) {
        ++dropped;
        continue;
      }
      if (options.rotation) result.rotation.solutions.push_back(rotation);
      if (!(twin.residual <= options.tolerance) || !(twin.R.determinant() < 0)) {
        ++twins_dropped;
      } else if (options.orthogonal) {
        const int index = result.orthogonal.count();
        PoseSolution original = rotation;
        original.mirror_of = index + 1;
        twin.mirror_of = index;
        result.orthogonal.solutions.push_back(original);
        result.orthogonal.solutions.push_back(twin);
      }
    }
    if (options.distance) result.distance.solutions.push_back(detail::make_distance(p, X_all, options.tolerance));
  }
  if (dropped > 0) {
    result.configuration.ill_conditioned = true;  // what the note says
    result.configuration.notes.push_back(
        std::to_string(dropped) +
        " candidate solution(s) satisfied (2.1) within tolerance but their poses did not fit the rays within "
        "tolerance: the problem is ill-conditioned there, and they are left out.");
  }
  if (twins_dropped > 0)
    result.configuration.notes.push_back(
        std::to_string(twins_dropped) +
        " rotation solution(s) fit the rays but their reflections across M1M2M3 did not, within tolerance: the "
        "Def 3 set leaves out those pairs (Theorem 1 pairs every rotation with a reflection; here rounding in the "
        "reflection exceeds the tolerance).");
  return O{result, {}};
}

bool finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}
bool finite(const PoseSolution& s) {
  return s.R.allFinite() && s.t.allFinite() && s.center.allFinite() && finite(s.depths) && finite(s.distances) &&
         std::isfinite(s.y2) && std::isfinite(s.y3) && std::isfinite(s.residual);
}
bool finite(const DistanceSolution& s) {
  return finite(s.distances) && std::isfinite(s.y2) && std::isfinite(s.y3) && std::isfinite(s.residual);
}
bool finite(const LeastSquaresSolution& s) {
  return s.R.allFinite() && s.t.allFinite() && s.center.allFinite() && std::isfinite(s.residual) &&
         std::isfinite(s.cost) && (!s.rms_px || std::isfinite(*s.rms_px));
}
bool finite(const Family& f) {
  return f.line_point.allFinite() && f.line_direction.allFinite() && f.circle_center.allFinite() &&
         std::isfinite(f.circle_radius) && finite(f.distances);
}
template <class S>
bool all_finite(const std::vector<S>& solutions) {
  return std::all_of(solutions.begin(), solutions.end(), [](const S& s) { return finite(s); });
}

// Input near the ends of double's range can overflow on the way (squares of coordinates near
// 1e154, say): an answer with an infinity or a NaN in it is an error, never an OK.
Error overflow(const std::string& what) {
  return {Status::not_finite, what + " overflows to infinity or NaN: the input's magnitudes are too extreme for double "
                                     "precision; scale the coordinates towards 1"};
}

Error overflow_error(const Result& r) {
  const char* where = !all_finite(r.distance.solutions)    ? "a distance solution"
                      : !all_finite(r.rotation.solutions)   ? "a rotation solution"
                      : !all_finite(r.orthogonal.solutions) ? "an orthogonal solution"
                      : !all_finite(r.least_squares)        ? "a least-squares solution"
                      : r.family && !finite(*r.family)      ? "the collinear family"
                                                            : nullptr;
  return where ? overflow(where) : Error{};
}

}  // namespace

Outcome<Result> solve(const Normalized& p, const Options& options) {
  using O = Outcome<Result>;
  Result result;
  result.configuration = classify(p, options);
  if (Error e = detail::coincidence_error(p, options.tolerance); e.status != Status::ok)
    return O::failure(e.status, e.message);
  Outcome<Result> out = p.n == 3 ? solve_p3p(p, options, std::move(result)) : detail::solve_pnp(p, options, std::move(result));
  if (out.ok())
    if (Error e = overflow_error(out.value); e.status != Status::ok) return O::failure(e.status, e.message);
  if (out.ok()) {
    // Half the digits lost: an answer to be read with care (1 / sqrt(eps), about 6.7e7).
    Configuration& c = out.value.configuration;
    if (c.condition_number > 1 / std::sqrt(std::numeric_limits<double>::epsilon()) && !c.ill_conditioned) {
      c.ill_conditioned = true;
      c.notes.push_back("The problem is ill-conditioned (condition number " + std::to_string(c.condition_number) +
                        "): near a degenerate configuration, such as the danger cylinder, about half the digits "
                        "of the solutions are lost.");
    }
  }
  return out;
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

Outcome<LeastSquaresSolution> solve_least_squares(const Problem& problem, const Options& options) {
  using O = Outcome<LeastSquaresSolution>;
  // The rays without the n x n matrices: nothing on this route looks at every pair.
  const Outcome<Normalized> p = detail::normalize_rays(problem, options);
  if (!p.ok()) return O::failure(p.error.status, p.error.message);
  if (p.value.n < 4)
    return O::failure(Status::invalid_count,
                      "the least-squares route needs at least 4 points; got " + std::to_string(p.value.n));
  Outcome<LeastSquaresSolution> out = detail::least_squares_route(p.value, options);
  if (out.ok() && !finite(out.value)) {
    const Error e = overflow("the least-squares solution");
    return O::failure(e.status, e.message);
  }
  return out;
}

}  // namespace pnpkit
