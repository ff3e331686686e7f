// solve_least_squares: the least-squares route alone, against solve()'s least_squares[0] on the
// same seeded problems (general, coplanar, the three image kinds), and its errors.
#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <string>
#include <vector>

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

TEST_CASE("solve_least_squares: points in grid order, as a scan gives them", "[lsq]") {
  // A 32 x 32 lattice listed row by row, on a gently curved surface 6 to 6.5 in front of the
  // camera: every 32nd point is one column, so a sample taken at a fixed stride would be collinear.
  Rng rng("least squares route grid");
  for (int k = 0; k < 3; ++k) {
    OutlierScene s = outlier_scene(rng, 1024, 0, 1.0);
    const Intrinsics K = outlier_scene_camera();
    for (int i = 0; i < 1024; ++i) {
      const double x = (i % 32) / 31.0 - 0.5, y = (i / 32) / 31.0 - 0.5;
      const Vec3 X(2 * x, 1.5 * y, 6 + 2 * (x * x - y * y));
      s.problem.object_points[i] = s.truth.R.transpose() * (X - s.truth.t);
      s.problem.image_points[i] = Vec2(K.fx * X.x() / X.z() + K.cx + rng.normal(), K.fy * X.y() / X.z() + K.cy + rng.normal());
    }
    const Result full = require_ok(solve(s.problem));
    REQUIRE(!full.least_squares.empty());
    INFO("problem " << k);
    check_same_minimum(require_ok(solve_least_squares(s.problem)), full.least_squares[0]);
  }
}

TEST_CASE("solve_least_squares: the classification's spreads are the centred points' singular values", "[lsq]") {
  // Points lifted off a plane (or spread off a line) by h, across the tolerance: classify() must
  // decide as the n x 3 SVD does, and report its condition number.
  Rng rng("least squares route spreads");
  for (const int n : {5, 40, 500})
    for (const double h : {1e-7, 2e-9, 5e-10, 0.0})
      for (const bool line : {false, true}) {
        std::vector<Vec3> M;
        for (int i = 0; i < n; ++i)
          M.push_back(line ? Vec3(rng.uniform(-3, 3), h * rng.normal(), h * rng.normal())
                           : Vec3(rng.uniform(-3, 3), rng.uniform(-2, 2), h * rng.normal()));
        const Mat3 turn = rng.rotation();
        for (Vec3& m : M) m = turn * m + Vec3(1, 2, 10);
        Eigen::MatrixXd centred(n, 3);
        Vec3 mean = Vec3::Zero();
        for (const Vec3& m : M) mean += m / n;
        for (int i = 0; i < n; ++i) centred.row(i) = (M[i] - mean).transpose();
        const Vec3 sv = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
        Problem problem;
        problem.object_points = M;
        problem.image_kind = ImageKind::bearings;
        for (const Vec3& m : M) problem.bearings.push_back(m);  // the camera at the origin
        const Configuration c = classify(require_ok(normalize(problem)));
        INFO("n " << n << ", h " << h << (line ? ", line" : ", plane") << ": singular values " << sv.transpose());
        const double line_spread = sv[1] / sv[0], plane_spread = sv[2] / sv[0];
        const PointConfiguration expected = line_spread <= 1e-9    ? PointConfiguration::collinear
                                            : plane_spread <= 1e-9 ? PointConfiguration::coplanar
                                                                   : PointConfiguration::general;
        // Not at the boundary, where rounding may decide either way.
        if (std::abs(line_spread / 1e-9 - 1) > 0.01 && std::abs(plane_spread / 1e-9 - 1) > 0.01)
          CHECK(c.points == expected);
        // Near a line the pose loses digits as 1 / spread^2 (classify.cpp), near a plane as 1 / spread.
        if (c.points == PointConfiguration::general)
          CHECK(c.condition_number ==
                Approx(std::max(1 / (line_spread * line_spread), 1 / plane_spread)).epsilon(1e-6));
      }
}
