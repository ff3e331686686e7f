#include "polish_depths.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pnpkit::p3p {

namespace {
Eigen::Vector3d equations(const TripleData& q, const Eigen::Vector3d& X) {
  return {X[0] * X[0] + X[1] * X[1] - 2 * q.c12 * X[0] * X[1] - q.d12 * q.d12,
          X[0] * X[0] + X[2] * X[2] - 2 * q.c13 * X[0] * X[2] - q.d13 * q.d13,
          X[1] * X[1] + X[2] * X[2] - 2 * q.c23 * X[1] * X[2] - q.d23 * q.d23};
}
}  // namespace

double relative_residual(const TripleData& q, const Eigen::Vector3d& X) {
  const Eigen::Vector3d f = equations(q, X);
  return std::max({std::abs(f[0]) / (q.d12 * q.d12), std::abs(f[1]) / (q.d13 * q.d13),
                   std::abs(f[2]) / (q.d23 * q.d23)});
}

Eigen::Vector3d polish_distances(const TripleData& q, Eigen::Vector3d X, int max_iterations) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  Eigen::Vector3d best = X;
  double best_residual = relative_residual(q, X);
  for (int it = 0; it < max_iterations && best_residual > 0; ++it) {
    Eigen::Matrix3d J;
    J << 2 * (X[0] - q.c12 * X[1]), 2 * (X[1] - q.c12 * X[0]), 0,
         2 * (X[0] - q.c13 * X[2]), 0, 2 * (X[2] - q.c13 * X[0]),
         0, 2 * (X[1] - q.c23 * X[2]), 2 * (X[2] - q.c23 * X[1]);
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(J);
    if (!(std::abs(lu.determinant()) > 0)) break;  // on the danger cylinder J is singular
    const Eigen::Vector3d step = lu.solve(equations(q, X));
    if (!step.allFinite()) break;
    X -= step;
    const double r = relative_residual(q, X);
    if (r < best_residual) {
      best_residual = r;
      best = X;
    }
    if (step.norm() <= 4 * kEps * X.norm()) break;
  }
  return best;
}

}  // namespace pnpkit::p3p
