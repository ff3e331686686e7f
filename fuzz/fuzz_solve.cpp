// fuzz_solve: pnp_solve and pnp_classify on any problem (fuzz_input.hpp's format, n 0..12, any
// image kind), random options and random caller buffers, some too small.
//
// Input after the problem: the options (read_options), a byte choosing NULL options, then per
// solution buffer (distance, rotation, orthogonal, least_squares) one byte: capacity (low 4 bits,
// modulo 10), depths array given (bit 4), distances array given (bit 5), NULL solutions when the
// capacity is 0 (bit 6); then one value: the angle for pnp_family_pose.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

const fuzz::Problem* g_problem = nullptr;
pnp_options_t g_options{};
void print_context() {
  if (g_problem == nullptr) return;
  fuzz::print_problem(g_problem->p);
  std::fprintf(stderr, "  options: definitions %u tolerance %.17g\n", g_options.definitions, g_options.tolerance);
}

struct Buffer {
  const char* name = "";
  std::size_t capacity = 0;
  bool null_solutions = false, with_depths = false, with_distances = false;
  std::unique_ptr<fuzz::Guarded<pnp_solution_t>> solutions;
  std::unique_ptr<fuzz::Guarded<double>> depths, distances;

  void read(fuzz::Reader& in, std::size_t n) {
    const std::uint8_t b = in.byte();
    capacity = (b & 15u) % 10u;
    with_depths = (b & 16u) != 0;
    with_distances = (b & 32u) != 0;
    null_solutions = capacity == 0 && (b & 64u) != 0;
    solutions = std::make_unique<fuzz::Guarded<pnp_solution_t>>(capacity);
    depths = std::make_unique<fuzz::Guarded<double>>(capacity * n);
    distances = std::make_unique<fuzz::Guarded<double>>(capacity * n);
  }
  void bind(pnp_solution_buffer_t& b) {
    b.solutions = null_solutions ? nullptr : solutions->data();
    b.depths = with_depths ? depths->data() : nullptr;
    b.distances = with_distances ? distances->data() : nullptr;
    b.capacity = capacity;
  }
  // Nothing at or after entry `from` (solutions) or double from * n (arrays) was written.
  void check_untouched(std::size_t from, std::size_t n, const char* why) const {
    FUZZ_CHECK(solutions->untouched(from), "pnp_solve (%s): %s.solutions written at or after entry %zu (capacity %zu)",
               why, name, from, capacity);
    FUZZ_CHECK(depths->untouched(from * n), "pnp_solve (%s): %s.depths written past solution %zu", why, name, from);
    FUZZ_CHECK(distances->untouched(from * n), "pnp_solve (%s): %s.distances written past solution %zu", why, name,
               from);
  }
};

enum SetKind { kDistance, kRotation, kOrthogonal, kLeastSquares };

