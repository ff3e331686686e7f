// The solution-count atlas: every cell must agree with a full solve of the P3P problem a camera
// at that cell's centre sees, Theorem 3's centre must show 4, and bad grids must be refused.
#include <cmath>
#include <vector>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

// A camera at O looking at the triangle's centroid: the bearings it sees, in its own frame.
Problem camera_at(const std::array<Vec3, 3>& M, const Vec3& O) {
  const Vec3 centroid = (M[0] + M[1] + M[2]) / 3;
  const Vec3 z = (centroid - O).normalized();
  const Vec3 x = z.unitOrthogonal(), y = z.cross(x);
  Mat3 R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  return bearing_problem(M, bearings_from(M, R, O));
}

AtlasGrid grid_over(const std::array<Vec3, 3>& M, const Vec3& origin, const Vec3& u, const Vec3& v, int columns,
                    int rows) {
  AtlasGrid g;
  g.triangle = M;
  g.origin = origin;
  g.step_u = u;
  g.step_v = v;
  g.columns = columns;
  g.rows = rows;
  return g;
}

}  // namespace

// The Def 2 count a full solve finds for a camera at O; -1 when it refuses.
int solved_count(const std::array<Vec3, 3>& M, const Vec3& O) {
  const Outcome<Result> solved = solve(camera_at(M, O));
  return solved.ok() ? solved.value.rotation.count() : -1;
}

TEST_CASE("atlas: every cell counts what a full solve finds there", "[atlas]") {
  Rng rng("atlas: every cell counts what a full solve finds there");
  int compared = 0, on_boundary = 0;
  // Enough cells across the danger cylinder to catch the fast route counting otherwise.
  for (int trial = 0; trial < 10; ++trial) {
    const std::array<Vec3, 3> M = random_triangle(rng, trial % 2 == 0);
    const Vec3 n = unit_normal(M), c = circumcentre(M);
    const double r = (M[0] - c).norm();
    // A plane slanted to the triangle, above it, crossing the danger cylinder.
    const Vec3 u = (M[1] - M[0]).normalized(), v = n.cross(u) + 0.3 * n;
    const Vec3 origin = c + rng.uniform(0.5, 2.0) * r * n - 1.5 * r * (u + v);
    const int side = 30;
    const AtlasGrid g = grid_over(M, origin, 3 * r * u / side, 3 * r * v / side, side, side + 3);
    const std::vector<std::uint8_t> counts = require_ok(solution_count_atlas(g));
    REQUIRE(counts.size() == static_cast<size_t>(side * (side + 3)));
    int disagreements = 0;
    for (int j = 0; j < g.rows; ++j)
      for (int i = 0; i < g.columns; ++i) {
        const Vec3 O = origin + i * g.step_u + j * g.step_v;
        const int expected = solved_count(M, O);
        // Within rounding of a boundary (two solutions merging on the danger cylinder) either count
        // is right: such cells are those whose count changes when O moves by 1e-5 r.
        bool stable = true;
        for (int k = 0; k < 3 && stable; ++k)
          for (double sign : {-1.0, 1.0}) stable = stable && solved_count(M, O + sign * 1e-5 * r * Vec3::Unit(k)) == expected;
        if (!stable) {
          ++on_boundary;
          continue;
        }
        ++compared;
        const int got = counts[j * g.columns + i];
        if (got != expected) {
          ++disagreements;
          UNSCOPED_INFO("trial " << trial << " triangle " << describe(M[0]) << " " << describe(M[1]) << " " << describe(M[2])
                                 << " cell (" << i << ", " << j << ") O = " << describe(O) << ": atlas " << got
                                 << ", solve " << expected);
        }
      }
    CHECK(disagreements == 0);
  }
  INFO(compared << " cells compared, " << on_boundary << " within 1e-5 r of a boundary");
  CHECK(on_boundary * 50 < compared);
}

TEST_CASE("atlas: Theorem 3's centre over the orthocentre shows 4 solutions", "[atlas]") {
  Rng rng("atlas: Theorem 3's centre over the orthocentre shows 4 solutions");
  for (int trial = 0; trial < 50; ++trial) {
    const std::array<Vec3, 3> M = random_triangle(rng, true);
    const Theorem3Construction c = require_ok(construct_theorem3(M, rng.uniform(1.5, 3.0) * std::sqrt(std::max(theorem3_hmin2(M), 0.01))));
    const std::vector<std::uint8_t> counts = require_ok(solution_count_atlas(grid_over(M, c.center, Vec3::UnitX(), Vec3::UnitY(), 1, 1)));
    INFO("trial " << trial << " O = " << describe(c.center));
    CHECK(int(counts[0]) == 4);
  }
}

TEST_CASE("atlas: the equilateral triangle's axis has 4 solutions above h = sqrt(2) and 1 below", "[atlas]") {
  const std::array<Vec3, 3> M{Vec3(1, 0, 0), Vec3(-0.5, std::sqrt(3) / 2, 0), Vec3(-0.5, -std::sqrt(3) / 2, 0)};
  // One column along the axis: h = 0.1, 0.2, ..., 3.0, skipping the boundary itself.
  const std::vector<std::uint8_t> counts =
      require_ok(solution_count_atlas(grid_over(M, Vec3(0, 0, 0.1), Vec3::UnitX(), Vec3(0, 0, 0.1), 1, 30)));
  for (int j = 0; j < 30; ++j) {
    const double h = 0.1 * (j + 1);
    INFO("h = " << h);
    CHECK(int(counts[j]) == (h > std::sqrt(2) ? 4 : 1));
  }
}

TEST_CASE("atlas: centres on the plane M1M2M3 are undefined", "[atlas]") {
  const std::array<Vec3, 3> M{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  // A vertical plane x = 0.3 from z = -1 to z = 1: row 5 is z = 0.
  const std::vector<std::uint8_t> counts =
      require_ok(solution_count_atlas(grid_over(M, Vec3(0.3, -1, -1), Vec3(0, 0.25, 0), Vec3(0, 0, 0.2), 9, 11)));
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 9; ++i) {
      INFO("cell (" << i << ", " << j << ")");
      const int count = counts[j * 9 + i];
      if (j == 5) CHECK(count == kAtlasUndefined);
      else CHECK((count >= 1 && count <= 4));
    }
}

TEST_CASE("atlas: bad grids are refused with their status", "[atlas][bad_input]") {
  const std::array<Vec3, 3> M{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const AtlasGrid good = grid_over(M, Vec3(0, 0, 1), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0), 4, 4);
  REQUIRE(solution_count_atlas(good).ok());
  auto status_of = [](const AtlasGrid& g) { return solution_count_atlas(g).error.status; };
  AtlasGrid g = good;
  g.origin.y() = NAN;
  CHECK(status_of(g) == Status::not_finite);
  g = good;
  g.triangle[2].z() = INFINITY;
  CHECK(status_of(g) == Status::not_finite);
  g = good;
  g.step_v.x() = NAN;
  CHECK(status_of(g) == Status::not_finite);
  g = good;
  for (const double tolerance : {0.0, -1e-9, 1.0, 5.0, double(NAN), double(INFINITY)}) {
    g.tolerance = tolerance;
    CHECK(status_of(g) == Status::invalid_tolerance);
  }
  g = good;
  g.columns = 0;
  CHECK(status_of(g) == Status::invalid_count);
  g = good;
  g.rows = kMaxAtlasSide + 1;
  CHECK(status_of(g) == Status::invalid_count);
  g = good;
  g.triangle[2] = Vec3(2, 0, 0);
  CHECK(status_of(g) == Status::degenerate_configuration);
}
