// Conversions between the three definitions' unknowns (Result 1, Section 3) and the Def 3 twin
// of a pose (Theorem 1, Remark 1).
#include <cmath>
#include <vector>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

// Rays of mixed kinds: normalized (last coordinate 1) and arbitrary bearings of any length.
std::vector<Vec3> random_rays(Rng& rng) {
  std::vector<Vec3> rays;
  for (int i = 0; i < 3; ++i) {
    if (rng.uniform(0, 1) < 0.5)
      rays.emplace_back(rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0);
    else
      rays.push_back(std::pow(10.0, rng.uniform(-3, 3)) * rng.unit_vector());
  }
  return rays;
}

std::vector<Vec3> points_of(const P3PSample& s) { return {s.object_points.begin(), s.object_points.end()}; }
std::vector<Vec3> rays_of(const P3PSample& s) { return {s.rays.begin(), s.rays.end()}; }

}  // namespace

TEST_CASE("distances and depths convert both ways (Result 1)", "[core]") {
  Rng rng("distances and depths convert both ways (Result 1)");
  for (int k = 0; k < 1000; ++k) {
    const std::vector<Vec3> rays = random_rays(rng);
    const std::vector<double> X{rng.uniform(0.01, 100), rng.uniform(0.01, 100), rng.uniform(0.01, 100)};
    const std::vector<double> x = depths_from_distances(rays, X);
    REQUIRE(x.size() == 3);
    for (int i = 0; i < 3; ++i) {
      INFO("sample " << k << ", ray " << describe(rays[i]) << ", X " << X[i] << ", x " << x[i]);
      CHECK(rel_diff(x[i] * rays[i].norm(), X[i]) <= 1e-14);  // X_i = |x_i| |m_i|
    }
    const std::vector<double> back = distances_from_depths(rays, x);
    REQUIRE(back.size() == 3);
    for (int i = 0; i < 3; ++i) CHECK(rel_diff(back[i], X[i]) <= 1e-14);
    // A negative depth is a point behind: its distance is still |x_i| |m_i|.
    const std::vector<double> flipped = distances_from_depths(rays, {-x[0], x[1], -x[2]});
    for (int i = 0; i < 3; ++i) CHECK(rel_diff(flipped[i], X[i]) <= 1e-14);
  }
}

TEST_CASE("depths and poses convert both ways (3.2), (3.5)", "[core]") {
  Rng rng("depths and poses convert both ways (3.2), (3.5)");
  int tested = 0;
  for (int k = 0; k < 2000; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    if (flatness(s.object_points) < 0.05) continue;  // keep (3.5) well conditioned for 1e-12
    ++tested;
    std::vector<double> depths(3);
    std::vector<Vec3> rays = rays_of(s);
    // Depths along the rays, some rays rescaled (the depth scales inversely).
    for (int i = 0; i < 3; ++i) {
      const Vec3 P = s.R * s.object_points[i] + s.t;
      depths[i] = P.z();
      if (rng.uniform(0, 1) < 0.3) {
        const double f = rng.uniform(0.1, 10);
        rays[i] *= f;
        depths[i] /= f;
      }
    }
    INFO("sample " << k << ": R =\n" << s.R << "\nt = " << describe(s.t));
    const std::vector<double> x = depths_from_pose(points_of(s), rays, s.R, s.t);
    REQUIRE(x.size() == 3);
    for (int i = 0; i < 3; ++i) CHECK(rel_diff(x[i], depths[i]) <= 1e-12);
    const Pose pose = require_ok(pose_from_depths(points_of(s), rays, depths));
    assert_near(pose.R, s.R, 1e-12, "R");
    CHECK((pose.t - s.t).norm() <= 1e-12 * std::max(1.0, s.t.norm()));
    CHECK(pose.R.determinant() > 0);
    const std::vector<double> again = depths_from_pose(points_of(s), rays, pose.R, pose.t);
    for (int i = 0; i < 3; ++i) CHECK(rel_diff(again[i], depths[i]) <= 1e-12);
    CHECK(ray_angle_residual(points_of(s), rays, pose.R, pose.t) <= 1e-12);
  }
  CHECK(tested >= 1000);
}

