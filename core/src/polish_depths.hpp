// The data of one P3P triple, and polishing a solution on the original equations.
//
// Equation (2.1), X_i^2 + X_j^2 - 2 X_i X_j cos(theta_ij) = d_ij^2 for the pairs 12, 13, 23, is
// (3.4) written in distances along unit rays (Result 1: X_i = x_i |m_i|). It is evaluated as
//     f_ij = (X_i - X_j)^2 + q_ij X_i X_j - d_ij^2,   q_ij = |b_i - b_j|^2 = 2 (1 - cos theta_ij)
// with q_ij taken from the unit bearings b_i themselves: for a small, distant triangle the terms of
// the first form are ~X^2 and cancel down to ~d^2, so it would lose the digits X^2 / d^2.
// Newton's method on this square 3x3 system converges quadratically to a simple solution from a
// start in its basin, which is what makes the elimination's ill-conditioned steps harmless: they
// only have to land in the basin.
#ifndef PNPKIT_POLISH_DEPTHS_HPP
#define PNPKIT_POLISH_DEPTHS_HPP

#include <Eigen/Core>

#include <array>

namespace pnpkit::p3p {

struct TripleData {
  double c12, c13, c23;  // cos theta_ij
  double q12, q13, q23;  // |b_i - b_j|^2 = 2 (1 - cos theta_ij), computed without cancellation
  double d12, d13, d23;  // |M_i - M_j|
};

// From unit bearings: the q_ij are computed from b_i - b_j directly. Inline: the fast P3P calls it.
inline TripleData triple_from_bearings(const std::array<Eigen::Vector3d, 3>& b, double d12, double d13, double d23) {
  return {b[0].dot(b[1]), b[0].dot(b[2]), b[1].dot(b[2]),
          (b[0] - b[1]).squaredNorm(), (b[0] - b[2]).squaredNorm(), (b[1] - b[2]).squaredNorm(),
          d12, d13, d23};
}
// From cosines alone (the distance-based definition posed directly).
TripleData triple_from_cosines(double c12, double c13, double c23, double d12, double d13, double d23);

// Largest relative violation of (2.1): max |f_ij| / d_ij^2.
double relative_residual(const TripleData& data, const Eigen::Vector3d& X);

// The condition number of (2.1)'s Jacobian at X: 1 is perfect; it is infinite on the danger
// cylinder, where two solutions merge.
double condition_number(const TripleData& data, const Eigen::Vector3d& X);

struct Polished {
  Eigen::Vector3d X;      // the iterate with the smallest residual
  double residual;        // its relative_residual
  double error_estimate;  // forward-error estimate: the last Newton step, or the rounding floor
                          // amplified by |J^-1|, whichever is larger, capped by the second-order
                          // bound sqrt(|f|) that holds near a double solution
};

// Newton steps from X until the step is at rounding level (at most max_iterations). Starts far
// from a solution, or near a double one (danger cylinder), need many steps; most take 3-5.
Polished polish_distances(const TripleData& data, Eigen::Vector3d X, int max_iterations = 30);

// The fast path's polish: at most max_steps Newton steps on X in place, stopping after a step below
// 1e-10 |X| (quadratic convergence leaves rounding-level error after it), without
// polish_distances' best-iterate bookkeeping and error estimate. True when a step fell below that
// bound and the final X has a relative_residual within tolerance (NaN is not).
bool newton_polish(const TripleData& data, Eigen::Vector3d& X, int max_steps, double tolerance);

}  // namespace pnpkit::p3p

#endif
