// Input validation (every error names what is wrong) and the degenerate configurations of
// Section 6 that the classification reports.
#include <cmath>
#include <limits>
#include <string>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

P3PSample base_sample() {
  Rng rng("bad input: base sample");
  return lambda_twist_sample(rng);
}

Problem pixel_problem(const P3PSample& s) {
  Problem p;
  p.image_kind = ImageKind::pixels;
  p.intrinsics = Intrinsics{800, 780, 320, 240, 0.5};
  for (int i = 0; i < 3; ++i) {
    p.object_points.push_back(s.object_points[i]);
    const double x = s.rays[i].x(), y = s.rays[i].y();
    p.image_points.emplace_back(800 * x + 0.5 * y + 320, 780 * y + 240);
  }
  return p;
}

Problem bearings_of(const P3PSample& s) {
  return bearing_problem(s.object_points, {s.rays[0], s.rays[1], s.rays[2]});
}

DistanceProblem distance_problem_of(const P3PSample& s) {
  DistanceProblem dp;
  dp.distances = Eigen::MatrixXd::Zero(3, 3);
  dp.ray_angles = Eigen::MatrixXd::Zero(3, 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        dp.distances(i, j) = (s.object_points[i] - s.object_points[j]).norm();
        dp.ray_angles(i, j) = angle_of(s.rays[i], s.rays[j]);
      }
  return dp;
}

template <class P>
void expect_error(const P& problem, Status status, const std::string& needle = "", const Options& options = {}) {
  const Outcome<Result> o = solve(problem, options);
  INFO("expected " << status_name(status) << " mentioning '" << needle << "'; got " << status_name(o.error.status)
                   << ": '" << o.error.message << "'");
  CHECK(o.error.status == status);
  CHECK_FALSE(o.error.message.empty());
  if (!needle.empty()) CHECK(o.error.message.find(needle) != std::string::npos);
}

std::string entry(const char* field, int i, int j) {
  return std::string(field) + "[" + std::to_string(i) + "][" + std::to_string(j) + "]";
}

}  // namespace

TEST_CASE("bad input: the base problems are valid", "[core]") {
  const P3PSample s = base_sample();
  CHECK(solve(normalized_problem(s)).ok());
  CHECK(solve(pixel_problem(s)).ok());
  CHECK(solve(bearings_of(s)).ok());
  CHECK(solve(distance_problem_of(s)).ok());
}

TEST_CASE("bad input: n below 3, and distance problems beyond 3", "[core]") {
  const P3PSample s = base_sample();
  for (int n : {0, 1, 2, 4, 5}) {
    Problem p;
    DistanceProblem dp;
    dp.distances = Eigen::MatrixXd::Zero(n, n);
    dp.ray_angles = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      p.object_points.push_back(s.object_points[i % 3] + Vec3(0, 0, i / 3));
      p.image_points.push_back(s.rays[i % 3].head<2>() + Vec2(0.1 * (i / 3), 0));
      for (int j = 0; j < n; ++j)
        if (i != j) {
          dp.distances(i, j) = 1 + 0.1 * (i + j);
          dp.ray_angles(i, j) = 0.3 + 0.01 * (i + j);
        }
    }
    INFO("n = " << n);
    if (n < 3) {
      expect_error(p, Status::invalid_count);
      expect_error(dp, Status::invalid_count);
    } else {
      // n >= 4 is solved from object points; posed directly under Def 1 it is not supported yet.
      CHECK(solve(p).error.status != Status::invalid_count);
      expect_error(dp, Status::invalid_input, "not supported");
    }
  }
}

