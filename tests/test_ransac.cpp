// RANSAC (core/src/ransac.hpp) against seeded scenes with outliers and their truth
// (outlier_scene in generators.hpp): the pose, the recall and precision of the inliers, the three
// kinds of input, points behind the camera, determinism, the adaptive stop, and bad options.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ransac.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

constexpr double kDegree = 3.14159265358979323846 / 180;
constexpr double kThresholdPx = 3;  // about 3 sigma at 1 px: an inlier falls outside with probability exp(-4.5) ~ 1%

// The threshold of kThresholdPx pixels in the scene's units (f = 800: normalized units, radians).
RansacOptions options_for(ImageKind kind, std::uint64_t seed = 0) {
  RansacOptions o;
  o.threshold = kind == ImageKind::pixels ? kThresholdPx : kThresholdPx / outlier_scene_camera().fx;
  o.seed = seed;
  return o;
}

struct Score {
  double recall;     // true inliers found, over the true inliers
  double precision;  // true inliers found, over the points found
};

Score score(const OutlierScene& s, const std::vector<int>& inliers) {
  int truth = 0, found = 0;
  for (bool outlier : s.outlier) truth += !outlier;
  for (int i : inliers) found += !s.outlier[i];
  return {static_cast<double>(found) / truth, static_cast<double>(found) / static_cast<double>(inliers.size())};
}

// What holds for every result: ascending distinct indices, center = -R^T t, R a rotation, rms_px
// exactly with intrinsics, a residual within the threshold's reach, iterations within the cap.
void check_shape(const RansacResult& r, const Problem& p, const RansacOptions& o) {
  REQUIRE(!r.inliers.empty());
  for (size_t k = 1; k < r.inliers.size(); ++k) REQUIRE(r.inliers[k - 1] < r.inliers[k]);
  REQUIRE(r.inliers.front() >= 0);
  REQUIRE(r.inliers.back() < static_cast<int>(p.object_points.size()));
  assert_near(r.center, Vec3(-(r.pose.R.transpose() * r.pose.t)), 1e-12, "center");
  assert_near(r.pose.R * r.pose.R.transpose(), Mat3::Identity(), 1e-12, "R R^T");
  CHECK(r.pose.R.determinant() > 0);
  CHECK(r.rms_px.has_value() == (p.image_kind == ImageKind::pixels));
  CHECK(r.residual >= 0);
  CHECK(r.iterations >= 1);
  CHECK(r.iterations <= o.max_iterations);
}

}  // namespace

TEST_CASE("ransac: n = 100, 30% and 60% outliers, 1 px noise: the pose, and the inliers", "[ransac]") {
  struct Expected {
    double outliers;       // the fraction
    int scenes;
    double rotation;       // largest rotation error, degrees
    double recall;         // smallest recall (precision: 0.95 always)
    int fewest, most;      // iterations
  };
  // About log(0.001) / log(1 - w^4) samples: 25 at 30% outliers, 267 at 60%, where 40 inliers
  // make the recall coarser (4 past 3 sigma is already 10%).
  const Expected e = GENERATE(values<Expected>({{0.3, 20, 0.25, 0.95, 1, 100}, {0.6, 10, 0.3, 0.9, 100, 2000}}));
  Rng rng("ransac outliers " + std::to_string(e.outliers));
  for (int k = 0; k < e.scenes; ++k) {
    const OutlierScene s = outlier_scene(rng, 100, e.outliers, 1.0);
    const RansacOptions o = options_for(ImageKind::pixels, static_cast<std::uint64_t>(k));
    const RansacResult r = require_ok(ransac(s.problem, o));
    const Score sc = score(s, r.inliers);
    INFO(e.outliers << " outliers, scene " << k << ": " << r.inliers.size() << " inliers, recall " << sc.recall
                    << ", precision " << sc.precision << ", rotation error "
                    << rotation_error(r.pose.R, s.truth.R) / kDegree << " deg, " << r.iterations << " iterations");
    check_shape(r, s.problem, o);
    CHECK(rotation_error(r.pose.R, s.truth.R) < e.rotation * kDegree);
    CHECK((r.pose.t - s.truth.t).norm() < 0.05 * std::max(1.0, s.truth.t.norm()));
    CHECK(sc.recall >= e.recall);
    CHECK(sc.precision >= 0.95);
    // The least-squares fit with 1 px noise per coordinate (rms sqrt 2 px, less the few cut off at
    // the threshold).
    REQUIRE(r.rms_px);
    CHECK(*r.rms_px > 0.9);
    CHECK(*r.rms_px < 1.6);
    CHECK(r.residual < 2 * kThresholdPx / 800);
    CHECK(r.iterations >= e.fewest);
    CHECK(r.iterations <= e.most);
  }
}

