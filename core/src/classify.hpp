// Step 3 of the pipeline: which configuration the points and rays are in.
#ifndef PNPKIT_CLASSIFY_HPP
#define PNPKIT_CLASSIFY_HPP

#include <array>
#include <optional>
#include <utility>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::detail {

// The first pair of control points that coincide (d_ij within tolerance of the largest d).
std::optional<std::pair<int, int>> coincident_points(const Normalized& p, double tolerance);
// The first pair of rays that coincide or are antipodal (sin theta_ij within tolerance).
std::optional<std::pair<int, int>> coincident_rays(const Normalized& p, double tolerance);

// n >= 4 points with object points: c.points becomes collinear, coplanar or stays general, each
// decided to within tolerance, with its notes and condition number. O(n) (an n x 3 SVD), and O(n^3)
// only for coplanar points up to kMaxCollinearTripleCheck.
void classify_points(const Normalized& p, double tolerance, Configuration& c);

// Up to this many points, collinear_triple looks at every triple (n^3 / 6 of them).
inline constexpr int kMaxCollinearTripleCheck = 60;
// The first three control points that are collinear within tolerance (nullopt past the limit).
std::optional<std::array<int, 3>> collinear_triple(const Normalized& p, double tolerance);

}  // namespace pnpkit::detail

#endif
