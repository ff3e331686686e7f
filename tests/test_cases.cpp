// The P3P cases (i)-(iv) of Section 5.1, built on purpose, and their labels in the user's
// labelling. The expected solutions of cases (ii)-(iv) are computed here from math-notes'
// equations, independently of the solver.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

// The true pose is among the rotation solutions.
int count_true_pose(const P3PScene& s, const Result& r, double tol) {
  int n = 0;
  for (const PoseSolution& p : r.rotation.solutions)
    n += rotation_error(p.R, s.R) <= tol && (p.center - s.O).norm() <= tol * s.X.maxCoeff();
  return n;
}

// The data of (5.5) for unit rays: cosines and A, k.
struct Unit {
  double c12, c13, c23, d12, A, k;
};

Unit unit_data(const P3PScene& s) {
  const Vec3 b1 = s.bearings[0].normalized(), b2 = s.bearings[1].normalized(), b3 = s.bearings[2].normalized();
  const double d12 = (s.M[0] - s.M[1]).norm(), d13 = (s.M[0] - s.M[2]).norm(), d23 = (s.M[1] - s.M[2]).norm();
  return {b1.dot(b2), b1.dot(b3), b2.dot(b3), d12, (d12 * d12 + d13 * d13 - d23 * d23) / (2 * d12 * d12),
          d13 * d13 / (d12 * d12)};
}

// Distances from ratios along unit rays: x1 = d12 / |u| (5.2), X = x1 (1, y2, y3).
Vec3 from_ratios(const Unit& q, double y2, double y3) {
  const double u = std::sqrt(y2 * y2 - 2 * q.c12 * y2 + 1);
  return q.d12 / u * Vec3(1, y2, y3);
}

// Both roots of y3^2 - 2 c13 y3 + 1 - k|u|^2 = 0 at y2 (C2).
std::vector<double> y3_roots(const Unit& q, double y2) {
  const double u2 = y2 * y2 - 2 * q.c12 * y2 + 1;
  const double disc = q.c13 * q.c13 - (1 - q.k * u2);
  if (disc < 0) return {};
  return {q.c13 - std::sqrt(disc), q.c13 + std::sqrt(disc)};
}

}  // namespace

TEST_CASE("case (ii): OM3 perpendicular to M1M2", "[core]") {
  Rng rng("case (ii): OM3 perpendicular to M1M2");
  int second = 0, built = 0;
  while (built < 300) {
    std::array<Vec3, 3> M;
    for (auto& p : M) p = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if (flatness(M) < 0.1) continue;
    // O in the plane through M3 perpendicular to M1M2.
    const Vec3 e = (M[1] - M[0]).normalized();
    Vec3 p = rng.unit_vector();
    p = (p - e.dot(p) * e).normalized();
    const Vec3 q = e.cross(p);
    const Vec3 O = M[2] + rng.uniform(-4, 4) * p + rng.uniform(-4, 4) * q;
    // Both angles M1 O M3 and M2 O M3 acute, and O off the triangle's plane.
    const double c13 = std::cos(angle_of(M[0] - O, M[2] - O)), c23 = std::cos(angle_of(M[1] - O, M[2] - O));
    if (c13 < 0.05 || c23 < 0.05) continue;
    if (std::abs(unit_normal(M).dot(O - M[0])) < 0.1) continue;
    ++built;
    const P3PScene s = make_scene(rng, M, O);
    INFO(describe_scene(s));
    REQUIRE(std::abs(cos_ray3_side12(s.bearings, s.X)) < 1e-13);

    const Result r = require_ok(solve(bearing_problem(s.M, s.bearings)));
    INFO("solver: " << describe_distances(r.distance.solutions));
    CHECK(count_true_pose(s, r, 1e-9) == 1);
    const int truth = match_distances(r.distance.solutions, s.X, 1e-9);
    REQUIRE(truth >= 0);
    CHECK(r.distance.solutions[truth].p3p_case == P3PCase::ii);

    // The other root of (C2) at the same y2 = c13 / c23 is a second solution iff it is positive.
    const Unit u = unit_data(s);
    const double y2 = u.c13 / u.c23;
    CHECK(rel_diff(y2, s.X[1] / s.X[0]) <= 1e-12);
    const std::vector<double> y3 = y3_roots(u, y2);
    REQUIRE(y3.size() == 2);
    const double y3_truth = s.X[2] / s.X[0];
    const double other = std::abs(y3[0] - y3_truth) < std::abs(y3[1] - y3_truth) ? y3[1] : y3[0];
    INFO("y2 = " << y2 << ", y3 of the truth " << y3_truth << ", other root " << other);
    int sharing = 0;  // solutions other than the truth with the truth's y2
    for (int k = 0; k < r.distance.count(); ++k)
      if (k != truth && rel_diff(r.distance.solutions[k].distances[1] / r.distance.solutions[k].distances[0], y2) <= 1e-8) ++sharing;
    if (other > 1e-6 * y3_truth && std::abs(other - y3_truth) > 1e-6 * y3_truth) {
      ++second;
      const int k = match_distances(r.distance.solutions, from_ratios(u, y2, other), 1e-8);
      CHECK(k >= 0);
      if (k >= 0) CHECK(r.distance.solutions[k].p3p_case == P3PCase::ii);
      CHECK(sharing == 1);
    } else if (other < -1e-6 * y3_truth) {
      CHECK(sharing == 0);
    }
    // Every label agrees with the geometry of its solution.
    for (const DistanceSolution& d : r.distance.solutions) {
      const double c = cos_ray3_side12(s.bearings, to_vec(d.distances));
      INFO("solution " << describe(to_vec(d.distances)) << ": cos " << c);
      if (std::abs(c) > 1e-6) CHECK(d.p3p_case == P3PCase::i);
      if (std::abs(c) < 1e-12) CHECK(d.p3p_case == P3PCase::ii);
    }
  }
  INFO("configurations with a second case (ii) solution: " << second);
  CHECK(second >= 20);
}