TEST_CASE("ransac: the pose is the least-squares fit of its inliers", "[ransac]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  const OutlierScene s = outlier_scene(rng, 100, 0.3, 1.0);
  const RansacResult r = require_ok(ransac(s.problem, options_for(ImageKind::pixels)));
  Problem inliers = s.problem;
  inliers.object_points.clear();
  inliers.image_points.clear();
  for (int i : r.inliers) {
    inliers.object_points.push_back(s.problem.object_points[i]);
    inliers.image_points.push_back(s.problem.image_points[i]);
  }
  const Result all = require_ok(solve(inliers));
  REQUIRE(!all.least_squares.empty());
  assert_near(r.pose.R, all.least_squares[0].R, 1e-8, "R against the least squares of the inliers");
  assert_near(r.pose.t, all.least_squares[0].t, 1e-8 * r.pose.t.norm(), "t");
  assert_near(*r.rms_px, *all.least_squares[0].rms_px, 1e-8, "rms_px");
}

TEST_CASE("ransac: without outliers it is the least-squares answer on every point", "[ransac]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  SECTION("noise-free, every kind of input: every point, the true pose") {
    for (const ImageKind kind : {ImageKind::pixels, ImageKind::normalized, ImageKind::bearings}) {
      const OutlierScene s = outlier_scene(rng, 30, 0.0, 0.0, kind);
      const RansacResult r = require_ok(ransac(s.problem, options_for(kind)));
      CHECK(r.inliers.size() == 30);
      assert_near(r.pose.R, s.truth.R, 1e-9, "R");
      assert_near(r.pose.t, s.truth.t, 1e-9 * std::max(1.0, s.truth.t.norm()), "t");
      CHECK(r.residual < 1e-9);
      if (r.rms_px) CHECK(*r.rms_px < 1e-6);
      CHECK(r.iterations <= 2);  // w = 1: the first good sample settles it
    }
  }
  SECTION("1 px noise, a threshold no inlier reaches: solve's best least-squares pose") {
    for (int k = 0; k < 5; ++k) {
      const OutlierScene s = outlier_scene(rng, 100, 0.0, 1.0);
      RansacOptions o = options_for(ImageKind::pixels);
      o.threshold = 8;  // exp(-32): no 1 px inlier is past it
      const RansacResult r = require_ok(ransac(s.problem, o));
      const Result all = require_ok(solve(s.problem));
      REQUIRE(!all.least_squares.empty());
      CHECK(r.inliers.size() == 100);
      assert_near(r.pose.R, all.least_squares[0].R, 1e-8, "R");
      assert_near(r.pose.t, all.least_squares[0].t, 1e-8 * r.pose.t.norm(), "t");
      assert_near(*r.rms_px, *all.least_squares[0].rms_px, 1e-8, "rms_px");
      assert_near(r.residual, all.least_squares[0].residual, 1e-8, "residual");
    }
  }
}

TEST_CASE("ransac: normalized points and bearings, thresholds in their own units", "[ransac]") {
  SECTION("normalized: the same inliers and pose as the same scene in pixels") {
    for (int k = 0; k < 5; ++k) {
      const std::string name = "ransac normalized " + std::to_string(k);
      Rng rng_px(name), rng_n(name);
      const OutlierScene px = outlier_scene(rng_px, 100, 0.3, 1.0, ImageKind::pixels);
      const OutlierScene s = outlier_scene(rng_n, 100, 0.3, 1.0, ImageKind::normalized);
      const RansacOptions o = options_for(ImageKind::normalized);
      const RansacResult r = require_ok(ransac(s.problem, o));
      const RansacResult r_px = require_ok(ransac(px.problem, options_for(ImageKind::pixels)));
      INFO("scene " << k);
      check_shape(r, s.problem, o);
      CHECK(!r.rms_px);
      CHECK(rotation_error(r.pose.R, s.truth.R) < 0.25 * kDegree);
      CHECK(score(s, r.inliers).recall >= 0.95);
      CHECK(score(s, r.inliers).precision >= 0.95);
      // With f = 800 and no skew the normalized error is the pixel error over 800.
      CHECK(r.inliers == r_px.inliers);
      assert_near(r.pose.R, r_px.pose.R, 1e-8, "R against pixels");
    }
  }
  SECTION("bearings all around the camera, many pointing backwards") {
    Rng rng("ransac bearings");
    for (int k = 0; k < 10; ++k) {
      const OutlierScene s = outlier_scene(rng, 100, 0.3, 1.0, ImageKind::bearings);
      const RansacOptions o = options_for(ImageKind::bearings, static_cast<std::uint64_t>(k));
      const RansacResult r = require_ok(ransac(s.problem, o));
      const Score sc = score(s, r.inliers);
      INFO("scene " << k << ": recall " << sc.recall << ", precision " << sc.precision);
      check_shape(r, s.problem, o);
      CHECK(!r.rms_px);
      CHECK(rotation_error(r.pose.R, s.truth.R) < 0.25 * kDegree);
      CHECK(sc.recall >= 0.95);
      CHECK(sc.precision >= 0.95);
      CHECK(r.residual < 2 * o.threshold);
      int backwards = 0;
      for (int i : r.inliers) backwards += s.problem.bearings[i].z() < 0;
      CHECK(backwards > 10);
    }
  }
}

