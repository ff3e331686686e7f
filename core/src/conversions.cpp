// Conversions between the three definitions' unknowns (Result 1 and the chain of Section 3):
//   X_i = |x_i| |m_i|   <->   x_i   <->   x_i m_i = R M_i + t  (3.2)
// and the Def 3 twin of a pose, its reflection across the plane M1M2M3 (Theorem 1, Remark 1).
#include <algorithm>
#include <cmath>
#include <string>

#include "geometry.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

std::vector<double> distances_from_depths(const std::vector<Vec3>& rays, const std::vector<double>& depths) {
  std::vector<double> X(std::min(rays.size(), depths.size()));
  for (size_t i = 0; i < X.size(); ++i) X[i] = std::abs(depths[i]) * rays[i].norm();
  return X;
}

std::vector<double> depths_from_distances(const std::vector<Vec3>& rays, const std::vector<double>& distances) {
  std::vector<double> x(std::min(rays.size(), distances.size()));
  for (size_t i = 0; i < x.size(); ++i) x[i] = distances[i] / rays[i].norm();
  return x;
}

std::vector<double> depths_from_pose(const std::vector<Vec3>& object_points, const std::vector<Vec3>& rays,
                                     const Mat3& R, const Vec3& t) {
  std::vector<double> x(std::min(object_points.size(), rays.size()));
  for (size_t i = 0; i < x.size(); ++i) x[i] = (R * object_points[i] + t).dot(rays[i]) / rays[i].squaredNorm();
  return x;
}

// (3.5) in the frame of Fig. 1, mapped back to the object frame: the camera-frame triangle
// x_i m_i and the object triangle M_i have congruent frames, and R carries one onto the other.
Outcome<Pose> pose_from_depths(const std::vector<Vec3>& object_points, const std::vector<Vec3>& rays,
                               const std::vector<double>& depths) {
  if (object_points.size() < 3 || rays.size() < 3 || depths.size() < 3)
    return Outcome<Pose>::failure(Status::invalid_count, "pose_from_depths needs three points, rays and depths");
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(depths[i]) > 0) || !std::isfinite(depths[i]))
      return Outcome<Pose>::failure(Status::degenerate_configuration,
                                    "depth " + std::to_string(i) + " is zero or not finite: the point would be at the optical centre");
  Mat3 object_frame;
  if (!geometry::triangle_frame(object_points[0], object_points[1], object_points[2], object_frame))
    return Outcome<Pose>::failure(Status::degenerate_configuration,
                                  "object_points[0..2] are collinear: the pose is not determined");
  Outcome<Pose> out;
  if (!geometry::triangle_motion(object_frame, object_points[0], depths[0] * rays[0], depths[1] * rays[1],
                                 depths[2] * rays[2], out.value.R, out.value.t))
    return Outcome<Pose>::failure(Status::degenerate_configuration,
                                  "the points x_i m_i are collinear: the pose is not determined");
  return out;
}

Pose mirror_pose(const std::array<Vec3, 3>& triangle, const Pose& pose) {
  const Vec3 n = geometry::triangle_normal(triangle[0], triangle[1], triangle[2]);
  const Mat3 H = Mat3::Identity() - 2 * n * n.transpose();
  return Pose{pose.R * H, pose.t + 2 * n.dot(triangle[0]) * (pose.R * n)};
}

double ray_angle_residual(const std::vector<Vec3>& object_points, const std::vector<Vec3>& rays, const Mat3& R,
                          const Vec3& t) {
  double worst = 0;
  for (size_t i = 0; i < std::min(object_points.size(), rays.size()); ++i) {
    const double a = geometry::angle_between(rays[i], R * object_points[i] + t);
    if (std::isnan(a)) return a;  // never let a NaN hide behind max()
    worst = std::max(worst, a);
  }
  return worst;
}

}  // namespace pnpkit
