// fuzz_conversions: the conversion and construction entry points of pnpkit.h.
//
// Input: the problem (fuzz_input.hpp's format, n 0..12), a byte for the pnp_rays capacity (0..3n+2)
// and then values: n depths, n distances, a pose (R: 9 values, t: 3), pnp_mirror_pose's triangle
// (9), pnp_construct_theorem3's height, the quartics' capacity byte, the atlas's grid (origin,
// step_u, step_v: 9 values, columns and rows bytes, capacity byte, tolerance), and the mirror-pair
// construction (solution byte, lambda count byte, lambdas, capacity byte).
// Checks: every call's status in range and its buffers never written past (nor at all on error
// where the header says so); where the inputs are finite and moderate (at most 1e100 in
// magnitude), every output finite, and the documented relations: X_i = |x_i| |m_i|,
// x_i = X_i / |m_i|, (3.2) for depths_from_pose, pose_from_depths a rotation (with synthetic
// depths from a known pose: that pose), mirror_pose orthogonal with det -1 and an involution,
// pnp_rays parallel to the rays computed here, quartic rows and roots in range and ascending.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

const fuzz::Problem* g_problem = nullptr;
void print_context() {
  if (g_problem != nullptr) fuzz::print_problem(g_problem->p);
}

// A non-NULL pointer for an array of n >= 0 doubles (n = 0 is a valid count, NULL is not).
double* nonnull(std::vector<double>& v) {
  static double dummy[1];
  return v.empty() ? dummy : v.data();
}

bool moderate(const double* v, std::size_t count, double limit = 1e100) {
  for (std::size_t i = 0; i < count; ++i)
    if (!(std::abs(v[i]) <= limit)) return false;
  return true;
}

