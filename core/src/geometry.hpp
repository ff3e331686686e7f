// Small geometric helpers shared by the pipeline steps.
#ifndef PNPKIT_GEOMETRY_HPP
#define PNPKIT_GEOMETRY_HPP

#include <Eigen/Geometry>

#include <array>
#include <algorithm>
#include <cmath>
#include <limits>

namespace pnpkit::geometry {

// The angle between two vectors, accurate near 0 and pi.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Orthonormal frame of a triangle, as columns: e1 along P1P2, e2 in the plane towards P3,
// e3 = e1 x e2. This is the frame of the paper's Fig. 1. Returns false when P1 P2 P3 are collinear
// to rounding level (then the frame would be rounding noise).
inline bool triangle_frame(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3,
                           Eigen::Matrix3d& frame) {
  Eigen::Vector3d a = p2 - p1;
  Eigen::Vector3d b = p3 - p1;
  // The frame depends on the directions of a and b only: a side that is tiny or huge is brought to
  // unit size first, so that its squared norm neither underflows (depths of 1e-164 gave a frame
  // 2e-3 from orthonormal) nor overflows.
  for (Eigen::Vector3d* side : {&a, &b}) {
    const double size = side->cwiseAbs().maxCoeff();
    if (size > 1e-100 && size < 1e100) continue;
    if (!(size > 0) || !std::isfinite(size)) return false;
    *side /= size;
  }
  const double la = a.norm();
  if (!(la > 0)) return false;
  const Eigen::Vector3d e1 = a / la;
  // Gram-Schmidt twice: once leaves e1.e2 at eps |b| / |b_perp|, which for a thin triangle is far
  // from orthogonal; a second pass brings it to eps ("twice is enough").
  Eigen::Vector3d b_perp = b - e1.dot(b) * e1;
  b_perp -= e1.dot(b_perp) * e1;
  const double lb = b_perp.norm();
  if (!(lb > 64 * std::numeric_limits<double>::epsilon() * std::max(la, b.norm()))) return false;
  frame.col(0) = e1;
  frame.col(1) = b_perp / lb;
  frame.col(2) = e1.cross(frame.col(1));
  return true;
}

// The unit normal of the triangle's plane, e1 x e2 of its frame (so a tiny or huge triangle does
// not overflow a cross product: coordinates of 1e94 made the plain one infinite and the reflection
// across the plane the identity); the plain cross product where the frame fails (collinear points).
inline Eigen::Vector3d triangle_normal(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3) {
  Eigen::Matrix3d frame;
  if (triangle_frame(p1, p2, p3, frame)) return frame.col(2);
  return (p2 - p1).cross(p3 - p1).normalized();
}

// (3.5): the rotation R and translation t with P_i = R M_i + t for a triangle M1M2M3 and a congruent
// triangle P1P2P3, from their frames (Fig. 1); object_frame is triangle_frame(M1, M2, M3) and m1 is
// M1. Returns false when P1 P2 P3 are collinear to rounding level.
inline bool triangle_motion(const Eigen::Matrix3d& object_frame, const Eigen::Vector3d& m1, const Eigen::Vector3d& p1,
                            const Eigen::Vector3d& p2, const Eigen::Vector3d& p3, Eigen::Matrix3d& R,
                            Eigen::Vector3d& t) {
  Eigen::Matrix3d camera_frame;
  if (!triangle_frame(p1, p2, p3, camera_frame)) return false;
  R = camera_frame * object_frame.transpose();
  t = p1 - R * m1;
  return true;
}

// Twice the triangle's area over its longest side squared: 0 for collinear points, and
// invariant to scale. It is the sine-like measure the classification compares with tolerance.
inline double collinearity(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2, const Eigen::Vector3d& p3) {
  const double longest2 = std::max({(p2 - p1).squaredNorm(), (p3 - p1).squaredNorm(), (p3 - p2).squaredNorm()});
  if (!(longest2 > 0)) return 0;
  return (p2 - p1).cross(p3 - p1).norm() / longest2;
}

}  // namespace pnpkit::geometry

#endif