TEST_CASE("case (iii): OM3 perpendicular to OM1 and OM2", "[core]") {
  Rng rng("case (iii): OM3 perpendicular to OM1 and OM2");
  int built = 0, pairs = 0;
  while (built < 300) {
    const Vec3 O(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    std::array<Vec3, 3> M;
    M[0] = O + rng.uniform(0.5, 4) * rng.unit_vector();
    M[1] = O + rng.uniform(0.5, 4) * rng.unit_vector();
    const Vec3 axis = (M[0] - O).cross(M[1] - O);
    if (axis.norm() < 0.2 * (M[0] - O).norm() * (M[1] - O).norm()) continue;  // OM1, OM2 well apart
    M[2] = O + rng.uniform(0.5, 4) / axis.norm() * axis;                     // lambda > 0
    if (std::abs(vertex_cosine(M, 0)) < 0.05 || flatness(M) < 0.05) continue;  // angle M2M1M3 != 90 degrees
    ++built;
    const P3PScene s = make_scene(rng, M, O);
    INFO(describe_scene(s) << ", cos at M1 " << vertex_cosine(M, 0));
    REQUIRE(std::abs(std::cos(angle_of(M[0] - O, M[2] - O))) < 1e-13);
    REQUIRE(std::abs(std::cos(angle_of(M[1] - O, M[2] - O))) < 1e-13);

    const Result r = require_ok(solve(bearing_problem(s.M, s.bearings)));
    INFO("solver: " << describe_distances(r.distance.solutions));
    CHECK(count_true_pose(s, r, 1e-9) == 1);
    const int truth = match_distances(r.distance.solutions, s.X, 1e-9);
    CHECK(truth >= 0);
    CHECK(r.distance.count() <= 2);
    CHECK(r.rotation.count() <= 2);
    CHECK(r.orthogonal.count() <= 4);
    for (const DistanceSolution& d : r.distance.solutions) CHECK(d.p3p_case == P3PCase::iii);
    for (const PoseSolution& p : r.orthogonal.solutions) CHECK(p.p3p_case == P3PCase::iii);

    // The expected set: each positive root y2 of N(y2) = A|u|^2 + m1.u = 0 (C3), with the
    // positive y3 of y3^2 = k|u|^2 - 1.
    const Unit u = unit_data(s);
    const double a = u.A, b = u.c12 * (1 - 2 * u.A), c = u.A - 1;
    const double disc = b * b - 4 * a * c;
    std::vector<Vec3> expected;
    if (disc >= 0)
      for (double y2 : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)}) {
        const double y3sq = u.k * (y2 * y2 - 2 * u.c12 * y2 + 1) - 1;
        if (y2 > 0 && y3sq > 0) expected.push_back(from_ratios(u, y2, std::sqrt(y3sq)));
      }
    INFO("expected " << expected.size() << " solution(s)");
    // Roots too close to 0 are left out of the count: they are not robustly positive.
    bool marginal = false;
    for (const Vec3& X : expected) marginal = marginal || X.minCoeff() < 1e-6 * X.maxCoeff();
    if (!marginal) CHECK(r.distance.count() == static_cast<int>(expected.size()));
    for (const Vec3& X : expected) {
      INFO("expected " << describe(X));
      if (X.minCoeff() >= 1e-6 * X.maxCoeff()) CHECK(match_distances(r.distance.solutions, X, 1e-8) >= 0);
    }
    pairs += r.distance.count() == 2;
  }
  INFO("configurations with two solutions: " << pairs);
  CHECK(pairs >= 10);
}

