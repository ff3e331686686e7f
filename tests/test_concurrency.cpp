// The C ABI from several threads at once: pnp_solve, pnp_classify, pnp_p3p and pnp_ransac on
// different problems, each thread in its own order, every answer bit for bit the single-threaded
// one. The library keeps no state between calls, so anything else is a bug (a static buffer, a
// shared cache, a non-reentrant libm call).
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "generators.hpp"
#include "pnpkit/pnpkit.h"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

// One problem in C form, owning its arrays.
struct CProblem {
  std::vector<double> object, image;
  pnp_image_kind_t kind = PNP_IMAGE_NORMALIZED;
  pnp_intrinsics_t K{};
  pnp_problem_t view() const {
    pnp_problem_t p{};
    p.n = object.size() / 3;
    p.object_points = object.data();
    p.image_kind = kind;
    p.image_points = image.data();
    p.intrinsics = K;
    return p;
  }
};

CProblem c_problem(const Problem& p) {
  CProblem c;
  for (const Vec3& M : p.object_points) c.object.insert(c.object.end(), {M.x(), M.y(), M.z()});
  for (const Vec2& u : p.image_points) c.image.insert(c.image.end(), {u.x(), u.y()});
  c.kind = p.image_kind == ImageKind::pixels ? PNP_IMAGE_PIXELS : PNP_IMAGE_NORMALIZED;
  if (p.image_kind == ImageKind::pixels) c.K = {p.intrinsics.fx, p.intrinsics.fy, p.intrinsics.cx, p.intrinsics.cy, 0};
  return c;
}

// Everything the calls write, as bytes: equal answers compare equal with ==.
struct Answer {
  std::vector<unsigned char> bytes;
  void add(const void* p, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(p);
    bytes.insert(bytes.end(), b, b + size);
  }
  // Field by field: struct padding holds no answer, and need not be equal.
  void add(const pnp_solution_t& s) {
    add(s.R, sizeof s.R), add(s.t, sizeof s.t), add(s.center, sizeof s.center), add(&s.y2, sizeof s.y2);
    add(&s.y3, sizeof s.y3), add(&s.residual, sizeof s.residual), add(&s.det, sizeof s.det);
    add(&s.mirror_of, sizeof s.mirror_of), add(&s.p3p_case, sizeof s.p3p_case), add(&s.cost, sizeof s.cost);
    add(&s.rms_px, sizeof s.rms_px);
  }
  void add(const pnp_configuration_t& c) {
    add(&c.n, sizeof c.n), add(&c.points, sizeof c.points), add(&c.rays, sizeof c.rays);
    add(&c.note_count, sizeof c.note_count), add(c.notes, sizeof c.notes), add(&c.ill_conditioned, sizeof c.ill_conditioned);
    add(&c.condition_number, sizeof c.condition_number), add(c.triple, sizeof c.triple);
  }
  void add(const pnp_ransac_result_t& r) {
    add(r.R, sizeof r.R), add(r.t, sizeof r.t), add(r.center, sizeof r.center), add(&r.inlier_count, sizeof r.inlier_count);
    add(&r.iterations, sizeof r.iterations), add(&r.rms_px, sizeof r.rms_px), add(&r.residual, sizeof r.residual);
    add(r.message, sizeof r.message);
  }
  bool operator==(const Answer& o) const { return bytes == o.bytes; }
};

