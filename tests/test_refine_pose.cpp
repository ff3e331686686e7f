// Least-squares refinement (refine_pose.hpp) against synthetic ground truth: exact data in the three
// error models, noisy pixels, merging of duplicate minima, reflections as starts, points behind the
// camera, and bearings that point backwards.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "refine_pose.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

constexpr double kPi = 3.14159265358979323846;

// A camera of 640 x 480 pixels with f = 800 (and a little skew, so K is exercised in full).
Intrinsics camera() {
  Intrinsics K;
  K.fx = 800;
  K.fy = 790;
  K.cx = 320;
  K.cy = 240;
  K.skew = 0.5;
  return K;
}

Vec2 to_pixels(const Intrinsics& K, const Vec3& X) {
  const double x = X.x() / X.z(), y = X.y() / X.z();
  return Vec2(K.fx * x + K.skew * y + K.cx, K.fy * y + K.cy);
}

Vec3 from_pixels(const Intrinsics& K, const Vec2& u) {
  const double y = (u.y() - K.cy) / K.fy;
  return Vec3((u.x() - K.cx - K.skew * y) / K.fx, y, 1.0);
}

struct Scene {
  std::vector<Vec3> M;  // object points
  Pose truth;
};

// n points seen inside the image, at depths in [4, 8]; the object origin sits among them.
Scene scene_in_front(Rng& rng, int n) {
  const Intrinsics K = camera();
  Scene s;
  s.truth.R = rng.rotation();
  s.truth.t = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 8));
  for (int i = 0; i < n; ++i) {
    const Vec3 m = from_pixels(K, Vec2(rng.uniform(0, 640), rng.uniform(0, 480)));
    const Vec3 X = rng.uniform(4, 8) * m;
    s.M.push_back(s.truth.R.transpose() * (X - s.truth.t));
  }
  return s;
}

// n points all around the camera (an omnidirectional one), at distances in [2, 10].
Scene scene_all_around(Rng& rng, int n) {
  Scene s;
  s.truth.R = rng.rotation();
  s.truth.t = Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
  for (int i = 0; i < n; ++i) {
    const Vec3 X = rng.uniform(2, 10) * rng.unit_vector();
    s.M.push_back(s.truth.R.transpose() * (X - s.truth.t));
  }
  return s;
}

Vec3 camera_point(const Scene& s, int i) { return s.truth.R * s.M[i] + s.truth.t; }

// The scene's image in the given kind; pixel noise sigma_px (pixels only), angular noise
// sigma_rad (bearings only, bearings of random lengths).
Problem image_of(const Scene& s, ImageKind kind, Rng& rng, double sigma_px = 0, double sigma_rad = 0) {
  Problem p;
  p.image_kind = kind;
  p.object_points = s.M;
  p.intrinsics = camera();
  for (size_t i = 0; i < s.M.size(); ++i) {
    const Vec3 X = camera_point(s, static_cast<int>(i));
    if (kind == ImageKind::pixels) {
      p.image_points.push_back(to_pixels(p.intrinsics, X) + sigma_px * Vec2(rng.normal(), rng.normal()));
    } else if (kind == ImageKind::normalized) {
      p.image_points.push_back(Vec2(X.x() / X.z(), X.y() / X.z()));
    } else {
      Vec3 b = X.normalized();
      if (sigma_rad > 0) {
        const Vec3 axis = b.cross(rng.unit_vector()).normalized();
        b = Eigen::AngleAxisd(sigma_rad * rng.normal(), axis) * b;
      }
      p.bearings.push_back(rng.uniform(0.1, 10) * b);
    }
  }
  return p;
}

// The pose rotated by angle radians about a random axis and moved by rel |t| in a random direction.
Pose perturb(const Pose& pose, Rng& rng, double angle, double rel) {
  Pose q;
  q.R = Eigen::AngleAxisd(angle, rng.unit_vector()).toRotationMatrix() * pose.R;
  q.t = pose.t + rel * pose.t.norm() * rng.unit_vector();
  return q;
}

double translation_error(const Pose& a, const Pose& b) { return (a.t - b.t).norm() / std::max(1.0, b.t.norm()); }

