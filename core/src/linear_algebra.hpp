// Small helpers shared by the linear routes of Section 6 (coplanar.cpp, dlt.cpp,
// collinear_family.cpp): ray conditioning for the homogeneous systems m_i x (...) = 0, the cross
// product matrix and the stacked rows of those systems, the nearest rotation, the positive-depth
// sign vote and the weighted re-solve of t given R. Internal: not part of the installed API.
#ifndef PNPKIT_LINEAR_ALGEBRA_HPP
#define PNPKIT_LINEAR_ALGEBRA_HPP

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::linear::detail {

// Whether p carries its n object points with their rays and bearings, as the coplanar route and
// the DLT need.
inline bool has_points_and_rays(const Normalized& p) {
  const size_t n = static_cast<size_t>(p.n);
  return p.has_points && p.object_points.size() == n && p.rays.size() == n && p.bearings.size() == n;
}

// A number for a message, to 3 significant digits.
inline std::string number(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v;
  return os.str();
}

// Right-handed orthonormal rows (x, y, z) with z given (unit): a rotation Q with Q z = e_z.
inline Mat3 frame_with_z(const Vec3& z) {
  Eigen::Index k = 0;
  z.cwiseAbs().minCoeff(&k);
  const Vec3 x = z.cross(Vec3::Unit(k)).normalized();
  Mat3 Q;
  Q.row(0) = x.transpose();
  Q.row(1) = z.cross(x).transpose();
  Q.row(2) = z.transpose();
  return Q;
}

// Hartley-style conditioning of the rays, m'_i = T m_i, and how many rows of m'_i x (...) = 0 each
// point contributes (see condition_rays).
struct ConditionedRays {
  std::vector<Vec3> rays;
  Mat3 T = Mat3::Identity();
  int rows = 2;
};

// Conditions the rays of p for a linear solve: image rays (x, y, 1) centred and scaled to a mean
// distance sqrt(2) with the 1 kept (two independent rows per point); bearings, which may point
// backwards and so are never divided by their z, rotated so their mean points along z and their
// lateral spread scaled likewise (all three rows per point).
inline ConditionedRays condition_rays(const Normalized& p) {
  ConditionedRays c;
  const size_t n = static_cast<size_t>(p.n);
  const double dn = static_cast<double>(n);
  c.rays.resize(n);
  if (p.image_kind != ImageKind::bearings) {
    c.rows = 2;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < n; ++i) mean += p.rays[i].head<2>() / dn;
    double spread = 0;
    for (size_t i = 0; i < n; ++i) spread += (p.rays[i].head<2>() - mean).norm() / dn;
    const double s = spread > 0 ? std::sqrt(2.0) / spread : 1.0;
    c.T << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  } else {
    c.rows = 3;
    Vec3 mean = Vec3::Zero();
    for (size_t i = 0; i < n; ++i) mean += p.bearings[i] / dn;
    const Mat3 Q = mean.norm() > 1e-6 ? frame_with_z(mean.normalized()) : Mat3::Identity();
    double lateral = 0, axial = 0;
    for (size_t i = 0; i < n; ++i) {
      const Vec3 b = Q * p.bearings[i];
      lateral += b.head<2>().norm() / dn;
      axial += std::abs(b.z()) / dn;
    }
    const double s = lateral > 0 ? std::clamp(std::sqrt(2.0) * axial / lateral, 1.0, 1e8) : 1.0;
    c.T = Eigen::Vector3d(s, s, 1).asDiagonal() * Q;
  }
  for (size_t i = 0; i < n; ++i) c.rays[i] = c.T * (p.image_kind == ImageKind::bearings ? p.bearings[i] : p.rays[i]);
  return c;
}

// The cross product matrix [v]x: skew(v) w = v x w.
inline Mat3 skew(const Vec3& v) {
  Mat3 K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return K;
}

// The homogeneous system m'_i x (X v_i) = 0 in the row-major entries of a 3 x D matrix X (the
// homography, D = 3, or the projection, D = 4), with m'_i the conditioned rays and v_i = point(i)
// the conditioned D-vector of point i: the coefficient of X(k, j) in row r of point i is
// [m'_i]x(r, k) v_i(j), rays.rows rows per point. Zero rows pad it to at least 3D rows, so that a
// full SVD has all 3D right singular vectors.
template <int D, class Point>
Eigen::Matrix<double, Eigen::Dynamic, 3 * D> cross_product_rows(const ConditionedRays& rays, Point point) {
  const size_t n = rays.rays.size();
  const Eigen::Index rows = std::max<Eigen::Index>(static_cast<Eigen::Index>(n) * rays.rows, 3 * D);
  Eigen::Matrix<double, Eigen::Dynamic, 3 * D> A = Eigen::Matrix<double, Eigen::Dynamic, 3 * D>::Zero(rows, 3 * D);
  for (size_t i = 0; i < n; ++i) {
    const Mat3 K = skew(rays.rays[i]);
    const Eigen::Matrix<double, D, 1> v = point(i);
    for (int r = 0; r < rays.rows; ++r) {
      const Eigen::Index row = static_cast<Eigen::Index>(i) * rays.rows + r;
      for (int k = 0; k < 3; ++k) A.template block<1, D>(row, D * k) = K(r, k) * v.transpose();
    }
  }
  return A;
}

// The nearest rotation (Frobenius norm) to A.
inline Mat3 nearest_rotation(const Mat3& A) {
  const Eigen::JacobiSVD<Mat3> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * Eigen::Vector3d(1, 1, d).asDiagonal() * svd.matrixV().transpose();
}

// The sign of a null vector fixed by positive depths: add each point's unit bearing b_i and its
// camera-frame point X_i as the null vector places it; flip() says whether the majority of
// b_i.X_i is negative (a tie decided by the sum of the cosines b_i.X_i / |X_i|).
struct DepthSignVote {
  int votes = 0;
  double weight = 0;

  void add(const Vec3& b, const Vec3& X) {
    const double c = b.dot(X);
    votes += c > 0 ? 1 : (c < 0 ? -1 : 0);
    weight += c / std::max(X.norm(), 1e-300);
  }
  bool flip() const { return votes < 0 || (votes == 0 && weight < 0); }
};

// t given R by least squares: t = argmin sum_i w_i |(I - b_i b_i^T)(R M_i + t)|^2 over the unit
// bearings b_i, each row weighted by w_i = 1 / d2_i with d2_i the squared distance of a
// camera-frame estimate of the point, so the residual measured is the sine of each ray angle.
// add() each point, then solve().
struct WeightedTranslation {
  Mat3 normal = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();

  // Point i: b its unit bearing, RM = R M_i, d2 its squared distance (skipped unless d2 > 0).
  void add(const Vec3& b, const Vec3& RM, double d2) {
    if (!(d2 > 0)) return;
    const Mat3 Qi = (Mat3::Identity() - b * b.transpose()) / d2;
    normal += Qi;
    rhs -= Qi * RM;
  }
  // The least-squares t; nullopt when the normal equations are singular (all rays parallel).
  std::optional<Vec3> solve() const {
    const Eigen::FullPivLU<Mat3> lu(normal);
    if (!lu.isInvertible()) return std::nullopt;
    return Vec3(lu.solve(rhs));
  }
};

}  // namespace pnpkit::linear::detail

#endif
