// Near the paper's branches and in badly scaled configurations: solutions must not be lost.
// Regressions found while building the solver: near case (ii) the quartic's roots are only good
// to O(sqrt eps), and for a small distant triangle every depth ratio is near 1 and E is near a
// multiple of (y2 - 1)^4.
#include <algorithm>

#include "configurations.hpp"
#include "pnpkit/pnpkit.h"
#include "test_helpers.hpp"

using namespace pnpkit;
using namespace pnpkit::testing;

TEST_CASE("near case (ii): perturbed Theorem 3 configurations keep their four solutions", "[core]") {
  Rng rng("near case (ii): perturbed Theorem 3");
  for (double noise : {1e-12, 1e-10, 1e-8}) {
    int constructed = 0, kept = 0;
    for (int k = 0; k < 200; ++k) {
      const std::array<Vec3, 3> M = random_triangle(rng, /*acute=*/true);
      const Outcome<Theorem3Construction> c = construct_theorem3(M, std::sqrt(std::max(0.0, theorem3_hmin2(M))) * rng.uniform(1.5, 3) + 0.1);
      if (!c.ok()) continue;
      ++constructed;
      std::array<Vec3, 3> bearings = c.value.bearings;
      for (Vec3& b : bearings) b += noise * b.norm() * rng.unit_vector();
      const Result r = require_ok(solve(bearing_problem(M, bearings)));
      // Every constructed solution moves by about noise times the conditioning; each must still
      // be there once, and nothing else.
      int matched = 0;
      for (const auto& X : c.value.distances) matched += match_distances(r.distance.solutions, to_vec(X), 1e-4) >= 0;
      std::string constructed_text;
      for (const auto& X : c.value.distances) constructed_text += describe(to_vec(X)) + " ";
      INFO("noise " << noise << ", triangle " << k << ": constructed " << constructed_text << "\nfound "
                    << describe_distances(r.distance.solutions));
      CHECK(r.distance.count() == 4);
      kept += matched == 4 && r.distance.count() == 4;
    }
    INFO("noise " << noise << ": " << kept << " of " << constructed << " kept all four");
    CHECK(constructed >= 150);
    CHECK(kept == constructed);
  }
}

TEST_CASE("small distant triangles: the truth is found to full precision", "[core]") {
  Rng rng("small distant triangles");
  for (double distance : {100.0, 1e3, 1e4}) {
    for (int k = 0; k < 300; ++k) {
      // A unit-sized triangle seen from far away: rays within about 1/distance of each other.
      const Mat3 R = rng.rotation();
      const Vec3 centre = distance * rng.unit_vector();
      std::array<Vec3, 3> M;
      for (Vec3& p : M) p = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const std::array<Vec3, 3> b = bearings_from(M, R, centre);
      const Result r = require_ok(solve(bearing_problem(M, b)));
      double best = 1e9;
      for (const PoseSolution& s : r.rotation.solutions) {
        best = std::min(best, rotation_error(s.R, R));
        CHECK(max_ray_angle(M, b, s.R, s.t) <= 1e-9);
      }
      INFO("distance " << distance << ", problem " << k << ": " << r.rotation.count() << " solutions, best rotation error "
                       << best);
      // The rotation is only determined to about eps times distance / size.
      CHECK(best <= 1e-12 * distance);
    }
  }
}

TEST_CASE("a nearly vanishing leading coefficient: small roots beside a huge one", "[core]") {
  // Problem 681824 of the accuracy benchmark (seed 1). E's leading coefficient is 1.6e-5 of the
  // others, so one root is near -2e4; without balancing, the companion matrix lost the true root
  // beside it. The configuration itself is well conditioned (cond of (2.1)'s Jacobian: 53).
  Problem p;
  p.image_kind = ImageKind::normalized;
  p.object_points = {{1.5423231002841091, -2.2323283759761132, -18.601424751557403},
                     {-7.5775416568674734, -8.799942245732872, -16.221209059657355},
                     {-5.8518617177779797, -0.11245384898068811, -18.185580797451124}};
  p.image_points = {{0.99598302288868767, -0.4717392898881112},
                    {0.51918054447218331, 0.74499282907088338},
                    {0.17443268324285244, -0.28620585701619816}};
  Mat3 R_true;
  R_true << 0.87769987893274315, -0.46575215939841419, -0.11277343897018562, -0.46596987331603124,
      -0.88441709752547437, 0.026047548185152099, -0.11187045938624658, 0.029687095181747773,
      -0.99327925413570406;
  const Vec3 t_true(4.7313671441145448, -5.1392847678552975, -8.9778791443279822);
  const Result r = require_ok(solve(p));
  int found = 0;
  for (const PoseSolution& s : r.rotation.solutions)
    found += rotation_error(s.R, R_true) < 1e-9 && (s.t - t_true).norm() < 1e-8 * t_true.norm();
  INFO(r.rotation.count() << " rotation solutions");
  CHECK(found == 1);
  // A scan of (2.1) along the ray of M1, independent of the quartic, finds 3 positive solutions.
  CHECK(r.rotation.count() == 3);
}

TEST_CASE("coordinates near the ends of double's range: an error or finite answers, never infinities", "[core]") {
  // Squares of image coordinates near 1e154 overflow; the routes square them. Fuzzing found an OK
  // with infinite depths here. Every number of an OK result must be finite, through the C++ API
  // and the C ABI (which adds the least-squares depths).
  Rng rng("extreme magnitudes");
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  for (const double big : {1e100, 1e150, 2e153, 1e154, 1e200, 1e300})
    for (const int outliers : {1, 3, 12}) {
      Problem problem;
      problem.image_kind = ImageKind::normalized;
      for (int i = 0; i < 12; ++i) {
        const Vec3 M(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 6));
        problem.object_points.push_back(M);
        problem.image_points.emplace_back(M.x() / M.z(), i < outliers ? -big * (1 + 0.1 * i) : M.y() / M.z());
      }
      INFO("magnitude " << big << ", " << outliers << " point(s) there");
      const Outcome<Result> r = solve(problem);
      if (!r.ok()) {
        CHECK(r.error.status == Status::not_finite);
      } else {
        for (const auto* set : {&r.value.rotation, &r.value.orthogonal})
          for (const PoseSolution& s : set->solutions) CHECK((s.R.allFinite() && s.t.allFinite() && finite(s.depths)));
        for (const LeastSquaresSolution& s : r.value.least_squares) CHECK((s.R.allFinite() && s.t.allFinite()));
      }
      // The C ABI: the same status, and finite least-squares depths.
      std::vector<double> M, m;
      for (int i = 0; i < 12; ++i) {
        M.insert(M.end(), problem.object_points[i].data(), problem.object_points[i].data() + 3);
        m.insert(m.end(), problem.image_points[i].data(), problem.image_points[i].data() + 2);
      }
      pnp_problem_t p{};
      p.n = 12;
      p.object_points = M.data();
      p.image_kind = PNP_IMAGE_NORMALIZED;
      p.image_points = m.data();
      std::vector<pnp_solution_t> solutions(16);
      std::vector<double> depths(16 * 12), distances(16 * 12);
      pnp_result_t result{};
      result.least_squares = {solutions.data(), depths.data(), distances.data(), 16, 0, 0, 0};
      const pnp_status_t status = pnp_solve(&p, nullptr, &result);
      CHECK((status == PNP_OK || status == PNP_ERR_NOT_FINITE));
      if (status == PNP_OK) {
        depths.resize(result.least_squares.count * 12);
        distances.resize(result.least_squares.count * 12);
        CHECK((finite(depths) && finite(distances)));
      }
    }
}