const char* kind_name(ImageKind kind) {
  return kind == ImageKind::pixels ? "pixels" : kind == ImageKind::normalized ? "normalized" : "bearings";
}

}  // namespace

TEST_CASE("refine: exact data from a perturbed start converges to the truth in all three models", "[refine]") {
  Rng rng(std::string("refine: exact data from a perturbed start"));
  int worst_iterations = 0;
  for (const ImageKind kind : {ImageKind::pixels, ImageKind::normalized, ImageKind::bearings}) {
    for (int trial = 0; trial < 20; ++trial) {
      const int n = 4 + trial % 17;
      const Scene s = scene_in_front(rng, n);
      const Normalized p = require_ok(normalize(image_of(s, kind, rng)));
      const Pose start = perturb(s.truth, rng, 0.1, 0.1);
      const refine::Refined r = refine::refine_pose(p, start);
      INFO(kind_name(kind) << " trial " << trial << " n = " << n << ": iterations " << r.iterations << ", cost "
                           << r.cost);
      CHECK(r.converged);
      CHECK(rotation_error(r.pose.R, s.truth.R) <= 1e-10);
      CHECK(translation_error(r.pose, s.truth) <= 1e-10);
      CHECK(r.residual <= 1e-10);
      CHECK(r.cost <= 1e-16 * n * (kind == ImageKind::pixels ? 800.0 * 800.0 : 1.0));
      CHECK(std::abs(r.pose.R.determinant() - 1) <= 1e-14);
      CHECK(r.iterations <= 15);  // Gauss-Newton speed: the Jacobians are right
      worst_iterations = std::max(worst_iterations, r.iterations);
    }
  }
  INFO("worst iteration count " << worst_iterations);
  SUCCEED();
}

TEST_CASE("refine: the pixel cost is the squared pixel error, skew included", "[refine]") {
  Rng rng(std::string("refine: the pixel cost is the squared pixel error"));
  const Scene s = scene_in_front(rng, 30);
  Problem problem = image_of(s, ImageKind::pixels, rng);
  double expected = 0;
  for (auto& u : problem.image_points) {
    const Vec2 e(rng.normal(), rng.normal());
    u += e;
    expected += e.squaredNorm();
  }
  const Normalized p = require_ok(normalize(problem));
  assert_near(refine::reprojection_cost(p, s.truth), expected, 1e-9 * expected, "cost at truth");

  // Normalized: the error on the image plane z = 1.
  Problem normalized = image_of(s, ImageKind::normalized, rng);
  double expected_normalized = 0;
  for (auto& u : normalized.image_points) {
    const Vec2 e = 1e-3 * Vec2(rng.normal(), rng.normal());
    u += e;
    expected_normalized += e.squaredNorm();
  }
  const Normalized q = require_ok(normalize(normalized));
  assert_near(refine::reprojection_cost(q, s.truth), expected_normalized, 1e-9 * expected_normalized,
              "normalized cost at truth");
}

