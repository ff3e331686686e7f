// The fast P3P: the Def 2 poses of one problem, with no classification and no heap allocation.
//
// The maths is Section 5.1's, as in p3p_depth_ratio.hpp: the depth-ratio quartic E in the shifted
// unknown z = y2 - 1 (built there from q_ij = |b_i - b_j|^2 so that small, distant triangles keep
// their digits), y3 from (C1), or near case (ii) from the quadratic (C2), each candidate polished
// by Newton's method on (2.1), the pose by (3.5) (the triangle frames of Fig. 1: no SVD), with
// the frames' normalizations moved to the object side, once per problem.
//
// The time is in chains of dependent divisions and square roots (about 4 ns each on the bench
// machine), so the code avoids them where a product serves: a reciprocal reused, x1 and y3 from one
// division, the residual test multiplied out, Halley's cube root (two divisions, not Newton's
// eight), no division or root per pose.
//
// Why Ferrari: a quartic from a companion-matrix eigensolver (what solve_distances uses, being
// backward stable in every case) costs some microseconds; Ferrari's closed form through the
// resolvent cubic costs a cbrt or an acos/cos and four square roots. Its weaknesses are known and
// local: it loses digits near a double root, near a vanishing leading coefficient, and where the
// resolvent root is near 0. Those are detected cheaply (ferrari_real_roots returns -1), and every
// root is polished by Newton on (2.1), which restores full accuracy to what the closed form only
// has to bring into Newton's basin.
//
// Where the fast route cannot vouch for its answer it hands the whole problem to the exact
// solver (solve_distances): cases (iii) and (iv) and their neighbourhoods, the neighbourhood of
// case (ii) (where the double root y2 = c13 / c23 splits into a close pair), a distrusted closed form (close roots, or a root
// count the discriminant contradicts), a polish that does not converge in 3 steps, two solutions
// that coincide to 1e-7 (near the danger cylinder), or a pose that does not fit its rays to the
// tolerance. The exact route's poses are held to the same fit: a pose that fails it is dropped. Case (ii)
// (two solutions sharing y2, every Theorem 3 configuration) stays on the fast route: the double
// root is known in closed form, y2 = c13 / c23, and is divided out as solve_distances does.
//
// Assumptions, checked by p3p_poses() before any work: finite input, nonzero bearings, distinct and
// non-collinear points, distinct and non-antipodal rays. Triangles far from unit size (beyond
// 1e+-60) are moved to M1 and scaled by a power of 2 first, so that no squared check overflows.
#ifndef PNPKIT_P3P_POSES_HPP
#define PNPKIT_P3P_POSES_HPP

#include <array>

#include "polish_depths.hpp"

namespace pnpkit::p3p {

struct FastDistances {
  int count = 0;
  std::array<Eigen::Vector3d, 4> X;  // distances along the rays
};

// Every positive solution of (2.1) by the fast route; false where it defers to solve_distances.
bool fast_distances(const TripleData& data, FastDistances& out);

}  // namespace pnpkit::p3p

#endif
