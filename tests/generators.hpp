// Seeded, reproducible problem generators that carry their ground truth.
// Shared by the tests and bench/ (header-only, no dependency on Catch2).
#ifndef PNPKIT_TESTS_GENERATORS_HPP
#define PNPKIT_TESTS_GENERATORS_HPP

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::testing {

// A seed derived from a name (FNV-1a), so each test has its own reproducible stream.
inline std::uint64_t seed_from(const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : name) { h ^= c; h *= 1099511628211ull; }
  return h;
}

struct Rng {
  std::mt19937_64 engine;
  explicit Rng(std::uint64_t seed) : engine(seed) {}
  explicit Rng(const std::string& name) : engine(seed_from(name)) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(engine); }
  Vec3 unit_vector() {
    Vec3 v;
    do { v = Vec3(normal(), normal(), normal()); } while (v.norm() < 1e-6);
    return v.normalized();
  }
  // Uniform on SO(3): a normalized Gaussian quaternion.
  Mat3 rotation() {
    Eigen::Quaterniond q(normal(), normal(), normal(), normal());
    q.normalize();
    return q.toRotationMatrix();
  }
};

// A P3P problem with its true pose. object_points M_i, normalized rays m_i = (u, v, 1).
struct P3PSample {
  std::array<Vec3, 3> object_points;
  std::array<Vec3, 3> rays;  // normalized, last coordinate 1
  Mat3 R;
  Vec3 t;
};

// The Lambda Twist generator: image points uniform in [-1, 1]^2 (normalized), depths uniform in
// [0.1, 10], a rotation uniform on SO(3) and a translation uniform in [-10, 10]^3.
inline P3PSample lambda_twist_sample(Rng& rng) {
  P3PSample s;
  s.R = rng.rotation();
  s.t = Vec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
  for (int i = 0; i < 3; ++i) {
    s.rays[i] = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0);
    const double depth = rng.uniform(0.1, 10);
    const Vec3 camera_point = depth * s.rays[i];
    s.object_points[i] = s.R.transpose() * (camera_point - s.t);
  }
  return s;
}

// The same sample as a Problem in normalized coordinates.
inline Problem normalized_problem(const P3PSample& s) {
  Problem p;
  p.image_kind = ImageKind::normalized;
  for (int i = 0; i < 3; ++i) {
    p.object_points.push_back(s.object_points[i]);
    p.image_points.push_back(s.rays[i].head<2>());
  }
  return p;
}

// A problem with outliers and its truth. Pixels and normalized: n points seen inside a 640 x 480 image
// with f = 800 at depths in [4, 8], Gaussian noise sigma_px per image coordinate (as normalized
// points: the same pixels through K^-1). Bearings: an omnidirectional camera, points in every
// direction at distances in [2, 10], angular noise sigma_px / 800 rad, bearings of random lengths.
// round(outlier_fraction * n) points at random indices are outliers: their images are uniform over
// the image (bearings: over the sphere), unrelated to their object points.
struct OutlierScene {
  Problem problem;
  Pose truth;
  std::vector<bool> outlier;  // by index
};

inline Intrinsics outlier_scene_camera() { return {800, 800, 320, 240, 0}; }

inline OutlierScene outlier_scene(Rng& rng, int n, double outlier_fraction, double sigma_px,
                                  ImageKind kind = ImageKind::pixels) {
  const Intrinsics K = outlier_scene_camera();
  const auto to_ray = [&](const Vec2& u) { return Vec3((u.x() - K.cx) / K.fx, (u.y() - K.cy) / K.fy, 1.0); };
  const auto random_pixel = [&] { return Vec2(rng.uniform(0, 640), rng.uniform(0, 480)); };
  OutlierScene s;
  s.truth.R = rng.rotation();
  s.truth.t = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  s.problem.image_kind = kind;
  if (kind == ImageKind::pixels) s.problem.intrinsics = K;
  // Exactly round(fraction * n) outliers: the first of a random permutation (Fisher-Yates).
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[std::min(i, static_cast<int>(rng.uniform(0, i + 1)))]);
  s.outlier.assign(n, false);
  for (int k = 0; k < static_cast<int>(std::lround(outlier_fraction * n)); ++k) s.outlier[order[k]] = true;
  for (int i = 0; i < n; ++i) {
    Vec3 X;  // the camera point
    if (kind == ImageKind::bearings) {
      X = rng.uniform(2, 10) * rng.unit_vector();
      Vec3 b = X.normalized();
      const Vec3 axis = b.cross(rng.unit_vector()).normalized();
      b = s.outlier[i] ? rng.unit_vector() : Eigen::AngleAxisd(sigma_px / K.fx * rng.normal(), axis) * b;
      s.problem.bearings.push_back(rng.uniform(0.1, 10) * b);
    } else {
      X = rng.uniform(4, 8) * to_ray(random_pixel());
      const Vec2 seen(K.fx * X.x() / X.z() + K.cx, K.fy * X.y() / X.z() + K.cy);
      const Vec2 u = s.outlier[i] ? random_pixel() : Vec2(seen + sigma_px * Vec2(rng.normal(), rng.normal()));
      s.problem.image_points.push_back(kind == ImageKind::pixels ? u : Vec2(to_ray(u).head<2>()));
    }
    s.problem.object_points.push_back(s.truth.R.transpose() * (X - s.truth.t));
  }
  return s;
}

// Rotation error in radians: the angle of R_a^T R_b.
inline double rotation_error(const Mat3& a, const Mat3& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  const Eigen::Matrix3d d = a.transpose() * b - Mat3::Identity();
  // acos loses precision near 0; use the Frobenius norm there: |R - I|_F = 2 sqrt(2) sin(theta/2).
  const double s = d.norm() / (2.0 * std::sqrt(2.0));
  return s < 0.5 ? 2.0 * std::asin(s) : std::acos(c);
}

}  // namespace pnpkit::testing

#endif