TEST_CASE("refine: noisy pixels reach a minimum below the truth with the expected rms", "[refine]") {
  Rng rng(std::string("refine: noisy pixels"));
  const double sigma = 1.0;
  for (const int n : {10, 50, 200, 2000}) {
    const int trials = n == 10 ? 20 : n == 2000 ? 1 : 5;
    double sum_ratio = 0, worst_rotation = 0;
    for (int trial = 0; trial < trials; ++trial) {
      const Scene s = scene_in_front(rng, n);
      const Normalized p = require_ok(normalize(image_of(s, ImageKind::pixels, rng, sigma)));
      const Pose start = perturb(s.truth, rng, 0.1, 0.1);
      const std::vector<LeastSquaresSolution> ls = refine::least_squares(p, {start});
      INFO("n = " << n << " trial " << trial);
      REQUIRE(ls.size() == 1);
      const LeastSquaresSolution& best = ls[0];
      const double truth_cost = refine::reprojection_cost(p, s.truth);
      CHECK(best.cost <= truth_cost);
      assert_near(best.cost, refine::reprojection_cost(p, Pose{best.R, best.t}), 1e-12 * best.cost, "cost field");
      assert_near(best.center, -(best.R.transpose() * best.t), 1e-12 * best.t.norm(), "center");
      const double rotation = rotation_error(best.R, s.truth.R);
      worst_rotation = std::max(worst_rotation, rotation);
      CHECK(rotation < kPi / 180);
      REQUIRE(best.rms_px.has_value());
      assert_near(*best.rms_px, std::sqrt(best.cost / n), 1e-12, "rms_px");
      // E[cost] = (2n - 6) sigma^2, so rms_px = sqrt(cost / n) ~ sigma sqrt((2n - 6) / n).
      const double expected_rms = sigma * std::sqrt((2.0 * n - 6) / n);
      const double ratio = *best.rms_px / expected_rms;
      sum_ratio += ratio;
      INFO("rms_px " << *best.rms_px << " expected " << expected_rms);
      if (n >= 50) CHECK(std::abs(ratio - 1) <= 0.3);
    }
    INFO("n = " << n << ": mean rms ratio " << sum_ratio / trials << ", worst rotation error " << worst_rotation);
    CHECK(std::abs(sum_ratio / trials - 1) <= 0.3);
    CHECK(worst_rotation < kPi / 180);
  }
}

TEST_CASE("refine: starts that reach the same minimum are merged", "[refine]") {
  Rng rng(std::string("refine: starts that reach the same minimum are merged"));
  for (const ImageKind kind : {ImageKind::pixels, ImageKind::normalized, ImageKind::bearings}) {
    for (const double sigma : {0.0, 1.0}) {
      const Scene s = scene_in_front(rng, 25);
      const Normalized p = require_ok(normalize(image_of(s, kind, rng, sigma, sigma * 1e-3)));
      std::vector<Pose> starts{s.truth, s.truth};
      for (int k = 0; k < 6; ++k) starts.push_back(perturb(s.truth, rng, 0.03 * (k + 1), 0.02 * (k + 1)));
      const std::vector<LeastSquaresSolution> ls = refine::least_squares(p, starts);
      INFO(kind_name(kind) << " sigma " << sigma);
      REQUIRE(ls.size() == 1);
      CHECK(rotation_error(ls[0].R, s.truth.R) < (sigma == 0 ? 1e-10 : 1e-2));
      CHECK(ls[0].rms_px.has_value() == (kind == ImageKind::pixels));
    }
  }
}

TEST_CASE("refine: distinct minima are kept apart and sorted by cost", "[refine]") {
  // Exact P3P data has up to four exact poses; random starts reach several of them, and sometimes a
  // spurious local minimum of the image error with a positive cost.
  Rng rng(std::string("refine: distinct minima are kept apart"));
  int most_exact = 0, spurious = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Scene s = scene_in_front(rng, 3);
    const Normalized p = require_ok(normalize(image_of(s, ImageKind::normalized, rng)));
    std::vector<Pose> starts;
    for (int k = 0; k < 40; ++k) {
      Pose start;
      start.R = rng.rotation();
      // The camera 6 units from the points' centroid, looking at it.
      const Vec3 centroid = (s.M[0] + s.M[1] + s.M[2]) / 3;
      start.t = Vec3(0, 0, 6) - start.R * centroid;
      starts.push_back(start);
    }
    const std::vector<LeastSquaresSolution> ls = refine::least_squares(p, starts);
    INFO("trial " << trial << ": " << ls.size() << " minima");
    REQUIRE(!ls.empty());
    int exact = 0;
    bool truth_found = false;
    for (size_t a = 0; a < ls.size(); ++a) {
      INFO("minimum " << a << ": cost " << ls[a].cost << ", residual " << ls[a].residual);
      if (ls[a].residual <= 1e-9) {
        ++exact;
        truth_found = truth_found || rotation_error(ls[a].R, s.truth.R) <= 1e-10;
      } else {
        // A genuine minimum: refining it again stays put.
        ++spurious;
        const refine::Refined again = refine::refine_pose(p, Pose{ls[a].R, ls[a].t});
        CHECK(again.converged);
        CHECK(again.cost >= ls[a].cost * (1 - 1e-9));
        CHECK(rotation_error(again.pose.R, ls[a].R) < 1e-4);
      }
      if (a > 0) CHECK(ls[a - 1].cost <= ls[a].cost);
      for (size_t b = 0; b < a; ++b) CHECK(rotation_error(ls[a].R, ls[b].R) > 1e-6);
    }
    CHECK(truth_found);
    CHECK(exact <= 4);
    most_exact = std::max(most_exact, exact);
  }
  INFO(spurious << " spurious minima");
  CHECK(most_exact >= 2);
}

