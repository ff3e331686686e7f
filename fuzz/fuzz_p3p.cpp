// fuzz_p3p: the fast P3P, pnp_p3p and pnp_p3p_batch.
//
// Input: a byte with the number of problems (1..8) and the batch's threads (bit 4: 2, else 1),
// then each problem in fuzz_input.hpp's format with n = 3 (its image side is turned into
// bearings: normalized (u, v, 1), pixels through the intrinsics, bearings as given).
// Checks, per problem: pnp_p3p's status in range, count 0 on error and at most 4, only the first
// count poses written; on PNP_OK finite poses, R a rotation (|R^T R - I| <= 1e-6, det +1) and, for
// well-scaled inputs (fuzz_check.hpp), each pose reproduces the three rays within 1e-6 rad; with
// the default tolerance and a well-conditioned problem, the same count as pnp_solve's rotation
// set (pnp_p3p's documented agreement). The batch gives the single calls' counts and poses bit for
// bit, and the status of the first failing problem.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_check.hpp"
#include "fuzz_input.hpp"

namespace {

constexpr std::size_t kMaxProblems = 8;

struct P3P {
  fuzz::Problem problem;           // the problem as decoded, with its bearings
  std::array<double, 9> object{}, bearings{};
  bool bearings_ok = false;        // the bearings are what the problem's image side means
};

const P3P* g_current = nullptr;
void print_context() {
  if (g_current == nullptr) return;
  std::fprintf(stderr, "  object_points = {");
  for (int k = 0; k < 9; ++k) std::fprintf(stderr, "%s%.17g", k ? ", " : "", g_current->object[k]);
  std::fprintf(stderr, "}\n  bearings = {");
  for (int k = 0; k < 9; ++k) std::fprintf(stderr, "%s%.17g", k ? ", " : "", g_current->bearings[k]);
  std::fprintf(stderr, "}\n");
}

P3P read_p3p(fuzz::Reader& in) {
  P3P q;
  fuzz::ProblemShape shape;
  shape.min_n = 3;
  shape.max_n = 3;
  shape.allow_none = false;
  q.problem = fuzz::read_problem(in, shape);
  const pnp_problem_t& p = q.problem.p;
  std::copy(q.problem.object.begin(), q.problem.object.end(), q.object.begin());
  q.bearings_ok = true;
  for (std::size_t i = 0; i < 3; ++i) {
    fuzz::Vec ray{};
    if (p.image_kind == PNP_IMAGE_BEARINGS) {
      ray = fuzz::at(p.image_points + 3 * i);
    } else if (!fuzz::ray_of(p, i, ray)) {
      // Pixels with bad intrinsics: use the raw image numbers, so that odd values still arrive.
      ray = {p.image_points[2 * i], p.image_points[2 * i + 1], 1.0};
      q.bearings_ok = false;
    }
    for (int k = 0; k < 3; ++k) q.bearings[3 * i + k] = ray[k];
  }
  return q;
}

// The bearings problem pnp_p3p solves, for pnp_solve and the geometric checks.
pnp_problem_t as_bearings(const P3P& q) {
  pnp_problem_t p{};
  p.n = 3;
  p.object_points = q.object.data();
  p.image_kind = PNP_IMAGE_BEARINGS;
  p.image_points = q.bearings.data();
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Reader in(data, size);
  fuzz::g_context = print_context;
  const std::uint8_t head = in.byte();
  const std::size_t problems = 1 + head % kMaxProblems;
  const unsigned threads = (head & 16u) ? 2u : 1u;
  std::vector<P3P> qs;
  for (std::size_t i = 0; i < problems; ++i) qs.push_back(read_p3p(in));

  std::vector<double> single_R(36 * problems), single_t(12 * problems);
  std::vector<std::size_t> single_count(problems);
  pnp_status_t first_failure = PNP_OK;
  for (std::size_t i = 0; i < problems; ++i) {
    const P3P& q = qs[i];
    g_current = &q;
    fuzz::Guarded<double> R(36), t(12);
    std::size_t count = 12345;
    const pnp_status_t st = pnp_p3p(q.object.data(), q.bearings.data(), R.data(), t.data(), &count);
    FUZZ_CHECK(fuzz::status_in_range(st), "pnp_p3p returned %d", static_cast<int>(st));
    FUZZ_CHECK(R.guard_intact() && t.guard_intact(), "pnp_p3p wrote past R[36] or t[12]");
    FUZZ_CHECK(count <= PNP_P3P_MAX_POSES, "pnp_p3p: count %zu", count);
    if (st != PNP_OK) {
      FUZZ_CHECK(count == 0, "pnp_p3p returned %s with count %zu", pnp_status_name(st), count);
      FUZZ_CHECK(st == PNP_ERR_NOT_FINITE || st == PNP_ERR_INVALID_INPUT || st == PNP_ERR_COINCIDENT_POINTS ||
                     st == PNP_ERR_COINCIDENT_RAYS || st == PNP_ERR_DEGENERATE_CONFIGURATION,
                 "pnp_p3p returned undocumented status %s", pnp_status_name(st));
      if (first_failure == PNP_OK) first_failure = st;
    }
    FUZZ_CHECK(R.untouched(9 * count) && t.untouched(3 * count), "pnp_p3p wrote poses past count %zu", count);
    const pnp_problem_t bp = as_bearings(q);
    const bool geometric = q.bearings_ok && fuzz::well_scaled(bp);
    for (std::size_t k = 0; k < count; ++k) {
      fuzz::check_orthogonal("pnp_p3p", &R[9 * k], 1);
      FUZZ_CHECK(fuzz::all_finite(&t[3 * k], 3), "pnp_p3p: pose %zu t not finite", k);
      if (geometric) {
        double worst = 0;
        std::size_t where = 0;
        FUZZ_CHECK(fuzz::pose_fits(bp, &R[9 * k], &t[3 * k], 1e-6, &worst, &where),
                   "pnp_p3p: pose %zu of %zu does not reproduce ray %zu: angle %.17g rad > 1e-6", k, count, where, worst);
      }
    }
    std::copy(R.data(), R.data() + 36, single_R.begin() + 36 * i);
    std::copy(t.data(), t.data() + 12, single_t.begin() + 12 * i);
    single_count[i] = count;

    // The documented agreement with pnp_solve's rotation solutions, where the problem is well
    // conditioned and the geometry well scaled. Well conditioned is a condition number below 1e4,
    // not merely unflagged: at 1.9e5 (a thin triangle, two solutions close together) the two routes
    // were found to keep different poses that each fit the rays to 1e-9, which the headers allow.
    if (st == PNP_OK && geometric && !fuzz::skipped("p3p_count")) {
      auto result = std::make_unique<pnp_result_t>();
      std::memset(result.get(), 0, sizeof *result);
      pnp_solution_t rotations[PNP_MAX_SOLUTIONS];
      result->rotation.solutions = rotations;
      result->rotation.capacity = PNP_MAX_SOLUTIONS;
      pnp_options_t o;
      pnp_options_default(&o);
      o.definitions = PNP_DEF_ROTATION;
      const pnp_status_t ss = pnp_solve(&bp, &o, result.get());
      if (ss == PNP_OK && result->configuration.ill_conditioned == 0 && result->configuration.condition_number < 1e4 &&
          result->rotation.count != count) {
        // Say what differs: each pose's worst ray angle and its smallest |R M_i + t| over the
        // scene's scale (near 0: the optical centre is on a control point), and pnp_solve's notes.
        std::fprintf(stderr, "pnp_p3p poses:\n");
        for (std::size_t k = 0; k < count; ++k) {
          double worst = 0;
          std::size_t where = 0;
          fuzz::pose_fits(bp, &R[9 * k], &t[3 * k], 0, &worst, &where);
          double nearest = HUGE_VAL;
          for (std::size_t j = 0; j < 3; ++j)
            nearest = std::min(nearest, fuzz::norm(fuzz::Vec(fuzz::transform(
                                            {R[9 * k], R[9 * k + 1], R[9 * k + 2], R[9 * k + 3], R[9 * k + 4],
                                             R[9 * k + 5], R[9 * k + 6], R[9 * k + 7], R[9 * k + 8]},
                                            {t[3 * k], t[3 * k + 1], t[3 * k + 2]}, &q.object[3 * j]))));
          std::fprintf(stderr, "  pose %zu: worst ray angle %.3g (ray %zu), min |R M_i + t| / scale %.3g\n", k, worst,
                       where, nearest / fuzz::scene_scale(bp, &t[3 * k]));
        }
        for (std::size_t k = 0; k < result->configuration.note_count; ++k)
          std::fprintf(stderr, "  pnp_solve note: %s\n", result->configuration.notes[k]);
        FUZZ_CHECK(result->rotation.count == count, "pnp_p3p gave %zu poses, pnp_solve %zu rotation solutions", count,
                   result->rotation.count);
      }
    }
  }

  // The batch: the same answers as the single calls.
  std::vector<double> objects(9 * problems), bearings(9 * problems);
  for (std::size_t i = 0; i < problems; ++i) {
    std::copy(qs[i].object.begin(), qs[i].object.end(), objects.begin() + 9 * i);
    std::copy(qs[i].bearings.begin(), qs[i].bearings.end(), bearings.begin() + 9 * i);
  }
  fuzz::Guarded<double> R(36 * problems), t(12 * problems);
  fuzz::Guarded<unsigned char> counts(problems);
  g_current = nullptr;
  const pnp_status_t bs = pnp_p3p_batch(problems, objects.data(), bearings.data(), R.data(), t.data(), counts.data(), threads);
  FUZZ_CHECK(bs == first_failure, "pnp_p3p_batch returned %s, the first single call failed with %s",
             pnp_status_name(bs), pnp_status_name(first_failure));
  FUZZ_CHECK(R.guard_intact() && t.guard_intact() && counts.guard_intact(), "pnp_p3p_batch wrote past its arrays");
  for (std::size_t i = 0; i < problems; ++i) {
    g_current = &qs[i];
    FUZZ_CHECK(counts[i] == single_count[i], "pnp_p3p_batch: problem %zu count %d, pnp_p3p %zu", i, counts[i],
               single_count[i]);
    for (std::size_t k = 0; k < 9 * single_count[i]; ++k)
      FUZZ_CHECK(std::memcmp(&R[36 * i + k], &single_R[36 * i + k], sizeof(double)) == 0,
                 "pnp_p3p_batch: problem %zu R[%zu] %.17g, pnp_p3p %.17g", i, k, R[36 * i + k], single_R[36 * i + k]);
    for (std::size_t k = 0; k < 3 * single_count[i]; ++k)
      FUZZ_CHECK(std::memcmp(&t[12 * i + k], &single_t[12 * i + k], sizeof(double)) == 0,
                 "pnp_p3p_batch: problem %zu t[%zu] differs", i, k);
    FUZZ_CHECK(R.untouched(36 * i + 9 * single_count[i], 36 * (i + 1)) &&
                   t.untouched(12 * i + 3 * single_count[i], 12 * (i + 1)),
               "pnp_p3p_batch: problem %zu, poses written past count %zu", i, single_count[i]);
  }
  g_current = nullptr;
  return 0;
}
