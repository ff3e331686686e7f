// The linear routes of Section 6 against their ground truth: coplanar points (Theorem 5) and the
// planar ambiguity twin, the DLT for n >= 6, and the collinear family (Theorem 6). Every expected
// value is computed here from the generated scene.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "configurations.hpp"
#include "linear_pose.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

const Intrinsics kCamera{800, 820, 320, 240, 0.3};

// A scene: object points, what the camera sees of them (camera-frame points P_i = R M_i + t),
// and the true pose.
struct Scene {
  std::vector<Vec3> M;
  std::vector<Vec3> P;
  Mat3 R;
  Vec3 t;
};

// Object points from camera-frame points and a random pose.
Scene scene_from_camera_points(Rng& rng, const std::vector<Vec3>& P) {
  Scene s;
  s.P = P;
  s.R = rng.rotation();
  s.t = Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
  for (const Vec3& X : P) s.M.push_back(s.R.transpose() * (X - s.t));
  return s;
}

// The problem the camera sees, in the given image kind; noise (normalized units) on image points.
Problem problem_of(Rng& rng, const Scene& s, ImageKind kind, double noise = 0) {
  Problem p;
  p.object_points = s.M;
  p.image_kind = kind;
  p.intrinsics = kCamera;
  for (const Vec3& X : s.P) {
    if (kind == ImageKind::bearings) {
      p.bearings.push_back(X * rng.uniform(0.5, 2.0));  // any positive length
      continue;
    }
    const double x = X.x() / X.z() + noise * rng.normal(), y = X.y() / X.z() + noise * rng.normal();
    if (kind == ImageKind::normalized)
      p.image_points.emplace_back(x, y);
    else
      p.image_points.emplace_back(kCamera.fx * x + kCamera.skew * y + kCamera.cx, kCamera.fy * y + kCamera.cy);
  }
  return p;
}

Normalized normalized_of(const Problem& problem) { return require_ok(normalize(problem)); }

// Orthonormal (e1, e2) spanning the plane orthogonal to unit n.
void plane_basis(const Vec3& n, Vec3& e1, Vec3& e2) {
  Eigen::Index k = 0;
  n.cwiseAbs().minCoeff(&k);
  e1 = n.cross(Vec3::Unit(k)).normalized();
  e2 = n.cross(e1);
}

// n coplanar camera-frame points: a plane through c with normal making an angle with the line of
// sight in [min_tilt, max_tilt] (radians), points within +-half of c along an in-plane basis.
std::vector<Vec3> plane_points(Rng& rng, int n, const Vec3& c, double half, double min_tilt, double max_tilt) {
  const Vec3 v = c.normalized();
  Vec3 a, b;
  plane_basis(v, a, b);
  const double tilt = rng.uniform(min_tilt, max_tilt), phi = rng.uniform(0, 2 * M_PI);
  const Vec3 normal = std::cos(tilt) * v + std::sin(tilt) * (std::cos(phi) * a + std::sin(phi) * b);
  Vec3 e1, e2;
  plane_basis(normal, e1, e2);
  std::vector<Vec3> P;
  for (int i = 0; i < n; ++i) P.push_back(c + rng.uniform(-half, half) * e1 + rng.uniform(-half, half) * e2);
  return P;
}

const char* kind_name(ImageKind k) {
  return k == ImageKind::normalized ? "normalized" : (k == ImageKind::pixels ? "pixels" : "bearings");
}

