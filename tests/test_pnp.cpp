// n >= 4 through solve(): the exact sets against the bounds, the degenerate configurations, and
// the least-squares set on noisy data.
#include <Eigen/SVD>

#include "configurations.hpp"
#include "test_helpers.hpp"

using namespace pnpkit;
using namespace pnpkit::testing;

namespace {

// n camera-frame points in front of a camera (image points in [-1, 1]^2 normalized, depths in
// [2, 8]), seen by a random pose. planar: all object points in one plane, through random points
// of that plane seen by the camera.
struct Scene {
  std::vector<Vec3> object_points;
  std::vector<Vec2> image;  // normalized
  Mat3 R;
  Vec3 t;
};

Scene random_scene(Rng& rng, int n, bool planar) {
  Scene s;
  s.R = rng.rotation();
  s.t = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
  const Vec3 plane_normal = rng.unit_vector();
  const Vec3 plane_point = Vec3(0, 0, 5);
  for (int i = 0; i < n; ++i) {
    const Vec3 m(rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0);
    // Depth along m: free, or where the ray meets the plane (kept when it is in front).
    double depth = rng.uniform(2, 8);
    if (planar) {
      depth = plane_normal.dot(plane_point) / plane_normal.dot(m);
      if (!(depth > 0.5 && depth < 50)) { --i; continue; }
    }
    const Vec3 camera_point = depth * m;
    s.object_points.push_back(s.R.transpose() * (camera_point - s.t));
    s.image.push_back(m.head<2>());
  }
  return s;
}

Problem normalized_problem(const Scene& s) {
  Problem p;
  p.image_kind = ImageKind::normalized;
  p.object_points = s.object_points;
  p.image_points = s.image;
  return p;
}

bool within_bounds(const Result& r) {
  const auto ok = [](const auto& set) { return !set.upper_bound || set.count() <= *set.upper_bound; };
  return ok(r.distance) && ok(r.rotation) && ok(r.orthogonal);
}

int truth_found(const std::vector<PoseSolution>& solutions, const Scene& s, double tol) {
  int found = 0;
  for (const PoseSolution& x : solutions)
    found += x.det > 0 && rotation_error(x.R, s.R) < tol && (x.t - s.t).norm() < tol * std::max(1.0, s.t.norm());
  return found;
}

}  // namespace

TEST_CASE("n >= 4, general position, noise-free: the truth is found and no count exceeds its bound", "[pnp]") {
  Rng rng("n >= 4 general noise-free");
  for (int n : {4, 5, 6, 7, 10, 20, 50}) {
    for (int k = 0; k < 60; ++k) {
      const Scene s = random_scene(rng, n, false);
      const Result r = require_ok(solve(normalized_problem(s)));
      INFO("n " << n << ", problem " << k << ": counts " << r.distance.count() << "/" << r.rotation.count() << "/"
                << r.orthogonal.count());
      CHECK(r.configuration.points == PointConfiguration::general);
      CHECK(truth_found(r.rotation.solutions, s, 1e-8) == 1);
      CHECK(within_bounds(r));
      CHECK(r.distance.upper_bound == (n == 4 ? 5 : 4));
      CHECK(r.rotation.upper_bound == 4);
      CHECK(r.orthogonal.upper_bound == (n == 4 ? 5 : 4));
      // Theorem 2: Def 1 and Def 3 are equivalent for n >= 4.
      CHECK(r.distance.count() == r.orthogonal.count());
      for (const PoseSolution& x : r.orthogonal.solutions) {
        CHECK(x.residual <= 1e-9);
        CHECK(static_cast<int>(x.depths.size()) == n);
        for (double depth : x.depths) CHECK(depth > 0);
      }
      // The least-squares set is present, sorted, and its best is the truth.
      REQUIRE(r.has_least_squares);
      REQUIRE(!r.least_squares.empty());
      for (size_t i = 1; i < r.least_squares.size(); ++i) CHECK(r.least_squares[i - 1].cost <= r.least_squares[i].cost);
      CHECK(rotation_error(r.least_squares[0].R, s.R) < 1e-8);
    }
  }
}

TEST_CASE("n >= 4, coplanar, noise-free: one rotation, its reflection, one set of distances", "[pnp]") {
  Rng rng("n >= 4 coplanar noise-free");
  for (int n : {4, 5, 8, 20, 50}) {
    for (int k = 0; k < 40; ++k) {
      const Scene s = random_scene(rng, n, true);
      const Result r = require_ok(solve(normalized_problem(s)));
      INFO("n " << n << ", problem " << k);
      CHECK(r.configuration.points == PointConfiguration::coplanar);
      CHECK(r.rotation.count() == 1);
      CHECK(r.orthogonal.count() == 2);
      CHECK(r.distance.count() == 1);
      CHECK(r.rotation.upper_bound == 1);
      CHECK(r.orthogonal.upper_bound == 2);
      CHECK(truth_found(r.rotation.solutions, s, 1e-8) == 1);
      REQUIRE(r.orthogonal.count() == 2);
      // Theorem 5: the two Def 3 solutions are mirror images across the plane of the points.
      CHECK(r.orthogonal.solutions[0].det == -r.orthogonal.solutions[1].det);
      CHECK(r.orthogonal.solutions[0].mirror_of == 1);
      CHECK(r.orthogonal.solutions[1].mirror_of == 0);
      CHECK(!r.mirror_pair);
    }
  }
}

