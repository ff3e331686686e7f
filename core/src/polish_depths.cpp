#include "polish_depths.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pnpkit::p3p {

namespace {

double f(double xi, double xj, double q, double d) { return (xi - xj) * (xi - xj) + q * xi * xj - d * d; }

Eigen::Vector3d equations(const TripleData& q, const Eigen::Vector3d& X) {
  return {f(X[0], X[1], q.q12, q.d12), f(X[0], X[2], q.q13, q.d13), f(X[1], X[2], q.q23, q.d23)};
}

Eigen::Matrix3d jacobian(const TripleData& q, const Eigen::Vector3d& X) {
  // d f_ij / d X_i = 2 (X_i - X_j) + q_ij X_j.
  const auto dfi = [](double xi, double xj, double qij) { return 2 * (xi - xj) + qij * xj; };
  Eigen::Matrix3d J;
  J << dfi(X[0], X[1], q.q12), dfi(X[1], X[0], q.q12), 0,
       dfi(X[0], X[2], q.q13), 0, dfi(X[2], X[0], q.q13),
       0, dfi(X[1], X[2], q.q23), dfi(X[2], X[1], q.q23);
  return J;
}

// The Newton step J^-1 f at X; false where J is singular (on the danger cylinder). The inverse is
// Eigen's closed form (cofactors), several times cheaper than a pivoted LU for 3x3: its error is
// of the same order, kappa eps, and Newton's iteration corrects an inexact step, since the
// accuracy it reaches is set by how well the equations are evaluated, not by the solve.
bool newton_step(const TripleData& q, const Eigen::Vector3d& X, Eigen::Vector3d& step) {
  Eigen::Matrix3d inverse;
  bool invertible = false;
  jacobian(q, X).computeInverseWithCheck(inverse, invertible, 0.0);
  if (!invertible) return false;
  step = inverse * equations(q, X);
  return step.allFinite();
}

}  // namespace

TripleData triple_from_cosines(double c12, double c13, double c23, double d12, double d13, double d23) {
  return {c12, c13, c23, 2 * (1 - c12), 2 * (1 - c13), 2 * (1 - c23), d12, d13, d23};
}

double relative_residual(const TripleData& q, const Eigen::Vector3d& X) {
  const Eigen::Vector3d r = equations(q, X);
  return std::max({std::abs(r[0]) / (q.d12 * q.d12), std::abs(r[1]) / (q.d13 * q.d13), std::abs(r[2]) / (q.d23 * q.d23)});
}

double condition_number(const TripleData& q, const Eigen::Vector3d& X) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(jacobian(q, X));
  const Eigen::Vector3d sv = svd.singularValues();
  return sv[2] > 0 ? sv[0] / sv[2] : std::numeric_limits<double>::infinity();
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
  // The equations cannot be evaluated closer to zero than rounding, a few eps d_max^2, so X is
  // known no better than |J^-1| times that: eps-level where J is well conditioned, O(sqrt eps)
  // near a double solution (the danger cylinder, or collinear points), where J is near singular.
  const double d_max = std::max({q.d12, q.d13, q.d23});
  const double floor = 8 * kEps * d_max * d_max;
  Eigen::Matrix3d inverse;
  bool invertible = false;
  jacobian(q, best.X).computeInverseWithCheck(inverse, invertible, 0.0);
  const double rounding_error = invertible ? inverse.cwiseAbs().rowwise().sum().maxCoeff() * floor : std::sqrt(floor);
  if (!(best.error_estimate < kUnknown)) best.error_estimate = 0;
  best.error_estimate = std::max(best.error_estimate, std::isfinite(rounding_error) ? rounding_error : std::sqrt(floor));
  // Both first-order estimates blow up near a double solution, where J is near singular and a
  // Newton step from an iterate that already fits can be the size of the triangle. There the
  // equations (quadratics, second derivatives O(1)) bound the error to second order instead:
  // |f| ~ |dX|^2, so dX ~ sqrt(|f|). Without this cap two distinct solutions near the danger
  // cylinder passed for one, and the true one was lost.
  const double second_order = 4 * std::sqrt(std::max(floor, best.residual * d_max * d_max));
  best.error_estimate = std::min(best.error_estimate, second_order);
  return best;
}

namespace {

// newton_step for the fast path. J = [a1 a2 0; b1 0 b3; 0 c2 c3] (f_ij depends on X_i and X_j only),
// and Cramer's rule on that pattern is a few products where the general 3x3 inverse is several
// times more; its error is of the same order, kappa eps, which the next step corrects.
bool sparse_newton_step(const TripleData& q, const Eigen::Vector3d& X, Eigen::Vector3d& step) {
  const double x1 = X[0], x2 = X[1], x3 = X[2];
  const double a1 = 2 * (x1 - x2) + q.q12 * x2, a2 = 2 * (x2 - x1) + q.q12 * x1;
  const double b1 = 2 * (x1 - x3) + q.q13 * x3, b3 = 2 * (x3 - x1) + q.q13 * x1;
  const double c2 = 2 * (x2 - x3) + q.q23 * x3, c3 = 2 * (x3 - x2) + q.q23 * x2;
  const double det = -(a1 * b3 * c2 + a2 * b1 * c3);
  if (det == 0) return false;
  const double f0 = f(x1, x2, q.q12, q.d12), f1 = f(x1, x3, q.q13, q.d13), f2 = f(x2, x3, q.q23, q.d23);
  const double inverse_det = 1 / det;  // one division, not three
  step = Eigen::Vector3d(-b3 * c2 * f0 - a2 * c3 * f1 + a2 * b3 * f2, -b1 * c3 * f0 + a1 * c3 * f1 - a1 * b3 * f2,
                         b1 * c2 * f0 - a1 * c2 * f1 - a2 * b1 * f2) * inverse_det;
  return step.allFinite();
}

}  // namespace

bool newton_polish(const TripleData& q, Eigen::Vector3d& X, int max_steps, double tolerance) {
  bool converged = false;
  for (int it = 0; it < max_steps && !converged; ++it) {
    Eigen::Vector3d step;
    if (!sparse_newton_step(q, X, step)) break;
    X -= step;
    converged = step.cwiseAbs().maxCoeff() <= 1e-10 * X.cwiseAbs().maxCoeff();
  }
  // Slow convergence means a near-singular J (the danger cylinder): X may fit (2.1) and still be
  // off by sqrt(tolerance), so the caller is told to hand the problem to the exact route.
  if (!converged) return false;
  // relative_residual(q, X) <= tolerance, without its three divisions.
  const Eigen::Vector3d r = equations(q, X);
  return std::abs(r[0]) <= tolerance * (q.d12 * q.d12) && std::abs(r[1]) <= tolerance * (q.d13 * q.d13) &&
         std::abs(r[2]) <= tolerance * (q.d23 * q.d23);
}

}  // namespace pnpkit::p3p
