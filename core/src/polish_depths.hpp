// Polishing a P3P solution on the original equations.
//
// Equation (2.1), X_i^2 + X_j^2 - 2 X_i X_j cos(theta_ij) = d_ij^2 for the pairs 12, 13, 23, is
// (3.4) written in distances along unit rays (Result 1: X_i = x_i |m_i|). Newton's method on
// this square 3x3 system converges quadratically to a simple solution from a start in its basin,
// which is what makes the elimination's ill-conditioned steps (near double roots of the quartic)
// harmless: they only have to land in the basin.
#ifndef PNPKIT_POLISH_DEPTHS_HPP
#define PNPKIT_POLISH_DEPTHS_HPP

#include <Eigen/Core>

namespace pnpkit::p3p {

// The data of (2.1) for one triple: cosines c12, c13, c23 and distances d12, d13, d23.
struct TripleData {
  double c12, c13, c23;
  double d12, d13, d23;
};

// Largest relative violation of (2.1): max |f_ij| / d_ij^2.
double relative_residual(const TripleData& data, const Eigen::Vector3d& X);

struct Polished {
  Eigen::Vector3d X;      // the iterate with the smallest residual
  double residual;        // its relative_residual
  double error_estimate;  // the size of the Newton step taken from it: a forward-error estimate
};

// Newton steps from X until the step is at rounding level (at most max_iterations). Starts far
// from a solution, or near a double one (danger cylinder), need many steps; most take 3-5.
Polished polish_distances(const TripleData& data, Eigen::Vector3d X, int max_iterations = 30);

}  // namespace pnpkit::p3p

#endif