// The checks of one solution set after PNP_OK.
void check_set(const fuzz::Problem& pr, const pnp_options_t& o, const Buffer& buf, const pnp_solution_buffer_t& b,
               SetKind kind, bool geometric) {
  const pnp_problem_t& p = pr.p;
  const std::size_t n = p.n;
  const char* name = buf.name;
  FUZZ_CHECK(b.count <= b.capacity, "pnp_solve: PNP_OK but %s.count %zu > capacity %zu", name, b.count, b.capacity);
  buf.check_untouched(b.count, n, "PNP_OK, entries past count");
  FUZZ_CHECK(b.requested == 0 || b.requested == 1, "pnp_solve: %s.requested = %d", name, b.requested);
  if (kind != kLeastSquares) {
    const unsigned bit = kind == kDistance ? PNP_DEF_DISTANCE : kind == kRotation ? PNP_DEF_ROTATION : PNP_DEF_ORTHOGONAL;
    if (b.requested) FUZZ_CHECK((o.definitions & bit) != 0, "pnp_solve: %s requested without its definition bit", name);
    if (!b.requested) FUZZ_CHECK(b.count == 0, "pnp_solve: %s not requested but count %zu", name, b.count);
    FUZZ_CHECK(b.count <= PNP_MAX_SOLUTIONS, "pnp_solve: %s.count %zu > PNP_MAX_SOLUTIONS", name, b.count);
    FUZZ_CHECK(b.upper_bound >= -1, "pnp_solve: %s.upper_bound %d", name, b.upper_bound);
  } else {
    FUZZ_CHECK(b.upper_bound == -1, "pnp_solve: least_squares.upper_bound %d, documented -1", b.upper_bound);
  }
  const double tolerance = o.tolerance;
  for (std::size_t k = 0; k < b.count; ++k) {
    const pnp_solution_t& s = b.solutions[k];
    const double* depths = b.depths != nullptr ? b.depths + k * n : nullptr;
    const double* distances = b.distances != nullptr ? b.distances + k * n : nullptr;
    FUZZ_CHECK(std::isfinite(s.residual) && s.residual >= 0, "pnp_solve: %s[%zu].residual = %.17g", name, k,
               s.residual);
    if (distances != nullptr)
      for (std::size_t i = 0; i < n; ++i)
        FUZZ_CHECK(std::isfinite(distances[i]) && distances[i] >= 0, "pnp_solve: %s[%zu] distance %zu = %.17g", name,
                   k, i, distances[i]);
    if (kind == kDistance) {
      FUZZ_CHECK(s.det == 0 && s.mirror_of == -1 && s.cost == 0 && std::isnan(s.rms_px),
                 "pnp_solve: distance[%zu] det %d mirror_of %d cost %g rms_px %g", k, s.det, s.mirror_of, s.cost,
                 s.rms_px);
      for (int i = 0; i < 9; ++i) FUZZ_CHECK(s.R[i] == 0, "pnp_solve: distance[%zu].R not zero", k);
      for (int i = 0; i < 3; ++i) FUZZ_CHECK(s.t[i] == 0 && s.center[i] == 0, "pnp_solve: distance[%zu] t/center not zero", k);
      FUZZ_CHECK(std::isfinite(s.y2) && std::isfinite(s.y3), "pnp_solve: distance[%zu] y2 %g y3 %g", k, s.y2, s.y3);
      if (distances != nullptr)
        for (std::size_t i = 0; i < n; ++i)
          FUZZ_CHECK(distances[i] > 0, "pnp_solve: distance[%zu] X_%zu = %.17g, Def 1 needs X_i > 0", k, i, distances[i]);
      if (depths != nullptr)
        for (std::size_t i = 0; i < n; ++i)
          FUZZ_CHECK(p.image_kind == PNP_IMAGE_NONE ? std::isnan(depths[i]) : std::isfinite(depths[i]),
                     "pnp_solve: distance[%zu] depth %zu = %.17g (NaN exactly for PNP_IMAGE_NONE)", k, i, depths[i]);
      continue;
    }
    // A pose: Def 2, Def 3 or least squares.
    const int det = kind == kOrthogonal ? s.det : 1;
    if (kind == kOrthogonal)
      FUZZ_CHECK(s.det == 1 || s.det == -1, "pnp_solve: orthogonal[%zu].det = %d", k, s.det);
    else
      FUZZ_CHECK(s.det == 1, "pnp_solve: %s[%zu].det = %d, expected +1", name, k, s.det);
    fuzz::check_orthogonal(name, s.R, det);
    FUZZ_CHECK(fuzz::all_finite(s.t, 3), "pnp_solve: %s[%zu].t not finite", name, k);
    fuzz::check_center(name, s.R, s.t, s.center);
    FUZZ_CHECK(s.mirror_of >= -1 && s.mirror_of < static_cast<int>(b.count), "pnp_solve: %s[%zu].mirror_of = %d",
               name, k, s.mirror_of);
    if (depths != nullptr)
      for (std::size_t i = 0; i < n; ++i)
        FUZZ_CHECK(std::isfinite(depths[i]), "pnp_solve: %s[%zu] depth %zu = %.17g", name, k, i, depths[i]);
    if (kind == kLeastSquares) {
      FUZZ_CHECK(s.mirror_of == -1 && static_cast<int>(s.p3p_case) == 0 && s.y2 == 0 && s.y3 == 0,
                 "pnp_solve: least_squares[%zu] mirror_of %d case %d y2 %g y3 %g", k, s.mirror_of,
                 static_cast<int>(s.p3p_case), s.y2, s.y3);
      FUZZ_CHECK(std::isfinite(s.cost) && s.cost >= 0, "pnp_solve: least_squares[%zu].cost = %.17g", k, s.cost);
      FUZZ_CHECK(p.image_kind == PNP_IMAGE_PIXELS ? std::isfinite(s.rms_px) && s.rms_px >= 0 : std::isnan(s.rms_px),
                 "pnp_solve: least_squares[%zu].rms_px = %.17g (kind %d)", k, s.rms_px, static_cast<int>(p.image_kind));
      continue;
    }
    FUZZ_CHECK(s.cost == 0 && std::isnan(s.rms_px), "pnp_solve: %s[%zu] cost %g rms_px %g (exact solution)", name, k,
               s.cost, s.rms_px);
    FUZZ_CHECK(std::isfinite(s.y2) && std::isfinite(s.y3), "pnp_solve: %s[%zu] y2 %g y3 %g", name, k, s.y2, s.y3);
    // An exact solution fits every ray within the tolerance (its residual says by how much).
    FUZZ_CHECK(s.residual <= tolerance, "pnp_solve: %s[%zu].residual %.17g > tolerance %.17g", name, k, s.residual,
               tolerance);
    if (geometric) {
      double worst = 0;
      std::size_t where = 0;
      const bool fits = fuzz::pose_fits(p, s.R, s.t, tolerance, &worst, &where);
      FUZZ_CHECK(fits, "pnp_solve: %s[%zu] does not reproduce ray %zu: angle %.17g rad, tolerance %.17g (reported residual %.17g)",
                 name, k, where, worst, tolerance, s.residual);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Reader in(data, size);
  const fuzz::Problem pr = fuzz::read_problem(in, fuzz::ProblemShape{});
  g_problem = &pr;
  fuzz::g_context = print_context;
  const pnp_problem_t& p = pr.p;
  const std::size_t n = p.n;
  pnp_options_t options = fuzz::read_options(in);
  const bool null_options = (in.byte() & 7u) == 7u;
  if (null_options) pnp_options_default(&options);
  g_options = options;

  Buffer bufs[4];
  const char* names[4] = {"distance", "rotation", "orthogonal", "least_squares"};
  for (int k = 0; k < 4; ++k) bufs[k].name = names[k];
  for (Buffer& b : bufs) b.read(in, n);
  const double family_angle = in.value();

  auto result = std::make_unique<pnp_result_t>();
  std::memset(result.get(), 0xAB, sizeof *result);
  pnp_solution_buffer_t* sets[4] = {&result->distance, &result->rotation, &result->orthogonal, &result->least_squares};
  for (int k = 0; k < 4; ++k) bufs[k].bind(*sets[k]);

  const pnp_status_t st = pnp_solve(&p, null_options ? nullptr : &options, result.get());
  fuzz::check_message("pnp_solve", st, result->message, true);
  for (const Buffer& b : bufs) {
    FUZZ_CHECK(b.solutions->guard_intact(), "pnp_solve: wrote past %s.solutions (capacity %zu)", b.name, b.capacity);
    FUZZ_CHECK(b.depths->guard_intact(), "pnp_solve: wrote past %s.depths (capacity %zu, n %zu)", b.name, b.capacity, n);
    FUZZ_CHECK(b.distances->guard_intact(), "pnp_solve: wrote past %s.distances", b.name);
  }
  if (st != PNP_OK) {
    for (const Buffer& b : bufs) b.check_untouched(0, n, pnp_status_name(st));
    if (st == PNP_ERR_BUFFER_TOO_SMALL) {
      bool some_short = false;
      for (int k = 0; k < 4; ++k) some_short = some_short || sets[k]->count > sets[k]->capacity;
      FUZZ_CHECK(some_short, "pnp_solve: PNP_ERR_BUFFER_TOO_SMALL but every count fits its capacity");
    }
  } else {
    const pnp_configuration_t& c = result->configuration;
    FUZZ_CHECK(c.n == n, "pnp_solve: configuration.n %zu for n %zu", c.n, n);
    FUZZ_CHECK(static_cast<int>(c.points) >= 0 && static_cast<int>(c.points) <= 3, "configuration.points %d",
               static_cast<int>(c.points));
    FUZZ_CHECK(static_cast<int>(c.rays) >= 0 && static_cast<int>(c.rays) <= 2, "configuration.rays %d",
               static_cast<int>(c.rays));
    FUZZ_CHECK(c.note_count <= PNP_MAX_NOTES, "configuration.note_count %zu", c.note_count);
    for (std::size_t i = 0; i < c.note_count; ++i)
      FUZZ_CHECK(fuzz::nul_terminated(c.notes[i]), "configuration.notes[%zu] not NUL-terminated", i);
    FUZZ_CHECK(c.ill_conditioned == 0 || c.ill_conditioned == 1, "ill_conditioned %d", c.ill_conditioned);
    FUZZ_CHECK(!std::isnan(c.condition_number) && c.condition_number >= 0, "condition_number %.17g", c.condition_number);
    if (n >= 3)
      for (int i = 0; i < 3; ++i) FUZZ_CHECK(c.triple[i] < n, "configuration.triple[%d] = %zu, n %zu", i, c.triple[i], n);

    const bool geometric = fuzz::well_scaled(p);
    check_set(pr, options, bufs[0], result->distance, kDistance, geometric);
    check_set(pr, options, bufs[1], result->rotation, kRotation, geometric);
    check_set(pr, options, bufs[2], result->orthogonal, kOrthogonal, geometric);
    check_set(pr, options, bufs[3], result->least_squares, kLeastSquares, geometric);

    const pnp_mirror_pair_t& mp = result->mirror_pair;
    FUZZ_CHECK(mp.present == 0 || mp.present == 1, "mirror_pair.present %d", mp.present);
    if (mp.present) {
      const int orth = static_cast<int>(result->orthogonal.count), rot = static_cast<int>(result->rotation.count);
      // The rotation index refers to the rotation set, so it is -1 when that set is empty (also when
      // it was not requested: fuzz/findings/fuzz_solve/mirror-pair-rotation-index).
      const bool rotation_ok = (mp.rotation >= -1 && mp.rotation < rot) ||
                               (fuzz::skipped("mirror_pair_rotation") && !result->rotation.requested);
      FUZZ_CHECK(mp.orthogonal[0] >= -1 && mp.orthogonal[0] < orth && mp.orthogonal[1] >= -1 && mp.orthogonal[1] < orth &&
                     rotation_ok,
                 "mirror_pair indices %d %d %d for counts %d %d", mp.orthogonal[0], mp.orthogonal[1], mp.rotation, orth, rot);
      FUZZ_CHECK(std::isfinite(mp.line_distance) && std::isfinite(mp.image_spread), "mirror_pair numbers %g %g",
                 mp.line_distance, mp.image_spread);
    }
    const pnp_family_t& f = result->family;
    FUZZ_CHECK(f.present == 0 || f.present == 1, "family.present %d", f.present);
    if (f.present) {
      FUZZ_CHECK(fuzz::all_finite(f.line_point, 3) && fuzz::all_finite(f.line_direction, 3) &&
                     fuzz::all_finite(f.circle_center, 3) && std::isfinite(f.circle_radius) && f.circle_radius >= 0,
                 "pnp_solve: family numbers not finite (radius %.17g)", f.circle_radius);
      FUZZ_CHECK(std::abs(fuzz::norm(fuzz::at(f.line_direction)) - 1) <= 1e-9, "family.line_direction not unit");
      FUZZ_CHECK(result->rotation.count == 0 && result->orthogonal.count == 0,
                 "pnp_solve: family present but rotation/orthogonal counts %zu %zu", result->rotation.count,
                 result->orthogonal.count);
      // Theorem 6: every member is a pose (an exact one where the data fit, below).
      double R[9], t[3];
      const double angle = std::isfinite(family_angle) ? std::fmod(family_angle, 10.0) : 0.0;
      const pnp_status_t fs = pnp_family_pose(&p, &f, angle, R, t);
      FUZZ_CHECK(fs == PNP_OK, "pnp_family_pose on pnp_solve's own family returned %s", pnp_status_name(fs));
      fuzz::check_orthogonal("pnp_family_pose", R, 1);
      FUZZ_CHECK(fuzz::all_finite(t, 3), "pnp_family_pose: t not finite");
      // Exact only where the rays fit the collinear points: where Def 1's one solution (the
      // family's distances) was found within the tolerance, and the problem is not flagged
      // (a condition number of 8.6e10 gave 1.1e-6 rad: CI, 2026-12-17).
      if (geometric && options.tolerance <= 1e-9 && result->distance.count == 1 &&
          !result->configuration.ill_conditioned) {
        double worst = 0;
        std::size_t where = 0;
        FUZZ_CHECK(fuzz::pose_fits(p, R, t, 1e-6, &worst, &where),
                   "pnp_family_pose(angle %.17g) does not reproduce ray %zu: angle %.17g rad", angle, where, worst);
      }
    }
  }

  // pnp_classify: configuration and message only; the buffers, mirror_pair and family untouched.
  auto classified = std::make_unique<pnp_result_t>();
  std::memset(classified.get(), 0xCD, sizeof *classified);
  auto before = std::make_unique<pnp_result_t>();
  std::memcpy(before.get(), classified.get(), sizeof *classified);
  const pnp_status_t cs = pnp_classify(&p, null_options ? nullptr : &options, classified.get());
  fuzz::check_message("pnp_classify", cs, classified->message, true);
  FUZZ_CHECK(std::memcmp(&classified->distance, &before->distance, sizeof before->distance) == 0 &&
                 std::memcmp(&classified->rotation, &before->rotation, sizeof before->rotation) == 0 &&
                 std::memcmp(&classified->orthogonal, &before->orthogonal, sizeof before->orthogonal) == 0 &&
                 std::memcmp(&classified->least_squares, &before->least_squares, sizeof before->least_squares) == 0 &&
                 std::memcmp(&classified->mirror_pair, &before->mirror_pair, sizeof before->mirror_pair) == 0 &&
                 std::memcmp(&classified->family, &before->family, sizeof before->family) == 0,
             "pnp_classify wrote outside configuration and message");
  if (st == PNP_OK) {
    FUZZ_CHECK(cs == PNP_OK, "pnp_solve accepted the problem but pnp_classify returned %s", pnp_status_name(cs));
    FUZZ_CHECK(classified->configuration.n == n, "pnp_classify: configuration.n %zu", classified->configuration.n);
  }
  if (cs == PNP_OK)
    FUZZ_CHECK(classified->configuration.note_count <= PNP_MAX_NOTES, "pnp_classify: note_count %zu",
               classified->configuration.note_count);
  g_problem = nullptr;
  return 0;
}
