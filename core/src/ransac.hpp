// Robust estimation for n >= 4 points with outliers: RANSAC (Fischler & Bolles 1981) whose minimal
// samples are solved by the depth-ratio P3P of Section 5.1 (p3p_depth_ratio.hpp), with local
// optimization (Chum, Matas & Kittler 2003) by the least-squares refinement of refine_pose.hpp.
//
// One iteration draws three distinct points, the sample, and a fourth one, its test point:
//   1. A sample is skipped when its control points are nearly collinear (collinearity below
//      kMinShape) or its rays span no volume (within tolerance): its poses would amplify the image
//      noise without bound, and exactly collinear points have a whole family of poses (Theorem 6).
//   2. The positive solutions X of (2.1) for the sample, at most 4, give the camera points X_i b_i
//      (b_i the unit bearings) and from them the poses, by (3.5).
//   3. Each pose meets the test point first (the T(1,1) test of Matas & Chum 2002): a pose from a
//      sample with an outlier almost always fails there, before its inliers are counted.
//   4. A pose with more inliers than any before is refined on its inliers and its inliers are
//      counted again, while the set keeps changing without shrinking (local optimization). Then the
//      number of samples needed is updated: with w the best inlier ratio,
//          k = log(1 - confidence) / log(1 - w^4),
//      capped by max_iterations. The power is 4, not the 3 of the minimal sample, because a sample
//      only leads anywhere when its test point is an inlier too (Chum & Matas 2002).
// The answer is the best pose, refined once more on its inliers.
//
// The inlier test is on the reprojection error in the problem's own units: pixels with intrinsics
// (K applied to the projection, as in refine_pose.cpp), the normalized image plane for normalized
// points, and the angle between m_i and R M_i + t (radians) for bearings. For image input a point
// behind the camera (z <= 0) is an outlier; for bearings its angle to m_i rejects it.
//
// Assumptions: object points and an image side (not a distance problem), n >= 4, at least four
// inliers, and inlier noise small next to the threshold.
//
// Determinism: samples are drawn from std::mt19937_64 seeded with options.seed (its output is fixed
// by the C++ standard) by uniform_index below, not by std::uniform_int_distribution, whose output is
// implementation-defined. The same seed draws the same samples on every platform, the WebAssembly
// build included, so the answer is the same wherever the arithmetic is (-ffp-contract=off).
#ifndef PNPKIT_RANSAC_HPP
#define PNPKIT_RANSAC_HPP

#include <Eigen/Core>

#include <random>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::robust {

// Samples below this collinearity (twice the area over the longest side squared) are skipped: their
// third point is within 1% of the longest side from the line through the other two.
inline constexpr double kMinShape = 1e-2;

// An index uniform in [0, n), n >= 1, from the engine's raw 64-bit outputs: the 2^64 mod n smallest
// outputs are drawn again, so that the rest is a whole number of copies of [0, n).
int uniform_index(std::mt19937_64& engine, int n);

// k above: the samples after which one with its three points and its test point all inliers has
// been drawn with probability confidence, at inlier ratio w in (0, 1]. Not rounded.
double samples_needed(double inlier_ratio, double confidence);

// The inlier test's error of point i under a pose, in the problem's units (see above); infinity for
// a point behind the camera (image input) or at the optical centre (bearings).
class ReprojectionError {
 public:
  explicit ReprojectionError(const Normalized& p);
  double operator()(int i, const Pose& pose) const;

 private:
  const Normalized* p_;
  Eigen::Matrix2d A_ = Eigen::Matrix2d::Identity();  // pixels: [[fx, skew], [0, fy]]
};

}  // namespace pnpkit::robust

#endif
