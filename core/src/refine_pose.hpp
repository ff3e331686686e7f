// Least-squares refinement of a pose on the reprojection error (n >= 4, noisy data).
//
// Levenberg-Marquardt on SO(3) x R^3: R <- exp([w]x) R, t <- t + dt, minimizing the sum of squared
// reprojection errors. The error model follows the input: pixels with intrinsics K, the normalized
// image plane for normalized points, and the tangent-plane angle for bearings (which may point
// backwards, where a projection to z = 1 would not exist).
#ifndef PNPKIT_REFINE_POSE_HPP
#define PNPKIT_REFINE_POSE_HPP

#include <optional>
#include <vector>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::refine {

struct Refined {
  Pose pose;
  double cost = 0;       // sum of squared reprojection errors at pose
  double residual = 0;   // largest angle between m_i and R M_i + t (radians)
  int invalid = 0;       // points without a residual at pose (behind the camera, or at its centre)
  int iterations = 0;
  bool converged = false;
};

inline constexpr int kMaxIterations = 50;

// Refines start on every point of p (which must have object points).
Refined refine_pose(const Normalized& p, const Pose& start, int max_iterations = kMaxIterations);

// The reprojection cost of a pose under p's error model, and the rms in pixels where p has pixels.
double reprojection_cost(const Normalized& p, const Pose& pose);

// The least-squares set: refines every start (rotations only, det +1), drops starts whose
// refinement puts a point behind the camera (for image input) or does not converge, merges
// refinements that reach the same minimum, and sorts by cost, best first.
std::vector<LeastSquaresSolution> least_squares(const Normalized& p, const std::vector<Pose>& starts);

// The O(n) route's minimum: only the start that fits the points best is refined (judged on the
// spread sample that refinement starts on, for large n). nullopt when there is no start or its
// refinement does not converge with every point in front of the camera.
std::optional<LeastSquaresSolution> least_squares_from_best_start(const Normalized& p, const std::vector<Pose>& starts);

}  // namespace pnpkit::refine

#endif
