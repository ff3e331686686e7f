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
// The Newton step J^-1 f at X; false where J is singular (on the danger cylinder).
bool newton_step(const TripleData& q, const Eigen::Vector3d& X, Eigen::Vector3d& step) {
  Eigen::Matrix3d J;
  J << 2 * (X[0] - q.c12 * X[1]), 2 * (X[1] - q.c12 * X[0]), 0,
       2 * (X[0] - q.c13 * X[2]), 0, 2 * (X[2] - q.c13 * X[0]),
       0, 2 * (X[1] - q.c23 * X[2]), 2 * (X[2] - q.c23 * X[1]);
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(J);
  if (!(std::abs(lu.determinant()) > 0)) return false;
  step = lu.solve(equations(q, X));
  return step.allFinite();
}

}  // namespace

double relative_residual(const TripleData& q, const Eigen::Vector3d& X) {
  const Eigen::Vector3d f = equations(q, X);
  return std::max({std::abs(f[0]) / (q.d12 * q.d12), std::abs(f[1]) / (q.d13 * q.d13),
                   std::abs(f[2]) / (q.d23 * q.d23)});
}

Polished polish_distances(const TripleData& q, Eigen::Vector3d X, int max_iterations) {
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr double kUnknown = std::numeric_limits<double>::infinity();
  Polished best{X, relative_residual(q, X), kUnknown};
  for (int it = 0; it <= max_iterations; ++it) {
    Eigen::Vector3d step;
    if (!newton_step(q, X, step)) break;
    const double step_size = step.cwiseAbs().maxCoeff();
    if (X == best.X) best.error_estimate = step_size;
    if (it == max_iterations || step_size <= 4 * kEps * X.cwiseAbs().maxCoeff()) break;
    X -= step;
    const double r = relative_residual(q, X);
    if (r <= best.residual) best = {X, r, kUnknown};
  }
  // Where no step could be taken (J singular: a double solution), the error of a double root
  // is of the order of the square root of the residual.
  if (best.error_estimate == kUnknown) best.error_estimate = std::sqrt(best.residual) * best.X.cwiseAbs().maxCoeff();
  return best;
}

}  // namespace pnpkit::p3p
