// Theorem 3 (Section 4): for any triangle, an optical centre with four P3P solutions. The
// expected solutions are rebuilt here from math-notes (orthocentre, swing about each side) and
// checked geometrically, then the solver must find exactly them.
#include <cmath>
#include <regex>
#include <vector>
#include <sstream>
#include <string>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

std::string describe_triangle(const std::array<Vec3, 3>& M, double h) {
  std::ostringstream os;
  os.precision(17);
  os << "triangle " << describe(M[0]) << ", " << describe(M[1]) << ", " << describe(M[2]) << ", h = " << h;
  return os.str();
}

// A constructed pose matches a solver pose.
bool same_pose(const Pose& a, const PoseSolution& b, double tol) {
  return rotation_error(a.R, b.R) <= tol && (a.t - b.t).norm() <= tol * std::max(1.0, a.t.norm());
}

// The checks shared by both cases: the constructed poses see what they should, the solver finds
// exactly the four constructed solutions, and the labels agree with the geometry.
void check_solver_finds(const Theorem3Construction& c, const std::array<Vec3, 4>& expected) {
  const std::array<Vec3, 3>& M = c.object_points;
  REQUIRE(c.distances.size() == 4);
  REQUIRE(c.poses.size() == 4);
  for (int k = 0; k < 4; ++k) {
    INFO("constructed solution " << k << ": expected " << describe(expected[k]) << ", constructed "
                                 << describe(to_vec(c.distances[k])));
    CHECK((to_vec(c.distances[k]) - expected[k]).cwiseAbs().maxCoeff() <= 1e-8 * expected[k].maxCoeff());
    // The constructed pose puts M_i on bearing i at distance X_i.
    const Pose& pose = c.poses[k];
    CHECK((pose.R.transpose() * pose.R - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK(pose.R.determinant() > 0);
    for (int i = 0; i < 3; ++i) {
      const Vec3 P = pose.R * M[i] + pose.t;
      CHECK(angle_of(P, c.bearings[i]) <= 1e-9);
      CHECK(rel_diff(P.norm(), expected[k][i]) <= 1e-8);
    }
  }

  const Result r = require_ok(solve(bearing_problem(M, c.bearings)));
  INFO("solver: " << describe_distances(r.distance.solutions));
  REQUIRE(r.distance.count() == 4);
  REQUIRE(r.rotation.count() == 4);
  REQUIRE(r.orthogonal.count() == 8);
  for (int k = 0; k < 4; ++k) {
    INFO("expected solution " << k << " " << describe(expected[k]));
    const int found = match_distances(r.distance.solutions, expected[k], 1e-8);
    CHECK(found >= 0);  // -1: missing, -2: found twice
    int poses = 0;
    for (const PoseSolution& p : r.rotation.solutions) poses += same_pose(c.poses[k], p, 1e-8);
    CHECK(poses == 1);
    if (found < 0) continue;
    // The label, from the geometry of the expected solution.
    const double cosine = cos_ray3_side12(c.bearings, expected[k]);
    INFO("cos(ray OM3, M1M2) = " << cosine << ", label " << case_name(r.distance.solutions[found].p3p_case));
    if (std::abs(cosine) < 1e-12) CHECK(r.distance.solutions[found].p3p_case == P3PCase::ii);
    if (std::abs(cosine) > 1e-6) CHECK(r.distance.solutions[found].p3p_case == P3PCase::i);
  }
}

// Every number in a message, in order.
std::vector<double> numbers_in(const std::string& message) {
  std::vector<double> out;
  const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  for (auto it = std::sregex_iterator(message.begin(), message.end(), number); it != std::sregex_iterator(); ++it)
    out.push_back(std::stod(it->str()));
  return out;
}

}  // namespace

TEST_CASE("Theorem 3 case 1: four solutions over the orthocentre", "[core]") {
  Rng rng("Theorem 3 case 1: four solutions over the orthocentre");
  int any_height = 0;  // triangles for which every h != 0 works (h_min^2 <= 0)
  for (int k = 0; k < 200; ++k) {
    const bool acute = rng.uniform(0, 1) < 0.6;
    const std::array<Vec3, 3> M = random_triangle(rng, acute);
    const double h_min2 = theorem3_hmin2(M);
    const double longest = std::max({(M[1] - M[0]).norm(), (M[2] - M[0]).norm(), (M[2] - M[1]).norm()});
    INFO("triangle " << k << (acute ? " (acute)" : " (obtuse)") << ", h_min^2 = " << h_min2);
    // Acute: the orthocentre is inside, between M_i and C_i, so h_min > 0. Some obtuse
    // triangles have h_min^2 < 0: every h != 0 works.
    if (acute) REQUIRE(h_min2 > 0);
    if (h_min2 <= 0) ++any_height;
    const double magnitude = h_min2 > 0 ? rng.uniform(1.2, 3) * std::sqrt(h_min2) : rng.uniform(0.3, 3) * longest;
    const double h = rng.uniform(0, 1) < 0.2 ? -magnitude : magnitude;
    INFO(describe_triangle(M, h));

    const Theorem3Construction c = require_ok(construct_theorem3(M, h));
    CHECK(c.case_number == 1);
    CHECK(c.right_angle_vertex == -1);
    CHECK(c.geometric_count == 4);
    const Vec3 G = orthocentre_of(M), n = unit_normal(M);
    const Vec3 O = G + h * n;
    CHECK((c.foot - G).norm() <= 1e-9 * longest);
    CHECK((c.center - O).norm() <= 1e-9 * longest);
    for (int i = 0; i < 3; ++i) {
      INFO("bearing " << i);
      CHECK(angle_of(c.camera.R * (M[i] - O), c.bearings[i]) <= 1e-12);
    }

    // The four expected solutions: the triangle, then M'_1, M'_2, M'_3.
    std::array<Vec3, 4> expected;
    expected[0] = Vec3((M[0] - O).norm(), (M[1] - O).norm(), (M[2] - O).norm());
    for (int i = 0; i < 3; ++i) {
      expected[i + 1] = swing_distances(M, O, i);
      INFO("swing of vertex " << i << ": " << describe(expected[i + 1]));
      // M'_i is on ray O M_i, past O, and the triangle with M'_i in place of M_i is congruent.
      REQUIRE(expected[i + 1][i] > 0);
      CHECK(rel_diff(expected[i + 1][i], expected[0][i]) > 1e-6);  // a different point
      const Vec3 Mi = O + expected[i + 1][i] * (M[i] - O).normalized();
      for (int j = 0; j < 3; ++j) {
        if (j == i) continue;
        CHECK(rel_diff((Mi - M[j]).norm(), (M[i] - M[j]).norm()) <= 1e-9);
        CHECK(expected[i + 1][j] == expected[0][j]);
      }
    }
    check_solver_finds(c, expected);

    // O over the orthocentre makes OM3 perpendicular to M1M2: the triangle and the M'_3
    // solution share x1 and x2, hence y2 (= 1 for these bearings, of length X_i), and are case (ii).
    for (int k3 : {0, 3}) CHECK(std::abs(cos_ray3_side12(c.bearings, expected[k3])) < 1e-12);
    const Result r = require_ok(solve(bearing_problem(M, c.bearings)));
    const int a = match_distances(r.distance.solutions, expected[0], 1e-8);
    const int b = match_distances(r.distance.solutions, expected[3], 1e-8);
    REQUIRE(a >= 0);
    REQUIRE(b >= 0);
    const DistanceSolution &sa = r.distance.solutions[a], &sb = r.distance.solutions[b];
    INFO("y2 of the triangle " << sa.y2 << ", of the M'_3 solution " << sb.y2);
    CHECK(std::abs(sa.y2 - 1) <= 1e-8);
    CHECK(std::abs(sb.y2 - 1) <= 1e-8);
    CHECK(std::abs(sa.y2 - sb.y2) <= 1e-8);
    CHECK(sa.p3p_case == P3PCase::ii);
    CHECK(sb.p3p_case == P3PCase::ii);
  }
  CHECK(any_height >= 10);
}

TEST_CASE("Theorem 3 case 1: heights at or below h_min are refused", "[core]") {
  Rng rng("Theorem 3 case 1: heights at or below h_min are refused");
  for (int k = 0; k < 200; ++k) {
    const std::array<Vec3, 3> M = random_triangle(rng, true);
    const double h_min = std::sqrt(theorem3_hmin2(M));
    const double h = rng.uniform(0.05, 0.95) * h_min * (rng.uniform(0, 1) < 0.5 ? -1 : 1);
    INFO(describe_triangle(M, h) << ", h_min = " << h_min);
    const Outcome<Theorem3Construction> c = construct_theorem3(M, h);
    INFO("message: " << c.error.message);
    REQUIRE(c.error.status == Status::invalid_input);
    // The message names the smallest height that works.
    int named = 0;
    for (double x : numbers_in(c.error.message)) named += rel_diff(x, h_min) <= 1e-9;
    CHECK(named == 1);
  }
}

TEST_CASE("Theorem 3: degenerate triangles and h = 0 are refused", "[core]") {
  const std::array<Vec3, 3> collinear{Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(3, 3, 3)};
  const Outcome<Theorem3Construction> a = construct_theorem3(collinear, 2.0);
  INFO(a.error.message);
  CHECK(a.error.status == Status::invalid_input);
  const std::array<Vec3, 3> line{Vec3(1, 2, 0.5), Vec3(1.5, 2.25, 0.75), Vec3(3, 3, 1.5)};
  CHECK(construct_theorem3(line, 1.0).error.status == Status::invalid_input);
  const std::array<Vec3, 3> repeated{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0)};
  CHECK(construct_theorem3(repeated, 1.0).error.status == Status::invalid_input);
  const std::array<Vec3, 3> triangle{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0.7, 1.6, 0)};
  const Outcome<Theorem3Construction> zero = construct_theorem3(triangle, 0.0);
  INFO(zero.error.message);
  CHECK(zero.error.status == Status::invalid_input);
  // The same triangle at a working height is constructed (so the refusals above mean something).
  CHECK(construct_theorem3(triangle, 3 * std::sqrt(theorem3_hmin2(triangle))).ok());
}

