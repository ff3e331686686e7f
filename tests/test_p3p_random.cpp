// Random P3P problems against their ground truth: normalized, pixel and bearing input, and the
// distance-based problem posed directly. Every expected value is computed here from the input.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

constexpr int kProblems = 2000;

// What the test knows: object points, the rays m_i the user's input stands for (recomputed here
// from that input), and the true pose.
struct Truth {
  std::array<Vec3, 3> M;
  std::array<Vec3, 3> m;
  Mat3 R;
  Vec3 t;
};

std::string describe_truth(const Truth& s) {
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < 3; ++i) os << "M" << i + 1 << " = " << describe(s.M[i]) << "  m" << i + 1 << " = " << describe(s.m[i]) << "\n";
  os << "R =\n" << s.R << "\nt = " << describe(s.t);
  return os.str();
}

// Checks shared by every pose solution (Def 2 and Def 3).
void check_pose(const Truth& s, const PoseSolution& p, const std::string& what) {
  INFO(what << ": R =\n" << p.R << "\nt = " << describe(p.t) << ", det field " << p.det);
  const double det = p.R.determinant();
  CHECK(std::abs(std::abs(det) - 1) <= 1e-12);
  CHECK((det > 0 ? 1 : -1) == p.det);
  const double orth = (p.R.transpose() * p.R - Mat3::Identity()).cwiseAbs().maxCoeff();
  CHECK(orth <= 1e-12);
  const double residual = max_ray_angle(s.M, s.m, p.R, p.t);
  CHECK(residual < 1e-9);
  CHECK(std::abs(p.residual - residual) <= 1e-12);
  const Vec3 center = -p.R.transpose() * p.t;
  CHECK((p.center - center).norm() <= 1e-12 * std::max(1.0, center.norm()));
  REQUIRE(p.depths.size() == 3);
  REQUIRE(p.distances.size() == 3);
  for (int i = 0; i < 3; ++i) {
    const Vec3 P = p.R * s.M[i] + p.t;
    INFO("point " << i << ": depth " << p.depths[i] << ", distance " << p.distances[i] << ", R M + t = " << describe(P));
    CHECK(p.depths[i] > 0);
    CHECK((p.depths[i] * s.m[i] - P).norm() <= 1e-9 * P.norm());
    CHECK(rel_diff(p.distances[i], P.norm()) <= 1e-11);
  }
  CHECK(rel_diff(p.y2, p.depths[1] / p.depths[0]) <= 1e-9);
  CHECK(rel_diff(p.y3, p.depths[2] / p.depths[0]) <= 1e-9);
}