TEST_CASE("case (iv): case (iii) with a right angle at M1", "[core]") {
  Rng rng("case (iv): case (iii) with a right angle at M1");
  for (int k = 0; k < 300; ++k) {
    // (M3 - M1).(M2 - M1) = (O - M1).(M2 - M1) when OM3 is perpendicular to OM1 and OM2, so the
    // right angle at M1 needs O M1 perpendicular to M1 M2.
    const auto [e, f] = random_orthonormal_pair(rng);
    std::array<Vec3, 3> M;
    M[0] = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    M[1] = M[0] + rng.uniform(0.3, 4) * e;
    const Vec3 O = M[0] + rng.uniform(0.3, 4) * f;
    const Vec3 axis = (M[0] - O).cross(M[1] - O);
    M[2] = O + rng.uniform(0.3, 4) / axis.norm() * axis;
    const P3PScene s = make_scene(rng, M, O);
    INFO("configuration " << k << ": " << describe_scene(s));
    REQUIRE(std::abs(vertex_cosine(M, 0)) < 1e-13);
    // (C4): angle M1M3M2 < angle M1OM2 < 90 degrees holds for this construction.
    const double at_M3 = angle_of(M[0] - M[2], M[1] - M[2]), at_O = angle_of(M[0] - O, M[1] - O);
    INFO("angle M1M3M2 " << at_M3 << ", angle M1OM2 " << at_O);
    CHECK(at_M3 < at_O);
    CHECK(at_O < M_PI / 2);

    const Result r = require_ok(solve(bearing_problem(s.M, s.bearings)));
    INFO("solver: " << describe_distances(r.distance.solutions));
    REQUIRE(r.distance.count() == 1);
    CHECK(r.rotation.count() == 1);
    CHECK(r.orthogonal.count() == 2);
    CHECK(match_distances(r.distance.solutions, s.X, 1e-9) == 0);
    CHECK(count_true_pose(s, r, 1e-9) == 1);
    CHECK(r.distance.solutions[0].p3p_case == P3PCase::iv);
    for (const PoseSolution& p : r.orthogonal.solutions) CHECK(p.p3p_case == P3PCase::iv);
  }
}

TEST_CASE("case (iv) as a distance problem: the (C4) condition", "[core]") {
  // theta13 = theta23 = 90 degrees and a right angle at M1 (d23^2 = d12^2 + d13^2). Then (2.1)
  // gives X1 = d12 cot(theta12), X2 = d12 / sin(theta12), X3 = sqrt(d13^2 - X1^2): one positive
  // solution iff angle M1M3M2 < theta12 < 90 degrees, where tan(angle M1M3M2) = d12 / d13.
  const double d12 = 1.5, d13 = 2.0, d23 = std::sqrt(d12 * d12 + d13 * d13);
  const double at_M3 = std::atan2(d12, d13);
  const auto problem = [&](double theta12) {
    DistanceProblem p;
    p.distances = Eigen::MatrixXd::Zero(3, 3);
    p.ray_angles = Eigen::MatrixXd::Zero(3, 3);
    p.distances(0, 1) = p.distances(1, 0) = d12;
    p.distances(0, 2) = p.distances(2, 0) = d13;
    p.distances(1, 2) = p.distances(2, 1) = d23;
    p.ray_angles(0, 1) = p.ray_angles(1, 0) = theta12;
    p.ray_angles(0, 2) = p.ray_angles(2, 0) = M_PI / 2;
    p.ray_angles(1, 2) = p.ray_angles(2, 1) = M_PI / 2;
    return p;
  };
  for (double theta12 : {at_M3 + 0.01, 0.7, 0.9, 1.2, 1.5, M_PI / 2 - 0.01}) {
    const Result r = require_ok(solve(problem(theta12)));
    const double X1 = d12 / std::tan(theta12);
    const Vec3 X(X1, d12 / std::sin(theta12), std::sqrt(d13 * d13 - X1 * X1));
    INFO("theta12 = " << theta12 << " (C4 holds), expected " << describe(X) << "; solver: " << describe_distances(r.distance.solutions));
    REQUIRE(r.distance.count() == 1);
    CHECK((to_vec(r.distance.solutions[0].distances) - X).cwiseAbs().maxCoeff() <= 1e-9 * X.maxCoeff());
    CHECK(r.distance.solutions[0].p3p_case == P3PCase::iv);
  }
  for (double theta12 : {0.1, 0.3, at_M3 - 0.01, M_PI / 2 + 0.01, 2.0, 3.0}) {
    const Result r = require_ok(solve(problem(theta12)));
    INFO("theta12 = " << theta12 << " (C4 fails); solver: " << describe_distances(r.distance.solutions));
    CHECK(r.distance.count() == 0);
  }
}