TEST_CASE("refine: a start with det R = -1 is skipped", "[refine]") {
  Rng rng(std::string("refine: a start with det R = -1 is skipped"));
  const Scene s = scene_in_front(rng, 12);
  const Normalized p = require_ok(normalize(image_of(s, ImageKind::pixels, rng, 0.5)));
  const Mat3 H = Eigen::Vector3d(1, 1, -1).asDiagonal();
  const Pose reflection{s.truth.R * H, s.truth.t};
  REQUIRE(reflection.R.determinant() < 0);
  CHECK(refine::least_squares(p, {reflection}).empty());
  const refine::Refined r = refine::refine_pose(p, reflection);
  CHECK(!r.converged);
  CHECK(r.iterations == 0);
  CHECK(r.pose.R == reflection.R);
  const std::vector<LeastSquaresSolution> ls = refine::least_squares(p, {reflection, perturb(s.truth, rng, 0.1, 0.1)});
  REQUIRE(ls.size() == 1);
  CHECK(ls[0].R.determinant() > 0);
  CHECK(rotation_error(ls[0].R, s.truth.R) < 1e-2);

  // A start that is a rotation only up to scale is projected onto SO(3) and refined.
  const Pose scaled{2.0 * perturb(s.truth, rng, 0.05, 0.05).R, s.truth.t};
  const std::vector<LeastSquaresSolution> from_scaled = refine::least_squares(p, {scaled});
  REQUIRE(from_scaled.size() == 1);
  CHECK(rotation_error(from_scaled[0].R, ls[0].R) < 1e-9);
}

TEST_CASE("refine: points behind the camera", "[refine]") {
  Rng rng(std::string("refine: points behind the camera"));
  const Scene s = scene_in_front(rng, 15);
  const Normalized p = require_ok(normalize(image_of(s, ImageKind::pixels, rng, 1.0)));
  // Turn the camera half a turn about its y axis: every point is behind it.
  const Mat3 half_turn = Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();
  const Pose behind{half_turn * s.truth.R, half_turn * s.truth.t};
  const double cost = refine::reprojection_cost(p, behind);
  CHECK(std::isfinite(cost));
  CHECK(cost >= 1e20);
  const refine::Refined r = refine::refine_pose(p, behind);
  CHECK(!r.converged);
  CHECK(refine::least_squares(p, {behind}).empty());

  // Random poses around the scene: whatever least_squares keeps has every point in front.
  std::vector<Pose> starts;
  for (int k = 0; k < 30; ++k) starts.push_back(perturb(s.truth, rng, rng.uniform(0, kPi), rng.uniform(0, 1)));
  const std::vector<LeastSquaresSolution> ls = refine::least_squares(p, starts);
  REQUIRE(!ls.empty());
  for (const LeastSquaresSolution& m : ls)
    for (const Vec3& M : s.M) CHECK((m.R * M + m.t).z() > 0);
  CHECK(rotation_error(ls[0].R, s.truth.R) < 1e-2);
}

