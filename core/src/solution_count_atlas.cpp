// The solution-count atlas: how many P3P solutions a triangle has as the optical centre moves over
// a grid of points. Section 4's picture made computable: the count changes across the danger
// cylinder (the cylinder through M1, M2, M3 orthogonal to their plane), and Theorem 3's centres
// over the orthocentre show 4.
//
// For a centre O the rays are the unit bearings b_i = (M_i - O) / |M_i - O|, and the count is the
// number of positive solutions of (2.1) that the depth-ratio solver of Section 5.1 finds: the
// Def 1 count, which is the Def 2 count because three non-collinear points give each positive
// distance triple exactly one rotation (3.5). The fast route of p3p_poses.hpp counts, handing
// what it cannot vouch for to the exact one. No pose is built, and nothing is allocated per cell.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry.hpp"
#include "p3p_depth_ratio.hpp"
#include "p3p_poses.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

namespace {

// A centre this close to the plane M1M2M3 (relative to the triangle's size) sees coplanar rays:
// every solution has a mirror twin that is the same pose, and the count is not defined (at a
// control point the rays themselves are not).
constexpr double kPlaneTolerance = 1e-9;

bool finite(const Vec3& v) { return v.allFinite(); }

}  // namespace

Outcome<std::vector<std::uint8_t>> solution_count_atlas(const AtlasGrid& grid) {
  using Counts = Outcome<std::vector<std::uint8_t>>;
  const std::array<Vec3, 3>& M = grid.triangle;
  for (int i = 0; i < 3; ++i)
    if (!finite(M[i])) return Counts::failure(Status::not_finite, "triangle point M" + std::to_string(i + 1) + " is not finite");
  if (!finite(grid.origin)) return Counts::failure(Status::not_finite, "origin is not finite");
  if (!finite(grid.step_u)) return Counts::failure(Status::not_finite, "step_u is not finite");
  if (!finite(grid.step_v)) return Counts::failure(Status::not_finite, "step_v is not finite");
  if (!(grid.tolerance > 0) || !(grid.tolerance < 1))
    return Counts::failure(Status::invalid_tolerance, "tolerance is " + std::to_string(grid.tolerance) +
                                                          "; it must be a number in (0, 1), as solve's");
  if (grid.columns <= 0 || grid.rows <= 0 || grid.columns > kMaxAtlasSide || grid.rows > kMaxAtlasSide)
    return Counts::failure(Status::invalid_count, "columns and rows must be in 1.." + std::to_string(kMaxAtlasSide));
  if (geometry::collinearity(M[0], M[1], M[2]) <= 1e-12)
    return Counts::failure(Status::degenerate_configuration, "the triangle's points are collinear (or coincide)");

  const double d12 = (M[0] - M[1]).norm(), d13 = (M[0] - M[2]).norm(), d23 = (M[1] - M[2]).norm();
  const double size = std::max({d12, d13, d23});
  const Vec3 normal = (M[1] - M[0]).cross(M[2] - M[0]).normalized();

  // The fast route decides its equalities at the default tolerance; any other goes the exact way.
  const bool fast_route = grid.tolerance == Options{}.tolerance;
  std::vector<std::uint8_t> counts(static_cast<size_t>(grid.columns) * static_cast<size_t>(grid.rows));
  for (int j = 0; j < grid.rows; ++j)
    for (int i = 0; i < grid.columns; ++i) {
      const Vec3 O = grid.origin + i * grid.step_u + j * grid.step_v;
      std::uint8_t& count = counts[static_cast<size_t>(j) * grid.columns + i];
      count = kAtlasUndefined;
      if (std::abs(normal.dot(O - M[0])) <= kPlaneTolerance * size) continue;
      // Off the plane, O is off every control point too.
      const std::array<Vec3, 3> b{(M[0] - O).normalized(), (M[1] - O).normalized(), (M[2] - O).normalized()};
      const p3p::TripleData triple = p3p::triple_from_bearings(b, d12, d13, d23);
      p3p::FastDistances fast;
      count = static_cast<std::uint8_t>(fast_route && p3p::fast_distances(triple, fast)
                                            ? fast.count
                                            : p3p::solve_distances(triple, grid.tolerance).count);
    }
  return Counts{std::move(counts), {}};
}

}  // namespace pnpkit
