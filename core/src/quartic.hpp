// Real roots of the univariate polynomials that the depth-ratio elimination produces.
//
// Roots are the eigenvalues of the companion matrix (a backward-stable method, with fixed-size
// Eigen storage and no heap allocation), each then polished by Newton's method on the
// polynomial. A double root perturbed by rounding may come out as a complex pair whose
// imaginary part is of the order of sqrt(machine epsilon); such near-real pairs are returned
// as real candidates, since the callers verify every candidate on the original equations.
#ifndef PNPKIT_QUARTIC_HPP
#define PNPKIT_QUARTIC_HPP

#include <array>

namespace pnpkit::poly {

// Coefficients in ascending order: c[0] + c[1] y + ... + c[4] y^4.
using Quartic = std::array<double, 5>;

// Candidate real roots of c (degree at most 4; leading coefficients that vanish relative to the
// largest are dropped). Writes them to roots and returns how many (at most 4).
int real_roots(const Quartic& c, std::array<double, 4>& roots);

// Roots of a y^2 + b y + c = 0 by the cancellation-free formula; near-real complex pairs give
// their real part once. Returns the count (0..2); a = 0 degrades to the linear case.
int quadratic_roots(double a, double b, double c, std::array<double, 2>& roots);

// c(y) = (y - r)^2 q(y) + remainder: the quotient q (ascending, degree 2) of c by (y - r)^2.
std::array<double, 3> deflate_double_root(const Quartic& c, double r);

double evaluate(const Quartic& c, double y);

}  // namespace pnpkit::poly

#endif
