// n >= 6 control points not all coplanar: the direct linear transform of (3.2) (Section 6,
// "n >= 6 in general position" in math-notes).
//
// Equation. x_i m_i = P (M_i, 1) with P = [R | t] up to the scale of the depths; eliminating x_i,
//     m_i x (P (M_i, 1)) = 0,
// two independent rows per point for image rays (last coordinate 1) and all three for bearings
// (which may point backwards and so are never divided by their z), linear in the 12 entries of P.
// Both sides are normalized first (Hartley): the object points centred and scaled to a mean
// distance sqrt(3) from their centroid (M' = T_M M); image rays (x, y, 1) centred and scaled to a
// mean distance sqrt(2) with the 1 kept; bearings rotated so their mean points along z and their
// lateral spread scaled likewise (m' = T m). P' = T P T_M^-1 is the null vector (SVD) of the stacked
// 2n x 12 (or 3n x 12) rows, and P = T^-1 P' T_M.
//
// Scale and sign. The left 3x3 block A of P is s R: |det A|^(1/3) = |s| fixes the magnitude, and the
// sign makes the depths x_i positive (the majority of m_i.(P (M_i, 1)) > 0). If the block then has
// det < 0 the rays fit a reflection better than any rotation, and that is reported, not forced.
// R is the nearest rotation to A / s (SVD). t is re-solved by least squares given R: the fit of
// (I - b_i b_i^T)(R M_i + t) = 0 over the unit bearings b_i, each row weighted by 1/|P_i|^2 with
// P_i = P (M_i, 1) / s the DLT's own camera-frame point, so the residual measured is the sine of
// each ray angle. No refinement on the reprojection error here.
//
// Assumptions. n >= 6; the points are not coplanar (then P's column along the plane normal is
// free, a 4-dimensional null space; Theorem 5's route applies) and the rays determine P (no second
// null vector: not all but one point coplanar, no coincident rays, the optical centre not on a
// twisted cubic through the points). On exact data the pose is exact to about 1e-12.
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "linear_algebra.hpp"
#include "linear_pose.hpp"

namespace pnpkit::linear {

namespace {

// Points within this share of their extent of one plane are coplanar for the DLT: its system
// then has a null space of dimension 4 to rounding.
constexpr double kCoplanar = 1e-9;
// P is undetermined when the second smallest singular value of the system, relative to the
// largest, falls below this.
constexpr double kRankGap = 1e-10;

}  // namespace

Outcome<Pose> solve_dlt(const Normalized& p) {
  using O = Outcome<Pose>;
  if (!detail::has_points_and_rays(p))
    return O::failure(Status::invalid_input, "the DLT needs object points and their image rays");
  if (p.n < 6) return O::failure(Status::invalid_count, "the DLT needs at least 6 points; got " + std::to_string(p.n));
  const size_t n = static_cast<size_t>(p.n);
  const double dn = static_cast<double>(n);

  // Object side: centroid, shape, scale.
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& m : p.object_points) centroid += m / dn;
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred(static_cast<Eigen::Index>(n), 3);
  double spread = 0;
  for (size_t i = 0; i < n; ++i) {
    centred.row(static_cast<Eigen::Index>(i)) = (p.object_points[i] - centroid).transpose();
    spread += (p.object_points[i] - centroid).norm() / dn;
  }
  const Vec3 shape = Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>>(centred).singularValues();
  if (!(shape[0] > 0)) return O::failure(Status::degenerate_configuration, "all control points coincide");
  if (shape[1] <= kCoplanar * shape[0])
    return O::failure(Status::degenerate_configuration,
                      "the control points are collinear: the DLT needs points in general position, and the pose "
                      "turns freely about their line (Theorem 6)");
  if (shape[2] <= kCoplanar * shape[0])
    return O::failure(Status::degenerate_configuration,
                      "the control points are coplanar (spread off their plane " + detail::number(shape[2] / shape[0]) +
                          " of their extent): the DLT's 12 unknowns are not determined; the coplanar route "
                          "(Theorem 5) applies");
  const double sM = std::sqrt(3.0) / spread;
  Eigen::Matrix4d TM = Eigen::Matrix4d::Identity();
  TM.topLeftCorner<3, 3>() *= sM;
  TM.topRightCorner<3, 1>() = -sM * centroid;
  const detail::ConditionedRays rays = detail::condition_rays(p);

  // Rows of m'_i x (P' M'_i) = 0 in the row-major entries of P'.
  const Eigen::Matrix<double, Eigen::Dynamic, 12> A = detail::cross_product_rows<4>(
      rays, [&](size_t i) -> Eigen::Vector4d { return TM * p.object_points[i].homogeneous(); });
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 12>> svd(A, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv[10] > kRankGap * sv[0]))
    return O::failure(Status::degenerate_configuration,
                      "the points and rays do not determine the projection (all but one point coplanar, coincident "
                      "rays, or the optical centre on a critical curve through the points)");
  const Eigen::Matrix<double, 12, 1> v = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> Pn;
  Pn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8), v(9), v(10), v(11);
  Eigen::Matrix<double, 3, 4> P = rays.T.inverse() * Pn * TM;

  // Scale |det|^(1/3), sign for positive depths.
  const double det = P.leftCols<3>().determinant();
  if (!(std::abs(det) > 0) || !std::isfinite(det))
    return O::failure(Status::degenerate_configuration, "the DLT's rotation block is singular: the rays do not fix a pose");
  P /= std::cbrt(std::abs(det));
  detail::DepthSignVote vote;
  for (size_t i = 0; i < n; ++i) vote.add(p.bearings[i], P * p.object_points[i].homogeneous());
  if (vote.flip()) P = -P;
  if (P.leftCols<3>().determinant() < 0)
    return O::failure(Status::degenerate_configuration,
                      "with positive depths the DLT fits a reflection (det < 0), not a rotation: no Def 2 pose "
                      "explains these rays linearly");

  Pose pose;
  pose.R = detail::nearest_rotation(P.leftCols<3>());
  // t = argmin sum_i w_i |(I - b_i b_i^T)(R M_i + t)|^2, w_i = 1 / |P (M_i, 1)|^2.
  detail::WeightedTranslation fit;
  for (size_t i = 0; i < n; ++i)
    fit.add(p.bearings[i], pose.R * p.object_points[i], (P * p.object_points[i].homogeneous()).squaredNorm());
  const std::optional<Vec3> t = fit.solve();
  if (!t)
    return O::failure(Status::degenerate_configuration, "all rays are parallel: the translation is not determined");
  pose.t = *t;
  if (!pose.R.allFinite() || !pose.t.allFinite())
    return O::failure(Status::internal_error, "the DLT pose is not finite");
  return O{pose, {}};
}

}  // namespace pnpkit::linear