void check_pose(const Scene& s, const Normalized& p, const Pose& pose, double tol, const std::string& what) {
  INFO(what << "\nR =\n" << pose.R << "\ntrue R =\n" << s.R << "\nt = " << pose.t.transpose() << ", true t = "
            << s.t.transpose());
  CHECK((pose.R.transpose() * pose.R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(pose.R.determinant() > 0);
  CHECK(rotation_error(pose.R, s.R) <= tol);
  CHECK((pose.t - s.t).norm() <= tol * std::max(1.0, s.t.norm()));
  CHECK(ray_angle_residual(p.object_points, p.rays, pose.R, pose.t) <= tol);
}

// Root mean square reprojection error in the normalized image plane.
double rms_normalized(const Normalized& p, const Pose& pose) {
  double sum = 0;
  for (int i = 0; i < p.n; ++i) {
    const Vec3 X = pose.R * p.object_points[static_cast<size_t>(i)] + pose.t;
    sum += (X.head<2>() / X.z() - p.rays[static_cast<size_t>(i)].head<2>()).squaredNorm();
  }
  return std::sqrt(sum / p.n);
}

// t minimizing sum_i |(I - b_i b_i^T)(R M_i + t)|^2 / |R M_i + t0|^2 (the sines of the ray angles).
Vec3 translation_given(const Normalized& p, const Mat3& R, const Vec3& t0) {
  Mat3 normal = Mat3::Zero();
  Vec3 rhs = Vec3::Zero();
  for (int i = 0; i < p.n; ++i) {
    const Vec3& b = p.bearings[static_cast<size_t>(i)];
    const Vec3 RM = R * p.object_points[static_cast<size_t>(i)];
    const Mat3 Q = (Mat3::Identity() - b * b.transpose()) / (RM + t0).squaredNorm();
    normal += Q;
    rhs -= Q * RM;
  }
  return normal.fullPivLu().solve(rhs);
}

}  // namespace

TEST_CASE("coplanar points: exact data gives the exact pose", "[linear]") {
  Rng rng(std::string("coplanar exact"));
  for (ImageKind kind : {ImageKind::normalized, ImageKind::pixels, ImageKind::bearings}) {
    for (int n : {4, 5, 20}) {
      for (int trial = 0; trial < 40; ++trial) {
        const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 7));
        const Scene s = scene_from_camera_points(rng, plane_points(rng, n, c, 1.5, 0.0, 1.3));
        const Normalized p = normalized_of(problem_of(rng, s, kind));
        const Pose pose = require_ok(linear::solve_coplanar(p));
        std::ostringstream what;
        what << kind_name(kind) << " n = " << n << " trial " << trial;
        check_pose(s, p, pose, 1e-9, what.str());
      }
    }
  }
}

TEST_CASE("coplanar points: bearings pointing backwards", "[linear]") {
  Rng rng(std::string("coplanar backward bearings"));
  int backward = 0;
  for (int n : {4, 5, 20}) {
    for (int trial = 0; trial < 40; ++trial) {
      // A plane anywhere around the camera; at least one point behind it (z < 0).
      std::vector<Vec3> P;
      do {
        P = plane_points(rng, n, 3.0 * rng.unit_vector(), 2.0, 0.0, 1.2);
      } while (std::none_of(P.begin(), P.end(), [](const Vec3& X) { return X.z() < 0; }));
      backward += static_cast<int>(std::count_if(P.begin(), P.end(), [](const Vec3& X) { return X.z() < 0; }));
      const Scene s = scene_from_camera_points(rng, P);
      const Normalized p = normalized_of(problem_of(rng, s, ImageKind::bearings));
      const Pose pose = require_ok(linear::solve_coplanar(p));
      check_pose(s, p, pose, 1e-9, "backward bearings n = " + std::to_string(n) + " trial " + std::to_string(trial));
      for (double x : depths_from_pose(p.object_points, p.rays, pose.R, pose.t)) CHECK(x > 0);
    }
  }
  CHECK(backward > 100);
}