TEST_CASE("bad input: NaN and infinity name the entry", "[core]") {
  const P3PSample s = base_sample();
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        INFO("value " << bad << " at [" << i << "][" << j << "]");
        Problem p = normalized_problem(s);
        p.object_points[i][j] = bad;
        expect_error(p, Status::not_finite, entry("object_points", i, j));
        Problem b = bearings_of(s);
        b.bearings[i][j] = bad;
        expect_error(b, Status::not_finite, entry("bearings", i, j));
        Problem bo = bearings_of(s);
        bo.object_points[i][j] = bad;
        expect_error(bo, Status::not_finite, entry("object_points", i, j));
        if (j < 2) {
          Problem q = normalized_problem(s);
          q.image_points[i][j] = bad;
          expect_error(q, Status::not_finite, entry("image_points", i, j));
          Problem x = pixel_problem(s);
          x.image_points[i][j] = bad;
          expect_error(x, Status::not_finite, entry("image_points", i, j));
        }
        if (i != j) {
          DistanceProblem d = distance_problem_of(s);
          d.distances(i, j) = bad;
          expect_error(d, Status::not_finite, entry("distances", i, j));
          DistanceProblem t = distance_problem_of(s);
          t.ray_angles(i, j) = bad;
          expect_error(t, Status::not_finite, entry("ray_angles", i, j));
        }
      }
    }
    const char* names[] = {"fx", "fy", "cx", "cy", "skew"};
    for (int f = 0; f < 5; ++f) {
      Problem p = pixel_problem(s);
      double* fields[] = {&p.intrinsics.fx, &p.intrinsics.fy, &p.intrinsics.cx, &p.intrinsics.cy, &p.intrinsics.skew};
      *fields[f] = bad;
      INFO("intrinsics." << names[f] << " = " << bad);
      expect_error(p, Status::not_finite, std::string("intrinsics.") + names[f]);
    }
  }
}

TEST_CASE("bad input: coincident points and rays", "[core]") {
  const P3PSample s = base_sample();
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      INFO("pair " << a << ", " << b);
      Problem p = normalized_problem(s);
      p.object_points[b] = p.object_points[a];
      expect_error(p, Status::coincident_points, "object_points[" + std::to_string(a) + "]");
      expect_error(p, Status::coincident_points, "object_points[" + std::to_string(b) + "]");
      Problem q = normalized_problem(s);
      q.image_points[b] = q.image_points[a];
      expect_error(q, Status::coincident_rays);
      Problem r = bearings_of(s);
      r.bearings[b] = 2.5 * r.bearings[a];  // the same ray, scaled
      expect_error(r, Status::coincident_rays);
      Problem t = bearings_of(s);
      t.bearings[b] = -3 * t.bearings[a];  // antipodal
      expect_error(t, Status::coincident_rays, "antipodal");
    }
}

TEST_CASE("bad input: intrinsics", "[core]") {
  const P3PSample s = base_sample();
  Problem p = pixel_problem(s);
  p.intrinsics.fx = 0;
  expect_error(p, Status::invalid_intrinsics, "fx");
  p = pixel_problem(s);
  p.intrinsics.fy = -780;
  expect_error(p, Status::invalid_intrinsics, "fy");
  p = pixel_problem(s);
  p.intrinsics.fx = -1;
  expect_error(p, Status::invalid_intrinsics, "fx");
  // Intrinsics are ignored for normalized input.
  Problem q = normalized_problem(s);
  q.intrinsics.fx = 0;
  CHECK(solve(q).ok());
}

TEST_CASE("bad input: tolerance", "[core]") {
  const P3PSample s = base_sample();
  for (double tol : {0.0, -1e-9, -1.0, kNaN, kInf}) {
    Options o;
    o.tolerance = tol;
    INFO("tolerance " << tol);
    expect_error(normalized_problem(s), Status::invalid_tolerance, "tolerance", o);
    expect_error(distance_problem_of(s), Status::invalid_tolerance, "tolerance", o);
    CHECK(normalize(normalized_problem(s), o).error.status == Status::invalid_tolerance);
  }
}

