// Step 3 of the pipeline: which configuration the points and rays are in.
#ifndef PNPKIT_CLASSIFY_HPP
#define PNPKIT_CLASSIFY_HPP

#include <optional>
#include <utility>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::detail {

// The first pair of control points that coincide (d_ij within tolerance of the largest d).
std::optional<std::pair<int, int>> coincident_points(const Normalized& p, double tolerance);
// The first pair of rays that coincide or are antipodal (sin theta_ij within tolerance).
std::optional<std::pair<int, int>> coincident_rays(const Normalized& p, double tolerance);

}  // namespace pnpkit::detail

#endif
