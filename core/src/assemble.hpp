// Step 5 of the pipeline, shared by the routes: solutions under Def 1, 2 and 3 from poses and
// distances, with their labels.
#ifndef PNPKIT_ASSEMBLE_HPP
#define PNPKIT_ASSEMBLE_HPP

#include <array>
#include <vector>

#include "p3p_depth_ratio.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit::detail {

// The data of (2.1) for points i, j, k (0-based): q_ij from the unit bearings where there are any.
p3p::TripleData triple_data(const Normalized& p, const std::array<int, 3>& index);

// A Def 2 or Def 3 solution from a pose: depths, distances, ratios y2 = x2/x1 and y3 = x3/x1, the
// ray-angle residual over every point, and the case of the sub-problem M1M2M3.
PoseSolution make_pose(const Normalized& p, const Pose& pose, int det, double tolerance);

// A Def 1 solution from distances X_i of every point: residual over every pair, ratios, case.
DistanceSolution make_distance(const Normalized& p, const std::vector<double>& X, double tolerance);

// Largest relative violation of (2.1), |X_i^2 + X_j^2 - 2 X_i X_j cos theta_ij - d_ij^2| / d_ij^2,
// over every pair.
double distance_residual(const Normalized& p, const std::vector<double>& X);

// An error for coincident control points, or for coincident rays where they make the problem
// degenerate (n = 3: two points on one ray), else ok.
Error coincidence_error(const Normalized& p, double tolerance);

// The route for n >= 4 (Sections 3, 4, 5.2 and 6). result already carries the classification.
Outcome<Result> solve_pnp(const Normalized& p, const Options& options, Result result);
// The least-squares route alone for n >= 4 points (solve_least_squares): the starts of the route
// solve_pnp would take, and only the one that fits every point best refined. p needs no n x n matrices.
Outcome<LeastSquaresSolution> least_squares_route(const Normalized& p, const Options& options);

}  // namespace pnpkit::detail

#endif
