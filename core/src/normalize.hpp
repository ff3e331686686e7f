// Step 2 of the pipeline, the part that routes reading single points use.
#ifndef PNPKIT_NORMALIZE_HPP
#define PNPKIT_NORMALIZE_HPP

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::detail {

// Every check of normalize(problem) and the rays m_i and unit bearings, but not the n x n matrices
// (distances and cosines are left empty): O(n) memory, for RANSAC, which never looks at all pairs.
Outcome<Normalized> normalize_rays(const Problem& problem, const Options& options);

}  // namespace pnpkit::detail

#endif
