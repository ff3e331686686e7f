// P3P by the depth-ratio method of Wu & Hu, Section 5.1 (equations (5.2), (5.5), (C1)-(C4)),
// with the typos corrected as in docs/math-notes.md.
//
// Unknowns: the depth ratios y2 = x2/x1, y3 = x3/x1. With unit rays m_i (cosines c_ij),
// u = y2 m2 - m1 and w = y3 m3 - m1, the system (5.5) is
//     u.w   = A |u|^2,     A = (d12^2 + d13^2 - d23^2) / (2 d12^2)
//     |w|^2 = k |u|^2,     k = d13^2 / d12^2
// and x1 = d12 / |u| (5.2). Branches, as in the paper:
//   (i)   m3.u != 0: substituting (C1), y3 = N / (m3.u) with N = A|u|^2 + m1.u, into the second
//         equation gives the quartic E(y2) = N^2 - 2 N (m3.u) c13 + (1 - k|u|^2) (m3.u)^2 = 0.
//   (ii)  m3.u = 0, m3.m2 != 0: y2 = c13 / c23, a double root of E when N vanishes there;
//         y3 from y3^2 - 2 c13 y3 + 1 - k|u|^2 = 0 (C2), up to two solutions sharing y2.
//         The double root is divided out of E and the rest solved as case (i).
//   (iii) m3.m1 = m3.m2 = 0, A != 0: every root of E is double; N(y2) = 0 gives y2 (C3).
//   (iv)  as (iii) with A = 0: y2 = 1 / c12 (C4).
// An equality is taken to hold when it does to within the caller's tolerance, as a cosine.
//
// In every branch y3 is taken from the quadratic (C2), which is the second equation of (5.5) at
// the found y2: (C1)'s quotient would choose one of its two roots, but it is 0/0 at case (ii)
// and loses its digits near it and wherever the roots of E cluster (a small, distant triangle
// has every depth ratio near 1, and E near a multiple of (y2 - 1)^4). Every candidate is
// polished by Newton's method on (2.1), accepted when its relative residual is within tolerance
// and all distances are positive, and merged with another only when the two coincide, to within
// tolerance or their estimated errors.
//
// Assumptions: the three control points are distinct and not collinear, the rays are distinct.
// No heap allocation.
#ifndef PNPKIT_P3P_DEPTH_RATIO_HPP
#define PNPKIT_P3P_DEPTH_RATIO_HPP

#include <array>

#include "pnpkit/pnpkit.hpp"
#include "polish_depths.hpp"
#include "quartic.hpp"

namespace pnpkit::p3p {

// The polynomials of (5.5), for unit rays, in the shifted unknowns z = y2 - 1 and w = y3 - 1, and
// with cos theta_ij = 1 - q_ij / 2. For a small, distant triangle every depth ratio is near 1 and
// every cosine near 1, and the coefficients in y2 would be differences of numbers near 1. Here
// they are built from q_ij = |b_i - b_j|^2 alone, with the O(1) parts cancelled by hand:
//   |u|^2 = q12 + q12 z + z^2,   m1.u = -q12/2 + c12 z,   m3.u = (q13 - q23)/2 + c23 z,
// and, with D = N - m3.u, the quartic E = N^2 - 2 c13 N (m3.u) + (1 - k|u|^2)(m3.u)^2 becomes
//   E = D^2 + q13 N (m3.u) - k |u|^2 (m3.u)^2.
struct Elimination {
  const TripleData& q;
  double A, k;

  explicit Elimination(const TripleData& data)
      : q(data),
        A((data.d12 * data.d12 + data.d13 * data.d13 - data.d23 * data.d23) / (2 * data.d12 * data.d12)),
        k((data.d13 * data.d13) / (data.d12 * data.d12)) {}

  std::array<double, 3> U() const { return {q.q12, q.q12, 1.0}; }  // |u|^2
  // N = A|u|^2 + m1.u
  std::array<double, 3> N_coefficients() const { return {A * q.q12 - q.q12 / 2, A * q.q12 + q.c12, A}; }
  std::array<double, 2> S() const { return {(q.q13 - q.q23) / 2, q.c23}; }  // m3.u

  double u2(double z) const { return q.q12 + (q.q12 + z) * z; }
  double N(double z) const {
    const auto n = N_coefficients();
    return (n[2] * z + n[1]) * z + n[0];
  }

  // D = N - m3.u, whose constant and linear terms are small: c12 - c23 = (q23 - q12) / 2.
  std::array<double, 3> D_coefficients() const {
    return {A * q.q12 - q.q12 / 2 - (q.q13 - q.q23) / 2, A * q.q12 + (q.q23 - q.q12) / 2, A};
  }

  // The products written out, in poly::multiply's order of summation (so the same bits) but
  // without its additions of zero products: this runs once per fast solve.
  poly::Quartic E() const {
    const std::array<double, 3> D = D_coefficients(), n = N_coefficients(), u = U();
    const std::array<double, 2> s = S();
    const double S0 = s[0] * s[0], S1 = s[0] * s[1] + s[1] * s[0], S2 = s[1] * s[1];  // (m3.u)^2
    const double DD[5] = {D[0] * D[0], D[0] * D[1] + D[1] * D[0], D[0] * D[2] + D[1] * D[1] + D[2] * D[0],
                          D[1] * D[2] + D[2] * D[1], D[2] * D[2]};
    const double NS[4] = {n[0] * s[0], n[0] * s[1] + n[1] * s[0], n[1] * s[1] + n[2] * s[0], n[2] * s[1]};
    const double US2[5] = {u[0] * S0, u[0] * S1 + u[1] * S0, u[0] * S2 + u[1] * S1 + u[2] * S0, u[1] * S2 + u[2] * S1,
                           u[2] * S2};
    return {DD[0] + q.q13 * NS[0] - k * US2[0], DD[1] + q.q13 * NS[1] - k * US2[1], DD[2] + q.q13 * NS[2] - k * US2[2],
            DD[3] + q.q13 * NS[3] - k * US2[3], DD[4] - k * US2[4]};
  }
};

struct DistanceSolutions {
  int count = 0;
  std::array<Eigen::Vector3d, 4> X;  // distances X1, X2, X3 along the rays
};

// Every positive solution of (2.1) for one triple, at most 4 (Theorem 1's bound).
DistanceSolutions solve_distances(const TripleData& data, double tolerance);

// The case (i)-(iv) that a solution falls in, for this labelling, decided to within tolerance.
P3PCase solution_case(const TripleData& data, const Eigen::Vector3d& X, double tolerance);

}  // namespace pnpkit::p3p

#endif
