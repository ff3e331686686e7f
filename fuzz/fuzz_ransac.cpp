// fuzz_ransac: pnp_ransac on problems of up to 60 points with outliers.
//
// Input: a byte for the outlier fraction (/ 256, at most 0.9), the problem (fuzz_input.hpp's
// format, n 0..60, no PNP_IMAGE_NONE 15 times in 16), then the options: a byte choosing NULL
// options, threshold (a byte: the default 2, else a value), confidence (likewise, 0.999), a byte
// for max_iterations (1..256, or 1 in 16 a raw 64-bit value), the seed (64 bits), and a byte
// choosing a NULL inlier_mask.
// Checks: status and message; on error every number of the result 0, rms_px NaN and the mask
// untouched; on PNP_OK finite numbers, R a rotation, center = -R^T t, the mask (never written past
// n) marks inlier_count points, 1 <= iterations <= max_iterations, rms_px finite exactly with
// pixels, and for well-scaled inputs the reported residual is the largest ray angle of the
// reported pose over the masked inliers, rms_px their pixel rms, and (images) every inlier is in
// front of the reported camera.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

const fuzz::Problem* g_problem = nullptr;
void print_context() {
  if (g_problem != nullptr) fuzz::print_problem(g_problem->p);
}

// The pixel reprojection error of point i under (R, t): the projection of R M + t through the
// intrinsics, against the measured pixel.
double pixel_error(const pnp_problem_t& p, std::size_t i, const double* R, const double* t) {
  const fuzz::Vec X = fuzz::Vec{
      R[0] * p.object_points[3 * i] + R[1] * p.object_points[3 * i + 1] + R[2] * p.object_points[3 * i + 2] + t[0],
      R[3] * p.object_points[3 * i] + R[4] * p.object_points[3 * i + 1] + R[5] * p.object_points[3 * i + 2] + t[1],
      R[6] * p.object_points[3 * i] + R[7] * p.object_points[3 * i + 1] + R[8] * p.object_points[3 * i + 2] + t[2]};
  const pnp_intrinsics_t& K = p.intrinsics;
  const double x = X[0] / X[2], y = X[1] / X[2];
  const double du = K.fx * x + K.skew * y + K.cx - p.image_points[2 * i];
  const double dv = K.fy * y + K.cy - p.image_points[2 * i + 1];
  return std::sqrt(du * du + dv * dv);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Reader in(data, size);
  fuzz::g_context = print_context;
  const double outliers = std::min(0.9, in.byte() / 256.0);
  fuzz::ProblemShape shape;
  shape.max_n = 60;
  shape.allow_none = (in.byte() & 15u) == 15u;
  const fuzz::Problem pr = fuzz::read_problem(in, shape, outliers);
  g_problem = &pr;
  const pnp_problem_t& p = pr.p;
  const std::size_t n = p.n;

  pnp_ransac_options_t o;
  pnp_ransac_options_default(&o);
  const bool null_options = (in.byte() & 15u) == 15u;
  if (in.byte() & 1u) o.threshold = in.value();
  if (in.byte() & 1u) o.confidence = in.value();
  const std::uint8_t it = in.byte();
  o.max_iterations = (it & 0xF0u) == 0xF0u ? static_cast<std::size_t>(in.u64()) : 1u + it;
  o.seed = in.u64();
  const bool null_mask = (in.byte() & 7u) == 7u;
  if (!null_options && o.max_iterations > 100000 && o.max_iterations <= 0x7fffffffu) o.max_iterations %= 100000;
  if (null_options) pnp_ransac_options_default(&o);

  fuzz::Guarded<unsigned char> mask(n);
  pnp_ransac_result_t r;
  std::memset(&r, 0xAB, sizeof r);
  const pnp_status_t st = pnp_ransac(&p, null_options ? nullptr : &o, &r, null_mask ? nullptr : mask.data());
  fuzz::check_message("pnp_ransac", st, r.message, true);
  FUZZ_CHECK(mask.guard_intact(), "pnp_ransac wrote past inlier_mask (n %zu)", n);
  if (st != PNP_OK) {
    FUZZ_CHECK(mask.untouched(), "pnp_ransac returned %s but wrote inlier_mask", pnp_status_name(st));
    bool zero = r.inlier_count == 0 && r.iterations == 0 && r.residual == 0 && std::isnan(r.rms_px);
    for (int k = 0; k < 9; ++k) zero = zero && r.R[k] == 0;
    for (int k = 0; k < 3; ++k) zero = zero && r.t[k] == 0 && r.center[k] == 0;
    FUZZ_CHECK(zero, "pnp_ransac returned %s but not every number of the result is 0 (rms_px NaN)",
               pnp_status_name(st));
    g_problem = nullptr;
    return 0;
  }
  FUZZ_CHECK(n >= 4, "pnp_ransac: PNP_OK for n = %zu", n);
  fuzz::check_orthogonal("pnp_ransac", r.R, 1);
  FUZZ_CHECK(fuzz::all_finite(r.t, 3), "pnp_ransac: t not finite");
  fuzz::check_center("pnp_ransac", r.R, r.t, r.center);
  FUZZ_CHECK(r.inlier_count >= 1 && r.inlier_count <= n, "pnp_ransac: inlier_count %zu, n %zu", r.inlier_count, n);
  const std::size_t max_iterations = null_options ? 10000 : o.max_iterations;
  FUZZ_CHECK(r.iterations >= 1 && r.iterations <= max_iterations, "pnp_ransac: iterations %zu, max %zu", r.iterations,
             max_iterations);
  FUZZ_CHECK(std::isfinite(r.residual) && r.residual >= 0, "pnp_ransac: residual %.17g", r.residual);
  FUZZ_CHECK(p.image_kind == PNP_IMAGE_PIXELS ? std::isfinite(r.rms_px) && r.rms_px >= 0 : std::isnan(r.rms_px),
             "pnp_ransac: rms_px %.17g for image kind %d", r.rms_px, static_cast<int>(p.image_kind));
  if (null_mask) {
    g_problem = nullptr;
    return 0;
  }
  std::size_t marked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    FUZZ_CHECK(mask[i] == 0 || mask[i] == 1, "pnp_ransac: inlier_mask[%zu] = %d", i, mask[i]);
    marked += mask[i];
  }
  FUZZ_CHECK(marked == r.inlier_count, "pnp_ransac: inlier_mask marks %zu points, inlier_count %zu", marked,
             r.inlier_count);
  if (fuzz::well_scaled(p)) {
    // residual: the largest ray angle over the inliers, of the reported pose.
    double worst = 0, slack = 0;
    std::size_t where = 0;
    double sum2 = 0;
    const double scale = fuzz::scene_scale(p, r.t);
    for (std::size_t i = 0; i < n; ++i) {
      if (!mask[i]) continue;
      fuzz::Vec ray;
      double ray_slack = 0;
      if (!fuzz::ray_of(p, i, ray, &ray_slack)) continue;
      const fuzz::RayFit f = fuzz::ray_fit(p.object_points + 3 * i, ray, r.R, r.t, scale);
      // "A point behind the camera is never an inlier" (pnpkit.h), read for the reported pose.
      if (p.image_kind != PNP_IMAGE_BEARINGS) {
        const double* M = p.object_points + 3 * i;
        const double z = r.R[6] * M[0] + r.R[7] * M[1] + r.R[8] * M[2] + r.t[2];
        FUZZ_CHECK(z > 0, "pnp_ransac: inlier %zu is behind the reported camera (z = %.17g)", i, z);
      }
      if (f.angle > worst) {
        worst = f.angle;
        where = i;
      }
      slack = std::max(slack, f.slack + ray_slack);
      if (p.image_kind == PNP_IMAGE_PIXELS) sum2 += std::pow(pixel_error(p, i, r.R, r.t), 2);
    }
    FUZZ_CHECK(std::abs(worst - r.residual) <= 1e-9 * std::max(worst, r.residual) + slack,
               "pnp_ransac: residual %.17g, but the largest ray angle over the inliers is %.17g (point %zu)", r.residual,
               worst, where);
    if (p.image_kind == PNP_IMAGE_PIXELS && std::isfinite(sum2)) {
      const double rms = std::sqrt(sum2 / static_cast<double>(r.inlier_count));
      FUZZ_CHECK(std::abs(rms - r.rms_px) <= 1e-6 * std::max(rms, r.rms_px) + 1e-9,
                 "pnp_ransac: rms_px %.17g, but the inliers' pixel rms is %.17g", r.rms_px, rms);
    }
  }
  g_problem = nullptr;
  return 0;
}