void check_result(const Truth& s, const Result& r) {
  INFO("problem:\n" << describe_truth(s));
  REQUIRE(r.distance.requested);
  REQUIRE(r.rotation.requested);
  REQUIRE(r.orthogonal.requested);
  CHECK(r.distance.upper_bound == std::optional<int>(4));
  CHECK(r.rotation.upper_bound == std::optional<int>(4));
  CHECK(r.orthogonal.upper_bound == std::optional<int>(8));
  CHECK(r.distance.count() <= 4);
  CHECK(r.rotation.count() <= 4);
  CHECK(r.orthogonal.count() <= 8);
  CHECK(r.orthogonal.count() == 2 * r.rotation.count());
  CHECK(r.distance.count() == r.rotation.count());

  // The truth is among the rotation solutions.
  double best_rot = INFINITY, best_t = INFINITY;
  for (const PoseSolution& p : r.rotation.solutions) {
    const double e = rotation_error(p.R, s.R), et = rel_diff(p.t, s.t);
    if (std::max(e, et) < std::max(best_rot, best_t)) { best_rot = e; best_t = et; }
  }
  INFO("closest rotation solution: rotation error " << best_rot << ", relative translation error " << best_t
                                                    << "; " << describe_distances(r.rotation.solutions));
  CHECK(best_rot < 1e-9);
  CHECK(best_t < 1e-9);

  for (int k = 0; k < r.rotation.count(); ++k) {
    const PoseSolution& p = r.rotation.solutions[k];
    check_pose(s, p, "rotation solution " + std::to_string(k));
    CHECK(p.det == 1);
    CHECK(p.mirror_of == -1);
  }

  const Vec3 n = unit_normal(s.M);
  const double scale = std::max({1.0, s.M[0].norm(), s.M[1].norm(), s.M[2].norm()});
  for (int k = 0; k < r.orthogonal.count(); ++k) {
    const PoseSolution& p = r.orthogonal.solutions[k];
    check_pose(s, p, "orthogonal solution " + std::to_string(k));
    INFO("orthogonal solution " << k << " has mirror_of " << p.mirror_of);
    REQUIRE(p.mirror_of >= 0);
    REQUIRE(p.mirror_of < r.orthogonal.count());
    REQUIRE(p.mirror_of != k);
    const PoseSolution& twin = r.orthogonal.solutions[p.mirror_of];
    CHECK(twin.mirror_of == k);
    CHECK(twin.det == -p.det);
    CHECK(twin.R.determinant() * p.R.determinant() < 0);
    // The two centres are mirror images across the plane M1M2M3.
    const Vec3 mid = 0.5 * (p.center + twin.center), diff = p.center - twin.center;
    const double c_scale = std::max(scale, p.center.norm());
    INFO("centres " << describe(p.center) << " and " << describe(twin.center) << ", normal " << describe(n));
    CHECK(std::abs(n.dot(mid - s.M[0])) <= 1e-9 * c_scale);
    CHECK(diff.cross(n).norm() <= 1e-9 * c_scale);
    // Every det +1 orthogonal solution is one of the rotation solutions.
    if (p.det == 1) {
      int same = 0;
      for (const PoseSolution& q : r.rotation.solutions)
        same += (q.R - p.R).cwiseAbs().maxCoeff() <= 1e-12 && (q.t - p.t).norm() <= 1e-12 * std::max(1.0, q.t.norm());
      CHECK(same == 1);
    }
  }

  // Distance solutions: (2.1) holds, each is the distance triple of one rotation solution, and
  // the ratios and the case label agree with the geometry.
  for (int k = 0; k < r.distance.count(); ++k) {
    const DistanceSolution& d = r.distance.solutions[k];
    REQUIRE(d.distances.size() == 3);
    const Vec3 X = to_vec(d.distances);
    INFO("distance solution " << k << ": " << describe(X) << ", y2 " << d.y2 << ", y3 " << d.y3 << ", case "
                              << case_name(d.p3p_case));
    CHECK(X.minCoeff() > 0);
    CHECK(distance_equation_residual(s.M, s.m, X) <= 1e-9);
    CHECK(match_distances(r.rotation.solutions, X, 1e-9) >= 0);
    const double x1 = X[0] / s.m[0].norm();
    CHECK(rel_diff(d.y2, X[1] / s.m[1].norm() / x1) <= 1e-12);
    CHECK(rel_diff(d.y3, X[2] / s.m[2].norm() / x1) <= 1e-12);
    const double c = cos_ray3_side12(s.m, X);
    INFO("cos(ray OM3, M1M2) = " << c);
    if (std::abs(c) > 1e-6) CHECK(d.p3p_case == P3PCase::i);
    if (std::abs(c) < 1e-12) CHECK(d.p3p_case == P3PCase::ii);
  }
}

Truth truth_of(const P3PSample& s) { return {s.object_points, s.rays, s.R, s.t}; }

}  // namespace

TEST_CASE("random P3P, normalized input", "[core]") {
  Rng rng("random P3P, normalized input");
  for (int k = 0; k < kProblems; ++k) {
    INFO("problem " << k);
    const P3PSample s = lambda_twist_sample(rng);
    const Result r = require_ok(solve(normalized_problem(s)));
    check_result(truth_of(s), r);
  }
}