TEST_CASE("Theorem 3 case 2: right triangles", "[core]") {
  Rng rng("Theorem 3 case 2: right triangles");
  constexpr int kTriangles = 200;
  int built = 0;
  for (int k = 0; k < kTriangles; ++k) {
    // The right angle at vertex j, exactly: legs along an orthonormal pair from a point near 0.
    const int j = static_cast<int>(rng.uniform(0, 3)) % 3;
    const Vec3 P = 0.25 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const auto [u, v] = random_orthonormal_pair(rng);
    const double a = rng.uniform(0.5, 3), b = rng.uniform(0.5, 3);
    std::array<Vec3, 3> M;
    M[j] = P;
    M[(j + 1) % 3] = P + a * u;
    M[(j + 2) % 3] = P + b * v;
    INFO("triangle " << k << ", right angle at vertex " << j << ", cos there " << vertex_cosine(M, j));
    REQUIRE(std::abs(vertex_cosine(M, j)) <= 1e-14);

    double h = rng.uniform(2, 5) * std::max(a, b);
    Outcome<Theorem3Construction> out = construct_theorem3(M, h);
    for (int retry = 0; retry < 4 && !out.ok() && out.error.status == Status::invalid_input; ++retry) {
      h *= 1.5;
      out = construct_theorem3(M, h);
    }
    INFO(describe_triangle(M, h) << ": " << out.error.message);
    if (!out.ok()) {
      CHECK(out.error.status == Status::invalid_input);
      continue;
    }
    ++built;
    const Theorem3Construction& c = out.value;
    CHECK(c.case_number == 2);
    CHECK(c.right_angle_vertex == j);
    CHECK(c.geometric_count == 2);
    const Vec3 G = foot_of(M[j], M[(j + 1) % 3], M[(j + 2) % 3]);
    const Vec3 O = G + h * unit_normal(M);
    CHECK((c.foot - G).norm() <= 1e-12);
    CHECK((c.center - O).norm() <= 1e-9 * h);

    // Geometric: the triangle and the right-angle vertex swung about the hypotenuse.
    std::array<Vec3, 4> expected;
    expected[0] = Vec3((M[0] - O).norm(), (M[1] - O).norm(), (M[2] - O).norm());
    expected[1] = swing_distances(M, O, j);
    REQUIRE(expected[1][j] > 0);
    const Vec3 Mj = O + expected[1][j] * (M[j] - O).normalized();
    for (int i = 0; i < 3; ++i)
      if (i != j) CHECK(rel_diff((Mj - M[i]).norm(), (M[j] - M[i]).norm()) <= 1e-9);
    // Algebraic: the other two must satisfy (2.1) and differ from the first two and each other.
    expected[2] = to_vec(c.distances.at(2));
    expected[3] = to_vec(c.distances.at(3));
    for (int e = 2; e < 4; ++e) {
      INFO("algebraic solution " << describe(expected[e]));
      CHECK(expected[e].minCoeff() > 0);
      CHECK(distance_equation_residual(M, c.bearings, expected[e]) <= 1e-10);
      for (int f = 0; f < e; ++f) CHECK((expected[e] - expected[f]).cwiseAbs().maxCoeff() > 1e-6 * expected[f].maxCoeff());
    }
    check_solver_finds(c, expected);
  }
  INFO("constructed " << built << " of " << kTriangles);
  REQUIRE(built >= kTriangles * 9 / 10);
}
