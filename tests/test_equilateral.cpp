// The equilateral triangle of math-notes, with its closed-form solutions: circumradius 1, optical
// centre O = (0, 0, h) on the axis, s = sqrt(1 + h^2), cos(alpha) = (h^2 - 1/2) / (h^2 + 1) and
// s' = s (2 cos(alpha) - 1). Four solutions iff h > sqrt(2): (s, s, s) and the three
// permutations of (s', s, s). Below, s' <= 0 and only (s, s, s) is positive.
#include <cmath>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

std::array<Vec3, 3> unit_equilateral() {
  std::array<Vec3, 3> M;
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    M[i] = Vec3(std::cos(a), std::sin(a), 0);
  }
  return M;
}

struct ClosedForm {
  double s, cos_alpha, s_prime;
};

ClosedForm closed_form(double h) {
  const double s = std::sqrt(1 + h * h);
  const double c = (h * h - 0.5) / (h * h + 1);
  return {s, c, s * (2 * c - 1)};
}

// The problem seen from O = (0, 0, h) by a camera with orientation R, as bearings.
Problem equilateral_problem(double h, const Mat3& R) {
  const std::array<Vec3, 3> M = unit_equilateral();
  return bearing_problem(M, bearings_from(M, R, Vec3(0, 0, h)));
}

}  // namespace

TEST_CASE("equilateral triangle: the closed form itself", "[core]") {
  const std::array<Vec3, 3> M = unit_equilateral();
  for (double h : {0.5, 1.0, 2.0, 3.0}) {
    const ClosedForm f = closed_form(h);
    const Vec3 O(0, 0, h);
    INFO("h = " << h);
    // s is |O M_i|, and alpha the angle each side subtends at O.
    for (int i = 0; i < 3; ++i) {
      CHECK(std::abs((M[i] - O).norm() - f.s) <= 1e-15);
      CHECK(std::abs(std::cos(angle_of(M[i] - O, M[(i + 1) % 3] - O)) - f.cos_alpha) <= 1e-15);
    }
    // (s', s, s) satisfies (2.1) for the pairs that involve the first point.
    const double d2 = 3;  // side^2 for circumradius 1
    CHECK(std::abs(f.s_prime * f.s_prime + f.s * f.s - 2 * f.s_prime * f.s * f.cos_alpha - d2) <= 1e-13);
  }
  const ClosedForm at2 = closed_form(2);
  CHECK(std::abs(at2.s - 2.2360679775) <= 1e-10);
  CHECK(std::abs(at2.s_prime - 0.8944271910) <= 1e-10);
}

TEST_CASE("equilateral triangle: four solutions iff h > sqrt(2)", "[core]") {
  Rng rng("equilateral triangle: four solutions iff h > sqrt(2)");
  const double heights[] = {0.05, 0.2, 0.4, 0.6, 0.7071, 0.8, 1.0, 1.2, 1.3, 1.38, 1.41, 1.4132,
                            1.4153, 1.418, 1.43, 1.45, 1.5, 1.6, 1.8, 2.0, 2.5, 3.0, 4.0, 6.0, 10.0, 25.0};
  for (double h : heights) {
    REQUIRE(std::abs(h - std::sqrt(2.0)) >= 1e-3);
    const ClosedForm f = closed_form(h);
    const Mat3 R = rng.rotation();
    const Result r = require_ok(solve(equilateral_problem(h, R)));
    INFO("h = " << h << ", s = " << f.s << ", s' = " << f.s_prime << "; solver: " << describe_distances(r.distance.solutions));
    const Vec3 all_s(f.s, f.s, f.s);
    if (h > std::sqrt(2.0)) {
      REQUIRE(f.s_prime > 0);
      REQUIRE(r.distance.count() == 4);
      CHECK(r.rotation.count() == 4);
      CHECK(r.orthogonal.count() == 8);
      CHECK(match_distances(r.distance.solutions, all_s, 1e-9) >= 0);
      for (int i = 0; i < 3; ++i) {
        Vec3 X = all_s;
        X[i] = f.s_prime;
        INFO("expected " << describe(X));
        CHECK(match_distances(r.distance.solutions, X, 1e-9) >= 0);
      }
    } else {
      REQUIRE(f.s_prime <= 0);
      REQUIRE(r.distance.count() == 1);
      CHECK(r.rotation.count() == 1);
      CHECK(r.orthogonal.count() == 2);
      CHECK(match_distances(r.distance.solutions, all_s, 1e-9) == 0);
    }
    // The true pose: the camera at O with orientation R.
    int truth = 0;
    for (const PoseSolution& p : r.rotation.solutions)
      truth += rotation_error(p.R, R) <= 1e-9 && (p.center - Vec3(0, 0, h)).norm() <= 1e-9 * f.s;
    CHECK(truth == 1);
    // O is over the circumcentre = orthocentre, so the true solution is case (ii) in this labelling.
    const int k = match_distances(r.distance.solutions, all_s, 1e-9);
    if (k >= 0) CHECK(r.distance.solutions[k].p3p_case == P3PCase::ii);
  }
}

TEST_CASE("equilateral triangle at h = 2: the printed numbers", "[core]") {
  const Result r = require_ok(solve(equilateral_problem(2.0, Mat3::Identity())));
  INFO(describe_distances(r.distance.solutions));
  REQUIRE(r.distance.count() == 4);
  int s_count = 0, s_prime_count = 0;
  for (const DistanceSolution& d : r.distance.solutions)
    for (double X : d.distances) {
      s_count += std::abs(X - 2.2360679775) <= 1e-10;
      s_prime_count += std::abs(X - 0.8944271910) <= 1e-10;
    }
  CHECK(s_count == 3 + 3 * 2);  // (s, s, s) and two s in each of the three others
  CHECK(s_prime_count == 3);
}