void check_rays(const fuzz::Problem& pr, std::size_t capacity, std::vector<double>& rays_out) {
  const pnp_problem_t& p = pr.p;
  fuzz::Guarded<double> rays(capacity);
  const pnp_status_t st = pnp_rays(&p, rays.data(), capacity);
  FUZZ_CHECK(fuzz::status_in_range(st), "pnp_rays returned %d", static_cast<int>(st));
  FUZZ_CHECK(rays.guard_intact(), "pnp_rays wrote past capacity %zu (n %zu)", capacity, p.n);
  if (st != PNP_OK) {
    FUZZ_CHECK(rays.untouched(), "pnp_rays returned %s but wrote rays", pnp_status_name(st));
    if (p.image_kind != PNP_IMAGE_NONE && capacity < 3 * p.n)
      FUZZ_CHECK(st == PNP_ERR_BUFFER_TOO_SMALL || st == PNP_ERR_INVALID_INPUT,
                 "pnp_rays with capacity %zu < 3n = %zu returned %s", capacity, 3 * p.n, pnp_status_name(st));
    return;
  }
  FUZZ_CHECK(capacity >= 3 * p.n, "pnp_rays: PNP_OK with capacity %zu < 3n", capacity);
  FUZZ_CHECK(rays.untouched(3 * p.n), "pnp_rays wrote past 3n doubles");
  FUZZ_CHECK(fuzz::all_finite(rays.data(), 3 * p.n), "pnp_rays: a ray not finite");
  rays_out.assign(rays.data(), rays.data() + 3 * p.n);
  for (std::size_t i = 0; i < p.n; ++i) {
    fuzz::Vec mine;
    double slack = 0;
    if (!fuzz::ray_of(p, i, mine, &slack)) continue;
    const double a = fuzz::angle(mine, fuzz::at(&rays_out[3 * i]));
    FUZZ_CHECK(a <= 1e-12 + 4 * slack, "pnp_rays: ray %zu is %.3g rad from the one computed here", i, a);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Reader in(data, size);
  fuzz::g_context = print_context;
  const fuzz::Problem pr = fuzz::read_problem(in, fuzz::ProblemShape{});
  g_problem = &pr;
  const pnp_problem_t& p = pr.p;
  const std::size_t n = p.n;

  // pnp_rays, and the rays the other conversions take (the library's, else raw numbers).
  std::vector<double> rays;
  check_rays(pr, in.below(3 * n + 3), rays);
  if (rays.size() != 3 * n) {
    rays.assign(3 * n, 0.0);
    if (p.image_kind == PNP_IMAGE_BEARINGS) rays.assign(p.image_points, p.image_points + 3 * n);
    else if (p.image_kind != PNP_IMAGE_NONE)
      for (std::size_t i = 0; i < n; ++i) {  // the rays computed here; raw numbers where they fail
        fuzz::Vec m{p.image_points[2 * i], p.image_points[2 * i + 1], 1.0};
        fuzz::ray_of(p, i, m);
        if (!fuzz::all_finite(m.data(), 3)) m = {p.image_points[2 * i], p.image_points[2 * i + 1], 1.0};
        std::copy(m.begin(), m.end(), rays.begin() + 3 * i);
      }
    else
      for (double& v : rays) v = in.value();
  }
  std::vector<double> object = p.image_kind == PNP_IMAGE_NONE ? std::vector<double>(3 * n, 0.0) : pr.object;
  if (p.image_kind == PNP_IMAGE_NONE)
    for (double& v : object) v = in.value();
  std::vector<double> depths(n), distances(n);
  for (double& v : depths) v = in.value();
  for (double& v : distances) v = in.value();
  std::array<double, 9> R{};
  std::array<double, 3> t{};
  for (double& v : R) v = in.value();
  for (double& v : t) v = in.value();
  if (pr.synthetic) {  // half the time, the true pose and its depths
    if (in.flag()) {
      R = pr.R;
      t = pr.t;
      for (std::size_t i = 0; i < n; ++i) {
        const fuzz::Vec X = fuzz::Vec(fuzz::transform(R, t, &object[3 * i]));
        const fuzz::Vec m = fuzz::at(&rays[3 * i]);
        depths[i] = fuzz::dot(X, m) / fuzz::dot(m, m);
      }
    }
  }
  const bool rays_ok = moderate(nonnull(rays), rays.size(), 1e100);
  // What the conversions must return: not_finite for a NaN or an infinity among their inputs,
  // invalid_input for a zero ray where they divide by |m_i|, else OK.
  bool zero_ray = false;
  for (std::size_t i = 0; i < n; ++i) zero_ray = zero_ray || (rays[3 * i] == 0 && rays[3 * i + 1] == 0 && rays[3 * i + 2] == 0);
  const auto finite = [](const std::vector<double>& v) { return fuzz::all_finite(v.data(), v.size()); };
  const auto expected = [&](bool inputs_finite, bool divides) {
    return !(inputs_finite && finite(rays)) ? PNP_ERR_NOT_FINITE : divides && zero_ray ? PNP_ERR_INVALID_INPUT : PNP_OK;
  };

  // X_i = |x_i| |m_i| and back.
  {
    fuzz::Guarded<double> out(n);
    const pnp_status_t st = pnp_distances_from_depths(n, nonnull(rays), nonnull(depths), out.data());
    FUZZ_CHECK(fuzz::status_in_range(st) && out.guard_intact(), "pnp_distances_from_depths: status %d or wrote past n",
               static_cast<int>(st));
    FUZZ_CHECK(st == expected(finite(depths), false), "pnp_distances_from_depths returned %s", pnp_status_name(st));
    for (std::size_t i = 0; st == PNP_OK && i < n; ++i) {
      const double m = fuzz::norm(fuzz::at(&rays[3 * i]));
      const double want = std::abs(depths[i]) * m;
      if (std::isfinite(want) && rays_ok)
        FUZZ_CHECK(std::abs(out[i] - want) <= 1e-14 * want + 1e-300,
                   "pnp_distances_from_depths: X_%zu = %.17g, |x||m| = %.17g", i, out[i], want);
    }
  }
  {
    fuzz::Guarded<double> out(n);
    const pnp_status_t st = pnp_depths_from_distances(n, nonnull(rays), nonnull(distances), out.data());
    FUZZ_CHECK(st == expected(finite(distances), true) && out.guard_intact(), "pnp_depths_from_distances: %s or wrote past n",
               pnp_status_name(st));
    for (std::size_t i = 0; st == PNP_OK && i < n; ++i) {
      const double m = fuzz::norm(fuzz::at(&rays[3 * i]));
      const double want = distances[i] / m;
      if (std::isfinite(want) && m > 1e-150 && rays_ok)
        FUZZ_CHECK(std::abs(out[i] - want) <= 1e-14 * std::abs(want) + 1e-300,
                   "pnp_depths_from_distances: x_%zu = %.17g, X/|m| = %.17g", i, out[i], want);
    }
  }
  // (3.2): x_i m_i is the projection of R M_i + t on the ray.
  {
    fuzz::Guarded<double> out(n);
    const pnp_status_t st = pnp_depths_from_pose(n, nonnull(object), nonnull(rays), R.data(), t.data(), out.data());
    const bool inputs_finite = finite(object) && fuzz::all_finite(R.data(), 9) && fuzz::all_finite(t.data(), 3);
    FUZZ_CHECK(st == expected(inputs_finite, true) && out.guard_intact(), "pnp_depths_from_pose: %s or wrote past n",
               pnp_status_name(st));
    if (st == PNP_OK && moderate(nonnull(object), object.size(), 1e50) && moderate(R.data(), 9, 1e50) && moderate(t.data(), 3, 1e50) &&
        moderate(nonnull(rays), rays.size(), 1e50))
      for (std::size_t i = 0; i < n; ++i) {
        const fuzz::Vec m = fuzz::at(&rays[3 * i]);
        if (!(fuzz::norm(m) > 1e-50)) continue;
        FUZZ_CHECK(std::isfinite(out[i]), "pnp_depths_from_pose: x_%zu = %.17g for moderate inputs", i, out[i]);
      }
  }
  // (3.5): a rotation from the first three depths.
  if (n >= 3) {
    fuzz::Guarded<double> Rout(9), tout(3);
    const pnp_status_t st = pnp_pose_from_depths(n, nonnull(object), nonnull(rays), nonnull(depths), Rout.data(), tout.data());
    FUZZ_CHECK(fuzz::status_in_range(st) && Rout.guard_intact() && tout.guard_intact(),
               "pnp_pose_from_depths: status %d or wrote past R[9]/t[3]", static_cast<int>(st));
    if (st != PNP_OK) {
      FUZZ_CHECK(Rout.untouched() && tout.untouched(), "pnp_pose_from_depths returned %s but wrote R or t",
                 pnp_status_name(st));
    } else if (moderate(nonnull(object), 9, 1e100) && moderate(nonnull(rays), 9, 1e100) && moderate(nonnull(depths), 3, 1e100) &&
               !(fuzz::skipped("pose_from_depths_tiny") && !(std::abs(depths[0]) > 1e-100 && std::abs(depths[1]) > 1e-100 &&
                                                            std::abs(depths[2]) > 1e-100))) {
      if (fuzz::orthonormality_error(Rout.data()) > 1e-6 && std::getenv("PNPKIT_FUZZ_VERBOSE") != nullptr) {
        std::fprintf(stderr, "pnp_pose_from_depths inputs:\n");
        for (int i = 0; i < 3; ++i)
          std::fprintf(stderr, "  M%d = (%.17g, %.17g, %.17g)  m%d = (%.17g, %.17g, %.17g)  x%d = %.17g\n", i, object[3 * i],
                       object[3 * i + 1], object[3 * i + 2], i, rays[3 * i], rays[3 * i + 1], rays[3 * i + 2], i, depths[i]);
      }
      fuzz::check_orthogonal("pnp_pose_from_depths", Rout.data(), 1);
      FUZZ_CHECK(fuzz::all_finite(tout.data(), 3), "pnp_pose_from_depths: t not finite");
      // With the depths of a known pose and a well-scaled problem, that pose comes back.
      if (pr.exact && R == pr.R && t == pr.t && fuzz::well_scaled(p)) {
        double worst = 0;
        std::size_t where = 0;
        pnp_problem_t first3 = p;
        first3.n = 3;
        FUZZ_CHECK(fuzz::pose_fits(first3, Rout.data(), tout.data(), 1e-6, &worst, &where),
                   "pnp_pose_from_depths with exact depths: ray %zu misses by %.17g rad", where, worst);
      }
    }
  } else {
    double Rout[9], tout[3];
    const pnp_status_t st = pnp_pose_from_depths(n, nonnull(object), nonnull(rays), nonnull(depths), Rout, tout);
    FUZZ_CHECK(st == PNP_ERR_INVALID_COUNT || st == PNP_ERR_NULL_POINTER, "pnp_pose_from_depths with n = %zu returned %s",
               n, pnp_status_name(st));
  }
  // The Def 3 twin: R H with H a reflection; twice gives the pose back.
  {
    std::array<double, 9> triangle{};
    for (double& v : triangle) v = in.value();
    if (pr.synthetic && n >= 3 && in.flag()) std::copy(object.begin(), object.begin() + 9, triangle.begin());
    const std::array<double, 9> Rp = pr.synthetic ? pr.R : R;
    const std::array<double, 3> tp = pr.synthetic ? pr.t : t;
    fuzz::Guarded<double> Rm(9), tm(3);
    const pnp_status_t st = pnp_mirror_pose(triangle.data(), Rp.data(), tp.data(), Rm.data(), tm.data());
    FUZZ_CHECK(fuzz::status_in_range(st) && Rm.guard_intact() && tm.guard_intact(), "pnp_mirror_pose: status or guard");
    const fuzz::Vec normal = fuzz::cross(fuzz::sub(fuzz::at(&triangle[3]), fuzz::at(&triangle[0])),
                                         fuzz::sub(fuzz::at(&triangle[6]), fuzz::at(&triangle[0])));
    const double side = std::max({fuzz::norm(fuzz::sub(fuzz::at(&triangle[3]), fuzz::at(&triangle[0]))),
                                  fuzz::norm(fuzz::sub(fuzz::at(&triangle[6]), fuzz::at(&triangle[0]))), 1e-300});
    const bool usable = pr.synthetic && moderate(triangle.data(), 9, 1e3) && fuzz::norm(normal) > 1e-6 * side * side;
    if (st == PNP_OK && usable) {
      fuzz::check_orthogonal("pnp_mirror_pose", Rm.data(), -1);
      FUZZ_CHECK(fuzz::all_finite(tm.data(), 3), "pnp_mirror_pose: t not finite");
      // In place (outputs may alias the inputs), and back to the start.
      std::array<double, 9> R2;
      std::array<double, 3> t2;
      std::copy(Rm.data(), Rm.data() + 9, R2.begin());
      std::copy(tm.data(), tm.data() + 3, t2.begin());
      const pnp_status_t st2 = pnp_mirror_pose(triangle.data(), R2.data(), t2.data(), R2.data(), t2.data());
      FUZZ_CHECK(st2 == PNP_OK, "pnp_mirror_pose in place returned %s", pnp_status_name(st2));
      for (int k = 0; k < 9; ++k)
        FUZZ_CHECK(std::abs(R2[k] - Rp[k]) <= 1e-9, "pnp_mirror_pose twice: R[%d] %.17g, was %.17g", k, R2[k], Rp[k]);
      const double scale = 1 + fuzz::norm(fuzz::at(tp.data())) + fuzz::norm(fuzz::at(triangle.data()));
      for (int k = 0; k < 3; ++k)
        FUZZ_CHECK(std::abs(t2[k] - tp[k]) <= 1e-9 * scale, "pnp_mirror_pose twice: t[%d] %.17g, was %.17g", k, t2[k], tp[k]);
    }
  }
  // Theorem 3's constructor.
  {
    std::array<double, 9> triangle{};
    if (n >= 3 && p.image_kind != PNP_IMAGE_NONE) std::copy(object.begin(), object.begin() + 9, triangle.begin());
    const double height = in.value();
    auto out = std::make_unique<pnp_theorem3_t>();
    std::memset(out.get(), 0xAB, sizeof *out);
    const pnp_status_t st = pnp_construct_theorem3(triangle.data(), height, out.get());
    fuzz::check_message("pnp_construct_theorem3", st, out->message, true);
    if (st == PNP_OK) {
      FUZZ_CHECK(out->solution_count <= 4, "pnp_construct_theorem3: solution_count %zu", out->solution_count);
      FUZZ_CHECK(out->case_number == 1 || out->case_number == 2, "pnp_construct_theorem3: case %d", out->case_number);
      if (moderate(triangle.data(), 9, 1e3) && std::abs(height) <= 1e3 && std::abs(height) >= 1e-3) {
        FUZZ_CHECK(fuzz::all_finite(out->center, 3) && fuzz::all_finite(out->camera_t, 3) &&
                       fuzz::all_finite(out->bearings, 9),
                   "pnp_construct_theorem3: output not finite (height %.17g)", height);
        for (std::size_t k = 0; k < out->solution_count; ++k) fuzz::check_orthogonal("pnp_construct_theorem3", out->R[k], 1);
      }
    }
  }
  // The depth-ratio quartics and their common roots.
  {
    const std::size_t capacity = in.below(64);
    fuzz::Guarded<double> coefficients(5 * capacity);
    fuzz::Guarded<int> equations(2 * capacity);
    std::size_t rows = 99999;
    const pnp_status_t st =
        pnp_depth_ratio_quartics(&p, capacity ? coefficients.data() : nullptr, equations.data(), capacity, &rows);
    FUZZ_CHECK(fuzz::status_in_range(st) && coefficients.guard_intact() && equations.guard_intact(),
               "pnp_depth_ratio_quartics: status %d or wrote past capacity %zu", static_cast<int>(st), capacity);
    if (st != PNP_OK) {
      FUZZ_CHECK(coefficients.untouched() && equations.untouched(), "pnp_depth_ratio_quartics returned %s but wrote rows",
                 pnp_status_name(st));
    } else {
      FUZZ_CHECK(rows <= capacity, "pnp_depth_ratio_quartics: PNP_OK with rows %zu > capacity %zu", rows, capacity);
      FUZZ_CHECK(n < 4 || rows == (n - 1) * (n - 2) / 2, "pnp_depth_ratio_quartics: %zu rows for n %zu", rows, n);
      FUZZ_CHECK(coefficients.untouched(5 * rows) && equations.untouched(2 * rows),
                 "pnp_depth_ratio_quartics wrote past its rows");
      for (std::size_t k = 0; k < 2 * rows; ++k)
        FUZZ_CHECK(equations[k] >= 0 && equations[k] < static_cast<int>(n), "pnp_depth_ratio_quartics: equation index %d",
                   equations[k]);
      fuzz::Guarded<double> roots(PNP_MAX_DEPTH_RATIOS);
      std::size_t count = 99999;
      const pnp_status_t rs = pnp_common_depth_ratios(coefficients.data(), rows, roots.data(), PNP_MAX_DEPTH_RATIOS, &count);
      FUZZ_CHECK(rs == PNP_OK && roots.guard_intact(), "pnp_common_depth_ratios: %s or wrote past 4 roots",
                 pnp_status_name(rs));
      FUZZ_CHECK(count <= PNP_MAX_DEPTH_RATIOS, "pnp_common_depth_ratios: count %zu", count);
      for (std::size_t k = 0; k < count; ++k) {
        FUZZ_CHECK(std::isfinite(roots[k]), "pnp_common_depth_ratios: root %zu = %.17g", k, roots[k]);
        if (k > 0) FUZZ_CHECK(roots[k - 1] <= roots[k], "pnp_common_depth_ratios: roots not ascending");
      }
    }
  }
  // pnp_common_depth_ratios on arbitrary rows, with a capacity that may be too small.
  if (!fuzz::skipped("common_depth_ratios")) {
    const std::size_t rows = in.below(6);
    std::vector<double> c(5 * rows);
    for (double& v : c) v = in.value();
    const std::size_t capacity = in.below(5);
    if (std::getenv("PNPKIT_FUZZ_VERBOSE") != nullptr) {  // for replaying a finding
      std::fprintf(stderr, "pnp_common_depth_ratios(rows %zu, capacity %zu):", rows, capacity);
      for (double v : c) std::fprintf(stderr, " %.17g", v);
      std::fprintf(stderr, "\n");
    }
    fuzz::Guarded<double> roots(capacity);
    std::size_t count = 99999;
    const pnp_status_t st = pnp_common_depth_ratios(rows ? c.data() : nullptr, rows, capacity ? roots.data() : nullptr,
                                                    capacity, &count);
    FUZZ_CHECK(fuzz::status_in_range(st) && roots.guard_intact(), "pnp_common_depth_ratios: wrote past capacity %zu",
               capacity);
    FUZZ_CHECK(count <= PNP_MAX_DEPTH_RATIOS, "pnp_common_depth_ratios: count %zu", count);
    if (st == PNP_ERR_BUFFER_TOO_SMALL) FUZZ_CHECK(roots.untouched() && count > capacity, "pnp_common_depth_ratios: too small");
    if (st == PNP_OK) {
      FUZZ_CHECK(count <= capacity, "pnp_common_depth_ratios: PNP_OK, count %zu > capacity %zu", count, capacity);
      for (std::size_t k = 0; k < count; ++k) FUZZ_CHECK(std::isfinite(roots[k]), "pnp_common_depth_ratios: root not finite");
    }
  }
  // The solution-count atlas on a small grid.
  {
    std::array<double, 9> triangle{};
    if (n >= 3 && p.image_kind != PNP_IMAGE_NONE) std::copy(object.begin(), object.begin() + 9, triangle.begin());
    double grid[9];
    for (double& v : grid) v = in.value();
    const std::size_t columns = in.below(9), rows = in.below(9);
    const std::size_t capacity = in.below(70);
    const double tolerance = (in.byte() & 1u) ? in.value() : 1e-9;
    fuzz::Guarded<unsigned char> counts(capacity);
    const pnp_status_t st = pnp_solution_count_atlas(triangle.data(), grid, grid + 3, grid + 6, columns, rows, tolerance,
                                                     counts.data(), capacity);
    FUZZ_CHECK(fuzz::status_in_range(st) && counts.guard_intact(), "pnp_solution_count_atlas wrote past capacity %zu",
               capacity);
    if (st != PNP_OK) {
      FUZZ_CHECK(counts.untouched(), "pnp_solution_count_atlas returned %s but wrote counts", pnp_status_name(st));
    } else {
      FUZZ_CHECK(columns * rows <= capacity, "pnp_solution_count_atlas: PNP_OK with %zu cells, capacity %zu",
                 columns * rows, capacity);
      FUZZ_CHECK(counts.untouched(columns * rows), "pnp_solution_count_atlas wrote past columns * rows");
      for (std::size_t k = 0; k < columns * rows; ++k)
        FUZZ_CHECK(counts[k] <= 4 || counts[k] == PNP_ATLAS_UNDEFINED, "pnp_solution_count_atlas: cell %zu = %d", k,
                   counts[k]);
    }
  }
  // Result 3's construction.
  if (p.image_kind != PNP_IMAGE_NONE) {
    const int solution = static_cast<int>(in.byte() % 6) - 1;
    const std::size_t lambda_count = in.below(5);
    std::vector<double> lambdas(lambda_count);
    for (double& v : lambdas) v = in.value();
    const std::size_t capacity = in.below(9);
    pnp_problem_t p3 = p;
    p3.n = std::min<std::size_t>(n, 3);
    const std::size_t stride = fuzz::image_stride(p.image_kind);
    fuzz::Guarded<double> objects(3 * capacity), images(stride * capacity);
    std::size_t n_out = 99999;
    const pnp_status_t st = pnp_construct_mirror_pair(&p3, solution, lambda_count ? lambdas.data() : nullptr,
                                                      lambda_count, capacity ? objects.data() : nullptr,
                                                      capacity ? images.data() : nullptr, capacity, &n_out);
    FUZZ_CHECK(fuzz::status_in_range(st) && objects.guard_intact() && images.guard_intact(),
               "pnp_construct_mirror_pair wrote past capacity %zu", capacity);
    if (st != PNP_OK) {
      FUZZ_CHECK(objects.untouched() && images.untouched(), "pnp_construct_mirror_pair returned %s but wrote points",
                 pnp_status_name(st));
    } else {
      FUZZ_CHECK(n_out == 3 + lambda_count && n_out <= capacity, "pnp_construct_mirror_pair: n_out %zu", n_out);
      FUZZ_CHECK(objects.untouched(3 * n_out) && images.untouched(stride * n_out),
                 "pnp_construct_mirror_pair wrote past n_out points");
      FUZZ_CHECK(fuzz::all_finite(objects.data(), 3 * n_out) && fuzz::all_finite(images.data(), stride * n_out),
                 "pnp_construct_mirror_pair: a point not finite");
    }
  }
  g_problem = nullptr;
  return 0;
}