TEST_CASE("refine: bearings that point backwards", "[refine]") {
  Rng rng(std::string("refine: bearings that point backwards"));
  for (int trial = 0; trial < 10; ++trial) {
    const Scene s = scene_all_around(rng, 20);
    int backwards = 0;
    for (int i = 0; i < 20; ++i) backwards += camera_point(s, i).z() < 0;
    REQUIRE(backwards > 0);

    // Exact bearings: back to the truth.
    const Normalized exact = require_ok(normalize(image_of(s, ImageKind::bearings, rng)));
    const Pose start = perturb(s.truth, rng, 0.1, 0.1);
    const refine::Refined r = refine::refine_pose(exact, start);
    INFO("trial " << trial << ": " << backwards << " backward rays, " << r.iterations << " iterations");
    CHECK(r.converged);
    CHECK(rotation_error(r.pose.R, s.truth.R) <= 1e-10);
    CHECK(translation_error(r.pose, s.truth) <= 1e-10);
    CHECK(r.residual <= 1e-10);

    // Noisy bearings (1 mrad): a minimum below the truth, near it, kept by least_squares.
    const Normalized noisy = require_ok(normalize(image_of(s, ImageKind::bearings, rng, 0, 1e-3)));
    const std::vector<LeastSquaresSolution> ls = refine::least_squares(noisy, {start});
    REQUIRE(ls.size() == 1);
    CHECK(ls[0].cost <= refine::reprojection_cost(noisy, s.truth));
    CHECK(rotation_error(ls[0].R, s.truth.R) < 3e-3);
    CHECK(!ls[0].rms_px.has_value());
    // The cost is about the sum of squared angles: the noise puts (1 mrad)^2 / 2 on each of the
    // 2 x 20 - 6 degrees of freedom left, 17e-6 in expectation.
    CHECK(ls[0].cost > 0.4 * 17e-6);
    CHECK(ls[0].cost < 2.0 * 17e-6);
  }

  // A direction opposite to its bearing does not fit it: the cost of one such point is |f - b|^2 = 4.
  Problem one;
  one.image_kind = ImageKind::bearings;
  one.object_points = {Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  one.bearings = {Vec3(0, 0, -1), Vec3(1, 0, 1), Vec3(0, 1, 1)};
  const Normalized q = require_ok(normalize(one));
  assert_near(refine::reprojection_cost(q, Pose{}), 4.0, 1e-15, "antipodal cost");
}

namespace {

// Moving pose by eps along any of the 12 directions +-w_k, +-dt_k (eps relative to |t| for dt)
// does not lower its cost: the refinement's gradient, and so its Jacobian, is the cost's.
void check_minimum(const Normalized& p, const Pose& pose, double eps) {
  const double cost = refine::reprojection_cost(p, pose);
  for (int k = 0; k < 6; ++k)
    for (const double sign : {-1.0, 1.0}) {
      Pose q = pose;
      if (k < 3) q.R = Eigen::AngleAxisd(sign * eps, Vec3::Unit(k)).toRotationMatrix() * pose.R;
      else q.t[k - 3] += sign * eps * pose.t.norm();
      INFO("direction " << k << " sign " << sign);
      CHECK(refine::reprojection_cost(p, q) >= cost);
    }
}

}  // namespace

TEST_CASE("refine: the sampled first stage (n > 64) keeps exact and noisy answers", "[refine]") {
  Rng rng(std::string("refine: the sampled first stage"));
  for (const ImageKind kind : {ImageKind::pixels, ImageKind::normalized, ImageKind::bearings})
    for (const int n : {65, 200, 1000}) {
      INFO(kind_name(kind) << " n = " << n);
      // Exact data: the truth to rounding, as with one stage.
      const Scene s = scene_in_front(rng, n);
      const Normalized exact = require_ok(normalize(image_of(s, kind, rng)));
      const refine::Refined r = refine::refine_pose(exact, perturb(s.truth, rng, 0.1, 0.1));
      CHECK(r.converged);
      CHECK(rotation_error(r.pose.R, s.truth.R) <= 1e-10);
      CHECK(translation_error(r.pose, s.truth) <= 1e-10);
      CHECK(r.residual <= 1e-10);

      // Noisy data: a minimum of the cost over every point, which refining again does not move,
      // and the fields describe the returned pose.
      const Normalized noisy = require_ok(normalize(image_of(s, kind, rng, 1.0, 1e-3)));
      const refine::Refined first = refine::refine_pose(noisy, perturb(s.truth, rng, 0.05, 0.05));
      REQUIRE(first.converged);
      check_minimum(noisy, first.pose, 1e-6);
      const refine::Refined again = refine::refine_pose(noisy, first.pose);
      CHECK(rotation_error(again.pose.R, first.pose.R) <= 1e-9);
      CHECK(translation_error(again.pose, first.pose) <= 1e-9);
      assert_near(first.cost, refine::reprojection_cost(noisy, first.pose), 1e-12 * first.cost, "cost field");
      assert_near(first.residual, ray_angle_residual(noisy.object_points, noisy.rays, first.pose.R, first.pose.t),
                  1e-12, "residual field");
      CHECK(std::abs(first.pose.R.determinant() - 1) <= 1e-14);
      CHECK(first.iterations <= 20);
    }
}

TEST_CASE("refine: least_squares_from_best_start refines the start that fits best", "[refine]") {
  Rng rng(std::string("refine: least_squares_from_best_start"));
  for (const int n : {12, 300}) {
    const Scene s = scene_in_front(rng, n);
    const Normalized p = require_ok(normalize(image_of(s, ImageKind::pixels, rng, 1.0)));
    // A good start among far ones (a half turn puts every point behind the camera; a reflection
    // is no rotation): the minimum is the good start's.
    const Mat3 half_turn = Eigen::AngleAxisd(kPi, Vec3::UnitY()).toRotationMatrix();
    const Pose good = perturb(s.truth, rng, 0.02, 0.02);
    const std::vector<Pose> starts{Pose{half_turn * s.truth.R, half_turn * s.truth.t},
                                   perturb(s.truth, rng, 0.6, 0.3), good,
                                   Pose{s.truth.R * Vec3(1, 1, -1).asDiagonal(), s.truth.t}};
    const std::optional<LeastSquaresSolution> best = refine::least_squares_from_best_start(p, starts);
    REQUIRE(best.has_value());
    const std::vector<LeastSquaresSolution> alone = refine::least_squares(p, {good});
    REQUIRE(alone.size() == 1);
    INFO("n = " << n);
    CHECK(rotation_error(best->R, alone[0].R) <= 1e-12);
    CHECK(best->cost == alone[0].cost);
    CHECK(best->rms_px.has_value());
    // Nothing to refine, or only starts that end behind the camera: no minimum.
    CHECK(!refine::least_squares_from_best_start(p, {}).has_value());
    CHECK(!refine::least_squares_from_best_start(p, {starts[0]}).has_value());
  }
}

TEST_CASE("refine: square pixels without skew (the closed-form passes) reach the general product's minimum", "[refine]") {
  // fy = fx (1 + 1e-12) takes the general J^T J; the minimum moves by about 1e-12, far below the
  // tolerances, so a wrong J^T r shows as a different minimum, and a wrong J^T J as more iterations
  // (Gauss-Newton's quadratic convergence on exact data needs the right one).
  Rng rng(std::string("refine: square pixels"));
  for (const int n : {6, 40, 300})
    for (const double sigma : {0.0, 1.0}) {
    const Scene s = scene_in_front(rng, n);
    Problem problem = image_of(s, ImageKind::pixels, rng, sigma);
    problem.intrinsics.fy = problem.intrinsics.fx;
    problem.intrinsics.skew = 0;
    const Normalized square = require_ok(normalize(problem));
    problem.intrinsics.fy = problem.intrinsics.fx * (1 + 1e-12);
    const Normalized general = require_ok(normalize(problem));
    const Pose start = perturb(s.truth, rng, 0.05, 0.05);
    const refine::Refined a = refine::refine_pose(square, start), b = refine::refine_pose(general, start);
    INFO("n = " << n << ", sigma = " << sigma);
    REQUIRE(a.converged);
    REQUIRE(b.converged);
    CHECK(rotation_error(a.pose.R, b.pose.R) <= 1e-9);
    CHECK(translation_error(a.pose, b.pose) <= 1e-9);
    if (sigma > 0) assert_near(a.cost, b.cost, 1e-9 * b.cost, "cost");
    CHECK(a.iterations <= b.iterations);
  }
}
