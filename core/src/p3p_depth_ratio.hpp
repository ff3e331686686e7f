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

namespace pnpkit::p3p {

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