TEST_CASE("case (i): a random configuration", "[core]") {
  Rng rng("case (i): a random configuration");
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const P3PSample p = lambda_twist_sample(rng);
    const Vec3 X((p.R * p.object_points[0] + p.t).norm(), (p.R * p.object_points[1] + p.t).norm(),
                 (p.R * p.object_points[2] + p.t).norm());
    const double c = cos_ray3_side12(p.rays, X);
    if (std::abs(c) < 1e-6) continue;
    ++checked;
    const Result r = require_ok(solve(normalized_problem(p)));
    INFO("sample " << k << ", true X " << describe(X) << ", cos(ray OM3, M1M2) " << c << "; solver: "
                   << describe_distances(r.distance.solutions));
    const int truth = match_distances(r.distance.solutions, X, 1e-9);
    REQUIRE(truth >= 0);
    CHECK(r.distance.solutions[truth].p3p_case == P3PCase::i);
  }
  CHECK(checked >= 190);
}

TEST_CASE("case labels follow the user's labelling", "[core]") {
  Rng rng("case labels follow the user's labelling");
  for (int k = 0; k < 30; ++k) {
    // A Theorem 3 case 1 configuration: O over the orthocentre, so the triangle is case (ii)
    // in every labelling, and so is the solution that swings the vertex labelled M3.
    const std::array<Vec3, 3> M = random_triangle(rng, true);
    const double h = rng.uniform(1.3, 3) * std::sqrt(theorem3_hmin2(M));
    const Vec3 O = orthocentre_of(M) + h * unit_normal(M);
    const Mat3 R = rng.rotation();
    const std::array<Vec3, 3> b = bearings_from(M, R, O);
    std::array<Vec3, 4> X;  // the triangle, then the swing of vertex 0, 1, 2 (original labels)
    X[0] = Vec3((M[0] - O).norm(), (M[1] - O).norm(), (M[2] - O).norm());
    for (int i = 0; i < 3; ++i) X[i + 1] = swing_distances(M, O, i);

    std::array<int, 3> perm{0, 1, 2};
    do {
      const std::array<Vec3, 3> Mp{M[perm[0]], M[perm[1]], M[perm[2]]};
      const std::array<Vec3, 3> bp{b[perm[0]], b[perm[1]], b[perm[2]]};
      const Result r = require_ok(solve(bearing_problem(Mp, bp)));
      INFO("triangle " << k << ", permutation " << perm[0] << perm[1] << perm[2] << "; solver: "
                       << describe_distances(r.distance.solutions));
      REQUIRE(r.distance.count() == 4);
      for (int s = 0; s < 4; ++s) {
        const Vec3 Xp(X[s][perm[0]], X[s][perm[1]], X[s][perm[2]]);
        const int found = match_distances(r.distance.solutions, Xp, 1e-8);
        INFO("expected " << describe(Xp));
        REQUIRE(found >= 0);
        const double c = cos_ray3_side12(bp, Xp);
        // Which vertex this solution swings, in the new labels (-1: none, the triangle).
        const int swung = s == 0 ? -1 : static_cast<int>(std::find(perm.begin(), perm.end(), s - 1) - perm.begin());
        INFO("swings new vertex " << swung << ", cos(ray OM3, M1M2) " << c << ", label "
                                  << case_name(r.distance.solutions[found].p3p_case));
        if (swung == -1 || swung == 2) {
          CHECK(std::abs(c) < 1e-12);
          CHECK(r.distance.solutions[found].p3p_case == P3PCase::ii);
        } else {
          CHECK(std::abs(c) > 1e-6);
          CHECK(r.distance.solutions[found].p3p_case == P3PCase::i);
        }
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
}
