// Roots of the univariate polynomials that the depth-ratio elimination produces.
//
// Roots are the eigenvalues of the balanced companion matrix (a backward-stable method, with
// fixed-size Eigen storage and no heap allocation). In floating point a root of multiplicity m
// moves by O(eps^(1/m)), so a double root may come out as a complex pair. root_candidates
// therefore returns the real part of every root, each polished by Newton's method on the
// polynomial, and the callers verify each candidate on the original equations.
#ifndef PNPKIT_QUARTIC_HPP
#define PNPKIT_QUARTIC_HPP

#include <array>
#include <cstddef>

namespace pnpkit::poly {

// Coefficients in ascending order: c[0] + c[1] y + ... + c[4] y^4.
using Quartic = std::array<double, 5>;

// Real parts of the roots of c, one per conjugate pair (degree at most 4; leading coefficients
// that vanish relative to the largest are dropped). Writes them to roots; returns how many.
int root_candidates(const Quartic& c, std::array<double, 4>& roots);

// The fast path's quartic solver: the real roots of c (c[4] != 0) in closed form, by Ferrari's
// method through the largest root of the resolvent cubic, unpolished (the fast path polishes on (2.1)
// instead). Returns the count (0..4), or -1 where the closed form cannot be trusted and the caller must
// use root_candidates: a leading coefficient that vanishes relative to the others, a resolvent root
// at or near 0 (where the factors are 0/0), a factor with a near-zero discriminant (a near-double
// root, which rounding may have turned complex), two real roots within 1e-4 of each other, a count
// of real roots that the quartic's discriminant contradicts, or anything not finite.
int ferrari_real_roots(const Quartic& c, std::array<double, 4>& roots);

// Roots of a y^2 + b y + c = 0 by the cancellation-free formula; near-real complex pairs give
// their real part once. Returns the count (0..2); a = 0 degrades to the linear case.
int quadratic_roots(double a, double b, double c, std::array<double, 2>& roots);

// c(y) = (y - r)^2 q(y) + remainder: the quotient q (ascending, degree 2) of c by (y - r)^2.
std::array<double, 3> deflate_double_root(const Quartic& c, double r);

double evaluate(const Quartic& c, double y);

// The product of two polynomials in ascending coefficients.
template <size_t P, size_t Q>
std::array<double, P + Q - 1> multiply(const std::array<double, P>& p, const std::array<double, Q>& q) {
  std::array<double, P + Q - 1> out{};
  for (size_t i = 0; i < P; ++i)
    for (size_t j = 0; j < Q; ++j) out[i + j] += p[i] * q[j];
  return out;
}

}  // namespace pnpkit::poly

#endif