TEST_CASE("coplanar points: the planar ambiguity twin", "[linear]") {
  Rng rng(std::string("coplanar twin"));
  constexpr int kTrials = 100;
  std::vector<double> twin_over_true, twin_over_pose, other_over_twin;
  for (int trial = 0; trial < kTrials; ++trial) {
    // An oblique view (normal 34 to 60 degrees off the line of sight) of a small, distant plane,
    // where the ambiguity is real; noise of about a pixel at f = 800.
    const Vec3 c(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(8, 12));
    const Scene s = scene_from_camera_points(rng, plane_points(rng, 10, c, 1.0, 0.6, 1.05));
    const Normalized p = normalized_of(problem_of(rng, s, ImageKind::normalized, 1.5e-3));
    const Pose pose = require_ok(linear::solve_coplanar(p));
    const std::optional<Pose> twin = linear::planar_ambiguity_twin(p, pose);
    INFO("trial " << trial);
    REQUIRE(twin.has_value());
    CHECK((twin->R.transpose() * twin->R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK(twin->R.determinant() > 0);
    const double angle = rotation_error(twin->R, pose.R);
    CHECK(angle > 0.5);  // twice the angle between normal and line of sight: a different rotation

    // The twin's plane normal is the pose's normal reflected about the line of sight to the centroid.
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& m : p.object_points) centroid += m / p.n;
    const Vec3 normal = (p.object_points[1] - p.object_points[0]).cross(p.object_points[2] - p.object_points[0]).normalized();
    const Vec3 centroid_camera = pose.R * centroid + pose.t;
    const Vec3 v = centroid_camera.normalized();
    const Vec3 n0 = pose.R * normal;
    CHECK((twin->R * normal - (2 * n0.dot(v) * v - n0)).norm() <= 1e-9);
    for (double x : depths_from_pose(p.object_points, p.rays, twin->R, twin->t)) CHECK(x > 0);

    // A local-minimum candidate: its reprojection error is comparable to the true pose's, while
    // the same rotation angle the other way about the same axis (tilting the plane further) is not.
    const double rms_true = rms_normalized(p, Pose{s.R, s.t});
    const double rms_pose = rms_normalized(p, pose);
    const double rms_twin = rms_normalized(p, *twin);
    const Vec3 axis = v.cross(n0).normalized();
    Mat3 other = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * pose.R;
    if (rotation_error(other, twin->R) < 1e-6) other = Eigen::AngleAxisd(-angle, axis).toRotationMatrix() * pose.R;
    const double rms_other = rms_normalized(p, Pose{other, translation_given(p, other, centroid_camera - other * centroid)});
    INFO("rms: true " << rms_true << ", linear pose " << rms_pose << ", twin " << rms_twin << ", other tilt " << rms_other);
    CHECK(rms_twin <= 8 * rms_true);
    twin_over_true.push_back(rms_twin / rms_true);
    twin_over_pose.push_back(rms_twin / rms_pose);
    other_over_twin.push_back(rms_other / rms_twin);
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  INFO("medians: twin / true " << median(twin_over_true) << ", twin / linear pose " << median(twin_over_pose)
                               << ", other tilt / twin " << median(other_over_twin));
  CHECK(median(twin_over_true) <= 4);
  CHECK(median(twin_over_pose) <= 2);
  CHECK(median(other_over_twin) >= 4);
}

TEST_CASE("coplanar points: no twin for a fronto-parallel view", "[linear]") {
  Rng rng(std::string("coplanar fronto-parallel"));
  for (int trial = 0; trial < 20; ++trial) {
    // The plane's normal along the line of sight to the points' centroid.
    const Vec3 c(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 7));
    Vec3 e1, e2;
    plane_basis(c.normalized(), e1, e2);
    std::vector<Eigen::Vector2d> offsets(8);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (auto& o : offsets) {
      o = Eigen::Vector2d(rng.uniform(-1, 1), rng.uniform(-1, 1));
      mean += o / 8;
    }
    std::vector<Vec3> P;
    for (const auto& o : offsets) P.push_back(c + (o.x() - mean.x()) * e1 + (o.y() - mean.y()) * e2);
    const Scene s = scene_from_camera_points(rng, P);
    const Normalized p = normalized_of(problem_of(rng, s, ImageKind::normalized));
    const Pose pose = require_ok(linear::solve_coplanar(p));
    CHECK_FALSE(linear::planar_ambiguity_twin(p, pose).has_value());
    // Tilted by a millidegree the twin exists again, and is nearly the same rotation.
    const Mat3 tilt = Eigen::AngleAxisd(2e-5, e1).toRotationMatrix();
    const std::optional<Pose> twin = linear::planar_ambiguity_twin(p, Pose{tilt * pose.R, pose.t});
    REQUIRE(twin.has_value());
  }
}

TEST_CASE("coplanar points: n = 5 with three collinear still determines the pose", "[linear]") {
  Rng rng(std::string("coplanar collinear triple n5"));
  const Vec3 c(0.2, -0.1, 5);
  std::vector<Vec3> P = plane_points(rng, 5, c, 1.5, 0.2, 0.8);
  P[2] = P[0] + 0.37 * (P[1] - P[0]);
  const Scene s = scene_from_camera_points(rng, P);
  const Normalized p = normalized_of(problem_of(rng, s, ImageKind::normalized));
  check_pose(s, p, require_ok(linear::solve_coplanar(p)), 1e-9, "n = 5 with M1 M2 M3 collinear");
}

TEST_CASE("DLT: exact data gives the exact pose", "[linear]") {
  Rng rng(std::string("dlt exact"));
  for (ImageKind kind : {ImageKind::normalized, ImageKind::pixels, ImageKind::bearings}) {
    for (int n : {6, 10, 100}) {
      for (int trial = 0; trial < 40; ++trial) {
        std::vector<Vec3> P;
        for (int i = 0; i < n; ++i) {
          if (kind == ImageKind::bearings && trial % 2 == 1)
            P.push_back(rng.uniform(2, 6) * rng.unit_vector());  // all around the camera, backwards too
          else
            P.emplace_back(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(4, 8));
        }
        const Scene s = scene_from_camera_points(rng, P);
        const Normalized p = normalized_of(problem_of(rng, s, kind));
        std::ostringstream what;
        what << kind_name(kind) << " n = " << n << " trial " << trial;
        const Outcome<Pose> pose = linear::solve_dlt(p);
        INFO(what.str());
        const Pose value = require_ok(pose);
        check_pose(s, p, value, 1e-9, what.str());
      }
    }
  }
}

TEST_CASE("collinear points: the family of Theorem 6", "[linear]") {
  Rng rng(std::string("collinear family"));
  for (ImageKind kind : {ImageKind::normalized, ImageKind::pixels, ImageKind::bearings}) {
    for (int n : {3, 5, 12}) {
      for (int trial = 0; trial < 30; ++trial) {
        // A camera-frame line with the points spread along it; for bearings anywhere around the
        // camera (points behind it too), kept at least 0.5 from the optical centre.
        Vec3 C, d;
        do {
          C = kind == ImageKind::bearings ? Vec3(3.0 * rng.unit_vector())
                                          : Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 7));
          d = rng.unit_vector();
        } while ((C - C.dot(d) * d).norm() < 0.5);
        std::vector<double> along;
        while (static_cast<int>(along.size()) < n) {
          const double a = rng.uniform(-2, 2);
          if (std::all_of(along.begin(), along.end(), [a](double b) { return std::abs(a - b) > 0.1; })) along.push_back(a);
        }
        std::vector<Vec3> P;
        for (double a : along) P.push_back(C + a * d);
        const Scene s = scene_from_camera_points(rng, P);
        const Normalized p = normalized_of(problem_of(rng, s, kind));
        std::ostringstream what;
        what << kind_name(kind) << " n = " << n << " trial " << trial;
        INFO(what.str());
        const Family f = require_ok(linear::collinear_family(p));
        // solve() reports it on both routes, P3P (n = 3) included.
        const Result solved = require_ok(solve(p));
        REQUIRE(solved.family.has_value());
        CHECK(solved.family->circle_radius == f.circle_radius);

        const Vec3 O = -s.R.transpose() * s.t;
        const double scale = std::max(1.0, O.norm());
        const Vec3 u = f.line_direction;
        CHECK(std::abs(u.norm() - 1) <= 1e-12);
        for (const Vec3& m : s.M) CHECK((m - f.line_point).cross(u).norm() <= 1e-9 * scale);
        CHECK((f.circle_center - f.line_point).cross(u).norm() <= 1e-9 * scale);  // on the line
        const Vec3 radial = O - f.circle_center;
        CHECK(std::abs(radial.dot(u)) <= 1e-9 * scale);                          // in the plane orthogonal to it
        CHECK(std::abs(radial.norm() - f.circle_radius) <= 1e-9 * f.circle_radius);  // on the circle
        REQUIRE(f.distances.size() == static_cast<size_t>(n));
        for (int i = 0; i < n; ++i) CHECK(rel_diff(f.distances[static_cast<size_t>(i)], s.P[static_cast<size_t>(i)].norm()) <= 1e-9);

        // The documented basis: e1 = u x (the axis least aligned with u), normalized; e2 = u x e1.
        Vec3 e1, e2;
        plane_basis(u, e1, e2);
        for (double a : {0.0, 0.7, 1.9, 3.1, -2.4, 5.5}) {
          const Pose pose = family_pose(p, f, a);
          INFO("angle " << a << "\nR =\n" << pose.R << "\nt = " << pose.t.transpose());
          CHECK((pose.R.transpose() * pose.R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-12);
          CHECK(pose.R.determinant() > 0);
          CHECK(ray_angle_residual(p.object_points, p.rays, pose.R, pose.t) < 1e-9);
          for (double x : depths_from_pose(p.object_points, p.rays, pose.R, pose.t)) CHECK(x > 0);
          const Vec3 centre = -pose.R.transpose() * pose.t;
          const Vec3 expected = f.circle_center + f.circle_radius * (std::cos(a) * e1 + std::sin(a) * e2);
          CHECK((centre - expected).norm() <= 1e-9 * scale);
        }
        // Without the distances family_pose solves the line from the rays: the same poses.
        Family bare = f;
        bare.distances.clear();
        for (double a : {0.3, 2.2}) {
          const Pose with = family_pose(p, f, a), without = family_pose(p, bare, a);
          CHECK(rotation_error(with.R, without.R) <= 1e-9);
          CHECK((with.t - without.t).norm() <= 1e-9 * scale);
        }
        // At the true centre's angle, the true pose.
        const double a_true = std::atan2(radial.dot(e2), radial.dot(e1));
        const Pose truth = family_pose(p, f, a_true);
        CHECK(rotation_error(truth.R, s.R) <= 1e-9);
        CHECK((truth.t - s.t).norm() <= 1e-9 * std::max(1.0, s.t.norm()));
      }
    }
  }
}