TEST_CASE("mirror_pose reflects across the plane M1M2M3", "[core]") {
  Rng rng("mirror_pose reflects across the plane M1M2M3");
  for (int k = 0; k < 1000; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    if (flatness(s.object_points) < 0.05) continue;
    const std::array<Vec3, 3>& M = s.object_points;
    const Pose pose{s.R, s.t};
    const Pose mirror = mirror_pose(M, pose);
    INFO("sample " << k << ": R =\n" << s.R << "\nt = " << describe(s.t) << "\nR' =\n" << mirror.R << "\nt' = "
                   << describe(mirror.t));
    const double scale = std::max({1.0, s.t.norm(), M[0].norm(), M[1].norm(), M[2].norm()});
    CHECK(std::abs(mirror.R.determinant() + 1) <= 1e-12);
    CHECK((mirror.R.transpose() * mirror.R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-12);
    // Twice is the identity.
    const Pose twice = mirror_pose(M, mirror);
    assert_near(twice.R, s.R, 1e-12, "R after two reflections");
    CHECK((twice.t - s.t).norm() <= 1e-12 * scale);
    // Points of the plane keep their images: R' P + t' = R P + t.
    for (int j = 0; j < 6; ++j) {
      const Vec3 P = j < 3 ? M[j] : M[0] + rng.uniform(-2, 2) * (M[1] - M[0]) + rng.uniform(-2, 2) * (M[2] - M[0]);
      CHECK(((mirror.R * P + mirror.t) - (pose.R * P + pose.t)).norm() <= 1e-12 * std::max(scale, P.norm()));
    }
    // A point off the plane is seen where the original camera sees its reflection.
    const Vec3 n = unit_normal(M);
    const Vec3 Q = M[0] + Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Vec3 Q_reflected = Q - 2 * n.dot(Q - M[0]) * n;
    CHECK(((mirror.R * Q + mirror.t) - (pose.R * Q_reflected + pose.t)).norm() <= 1e-11 * std::max(scale, Q.norm()));
    // The optical centres are mirror images across the plane.
    const Vec3 O = -pose.R.transpose() * pose.t, O2 = -mirror.R.transpose() * mirror.t;
    CHECK((O2 - (O - 2 * n.dot(O - M[0]) * n)).norm() <= 1e-11 * std::max(scale, O.norm()));
  }
}

TEST_CASE("pose_from_depths fails cleanly for collinear points", "[core]") {
  const std::vector<Vec3> rays{Vec3(0.1, 0.2, 1), Vec3(-0.3, 0.1, 1), Vec3(0.2, -0.4, 1)};
  const std::vector<double> depths{2, 3, 4};
  // On a coordinate axis, and on a general line with exactly representable points (M3 = 2 M2 - M1).
  const std::vector<std::vector<Vec3>> lines{
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(3, 0, 0)},
      {Vec3(1, 2, 3), Vec3(2, 4, 6), Vec3(3, 6, 9)},
      {Vec3(0.5, -1.25, 2), Vec3(1.5, 0.75, 1), Vec3(2.5, 2.75, 0)},
      {Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(2, 0, 5)},  // two coincide
  };
  for (size_t k = 0; k < lines.size(); ++k) {
    const Outcome<Pose> o = pose_from_depths(lines[k], rays, depths);
    INFO("line " << k << ": status " << status_name(o.error.status) << ", message '" << o.error.message
                 << "', R =\n" << o.value.R << "\nt = " << describe(o.value.t));
    CHECK_FALSE(o.ok());
    CHECK(o.error.status == Status::degenerate_configuration);
    CHECK_FALSE(o.error.message.empty());
  }
  // Too few entries.
  const Outcome<Pose> few = pose_from_depths({Vec3(0, 0, 0), Vec3(1, 0, 0)}, rays, depths);
  CHECK(few.error.status == Status::invalid_count);
}

TEST_CASE("pose_from_depths fails for a zero depth", "[core]") {
  // The header: "Fails when M1 M2 M3 are collinear or a depth is zero."
  const std::vector<Vec3> points{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::vector<Vec3> rays{Vec3(0.1, 0.2, 1), Vec3(-0.3, 0.1, 1), Vec3(0.2, -0.4, 1)};
  for (int i = 0; i < 3; ++i) {
    std::vector<double> depths{2, 3, 4};
    depths[i] = 0;
    const Outcome<Pose> o = pose_from_depths(points, rays, depths);
    INFO("zero depth " << i << ": status " << status_name(o.error.status) << ", R =\n" << o.value.R);
    CHECK_FALSE(o.ok());
  }
}