TEST_CASE("bad input: zero bearing, row counts, shapes", "[core]") {
  const P3PSample s = base_sample();
  for (int i = 0; i < 3; ++i) {
    Problem b = bearings_of(s);
    b.bearings[i] = Vec3::Zero();
    INFO("zero bearing " << i);
    expect_error(b, Status::invalid_input, "bearings[" + std::to_string(i) + "]");
  }
  Problem p = normalized_problem(s);
  p.image_points.pop_back();
  expect_error(p, Status::invalid_input, "image_points");
  Problem q = normalized_problem(s);
  q.image_points.push_back(Vec2(0.1, 0.2));
  expect_error(q, Status::invalid_input, "image_points");
  Problem b = bearings_of(s);
  b.bearings.pop_back();
  expect_error(b, Status::invalid_input, "bearings");
  Problem c = bearings_of(s);
  c.object_points.push_back(Vec3(1, 2, 3));
  expect_error(c, Status::invalid_input);
  DistanceProblem d = distance_problem_of(s);
  d.ray_angles = Eigen::MatrixXd::Zero(3, 4);
  expect_error(d, Status::invalid_input);
}

TEST_CASE("bad input: distance problems that are not symmetric or negative", "[core]") {
  const P3PSample s = base_sample();
  DistanceProblem a = distance_problem_of(s);
  a.distances(0, 1) *= 1.01;
  expect_error(a, Status::invalid_input, "symmetric");
  DistanceProblem b = distance_problem_of(s);
  b.ray_angles(2, 1) += 0.05;
  expect_error(b, Status::invalid_input, "symmetric");
  DistanceProblem c = distance_problem_of(s);
  c.distances(0, 2) = c.distances(2, 0) = -c.distances(0, 2);
  expect_error(c, Status::invalid_input, "distances");
  DistanceProblem d = distance_problem_of(s);
  d.ray_angles(1, 2) = d.ray_angles(2, 1) = -0.2;
  expect_error(d, Status::invalid_input, "ray_angles");
  DistanceProblem e = distance_problem_of(s);
  e.distances(1, 1) = 0.5;
  expect_error(e, Status::invalid_input, "distances[1][1]");
}