TEST_CASE("ransac: a point behind the camera is an outlier even where its image fits", "[ransac]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  OutlierScene s = outlier_scene(rng, 60, 0.0, 1.0);
  // M' with R M' + t = -(R M + t): the camera point through the optical centre, on the same image
  // line, so its projection x/z, y/z is that of M exactly.
  const std::vector<int> mirrored = {3, 17, 29, 41, 55};
  for (int i : mirrored) {
    const Vec3 X = s.truth.R * s.problem.object_points[i] + s.truth.t;
    s.problem.object_points.push_back(s.truth.R.transpose() * (-X - s.truth.t));
    s.problem.image_points.push_back(s.problem.image_points[i]);
  }
  const RansacResult r = require_ok(ransac(s.problem, options_for(ImageKind::pixels)));
  CHECK(rotation_error(r.pose.R, s.truth.R) < 0.25 * kDegree);
  for (int i : r.inliers) CHECK(i < 60);
  CHECK(r.inliers.size() >= 57);
}

TEST_CASE("ransac: coplanar points (a planar target) with outliers", "[ransac]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  const Intrinsics K = outlier_scene_camera();
  Problem p;
  p.image_kind = ImageKind::pixels;
  p.intrinsics = K;
  const Mat3 R = Eigen::AngleAxisd(0.5, Vec3(1, 2, 0).normalized()).toRotationMatrix();
  const Vec3 t(0.2, -0.1, 5);
  std::vector<bool> outlier;
  for (int i = 0; i < 60; ++i) {
    const Vec3 M(rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), 0);
    const Vec3 X = R * M + t;
    outlier.push_back(i % 3 == 1);
    p.object_points.push_back(M);
    p.image_points.push_back(outlier.back() ? Vec2(rng.uniform(0, 640), rng.uniform(0, 480))
                                            : Vec2(K.fx * X.x() / X.z() + K.cx + rng.normal(),
                                                   K.fy * X.y() / X.z() + K.cy + rng.normal()));
  }
  const RansacResult r = require_ok(ransac(p, options_for(ImageKind::pixels)));
  CHECK(rotation_error(r.pose.R, R) < 0.5 * kDegree);
  int found = 0;
  for (int i : r.inliers) found += !outlier[i];
  CHECK(found >= 38);  // of 40
  CHECK(found == static_cast<int>(r.inliers.size()));
}

TEST_CASE("ransac: one seed gives one answer; other seeds other samples, the same pose", "[ransac]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  const OutlierScene s = outlier_scene(rng, 100, 0.3, 1.0);
  const RansacOptions o = options_for(ImageKind::pixels, 42);
  const RansacResult a = require_ok(ransac(s.problem, o));
  const RansacResult b = require_ok(ransac(s.problem, o));
  CHECK(a.inliers == b.inliers);
  CHECK(a.iterations == b.iterations);
  CHECK(a.pose.R == b.pose.R);  // bit for bit
  CHECK(a.pose.t == b.pose.t);
  CHECK(*a.rms_px == *b.rms_px);
  CHECK(a.residual == b.residual);

  std::vector<int> iterations;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const RansacResult r = require_ok(ransac(s.problem, options_for(ImageKind::pixels, seed)));
    INFO("seed " << seed);
    CHECK(rotation_error(r.pose.R, a.pose.R) < 0.01 * kDegree);
    CHECK(score(s, r.inliers).recall >= 0.95);
    CHECK(score(s, r.inliers).precision >= 0.95);
    iterations.push_back(r.iterations);
  }
  CHECK(std::count(iterations.begin(), iterations.end(), iterations[0]) < 8);  // the samples differ
}