TEST_CASE("random P3P, pixel input", "[core]") {
  Rng rng("random P3P, pixel input");
  const Intrinsics K{800, 780, 320, 240, 0.5};
  for (int k = 0; k < kProblems; ++k) {
    INFO("problem " << k);
    const P3PSample s = lambda_twist_sample(rng);
    Problem p;
    p.image_kind = ImageKind::pixels;
    p.intrinsics = K;
    Truth truth = truth_of(s);
    for (int i = 0; i < 3; ++i) {
      const double x = s.rays[i].x(), y = s.rays[i].y();
      const Vec2 px(K.fx * x + K.skew * y + K.cx, K.fy * y + K.cy);
      p.object_points.push_back(s.object_points[i]);
      p.image_points.push_back(px);
      // m_i = K^-1 (u, v, 1), recomputed from the pixels.
      const double my = (px.y() - K.cy) / K.fy;
      truth.m[i] = Vec3((px.x() - K.cx - K.skew * my) / K.fx, my, 1.0);
      INFO("pixel " << i << " round trip");
      CHECK((truth.m[i] - s.rays[i]).norm() <= 1e-12);
    }
    const Result r = require_ok(solve(p));
    check_result(truth, r);
  }
}

TEST_CASE("random P3P, bearing input with scaled and backward rays", "[core]") {
  Rng rng("random P3P, bearing input with scaled and backward rays");
  int backward = 0;
  for (int k = 0; k < kProblems; ++k) {
    INFO("problem " << k);
    // Camera-frame points anywhere on spheres around the camera: in front or behind.
    Truth s;
    s.R = rng.rotation();
    s.t = Vec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
    for (int i = 0; i < 3; ++i) {
      const Vec3 P = rng.uniform(0.1, 10) * rng.unit_vector();
      s.M[i] = s.R.transpose() * (P - s.t);
      s.m[i] = std::pow(10.0, rng.uniform(-3, 3)) * P.normalized();
      backward += s.m[i].z() < 0;
    }
    const Result r = require_ok(solve(bearing_problem(s.M, s.m)));
    check_result(s, r);
  }
  INFO("rays pointing backwards: " << backward << " of " << 3 * kProblems);
  CHECK(backward > kProblems);
}

TEST_CASE("random distance problems contain the true distances", "[core]") {
  Rng rng("random distance problems contain the true distances");
  for (int k = 0; k < 500; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    DistanceProblem dp;
    dp.distances = Eigen::MatrixXd::Zero(3, 3);
    dp.ray_angles = Eigen::MatrixXd::Zero(3, 3);
    Vec3 X_true;
    for (int i = 0; i < 3; ++i) {
      X_true[i] = (s.R * s.object_points[i] + s.t).norm();
      for (int j = 0; j < 3; ++j) {
        if (i == j) continue;
        dp.distances(i, j) = (s.object_points[i] - s.object_points[j]).norm();
        dp.ray_angles(i, j) = angle_of(s.rays[i], s.rays[j]);
      }
    }
    INFO("problem " << k << ": d = " << dp.distances << "\ntheta = " << dp.ray_angles << "\ntrue X = " << describe(X_true));
    const Result r = require_ok(solve(dp));
    INFO(describe_distances(r.distance.solutions));
    CHECK(r.distance.requested);
    CHECK_FALSE(r.rotation.requested);
    CHECK_FALSE(r.orthogonal.requested);
    CHECK(r.rotation.count() == 0);
    CHECK(r.orthogonal.count() == 0);
    CHECK(r.distance.count() <= 4);
    CHECK(match_distances(r.distance.solutions, X_true, 1e-9) >= 0);
    for (const DistanceSolution& d : r.distance.solutions) {
      const Vec3 X = to_vec(d.distances);
      CHECK(X.minCoeff() > 0);
      double worst = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
          const double d2 = dp.distances(i, j) * dp.distances(i, j);
          worst = std::max(worst, std::abs(X[i] * X[i] + X[j] * X[j] - 2 * X[i] * X[j] * std::cos(dp.ray_angles(i, j)) - d2) / d2);
        }
      INFO("solution " << describe(X) << " violates (2.1) by " << worst);
      CHECK(worst <= 1e-9);
      CHECK(rel_diff(d.y2, X[1] / X[0]) <= 1e-12);
      CHECK(rel_diff(d.y3, X[2] / X[0]) <= 1e-12);
    }
  }
}