TEST_CASE("degenerate: collinear control points", "[core]") {
  Rng rng("degenerate: collinear control points");
  for (int k = 0; k < 100; ++k) {
    const Vec3 A(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Vec3 d = rng.unit_vector();
    const std::array<Vec3, 3> M{A + rng.uniform(-3, -0.5) * d, A + rng.uniform(-0.2, 0.2) * d, A + rng.uniform(0.5, 3) * d};
    // A centre well off the line.
    Vec3 off = rng.unit_vector();
    off = (off - d.dot(off) * d).normalized();
    const Vec3 O = A + rng.uniform(-2, 2) * d + rng.uniform(1, 5) * off;
    const Mat3 R = rng.rotation();
    const std::array<Vec3, 3> b = bearings_from(M, R, O);
    const Vec3 X((M[0] - O).norm(), (M[1] - O).norm(), (M[2] - O).norm());
    const Result r = require_ok(solve(bearing_problem(M, b)));
    INFO("configuration " << k << ": M = " << describe(M[0]) << ", " << describe(M[1]) << ", " << describe(M[2])
                          << "; O = " << describe(O) << "; true X = " << describe(X) << "; solver: "
                          << describe_distances(r.distance.solutions));
    CHECK(r.configuration.points == PointConfiguration::collinear);
    bool note = false;
    for (const std::string& n : r.configuration.notes) note = note || n.find("collinear") != std::string::npos;
    CHECK(note);
    CHECK(r.rotation.requested);
    CHECK(r.orthogonal.requested);
    CHECK_FALSE(r.rotation.upper_bound.has_value());  // the pose turns freely about the line
    CHECK_FALSE(r.orthogonal.upper_bound.has_value());
    // Theorem 6: the distances are still determined, so every solution is the true one (up to
    // the precision a multiple root allows).
    CHECK(r.distance.count() >= 1);
    for (const DistanceSolution& s : r.distance.solutions) {
      const Vec3 Y = to_vec(s.distances);
      INFO("solution " << describe(Y));
      CHECK(Y.minCoeff() > 0);
      CHECK(distance_equation_residual(M, b, Y) <= 1e-9);
      CHECK((Y - X).cwiseAbs().maxCoeff() <= 1e-6 * X.maxCoeff());
    }
  }
}

// Theorem 6: the distances are unique. The solution is a multiple root of (2.1), so Newton stalls
// O(sqrt eps) from it; the copies must still be merged into one.
TEST_CASE("degenerate: collinear control points have one distance solution", "[core]") {
  Rng rng("degenerate: collinear control points");  // the same configurations as above
  int repeated = 0;
  for (int k = 0; k < 100; ++k) {
    const Vec3 A(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Vec3 d = rng.unit_vector();
    const std::array<Vec3, 3> M{A + rng.uniform(-3, -0.5) * d, A + rng.uniform(-0.2, 0.2) * d, A + rng.uniform(0.5, 3) * d};
    Vec3 off = rng.unit_vector();
    off = (off - d.dot(off) * d).normalized();
    const Vec3 O = A + rng.uniform(-2, 2) * d + rng.uniform(1, 5) * off;
    const Mat3 R = rng.rotation();
    const Result r = require_ok(solve(bearing_problem(M, bearings_from(M, R, O))));
    INFO("configuration " << k << ": M = " << describe(M[0]) << ", " << describe(M[1]) << ", " << describe(M[2])
                          << "; O = " << describe(O) << "; solver: " << describe_distances(r.distance.solutions));
    repeated += r.distance.count() != 1;
    CHECK(r.distance.count() == 1);
  }
  INFO("configurations with more than one distance solution: " << repeated << " of 100");
  CHECK(repeated == 0);
}

TEST_CASE("degenerate: coplanar rays and coincident points are classified", "[core]") {
  Rng rng("degenerate: coplanar rays and coincident points are classified");
  for (int k = 0; k < 50; ++k) {
    const std::array<Vec3, 3> M = random_triangle(rng, rng.uniform(0, 1) < 0.5);
    // O in the plane of the triangle, away from its side lines.
    Vec3 O;
    do {
      O = M[0] + rng.uniform(-2, 2) * (M[1] - M[0]) + rng.uniform(-2, 2) * (M[2] - M[0]);
    } while (std::min({flatness({O, M[0], M[1]}), flatness({O, M[0], M[2]}), flatness({O, M[1], M[2]})}) < 0.05);
    const Problem p = bearing_problem(M, bearings_from(M, rng.rotation(), O));
    const Normalized n = require_ok(normalize(p));
    const Configuration c = classify(n);
    INFO("configuration " << k << ": O = " << describe(O));
    CHECK(c.rays == RayConfiguration::coplanar);
    CHECK(c.points == PointConfiguration::general);
    bool note = false;
    for (const std::string& s : c.notes) note = note || s.find("coplanar") != std::string::npos;
    CHECK(note);
    const Outcome<Result> r = solve(p);
    if (r.ok()) CHECK(r.value.configuration.rays == RayConfiguration::coplanar);
  }
  // The same problem with O off the plane is general.
  const P3PSample s = base_sample();
  const Configuration general = classify(require_ok(normalize(normalized_problem(s))));
  CHECK(general.points == PointConfiguration::general);
  CHECK(general.rays == RayConfiguration::general);

  Problem p = normalized_problem(s);
  p.object_points[2] = p.object_points[0];
  const Configuration c = classify(require_ok(normalize(p)));
  CHECK(c.points == PointConfiguration::coincident);
  CHECK_FALSE(c.notes.empty());
}

// ---- The limits on n, denormals, skew, and the ransac options (issue 6, the validation audit) ----

namespace {

// n points in general position, seen in normalized coordinates (or as bearings), none coincident.
Problem grid_problem(int n, ImageKind kind = ImageKind::normalized) {
  Problem p;
  p.image_kind = kind;
  for (int i = 0; i < n; ++i) {
    const Vec3 X(0.01 * (i % 97) - 0.5, 0.01 * ((i / 97) % 97) - 0.5, 5 + 0.001 * (i / 9409) + 0.0003 * (i % 7));
    p.object_points.push_back(X);
    if (kind == ImageKind::bearings) p.bearings.push_back(X);
    else p.image_points.push_back(X.head<2>() / X.z());
  }
  return p;
}

template <class T>
void expect_outcome(const Outcome<T>& o, Status status, const std::string& needle) {
  INFO("expected " << status_name(status) << " mentioning '" << needle << "'; got " << status_name(o.error.status)
                   << ": '" << o.error.message << "'");
  CHECK(o.error.status == status);
  CHECK(o.error.message.find(needle) != std::string::npos);
}

}  // namespace

TEST_CASE("bad input: n above the limits, per call", "[core]") {
  // solve, classify (through normalize): at most kMaxSolvePoints, refused before the n x n matrices.
  CHECK(normalize(grid_problem(kMaxSolvePoints)).ok());
  expect_outcome(normalize(grid_problem(kMaxSolvePoints + 1)), Status::invalid_count,
                 "object_points has " + std::to_string(kMaxSolvePoints + 1) + " points");
  expect_outcome(solve(grid_problem(kMaxSolvePoints + 1)), Status::invalid_count, "use ransac");
  DistanceProblem big;
  big.distances = big.ray_angles = Eigen::MatrixXd::Zero(kMaxSolvePoints + 1, kMaxSolvePoints + 1);
  expect_outcome(solve(big), Status::invalid_count, "distances has");
  // The O(n) routes take more: ransac and the least-squares route.
  const Problem many = grid_problem(20000);
  RansacOptions o = ransac_options_for(ImageKind::normalized);
  o.max_iterations = 5;
  CHECK(ransac(many, o).error.status != Status::invalid_count);
  CHECK(solve_least_squares(many).error.status != Status::invalid_count);
  // Beyond kMaxPoints nothing is taken (the rows are not checked one by one first).
  Problem huge;
  huge.object_points.assign(static_cast<std::size_t>(kMaxPoints) + 1, Vec3(0, 0, 1));
  huge.image_points.assign(static_cast<std::size_t>(kMaxPoints) + 1, Vec2(0, 0));
  expect_outcome(ransac(huge, o), Status::invalid_count, "more than the 1000000");
  expect_outcome(solve_least_squares(huge), Status::invalid_count, "more than the 1000000");
  expect_outcome(solve(huge), Status::invalid_count, "object_points has 1000001 points");
}

TEST_CASE("bad input: denormal and huge intrinsics, skew", "[core]") {
  const P3PSample s = base_sample();
  const double denormal = std::numeric_limits<double>::denorm_min();
  const struct {
    double Intrinsics::*field;
    double value;
    Status status;
    const char* mentions;
  } cases[] = {
      {&Intrinsics::fx, 0, Status::invalid_intrinsics, "intrinsics.fx is 0"},
      {&Intrinsics::fx, -800, Status::invalid_intrinsics, "intrinsics.fx is -800"},
      {&Intrinsics::fy, -0.0, Status::invalid_intrinsics, "intrinsics.fy"},
      {&Intrinsics::fx, denormal, Status::invalid_intrinsics, "intrinsics.fx"},
      {&Intrinsics::fy, denormal, Status::invalid_intrinsics, "intrinsics.fy"},
      {&Intrinsics::fx, kNaN, Status::not_finite, "intrinsics.fx"},
      {&Intrinsics::cx, kInf, Status::not_finite, "intrinsics.cx"},
      {&Intrinsics::cy, -kInf, Status::not_finite, "intrinsics.cy"},
      {&Intrinsics::skew, kNaN, Status::not_finite, "intrinsics.skew"},
  };
  for (const auto& c : cases) {
    Problem p = pixel_problem(s);
    p.intrinsics.*c.field = c.value;
    INFO(c.mentions << " = " << c.value);
    expect_error(p, c.status, c.mentions);
  }
  // det K = fx fy: no skew makes K singular, so any finite skew is taken (and the rays follow it).
  for (double skew : {-1e6, 1e6, 800.0}) {
    Problem p = pixel_problem(s);
    p.intrinsics.skew = skew;
    INFO("skew " << skew);
    CHECK(normalize(p).ok());
  }
  // A denormal coordinate is finite and taken where it means something.
  Problem q = normalized_problem(s);
  q.image_points[0].x() = denormal;
  CHECK(normalize(q).ok());
}

TEST_CASE("bad input: the ransac options, per image kind", "[core][ransac]") {
  CHECK(ransac_options_for(ImageKind::pixels).threshold == 2);
  CHECK(ransac_options_for(ImageKind::normalized).threshold == 0.0025);
  CHECK(ransac_options_for(ImageKind::bearings).threshold == 0.0025);
  CHECK(ransac_options_for(ImageKind::bearings).confidence == RansacOptions{}.confidence);
  const struct {
    ImageKind kind;
    double threshold, confidence;
    int max_iterations;
    const char* mentions;
  } bad[] = {
      {ImageKind::pixels, 0, 0.999, 100, "threshold is 0"},
      {ImageKind::pixels, -2, 0.999, 100, "threshold is -2"},
      {ImageKind::pixels, kNaN, 0.999, 100, "threshold is nan"},
      {ImageKind::normalized, kInf, 0.999, 100, "threshold is inf"},
      {ImageKind::bearings, M_PI, 0.999, 100, "below pi"},
      {ImageKind::bearings, 4, 0.999, 100, "below pi"},
      {ImageKind::pixels, 2, 0, 100, "confidence is 0"},
      {ImageKind::pixels, 2, 1, 100, "confidence is 1"},
      {ImageKind::pixels, 2, kNaN, 100, "confidence is nan"},
      {ImageKind::pixels, 2, -0.5, 100, "confidence is -0.5"},
      {ImageKind::pixels, 2, 0.999, 0, "max_iterations is 0"},
      {ImageKind::pixels, 2, 0.999, -1, "max_iterations is -1"},
  };
  Rng rng("bad input: ransac options");
  for (const auto& b : bad) {
    Problem p = outlier_scene(rng, 20, 0.2, 1, b.kind).problem;
    RansacOptions o;
    o.threshold = b.threshold;
    o.confidence = b.confidence;
    o.max_iterations = b.max_iterations;
    INFO(b.mentions);
    expect_outcome(ransac(p, o), Status::invalid_input, b.mentions);
    // The option is named whatever else is wrong with the problem.
    p.object_points[0].x() = kNaN;
    expect_outcome(ransac(p, o), Status::invalid_input, b.mentions);
  }
}

// The known gap of issue 6: a threshold of 2 (the pixel default) in normalized units or radians
// takes every point as an inlier; the kind's default does not.
TEST_CASE("bad input: the default ransac threshold depends on the image kind", "[core][ransac]") {
  for (ImageKind kind : {ImageKind::normalized, ImageKind::bearings}) {
    Rng rng("bad input: default threshold");
    const OutlierScene s = outlier_scene(rng, 60, 0.3, 1, kind);
    const Outcome<RansacResult> pixel_default = ransac(s.problem, RansacOptions{});
    const Outcome<RansacResult> kind_default = ransac(s.problem, ransac_options_for(kind));
    REQUIRE(kind_default.ok());
    INFO("kind " << static_cast<int>(kind));
    for (int i : kind_default.value.inliers) CHECK_FALSE(s.outlier[i]);
    CHECK(kind_default.value.inliers.size() >= 30);
    // With 2 the outliers get in (or nothing is consistent): the reason for the kind's default.
    if (pixel_default.ok()) CHECK(pixel_default.value.inliers.size() > kind_default.value.inliers.size());
  }
}