TEST_CASE("ransac: the sampler is fixed on every platform", "[ransac]") {
  // mt19937_64 is fixed by the standard ([rand.predef]: the 10000th output of a default-constructed
  // one); uniform_index is pnpkit's own, so these indices are the same everywhere.
  std::mt19937_64 standard;
  standard.discard(9999);
  CHECK(standard() == 9981545732273789042ull);
  std::mt19937_64 engine(0);
  std::vector<int> drawn;
  for (int k = 0; k < 12; ++k) drawn.push_back(robust::uniform_index(engine, 100));
  CHECK(drawn == std::vector<int>{94, 67, 33, 78, 96, 18, 63, 44, 18, 33, 7, 4});
  // Uniform: 70000 draws in [0, 7), each value 10000 times give or take 4 standard deviations.
  std::vector<int> counts(7, 0);
  for (int k = 0; k < 70000; ++k) ++counts[robust::uniform_index(engine, 7)];
  for (int c : counts) CHECK(std::abs(c - 10000) < 4 * 93);
}

TEST_CASE("ransac: the adaptive stop", "[ransac]") {
  SECTION("samples_needed is log(1 - confidence) / log(1 - w^4)") {
    assert_near(robust::samples_needed(0.9, 0.999), std::log(0.001) / std::log(1 - std::pow(0.9, 4)), 1e-12, "w 0.9");
    assert_near(robust::samples_needed(0.7, 0.999), 25.158592325409817, 1e-9, "w 0.7");
    CHECK(robust::samples_needed(1.0, 0.999) == 0);
    CHECK(robust::samples_needed(0.5, 0.9999) > robust::samples_needed(0.5, 0.99));
  }
  SECTION("10% outliers: a handful of samples, not max_iterations") {
    Rng rng("ransac adaptive stop");
    for (int k = 0; k < 10; ++k) {
      const OutlierScene s = outlier_scene(rng, 100, 0.1, 1.0);
      const RansacResult r = require_ok(ransac(s.problem, options_for(ImageKind::pixels)));
      INFO("scene " << k << ": " << r.iterations << " iterations");
      CHECK(r.iterations < 40);  // about log(0.001) / log(1 - 0.9^4) = 6.5
      CHECK(rotation_error(r.pose.R, s.truth.R) < 0.25 * kDegree);
    }
  }
  SECTION("max_iterations caps it, and a higher confidence draws more") {
    Rng rng("ransac cap");
    const OutlierScene s = outlier_scene(rng, 100, 0.6, 1.0);
    RansacOptions o = options_for(ImageKind::pixels);
    o.max_iterations = 5;
    const Outcome<RansacResult> capped = ransac(s.problem, o);
    if (capped.ok()) CHECK(capped.value.iterations == 5);
    else CHECK(capped.error.status == Status::degenerate_configuration);
    o.max_iterations = 100000;
    o.confidence = 0.9;
    const RansacResult low = require_ok(ransac(s.problem, o));
    o.confidence = 0.999999;
    const RansacResult high = require_ok(ransac(s.problem, o));
    CHECK(high.iterations > 2 * low.iterations);
  }
}

