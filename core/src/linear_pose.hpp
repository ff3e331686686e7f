// The linear routes of Section 6: coplanar points (Theorem 5), n >= 6 in general position (a DLT on
// (3.2)), and the one-parameter family of collinear points (Theorem 6).
#ifndef PNPKIT_LINEAR_POSE_HPP
#define PNPKIT_LINEAR_POSE_HPP

#include <optional>
#include <vector>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::linear {

// Theorem 5: n >= 4 points in one plane, no three collinear. With the points in the plane's own
// frame (Z = 0), x_i m_i = [r1 r2 t] (X_i, Y_i, 1)^T is a homography up to scale, solved linearly;
// the scale is fixed by |r1| = 1 (the paper prints "r1.r2 = 1"), the sign by positive depths, and
// [r1 r2 r1 x r2] is projected onto SO(3). Exact data gives the unique Def 2 solution.
Outcome<Pose> solve_coplanar(const Normalized& p);

// The other pose of the planar ambiguity (as in IPPE): the rotation that fits the same homography
// to first order with the plane tilted the other way. A starting point for refinement on noisy
// data; nullopt where it coincides with pose (fronto-parallel view).
std::optional<Pose> planar_ambiguity_twin(const Normalized& p, const Pose& pose);

// n >= 6 points not all coplanar: the DLT of (3.2), m_i x (R M_i + t) = 0, solved as the null
// vector of a 2n x 12 matrix (with the points centred and scaled first), the scale and sign fixed by
// det R > 0 and positive depths, then R projected onto SO(3). No refinement here.
Outcome<Pose> solve_dlt(const Normalized& p);

// Theorem 6: all points on one line (n >= 3), the optical centre off it. The distances X_i are
// unique; the optical centres fill a circle around the line.
Outcome<Family> collinear_family(const Normalized& p);

}  // namespace pnpkit::linear

#endif