TEST_CASE("linear routes: refused input", "[linear]") {
  Rng rng(std::string("linear errors"));
  const auto scene = [&](std::vector<Vec3> P) { return normalized_of(problem_of(rng, scene_from_camera_points(rng, P), ImageKind::normalized)); };
  const auto expect = [](Status status, const Error& e, const std::string& words) {
    INFO(status_name(e.status) << ": " << e.message);
    CHECK(e.status == status);
    CHECK(e.message.find(words) != std::string::npos);
  };

  SECTION("coplanar: three of four points collinear") {
    std::vector<Vec3> P = plane_points(rng, 4, Vec3(0, 0, 5), 1.5, 0.2, 0.8);
    P[3] = P[0] + 0.6 * (P[2] - P[0]);
    expect(Status::degenerate_configuration, linear::solve_coplanar(scene(P)).error, "three of the coplanar points are collinear");
  }
  SECTION("coplanar: all but one of six points collinear") {
    std::vector<Vec3> P = plane_points(rng, 6, Vec3(0, 0, 5), 1.5, 0.2, 0.8);
    for (int i = 2; i < 5; ++i) P[static_cast<size_t>(i)] = P[0] + (0.3 * i - 0.2) * (P[1] - P[0]);
    expect(Status::degenerate_configuration, linear::solve_coplanar(scene(P)).error, "collinear");
  }
  SECTION("coplanar: three points") {
    expect(Status::invalid_count, linear::solve_coplanar(scene(plane_points(rng, 3, Vec3(0, 0, 5), 1.5, 0.2, 0.8))).error,
           "at least 4");
  }
  SECTION("coplanar: points off any plane") {
    std::vector<Vec3> P;
    for (int i = 0; i < 6; ++i) P.emplace_back(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(4, 8));
    expect(Status::degenerate_configuration, linear::solve_coplanar(scene(P)).error, "not coplanar");
  }
  SECTION("DLT: five points") {
    std::vector<Vec3> P;
    for (int i = 0; i < 5; ++i) P.emplace_back(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(4, 8));
    expect(Status::invalid_count, linear::solve_dlt(scene(P)).error, "the DLT needs at least 6 points");
  }
  SECTION("DLT: coplanar points") {
    expect(Status::degenerate_configuration, linear::solve_dlt(scene(plane_points(rng, 10, Vec3(0, 0, 5), 1.5, 0.2, 0.8))).error,
           "coplanar");
  }
  SECTION("DLT: all but one point coplanar") {
    std::vector<Vec3> P = plane_points(rng, 9, Vec3(0, 0, 5), 1.5, 0.2, 0.8);
    P.emplace_back(0.5, 0.3, 6.5);
    expect(Status::degenerate_configuration, linear::solve_dlt(scene(P)).error, "do not determine");
  }
  SECTION("collinear: points not on a line") {
    expect(Status::degenerate_configuration, linear::collinear_family(scene(plane_points(rng, 5, Vec3(0, 0, 5), 1.5, 0.2, 0.8))).error,
           "not collinear");
  }
  SECTION("collinear: optical centre on the line") {
    Problem problem;
    problem.image_kind = ImageKind::bearings;
    for (int i = 0; i < 4; ++i) {
      problem.object_points.emplace_back(1.0 + i, 2.0, 3.0);
      problem.bearings.emplace_back(0.0, 0.0, 1.0);
    }
    // normalize accepts coincident rays; the route must refuse them.
    const Outcome<Normalized> p = normalize(problem);
    REQUIRE(p.ok());
    expect(Status::degenerate_configuration, linear::collinear_family(p.value).error, "optical");
  }
  SECTION("family_pose: a family that defines no pose gives NaNs") {
    std::vector<Vec3> P;
    for (int i = 0; i < 4; ++i) P.push_back(Vec3(0.2, -0.3, 5) + (0.5 * i - 1) * Vec3(0.6, 0.0, 0.8));
    const Normalized p = scene(P);
    Family f = require_ok(linear::collinear_family(p));
    CHECK(family_pose(p, f, 0.4).R.allFinite());
    f.line_direction.setZero();
    CHECK_FALSE(family_pose(p, f, 0.4).R.allFinite());
  }
  SECTION("no object points") {
    DistanceProblem d;
    d.distances = Eigen::MatrixXd::Constant(4, 4, 1.0);
    d.ray_angles = Eigen::MatrixXd::Constant(4, 4, 0.3);
    d.distances.diagonal().setZero();
    d.ray_angles.diagonal().setZero();
    const Outcome<Normalized> p = normalize(d);
    REQUIRE(p.ok());
    CHECK(linear::solve_coplanar(p.value).error.status == Status::invalid_input);
    CHECK(linear::solve_dlt(p.value).error.status == Status::invalid_input);
    CHECK(linear::collinear_family(p.value).error.status == Status::invalid_input);
  }
}