TEST_CASE("ransac: bad options and problems it cannot take", "[ransac]") {
  Rng rng(Catch::getResultCapture().getCurrentTestName());
  const OutlierScene s = outlier_scene(rng, 20, 0.2, 1.0);
  struct Case {
    const char* what;
    RansacOptions options;
    const char* field;
  };
  const auto with = [](auto change) {
    RansacOptions o;
    change(o);
    return o;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"threshold 0", with([](RansacOptions& o) { o.threshold = 0; }), "threshold"},
      {"threshold negative", with([](RansacOptions& o) { o.threshold = -2; }), "threshold"},
      {"threshold NaN", with([&](RansacOptions& o) { o.threshold = nan; }), "threshold"},
      {"threshold infinite", with([&](RansacOptions& o) { o.threshold = inf; }), "threshold"},
      {"confidence 0", with([](RansacOptions& o) { o.confidence = 0; }), "confidence"},
      {"confidence 1", with([](RansacOptions& o) { o.confidence = 1; }), "confidence"},
      {"confidence NaN", with([&](RansacOptions& o) { o.confidence = nan; }), "confidence"},
      {"max_iterations 0", with([](RansacOptions& o) { o.max_iterations = 0; }), "max_iterations"},
      {"max_iterations negative", with([](RansacOptions& o) { o.max_iterations = -3; }), "max_iterations"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const Outcome<RansacResult> r = ransac(s.problem, c.options);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error.status == Status::invalid_input);
    CHECK_THAT(r.error.message, Catch::Contains(std::string("ransac ") + c.field));
  }
  SECTION("n = 3 has no redundancy") {
    Problem p = s.problem;
    p.object_points.resize(3);
    p.image_points.resize(3);
    const Outcome<RansacResult> r = ransac(p, RansacOptions{});
    CHECK(r.error.status == Status::invalid_count);
    CHECK_THAT(r.error.message, Catch::Contains("at least 4 points"));
  }
  SECTION("a distance problem has no poses to sample") {
    DistanceProblem d;
    d.distances = Eigen::MatrixXd::Ones(4, 4) - Eigen::MatrixXd::Identity(4, 4);
    d.ray_angles = 0.1 * d.distances;
    const Outcome<RansacResult> r = ransac(require_ok(normalize(d)), RansacOptions{});
    CHECK(r.error.status == Status::invalid_input);
    CHECK_THAT(r.error.message, Catch::Contains("object_points"));
  }
  SECTION("input errors are normalize's") {
    Problem p = s.problem;
    p.image_points[4].y() = nan;
    CHECK(ransac(p, RansacOptions{}).error.status == Status::not_finite);
    Options bad_tolerance;
    bad_tolerance.tolerance = 0;
    CHECK(ransac(s.problem, RansacOptions{}, bad_tolerance).error.status == Status::invalid_tolerance);
  }
  SECTION("collinear control points: every sample is degenerate") {
    Problem p;
    p.image_kind = ImageKind::normalized;
    for (int i = 0; i < 10; ++i) {
      p.object_points.emplace_back(0.3 * i, 0.1 * i, 5);
      p.image_points.emplace_back(0.3 * i / 5, 0.1 * i / 5);
    }
    RansacOptions o;
    o.max_iterations = 200;
    const Outcome<RansacResult> r = ransac(p, o);
    CHECK(r.error.status == Status::degenerate_configuration);
    CHECK_THAT(r.error.message, Catch::Contains("all 200 samples drawn were degenerate"));
  }
}

TEST_CASE("ransac: examples/ransac.jsonl is the generator's scene, and ransac finds its inliers", "[ransac]") {
  // How the example was made: outlier_scene(Rng("examples/ransac.jsonl"), 100, 0.3, 1.0) of
  // tests/generators.hpp (pixels, f = 800, 640 x 480), written as one JSON line with
  // "ransac": {"threshold_px": 3, "confidence": 0.999, "max_iterations": 10000, "seed": 0}.
  // The check is to 1e-12: the file has the numbers to 17 digits.
  Rng rng(std::string("examples/ransac.jsonl"));
  const OutlierScene s = outlier_scene(rng, 100, 0.3, 1.0);
  std::ifstream in(std::string(PNPKIT_EXAMPLES_DIR) + "/ransac.jsonl");
  std::string line;
  REQUIRE(std::getline(in, line));
  const nlohmann::json j = nlohmann::json::parse(line);
  REQUIRE(j.at("object_points").size() == 100);
  REQUIRE(j.at("image_points").size() == 100);
  for (size_t i = 0; i < 100; ++i) {
    for (int c = 0; c < 3; ++c)
      assert_near(j.at("object_points")[i][c].get<double>(), s.problem.object_points[i][c], 1e-12, "object_points");
    for (int c = 0; c < 2; ++c)
      assert_near(j.at("image_points")[i][c].get<double>(), s.problem.image_points[i][c], 1e-9, "image_points");
  }
  CHECK(j.at("intrinsics") == nlohmann::json({{"fx", 800}, {"fy", 800}, {"cx", 320}, {"cy", 240}}));
  CHECK(j.at("ransac").at("threshold_px") == 3);

  const RansacResult r = require_ok(ransac(s.problem, options_for(ImageKind::pixels)));
  CHECK(rotation_error(r.pose.R, s.truth.R) < 0.25 * kDegree);
  CHECK(score(s, r.inliers).recall >= 0.95);
  CHECK(score(s, r.inliers).precision >= 0.95);
}
