// solve_least_squares: the least-squares route alone, against solve()'s least_squares[0] on the
// same seeded problems (general, coplanar, the three image kinds), and its errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "generators.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

// The same minimum: the rotations and translations agree to well below the noise's effect.
void check_same_minimum(const LeastSquaresSolution& fast, const LeastSquaresSolution& full) {
  CHECK(rotation_error(fast.R, full.R) < 1e-8);
  CHECK((fast.t - full.t).norm() < 1e-8 * std::max(1.0, full.t.norm()));
  CHECK(fast.cost == Approx(full.cost).epsilon(1e-9).margin(1e-20));
  CHECK(fast.residual == Approx(full.residual).epsilon(1e-6).margin(1e-15));
  CHECK(fast.rms_px.has_value() == full.rms_px.has_value());
  assert_near(fast.center, Vec3(-(fast.R.transpose() * fast.t)), 1e-12, "center");
}

}  // namespace

TEST_CASE("solve_least_squares: the best least-squares minimum of solve(), for every image kind and n", "[lsq]") {
  for (ImageKind kind : {ImageKind::pixels, ImageKind::normalized, ImageKind::bearings})
    for (int n : {4, 5, 6, 10, 100}) {
      Rng rng("least squares route " + std::to_string(static_cast<int>(kind)) + " " + std::to_string(n));
      for (int k = 0; k < 20; ++k) {
        const OutlierScene s = outlier_scene(rng, n, 0, 1.0, kind);
        const Result full = require_ok(solve(s.problem));
        REQUIRE(!full.least_squares.empty());
        const LeastSquaresSolution fast = require_ok(solve_least_squares(s.problem));
        INFO("kind " << static_cast<int>(kind) << ", n " << n << ", problem " << k);
        check_same_minimum(fast, full.least_squares[0]);
      }
    }
}

TEST_CASE("solve_least_squares: noise-free data gives the true pose", "[lsq]") {
  Rng rng("least squares route exact");
  for (int n : {4, 7, 1000}) {
    const OutlierScene s = outlier_scene(rng, n, 0, 0.0);
    const LeastSquaresSolution fast = require_ok(solve_least_squares(s.problem));
    CHECK(rotation_error(fast.R, s.truth.R) < 1e-10);
    CHECK((fast.t - s.truth.t).norm() < 1e-10);
  }
}

TEST_CASE("solve_least_squares: coplanar points take the linear route of Theorem 5", "[lsq]") {
  Rng rng("least squares route coplanar");
  for (int k = 0; k < 10; ++k) {
    OutlierScene s = outlier_scene(rng, 12, 0, 0.5);
    // Flatten the object onto z = 0 and re-project it with the same camera and some noise.
    const Intrinsics K = outlier_scene_camera();
    for (size_t i = 0; i < s.problem.object_points.size(); ++i) {
      Vec3& M = s.problem.object_points[i];
      M.z() = 0;
      const Vec3 X = s.truth.R * M + s.truth.t;
      if (!(X.z() > 0.5)) M = Vec3(0.1 * static_cast<double>(i), 0.05 * static_cast<double>(i * i % 7), 0);
      const Vec3 Y = s.truth.R * M + s.truth.t;
      s.problem.image_points[i] = Vec2(K.fx * Y.x() / Y.z() + K.cx + 0.5 * rng.normal(), K.fy * Y.y() / Y.z() + K.cy + 0.5 * rng.normal());
    }
    const Outcome<Result> full = solve(s.problem);
    if (!full.ok() || full.value.configuration.points != PointConfiguration::coplanar || full.value.least_squares.empty())
      continue;
    check_same_minimum(require_ok(solve_least_squares(s.problem)), full.value.least_squares[0]);
  }
}

TEST_CASE("solve_least_squares: errors", "[lsq]") {
  Rng rng("least squares route errors");
  OutlierScene s = outlier_scene(rng, 3, 0, 0.0);
  CHECK(solve_least_squares(s.problem).error.status == Status::invalid_count);
  s = outlier_scene(rng, 6, 0, 0.0);
  for (size_t i = 0; i < 6; ++i) s.problem.object_points[i] = Vec3(static_cast<double>(i), 2.0 * static_cast<double>(i), 1);
  CHECK(solve_least_squares(s.problem).error.status == Status::degenerate_configuration);
  s.problem.image_points[2].x() = NAN;
  CHECK(solve_least_squares(s.problem).error.status == Status::not_finite);
}
