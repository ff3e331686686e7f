// Step 4 for n >= 4 (Sections 3, 4 and 6 of the paper): pick the route by the configuration.
//   general:   the 8 Def 3 candidates of a well-conditioned triple (its P3P rotations and their
//              reflections across its plane) are kept when they fit every point (Theorem 2 and
//              Section 4); n >= 6 adds the DLT of (3.2). Def 2 is the det +1 part, Def 1 the
//              distances of the Def 3 set (Theorem 2), and Result 3's mirror pair is reported.
//   coplanar:  the linear solution of Theorem 5 and its reflection across the plane.
//   collinear: the family of Theorem 6.
// Every route also refines its candidates on the reprojection error: the least-squares set.
#include <algorithm>
#include <cmath>
#include <string>

#include "assemble.hpp"
#include "classify.hpp"
#include "geometry.hpp"
#include "linear_pose.hpp"
#include "refine_pose.hpp"

namespace pnpkit::detail {

namespace {

struct Bounds {
  std::optional<int> distance, rotation, orthogonal;
};

// Theorem 4 for points in general position; Theorems 5 and 6 for the degenerate ones.
Bounds bounds_for(PointConfiguration points, int n) {
  switch (points) {
    case PointConfiguration::coplanar: return {1, 1, 2};
    case PointConfiguration::collinear: return {1, std::nullopt, std::nullopt};
    default: return n == 4 ? Bounds{5, 4, 5} : Bounds{4, 4, 4};
  }
}

// The triple whose P3P candidates are the most reliable: the largest product of its shape (2 area
// over the longest side squared) and the volume its unit rays span. Looks at every triple of the
// first points and of the extreme ones, so the cost stays bounded for large n.
std::array<int, 3> choose_triple(const Normalized& p, double tolerance) {
  std::vector<int> pool;
  for (int i = 0; i < std::min(p.n, 10); ++i) pool.push_back(i);
  // The extremes: farthest from M1, then farthest from that line, then from that plane.
  const auto farthest = [&](auto&& measure) {
    int best = 0;
    double value = -1;
    for (int i = 0; i < p.n; ++i)
      if (const double v = measure(p.object_points[i]); v > value) { value = v; best = i; }
    return best;
  };
  const Vec3& a = p.object_points[0];
  const int b = farthest([&](const Vec3& m) { return (m - a).squaredNorm(); });
  const Vec3 ab = (p.object_points[b] - a).normalized();
  const int c = farthest([&](const Vec3& m) { return ((m - a) - ab.dot(m - a) * ab).squaredNorm(); });
  const Vec3 normal = ab.cross(p.object_points[c] - a).normalized();
  const int d = farthest([&](const Vec3& m) { return std::abs(normal.dot(m - a)); });
  for (int extra : {b, c, d})
    if (std::find(pool.begin(), pool.end(), extra) == pool.end()) pool.push_back(extra);

  std::array<int, 3> best{0, 1, 2};
  double best_score = -1;
  for (size_t i = 0; i < pool.size(); ++i)
    for (size_t j = i + 1; j < pool.size(); ++j)
      for (size_t k = j + 1; k < pool.size(); ++k) {
        const int u = pool[i], v = pool[j], w = pool[k];
        const double spread = std::abs(p.bearings[u].dot(p.bearings[v].cross(p.bearings[w])));
        // shape is at most sqrt(3) / 2 (equilateral), so a spread below the best score cannot win.
        if (spread <= tolerance || spread <= best_score) continue;
        const double shape = geometry::collinearity(p.object_points[u], p.object_points[v], p.object_points[w]);
        if (shape <= tolerance) continue;
        if (shape * spread > best_score) {
          best_score = shape * spread;
          best = {std::min({u, v, w}), u + v + w - std::min({u, v, w}) - std::max({u, v, w}), std::max({u, v, w})};
        }
      }
  return best;
}

std::vector<Vec3> pick(const std::vector<Vec3>& all, const std::array<int, 3>& index) {
  return {all[index[0]], all[index[1]], all[index[2]]};
}

// A Def 3 candidate: a pose and whether it is a rotation (+1) or a reflection (-1).
struct Candidate {
  Pose pose;
  int det;
};

// The P3P candidates of a triple: each rotation and its reflection across the triple's plane.
std::vector<Candidate> triple_candidates(const Normalized& p, const std::array<int, 3>& triple, double tolerance,
                                         Configuration& configuration) {
  const p3p::TripleData q = triple_data(p, triple);
  const p3p::DistanceSolutions found = p3p::solve_distances(q, tolerance);
  const std::vector<Vec3> points = pick(p.object_points, triple), rays = pick(p.rays, triple);
  const std::array<Vec3, 3> plane{points[0], points[1], points[2]};
  std::vector<Candidate> out;
  for (int k = 0; k < found.count; ++k) {
    const Eigen::Vector3d& X = found.X[k];
    configuration.condition_number = std::max(configuration.condition_number, p3p::condition_number(q, X));
    const Outcome<Pose> pose = pose_from_depths(points, rays, depths_from_distances(rays, {X[0], X[1], X[2]}));
    if (!pose.ok()) continue;
    out.push_back({pose.value, +1});
    out.push_back({mirror_pose(plane, pose.value), -1});
  }
  return out;
}

// Polishes a candidate on every point. A reflection (det -1) is refined as the rotation R H of the
// points reflected across its plane (H M), which is the same camera.
Pose polish(const Normalized& p, const Candidate& c, const std::array<Vec3, 3>& plane) {
  if (c.det > 0) return refine::refine_pose(p, c.pose).pose;
  const Vec3 n = geometry::triangle_normal(plane[0], plane[1], plane[2]);
  const Mat3 H = Mat3::Identity() - 2 * n * n.transpose();
  const Vec3 shift = 2 * n.dot(plane[0]) * n;  // the reflection is M -> H M + shift
  Normalized reflected = p;
  for (Vec3& m : reflected.object_points) m = H * m + shift;
  // R' M + t' = (R' H)(H M + shift) + t' - R' H shift, and R' H is a rotation.
  const Pose as_rotation{c.pose.R * H, c.pose.t - c.pose.R * H * shift};
  const Pose refined = refine::refine_pose(reflected, as_rotation).pose;
  return {refined.R * H, refined.t + refined.R * shift};
}

bool same_pose(const Pose& a, const Pose& b, double tolerance) {
  const double scale = std::max({1.0, a.t.norm(), b.t.norm()});
  return (a.R - b.R).cwiseAbs().maxCoeff() <= tolerance && (a.t - b.t).norm() <= tolerance * scale;
}

// Fills the three sets from the exact solutions (rotations and reflections). mirror_of links a
// rotation and a reflection that are each other's reflection across the plane M1M2M3 (the user's
// first three points), whichever triple produced them.
void fill_sets(const Normalized& p, const Options& options, const std::vector<Candidate>& exact, Result& result) {
  std::vector<PoseSolution> rotations, orthogonal;
  const std::array<Vec3, 3> first{p.object_points[0], p.object_points[1], p.object_points[2]};
  const bool has_plane = geometry::collinearity(first[0], first[1], first[2]) > options.tolerance;
  for (const Candidate& c : exact) orthogonal.push_back(make_pose(p, c.pose, c.det, options.tolerance));
  for (size_t a = 0; a < exact.size() && has_plane; ++a) {
    if (exact[a].det < 0) continue;
    const Pose twin = mirror_pose(first, exact[a].pose);
    for (size_t b = 0; b < exact.size(); ++b)
      if (exact[b].det < 0 && same_pose(twin, exact[b].pose, 1e3 * options.tolerance)) {
        orthogonal[a].mirror_of = static_cast<int>(b);
        orthogonal[b].mirror_of = static_cast<int>(a);
      }
  }
  for (PoseSolution s : orthogonal)
    if (s.det > 0) {
      s.mirror_of = -1;
      rotations.push_back(s);
    }

  if (options.orthogonal) result.orthogonal.solutions = orthogonal;
  if (options.rotation) result.rotation.solutions = rotations;
  if (options.distance)
    for (const PoseSolution& s : orthogonal) {
      // Theorem 2: for n >= 4 the Def 1 solutions are the distances of the Def 3 ones.
      bool known = false;
      for (const DistanceSolution& d : result.distance.solutions) {
        double gap = 0;
        for (int i = 0; i < p.n; ++i) gap = std::max(gap, std::abs(d.distances[i] - s.distances[i]) / s.distances[i]);
        known = known || gap <= options.tolerance;
      }
      if (!known) result.distance.solutions.push_back(make_distance(p, s.distances, options.tolerance));
    }

  // Result 3: a rotation and its reflection across M1M2M3 that both fit every point.
  for (size_t a = 0; a < orthogonal.size(); ++a) {
    if (orthogonal[a].det < 0 || orthogonal[a].mirror_of < 0) continue;
    MirrorPair pair;
    int rank = 0;  // its index among the rotations
    for (size_t b = 0; b < a; ++b) rank += orthogonal[b].det > 0;
    // Indices into the sets the result holds: -1 for a set that was not asked for.
    if (options.orthogonal) pair.orthogonal = {static_cast<int>(a), orthogonal[a].mirror_of};
    pair.rotation = options.rotation ? rank : -1;
    const Vec3 O = orthogonal[a].center, O2 = orthogonal[orthogonal[a].mirror_of].center;
    const Vec3 axis = (O2 - O).normalized();
    for (int j = 3; j < p.n; ++j) {
      const Vec3 v = p.object_points[j] - O;
      pair.line_distance = std::max(pair.line_distance, (v - axis.dot(v) * axis).norm() / (O2 - O).norm());
      for (int k = j + 1; k < p.n; ++k)
        pair.image_spread = std::max(pair.image_spread, geometry::angle_between(p.rays[j], p.rays[k]));
    }
    pair.only_solutions = orthogonal.size() == 2;
    result.mirror_pair = pair;
    break;
  }
}

void cap_at_bounds(Result& result) {
  const auto over = [](const auto& set) { return set.upper_bound && set.count() > *set.upper_bound; };
  if (over(result.distance) || over(result.rotation) || over(result.orthogonal)) {
    // Only near a degenerate configuration can tolerance admit more than the paper allows.
    result.configuration.ill_conditioned = true;
    result.configuration.notes.push_back(
        "More solutions fit within tolerance than the paper's bound allows: the configuration is near a degenerate "
        "one, and some of these are near-solutions. Lower the tolerance to separate them.");
  }
}

Outcome<Result> general_route(const Normalized& p, const Options& options, Result result) {
  const double tol = options.tolerance;
  const std::array<int, 3> triple = choose_triple(p, tol);
  result.configuration.triple = triple;
  const std::vector<Vec3> points = pick(p.object_points, triple);
  const std::array<Vec3, 3> plane{points[0], points[1], points[2]};
  std::vector<Candidate> candidates = triple_candidates(p, triple, tol, result.configuration);

  std::vector<Pose> starts;
  for (const Candidate& c : candidates)
    if (c.det > 0) starts.push_back(c.pose);
  if (p.n >= 6)
    if (const Outcome<Pose> dlt = linear::solve_dlt(p); dlt.ok()) {
      starts.push_back(dlt.value);
      candidates.push_back({dlt.value, +1});
    }

  // Exact solutions: candidates that fit every point, after polishing on every point. Rounding in
  // the triple's solve leaves misfits far below sqrt(tolerance); a larger misfit is noise or a
  // wrong candidate, which polishing could not bring within tolerance, so it is not tried.
  std::vector<Candidate> exact;
  for (const Candidate& c : candidates) {
    Candidate polished = c;
    const double misfit = ray_angle_residual(p.object_points, p.rays, c.pose.R, c.pose.t);
    if (misfit > std::sqrt(tol)) continue;
    if (misfit > tol) {
      polished.pose = polish(p, c, plane);
      if (!(ray_angle_residual(p.object_points, p.rays, polished.pose.R, polished.pose.t) <= tol)) continue;
    }
    bool known = false;
    for (const Candidate& e : exact) known = known || (e.det == polished.det && same_pose(e.pose, polished.pose, 1e3 * tol));
    if (!known) exact.push_back(polished);
  }
  fill_sets(p, options, exact, result);
  cap_at_bounds(result);
  result.has_least_squares = true;
  result.least_squares = refine::least_squares(p, starts);
  return Outcome<Result>{result, {}};
}

Outcome<Result> coplanar_route(const Normalized& p, const Options& options, Result result) {
  using O = Outcome<Result>;
  if (const auto triple = collinear_triple(p, options.tolerance))
    return O::failure(Status::degenerate_configuration,
                      "object_points[" + std::to_string((*triple)[0]) + "], [" + std::to_string((*triple)[1]) + "] and [" +
                          std::to_string((*triple)[2]) +
                          "] are collinear: the coplanar solution (Theorem 5) needs no three collinear points");
  const Outcome<Pose> linear = linear::solve_coplanar(p);
  if (!linear.ok()) return O::failure(linear.error.status, linear.error.message);
  const std::array<int, 3> triple = choose_triple(p, options.tolerance);
  result.configuration.triple = triple;
  const std::vector<Vec3> points = pick(p.object_points, triple);
  const std::array<Vec3, 3> plane{points[0], points[1], points[2]};

  std::vector<Pose> starts{linear.value};
  if (const auto twin = linear::planar_ambiguity_twin(p, linear.value)) starts.push_back(*twin);
  const Pose polished = refine::refine_pose(p, linear.value).pose;
  std::vector<Candidate> exact;
  if (ray_angle_residual(p.object_points, p.rays, polished.R, polished.t) <= options.tolerance) {
    // Theorem 5: the reflection across the plane of the points fits them all as well, exactly for
    // exactly coplanar points; within the tolerance it is checked like every solution (a triple
    // near a line gave a plane 0.29 rad off, found by fuzzing).
    exact.push_back({polished, +1});
    const Pose reflection = mirror_pose(plane, polished);
    if (ray_angle_residual(p.object_points, p.rays, reflection.R, reflection.t) <= options.tolerance)
      exact.push_back({reflection, -1});
  }
  fill_sets(p, options, exact, result);
  result.mirror_pair.reset();  // every point is in the plane: the twin is Theorem 5's, not Result 3's
  result.has_least_squares = true;
  result.least_squares = refine::least_squares(p, starts);
  return O{result, {}};
}

Outcome<Result> collinear_route(const Normalized& p, const Options& options, Result result) {
  using O = Outcome<Result>;
  const Outcome<Family> family = linear::collinear_family(p);
  if (!family.ok()) return O::failure(family.error.status, family.error.message);
  result.family = family.value;
  const DistanceSolution d = make_distance(p, family.value.distances, options.tolerance);
  if (options.distance && d.residual <= options.tolerance) result.distance.solutions.push_back(d);
  // The least-squares minima form the same circle; none is singled out.
  result.has_least_squares = true;
  return O{result, {}};
}

}  // namespace

Outcome<LeastSquaresSolution> least_squares_route(const Normalized& p, const Options& options) {
  using O = Outcome<LeastSquaresSolution>;
  Configuration configuration;
  classify_points(p, options.tolerance, configuration);
  std::vector<Pose> starts;
  if (configuration.points == PointConfiguration::collinear) {
    return O::failure(Status::degenerate_configuration,
                      "the control points are collinear: the least-squares minima form a circle about their line "
                      "(Theorem 6), and none is singled out");
  } else if (configuration.points == PointConfiguration::coplanar) {
    const Outcome<Pose> linear = linear::solve_coplanar(p);
    if (!linear.ok()) return O::failure(linear.error.status, linear.error.message);
    starts.push_back(linear.value);
    if (const auto twin = linear::planar_ambiguity_twin(p, linear.value)) starts.push_back(*twin);
  } else {
    // Only the rotations are starts, so the fast P3P serves: no classification, no reflections.
    const std::array<int, 3> triple = choose_triple(p, options.tolerance);
    P3PPoses poses;
    if (p3p_poses({p.object_points[triple[0]], p.object_points[triple[1]], p.object_points[triple[2]]},
                  {p.rays[triple[0]], p.rays[triple[1]], p.rays[triple[2]]}, poses) == Status::ok)
      for (int k = 0; k < poses.count; ++k) starts.push_back({poses.R[k], poses.t[k]});
    if (starts.empty() && p.n >= 6)
      if (const Outcome<Pose> dlt = linear::solve_dlt(p); dlt.ok()) starts.push_back(dlt.value);
  }
  // Refining every start on every point is what the exact route spends its time on; the start with
  // the lowest reprojection cost is almost always in the basin of the best minimum, so it alone is.
  const std::optional<LeastSquaresSolution> found = refine::least_squares_from_best_start(p, starts);
  if (!found)
    return O::failure(Status::degenerate_configuration,
                      "no pose to refine, or its refinement did not converge in front of the camera");
  return O{*found, {}};
}

Outcome<Result> solve_pnp(const Normalized& p, const Options& options, Result result) {
  using O = Outcome<Result>;
  if (!p.has_points)
    return O::failure(Status::invalid_input,
                      "a distance problem (distances and ray_angles) with n >= 4 is not supported yet: give "
                      "object_points and an image side");
  const Bounds bounds = bounds_for(result.configuration.points, p.n);
  result.distance.requested = options.distance;
  result.rotation.requested = options.rotation;
  result.orthogonal.requested = options.orthogonal;
  result.distance.upper_bound = bounds.distance;
  result.rotation.upper_bound = bounds.rotation;
  result.orthogonal.upper_bound = bounds.orthogonal;
  switch (result.configuration.points) {
    case PointConfiguration::collinear: return collinear_route(p, options, std::move(result));
    case PointConfiguration::coplanar: return coplanar_route(p, options, std::move(result));
    default: return general_route(p, options, std::move(result));
  }
}

}  // namespace pnpkit::detail