TEST_CASE("n >= 4, collinear: the family holds the true centre and the distances are exact", "[pnp]") {
  Rng rng("n >= 4 collinear");
  for (int n : {4, 6, 12}) {
    for (int k = 0; k < 30; ++k) {
      const Vec3 a(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const Vec3 dir = rng.unit_vector();
      const Vec3 O = a + 3 * rng.unit_vector();
      const Mat3 R = rng.rotation();
      std::vector<Vec3> points;
      for (int i = 0; i < n; ++i) points.push_back(a + (i - n / 2.0 + rng.uniform(0, 0.5)) * dir);
      Problem p;
      p.image_kind = ImageKind::bearings;
      p.object_points = points;
      for (const Vec3& m : points) p.bearings.push_back(R * (m - O));
      const Result r = require_ok(solve(p));
      INFO("n " << n << ", problem " << k);
      CHECK(r.configuration.points == PointConfiguration::collinear);
      REQUIRE(r.family);
      CHECK(!r.rotation.upper_bound);
      CHECK(!r.orthogonal.upper_bound);
      REQUIRE(r.distance.count() == 1);
      for (int i = 0; i < n; ++i) assert_near(r.distance.solutions[0].distances[i], (points[i] - O).norm(), 1e-8, "X_i");
      const Family& f = *r.family;
      const Vec3 off = O - f.circle_center;
      CHECK(std::abs(off.dot(f.line_direction)) < 1e-8);
      assert_near(off.norm(), f.circle_radius, 1e-8, "radius");
    }
  }
}

TEST_CASE("n >= 4: bad input", "[pnp]") {
  Rng rng("n >= 4 bad input");
  const Scene s = random_scene(rng, 6, false);
  SECTION("duplicate points") {
    Problem p = normalized_problem(s);
    p.object_points[4] = p.object_points[1];
    const Outcome<Result> r = solve(p);
    CHECK(r.error.status == Status::coincident_points);
    CHECK(r.error.message.find("object_points[1]") != std::string::npos);
  }
  SECTION("three collinear points among coplanar ones") {
    Problem p;
    p.image_kind = ImageKind::normalized;
    p.object_points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 2, 0}};
    const Mat3 R = Mat3::Identity();
    const Vec3 t(0.1, -0.2, 4);
    for (const Vec3& m : p.object_points) {
      const Vec3 c = R * m + t;
      p.image_points.push_back(c.head<2>() / c.z());
    }
    const Outcome<Result> r = solve(p);
    CHECK(r.error.status == Status::degenerate_configuration);
    CHECK(r.error.message.find("collinear") != std::string::npos);
  }
}

TEST_CASE("n >= 4: almost coplanar points are flagged as ill-conditioned", "[pnp]") {
  Rng rng("n >= 4 almost coplanar");
  Scene s = random_scene(rng, 8, true);
  // Lift one point off the plane so that the out-of-plane spread (the smallest singular value of the
  // centred points over the largest) is about 4e-9: past tolerance (so not coplanar), but a
  // condition number near 2.5e8, past 1 / sqrt(eps).
  const auto spread = [&] {
    Eigen::MatrixXd c(8, 3);
    Vec3 mean = Vec3::Zero();
    for (const Vec3& m : s.object_points) mean += m / 8;
    for (int i = 0; i < 8; ++i) c.row(i) = (s.object_points[i] - mean).transpose();
    const Vec3 sv = Eigen::JacobiSVD<Eigen::MatrixXd>(c).singularValues();
    return std::make_pair(sv[0], sv[2] / sv[0]);
  };
  Vec3 normal = (s.object_points[1] - s.object_points[0]).cross(s.object_points[2] - s.object_points[0]).normalized();
  s.object_points[5] += 4e-9 * spread().first * normal / std::sqrt(1 - 1.0 / 8);
  INFO("out-of-plane spread " << spread().second);
  REQUIRE(spread().second > 2e-9);
  REQUIRE(spread().second < 1e-8);
  Problem p = normalized_problem(s);
  const Result r = require_ok(solve(p));
  CHECK(r.configuration.points == PointConfiguration::general);
  CHECK(r.configuration.ill_conditioned);
  CHECK(r.configuration.condition_number > 1 / std::sqrt(std::numeric_limits<double>::epsilon()));
  CHECK(!r.configuration.notes.empty());
}

TEST_CASE("n >= 4, noisy pixels: least squares carries the answer, best first", "[pnp]") {
  Rng rng("n >= 4 noisy pixels");
  for (int n : {4, 6, 20, 100}) {
    for (int k = 0; k < 20; ++k) {
      const Scene s = random_scene(rng, n, false);
      Problem p;
      p.image_kind = ImageKind::pixels;
      p.intrinsics = {800, 800, 320, 240, 0};
      p.object_points = s.object_points;
      for (const Vec2& m : s.image) p.image_points.push_back(Vec2(800 * m.x() + 320 + rng.normal(), 800 * m.y() + 240 + rng.normal()));
      const Result r = require_ok(solve(p));
      INFO("n " << n << ", problem " << k);
      REQUIRE(!r.least_squares.empty());
      const LeastSquaresSolution& best = r.least_squares[0];
      REQUIRE(best.rms_px);
      CHECK(*best.rms_px < 3);
      CHECK(rotation_error(best.R, s.R) < (n == 4 ? 0.2 : 0.05));
      // With 1 px noise no pose fits within 1e-9 rad: the exact sets are empty.
      CHECK(r.rotation.count() == 0);
    }
  }
}