Answer solve_everything(const CProblem& c) {
  Answer a;
  const pnp_problem_t p = c.view();
  // pnp_solve with room for every solution of every set.
  std::vector<pnp_solution_t> solutions(4 * PNP_MAX_SOLUTIONS);
  auto result = std::make_unique<pnp_result_t>();
  std::memset(result.get(), 0, sizeof(pnp_result_t));
  pnp_solution_buffer_t* sets[] = {&result->distance, &result->rotation, &result->orthogonal, &result->least_squares};
  for (int k = 0; k < 4; ++k) {
    sets[k]->solutions = &solutions[k * PNP_MAX_SOLUTIONS];
    sets[k]->capacity = PNP_MAX_SOLUTIONS;
  }
  const pnp_status_t solved = pnp_solve(&p, nullptr, result.get());
  a.add(&solved, sizeof solved);
  for (pnp_solution_buffer_t* set : sets) {
    a.add(&set->count, sizeof set->count);
    for (std::size_t k = 0; k < std::min(set->count, set->capacity); ++k) a.add(set->solutions[k]);
  }
  a.add(result->message, sizeof result->message);
  a.add(result->configuration);
  // pnp_classify alone.
  auto classified = std::make_unique<pnp_result_t>();
  std::memset(classified.get(), 0, sizeof(pnp_result_t));
  const pnp_status_t classify_status = pnp_classify(&p, nullptr, classified.get());
  a.add(&classify_status, sizeof classify_status);
  a.add(classified->configuration);
  a.add(classified->message, sizeof classified->message);
  if (p.n == 3) {
    double bearings[9], R[36] = {}, t[12] = {};
    for (int i = 0; i < 3; ++i) {
      bearings[3 * i] = c.image[2 * i];
      bearings[3 * i + 1] = c.image[2 * i + 1];
      bearings[3 * i + 2] = 1;
    }
    size_t count = 0;
    const pnp_status_t fast = pnp_p3p(c.object.data(), bearings, R, t, &count);
    a.add(&fast, sizeof fast);
    a.add(&count, sizeof count);
    a.add(R, sizeof R);
    a.add(t, sizeof t);
  } else {
    pnp_ransac_options_t options;
    pnp_ransac_options_default(&options);
    options.threshold = c.kind == PNP_IMAGE_PIXELS ? 3 : 3.0 / 800;
    options.seed = 7;
    pnp_ransac_result_t ransac{};
    std::vector<unsigned char> inliers(p.n);
    const pnp_status_t robust = pnp_ransac(&p, &options, &ransac, inliers.data());
    a.add(&robust, sizeof robust);
    a.add(ransac);
    a.add(inliers.data(), inliers.size());
  }
  return a;
}

}  // namespace

TEST_CASE("concurrency: C ABI calls on 4 threads give the single-threaded answers, bit for bit", "[concurrency]") {
  Rng rng("concurrency: C ABI");
  std::vector<CProblem> problems;
  for (int k = 0; k < 40; ++k) problems.push_back(c_problem(normalized_problem(lambda_twist_sample(rng))));
  for (int k = 0; k < 12; ++k) {
    const int n = k % 3 == 0 ? 6 : k % 3 == 1 ? 40 : 200;
    problems.push_back(c_problem(outlier_scene(rng, n, k % 2 ? 0.3 : 0.0, 1.0, k % 4 < 2 ? ImageKind::pixels : ImageKind::normalized).problem));
  }
  problems.push_back(problems.front());
  problems.back().object[3] = NAN;  // a refused problem among them: its error message too
  std::vector<Answer> reference;
  for (const CProblem& c : problems) reference.push_back(solve_everything(c));

  REQUIRE(problems.size() == 53);  // a prime: every thread's stride below visits every problem

  constexpr int kThreads = 4, kRounds = 3;
  std::vector<int> mismatches(kThreads, 0);
  std::vector<std::size_t> first_mismatch(kThreads, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&, k] {
      // Each thread its own order (a different start and stride), so that different problems overlap.
      for (int round = 0; round < kRounds; ++round)
        for (std::size_t j = 0; j < problems.size(); ++j) {
          const std::size_t i = (k * 7 + j * (2 * k + 1)) % problems.size();
          if (!(solve_everything(problems[i]) == reference[i]) && mismatches[k]++ == 0) first_mismatch[k] = i;
        }
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) {
    INFO("thread " << k << ", first mismatch at problem " << first_mismatch[k]);
    CHECK(mismatches[k] == 0);
  }
  int ok_solves = 0;
  for (const Answer& a : reference) {
    pnp_status_t status;
    std::memcpy(&status, a.bytes.data(), sizeof status);
    ok_solves += status == PNP_OK;
  }
  CHECK(ok_solves == 52);  // all but the refused one solved
}
