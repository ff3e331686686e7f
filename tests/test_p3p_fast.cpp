// The fast P3P (p3p_poses, pnp_p3p, pnp_p3p_batch) against the exact solver, solve(): the same
// poses and counts on random problems, on Theorem 3's four-solution configurations, on cases
// (ii)-(iv) built on purpose and near the degenerate ones; the batch against single calls.
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "configurations.hpp"
#include "pnpkit/pnpkit.h"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

P3PPoses fast_poses(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& b) {
  P3PPoses poses;
  REQUIRE(p3p_poses(M, b, poses) == Status::ok);
  return poses;
}

// The index of the pose nearest (R, t), or -1 when none is within tol.
int match_pose(const P3PPoses& poses, const Mat3& R, const Vec3& t, double tol) {
  for (int k = 0; k < poses.count; ++k)
    if (rotation_error(poses.R[k], R) <= tol && (poses.t[k] - t).norm() <= tol * std::max(1.0, t.norm())) return k;
  return -1;
}

// p3p_poses() gives solve()'s rotation solutions, in solve()'s order. Returns the fast poses.
P3PPoses check_agrees(const std::array<Vec3, 3>& M, const std::array<Vec3, 3>& b, double tol = 1e-9) {
  const P3PPoses fast = fast_poses(M, b);
  const Result r = require_ok(solve(bearing_problem(M, b)));
  INFO("fast count " << fast.count << ", exact " << r.rotation.count() << "\n" << describe_distances(r.distance.solutions));
  CHECK(fast.count == r.rotation.count());
  for (const PoseSolution& s : r.rotation.solutions) CHECK(match_pose(fast, s.R, s.t, tol) >= 0);
  for (int k = 0; k < fast.count; ++k) CHECK(max_ray_angle(M, b, fast.R[k], fast.t[k]) <= 1e-9);
  return fast;
}

std::array<Vec3, 3> rays_of(const P3PSample& s) { return s.rays; }

// Heap allocations made while counting is on (this binary's operator new counts them; one thread).
bool counting_allocations = false;
long allocations = 0;

}  // namespace

// GCC takes malloc/free inside replaced operators for a mismatch: they are the pair here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  if (counting_allocations) ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Every form that the replaced deletes free, so that none is paired with another allocator's new
// (Catch2 allocates with new(std::nothrow); ASan reported the mismatch).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (counting_allocations) ++allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

TEST_CASE("fast P3P: no heap allocation, on the fast route and on the exact fallback", "[p3p_fast]") {
  // The inputs first (the generators allocate), then only p3p_poses and pnp_p3p under the counter.
  Rng rng("fast P3P: no heap allocation");
  std::vector<std::array<Vec3, 3>> M, b;
  for (int k = 0; k < 2000; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    M.push_back(s.object_points);
    b.push_back(s.rays);
  }
  // Theorem 3 (case (ii) on the fast route) and the equilateral triangle seen along its axis at
  // h = 1/sqrt(2), where the rays are mutually perpendicular (case (iv), on the exact fallback).
  const std::array<Vec3, 3> equilateral{Vec3(1, 0, 0), Vec3(-0.5, std::sqrt(3) / 2, 0), Vec3(-0.5, -std::sqrt(3) / 2, 0)};
  M.push_back(equilateral);
  b.push_back(require_ok(construct_theorem3(equilateral, 2.0)).bearings);
  M.push_back(equilateral);
  const Vec3 O(0, 0, 1 / std::sqrt(2.0));
  b.push_back({equilateral[0] - O, equilateral[1] - O, equilateral[2] - O});
  M.push_back({equilateral[0], equilateral[0], equilateral[2]});  // refused: coincident points
  b.push_back(b.back());
  counting_allocations = true;
  const std::vector<double> counted(3);  // the counter counts
  counting_allocations = false;
  REQUIRE(allocations == 1);
  allocations = 0;
  long solutions = 0;
  P3PPoses poses;
  counting_allocations = true;
  for (std::size_t i = 0; i < M.size(); ++i) {
    if (p3p_poses(M[i], b[i], poses) == Status::ok) solutions += poses.count;
    double R[36], t[12], object[9], rays[9];
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 3; ++c) {
        object[3 * j + c] = M[i][j][c];
        rays[3 * j + c] = b[i][j][c];
      }
    size_t count = 0;
    pnp_p3p(object, rays, R, t, &count);
  }
  counting_allocations = false;
  CHECK(allocations == 0);
  CHECK(solutions > 3000);  // the loop did solve
}

TEST_CASE("fast P3P: random Lambda Twist problems agree with the exact solver", "[p3p_fast]") {
  Rng rng("fast P3P: random Lambda Twist problems");
  for (int k = 0; k < 5000; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    INFO("problem " << k);
    const P3PPoses fast = check_agrees(s.object_points, rays_of(s));
    CHECK(match_pose(fast, s.R, s.t, 1e-6) >= 0);
  }
}

TEST_CASE("fast P3P: Theorem 3 configurations give all four", "[p3p_fast]") {
  Rng rng("fast P3P: Theorem 3");
  int built = 0;
  for (int k = 0; k < 300; ++k) {
    const std::array<Vec3, 3> M = random_triangle(rng, /*acute=*/k % 2 == 0);
    const double h = std::sqrt(std::max(0.0, theorem3_hmin2(M))) * rng.uniform(1.5, 3) + 0.1;
    const Outcome<Theorem3Construction> c = construct_theorem3(M, h);
    if (!c.ok()) continue;
    ++built;
    const P3PPoses fast = check_agrees(M, c.value.bearings);
    REQUIRE(fast.count == 4);
    for (const Pose& p : c.value.poses) CHECK(match_pose(fast, p.R, p.t, 1e-8) >= 0);
  }
  CHECK(built >= 200);
}

TEST_CASE("fast P3P: the equilateral triangle seen from over its centre", "[p3p_fast]") {
  // Theorem 3, case 1, in closed form: the orthocentre is the centroid.
  const std::array<Vec3, 3> M{Vec3(1, 0, 0), Vec3(-0.5, std::sqrt(3) / 2, 0), Vec3(-0.5, -std::sqrt(3) / 2, 0)};
  const Theorem3Construction c = require_ok(construct_theorem3(M, 2.0));
  const P3PPoses fast = check_agrees(M, c.bearings);
  REQUIRE(fast.count == 4);
  for (const Pose& p : c.poses) CHECK(match_pose(fast, p.R, p.t, 1e-12) >= 0);
}

TEST_CASE("fast P3P: cases (ii), (iii) and (iv) built on purpose", "[p3p_fast]") {
  Rng rng("fast P3P: cases (ii)-(iv)");
  for (int k = 0; k < 200; ++k) {
    // (ii): O in the plane through M3 perpendicular to M1M2.
    std::array<Vec3, 3> M;
    for (auto& p : M) p = Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    if (flatness(M) < 0.1) continue;
    const Vec3 e = (M[1] - M[0]).normalized();
    const Vec3 p = (rng.unit_vector() - e * e.dot(rng.unit_vector())).normalized(), q = e.cross(p);
    const Vec3 O = M[2] + rng.uniform(-4, 4) * p + rng.uniform(-4, 4) * q;
    if (std::abs(unit_normal(M).dot(O - M[0])) < 0.1) continue;
    const P3PScene s = make_scene(rng, M, O);
    INFO("case (ii), " << describe_scene(s));
    check_agrees(s.M, s.bearings);
  }
  for (int k = 0; k < 200; ++k) {
    // (iii), and (iv) for odd k: OM3 perpendicular to OM1 and OM2; (iv) adds OM1 perpendicular to M1M2.
    const Vec3 O(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    std::array<Vec3, 3> M;
    M[0] = O + rng.uniform(0.5, 4) * rng.unit_vector();
    const Vec3 r = rng.unit_vector();
    M[1] = k % 2 ? Vec3(M[0] + rng.uniform(0.5, 4) * (M[0] - O).cross(r).normalized())
                 : Vec3(O + rng.uniform(0.5, 4) * r);
    const Vec3 axis = (M[0] - O).cross(M[1] - O);
    if (axis.norm() < 0.2 * (M[0] - O).norm() * (M[1] - O).norm()) continue;
    M[2] = O + rng.uniform(0.5, 4) / axis.norm() * axis;
    if (flatness(M) < 0.05) continue;
    const P3PScene s = make_scene(rng, M, O);
    INFO((k % 2 ? "case (iv), " : "case (iii), ") << describe_scene(s));
    check_agrees(s.M, s.bearings);
  }
}

TEST_CASE("fast P3P: near-degenerate configurations", "[p3p_fast]") {
  Rng rng("fast P3P: near-degenerate");
  // Perturbed Theorem 3 configurations: near case (ii), two solutions nearly share y2.
  for (double noise : {1e-12, 1e-10, 1e-8, 1e-6}) {
    for (int k = 0; k < 100; ++k) {
      const std::array<Vec3, 3> M = random_triangle(rng, /*acute=*/true);
      const Outcome<Theorem3Construction> c = construct_theorem3(M, std::sqrt(std::max(0.0, theorem3_hmin2(M))) * rng.uniform(1.5, 3) + 0.1);
      if (!c.ok()) continue;
      std::array<Vec3, 3> b = c.value.bearings;
      for (Vec3& v : b) v += noise * v.norm() * rng.unit_vector();
      INFO("noise " << noise << ", triangle " << k);
      check_agrees(M, b, 1e-6);
    }
  }
  // Small, distant triangles: every depth ratio near 1, E near a multiple of z^4.
  for (double distance : {100.0, 1e3, 1e4}) {
    for (int k = 0; k < 100; ++k) {
      const Mat3 R = rng.rotation();
      const Vec3 centre = distance * rng.unit_vector();
      std::array<Vec3, 3> M;
      for (Vec3& p : M) p = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const std::array<Vec3, 3> b = bearings_from(M, R, centre);
      INFO("distance " << distance << ", problem " << k);
      const P3PPoses fast = check_agrees(M, b, 1e-12 * distance);
      CHECK(match_pose(fast, R, -R * centre, 1e-12 * distance) >= 0);
    }
  }
}

TEST_CASE("fast P3P and solve: every pose is a rotation, also for nearly collinear points", "[p3p_fast]") {
  // The fast pose (P G) is a rotation only as far as the distances are precise; past 1e-14 it must
  // give way to Gram-Schmidt frames, and those must be orthogonalized twice: once leaves e1.e2 at
  // eps / collinearity (R^T R - I reached 0.6 at collinearity 1e-6 with P G alone, 2e-6 at 1e-8
  // with single Gram-Schmidt).
  Rng rng("fast P3P: rotations");
  const auto orthonormality = [](const Mat3& R) { return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff(); };
  double worst_fast = 0, worst_solve = 0;
  int poses = 0;
  for (double collinearity : {1e-1, 1e-2, 1e-4, 1e-6, 1e-8}) {
    for (int k = 0; k < 200; ++k) {
      const Mat3 R = rng.rotation();
      const Vec3 t(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(4, 8));
      const std::array<Vec3, 3> M{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(rng.uniform(-0.9, 0.9), collinearity, 0)};
      const std::array<Vec3, 3> b{R * M[0] + t, R * M[1] + t, R * M[2] + t};
      const P3PPoses fast = fast_poses(M, b);
      INFO("collinearity " << collinearity << ", problem " << k);
      const Result r = require_ok(solve(bearing_problem(M, b)));
      // At 1e-8 the poses lose most digits (eps / collinearity^2), solve() flags the problem, and
      // which poses still fit the rays to 1e-9 is up to rounding: each route keeps only those.
      if (collinearity >= 1e-6) {
        CHECK(fast.count >= 1);
        CHECK(fast.count == r.rotation.count());
      } else {
        CHECK(r.configuration.ill_conditioned);
      }
      for (int i = 0; i < fast.count; ++i) CHECK(max_ray_angle(M, b, fast.R[i], fast.t[i]) <= 2e-9);
      for (int i = 0; i < fast.count; ++i) worst_fast = std::max(worst_fast, orthonormality(fast.R[i]));
      poses += fast.count;
      for (const PoseSolution& s : r.rotation.solutions) worst_solve = std::max(worst_solve, orthonormality(s.R));
    }
  }
  for (int k = 0; k < 2000; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    const P3PPoses fast = fast_poses(s.object_points, s.rays);
    for (int i = 0; i < fast.count; ++i) worst_fast = std::max(worst_fast, orthonormality(fast.R[i]));
  }
  CHECK(poses >= 1000);
  CHECK(worst_fast <= 1e-13);
  CHECK(worst_solve <= 1e-13);
}

TEST_CASE("fast P3P: bad input is refused before any work", "[p3p_fast]") {
  const std::array<Vec3, 3> M{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  const std::array<Vec3, 3> b{Vec3(0, 0, 1), Vec3(0.1, 0, 1), Vec3(0, 0.1, 1)};
  P3PPoses poses;
  auto with_point = [&](int i, const Vec3& v) { auto m = M; m[i] = v; return m; };
  auto with_ray = [&](int i, const Vec3& v) { auto m = b; m[i] = v; return m; };
  CHECK(p3p_poses(with_point(1, Vec3(NAN, 0, 0)), b, poses) == Status::not_finite);
  CHECK(p3p_poses(M, with_ray(2, Vec3(0, INFINITY, 1)), poses) == Status::not_finite);
  CHECK(p3p_poses(M, with_ray(0, Vec3::Zero()), poses) == Status::invalid_input);
  CHECK(p3p_poses(with_point(2, M[1]), b, poses) == Status::coincident_points);
  CHECK(p3p_poses(M, with_ray(2, 3 * b[1]), poses) == Status::coincident_rays);
  CHECK(p3p_poses(M, with_ray(2, -b[1]), poses) == Status::coincident_rays);
  CHECK(p3p_poses(with_point(2, Vec3(2, 0, 0)), b, poses) == Status::degenerate_configuration);
  CHECK(poses.count == 0);
  CHECK(p3p_poses(M, b, poses) == Status::ok);
}

TEST_CASE("fast P3P: pnp_p3p_batch equals pnp_p3p, on 1 and 2 threads", "[p3p_fast]") {
  Rng rng("fast P3P: batch");
  constexpr size_t kProblems = 1001;
  std::vector<double> M(9 * kProblems), m(9 * kProblems);
  for (size_t i = 0; i < kProblems; ++i) {
    const P3PSample s = lambda_twist_sample(rng);
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 3; ++c) {
        M[9 * i + 3 * j + c] = s.object_points[j][c];
        m[9 * i + 3 * j + c] = s.rays[j][c];
      }
  }
  M[9 * 500] = NAN;  // one bad problem: count 0, its status returned, the rest solved
  M[9 * 700 + 3] = M[9 * 700];
  M[9 * 700 + 4] = M[9 * 700 + 1];
  M[9 * 700 + 5] = M[9 * 700 + 2];
  std::vector<double> R1(36 * kProblems), t1(12 * kProblems), R2(36 * kProblems), t2(12 * kProblems);
  std::vector<unsigned char> c1(kProblems), c2(kProblems);
  CHECK(pnp_p3p_batch(kProblems, M.data(), m.data(), R1.data(), t1.data(), c1.data(), 1) == PNP_ERR_NOT_FINITE);
  CHECK(pnp_p3p_batch(kProblems, M.data(), m.data(), R2.data(), t2.data(), c2.data(), 2) == PNP_ERR_NOT_FINITE);
  CHECK(c1 == c2);
  CHECK(c1[500] == 0);
  CHECK(c1[700] == 0);
  for (size_t i = 0; i < kProblems; ++i) {
    double R[36], t[12];
    size_t count = 9;
    const pnp_status_t s = pnp_p3p(&M[9 * i], &m[9 * i], R, t, &count);
    INFO("problem " << i);
    CHECK((s == PNP_OK) == (i != 500 && i != 700));
    REQUIRE(count == c1[i]);
    for (size_t k = 0; k < 9 * count; ++k) CHECK((R[k] == R1[36 * i + k] && R[k] == R2[36 * i + k]));
    for (size_t k = 0; k < 3 * count; ++k) CHECK((t[k] == t1[12 * i + k] && t[k] == t2[12 * i + k]));
  }
  CHECK(pnp_p3p_batch(0, nullptr, nullptr, nullptr, nullptr, nullptr, 0) == PNP_OK);
  CHECK(pnp_p3p_batch(1, nullptr, m.data(), R1.data(), t1.data(), c1.data(), 0) == PNP_ERR_NULL_POINTER);
  CHECK(pnp_p3p_batch(3, M.data(), m.data(), R1.data(), t1.data(), c1.data(), 0) == PNP_OK);
}

TEST_CASE("fast P3P: triangles scaled to 2^+-330 give the same poses, scaled, with no overflow", "[p3p_fast]") {
  // Squared lengths of such triangles overflow or underflow (their fourth powers certainly do); the
  // fast route solves them about M1 at size 1, which a power of 2 keeps exact.
  Rng rng("fast P3P: extreme scales");
  int compared = 0;
  for (int k = 0; k < 200; ++k) {
    const P3PSample s = lambda_twist_sample(rng);
    P3PPoses reference;
    if (p3p_poses(s.object_points, s.rays, reference) != Status::ok || reference.count == 0) continue;
    for (const int exponent : {330, -330, 600, -600}) {
      const double scale = std::ldexp(1.0, exponent);
      std::array<Vec3, 3> M = s.object_points, b = s.rays;
      for (int i = 0; i < 3; ++i) M[i] *= scale;
      // The rays scaled too: their squared lengths leave double's range as well.
      for (int i = 0; i < 3; ++i) b[i] *= scale;
      P3PPoses scaled;
      INFO("problem " << k << ", scale 2^" << exponent);
      REQUIRE(p3p_poses(M, b, scaled) == Status::ok);
      REQUIRE(scaled.count == reference.count);
      for (int j = 0; j < reference.count; ++j) {
        CHECK(rotation_error(scaled.R[j], reference.R[j]) <= 1e-9);
        CHECK((scaled.t[j] / scale - reference.t[j]).norm() <= 1e-9 * std::max(1.0, reference.t[j].norm()));
      }
      ++compared;
    }
  }
  CHECK(compared >= 600);
}

TEST_CASE("fast P3P: every pose fits its rays, also for slivers just above the collinearity tolerance", "[p3p_fast]") {
  // Triangles whose collinearity is a few times the 1e-9 tolerance: the distances lose most of their
  // digits, and a pose that no longer fits a ray to 1e-9 is dropped, never reported (fuzzing found
  // poses 2 rad off a ray here before the fit was checked).
  Rng rng("fast P3P: slivers");
  int problems = 0;
  for (const double collinearity : {1.5e-9, 3e-9, 1e-8, 1e-7}) {
    for (int k = 0; k < 300; ++k) {
      const Mat3 R = rng.rotation();
      const Vec3 t(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(2, 20));
      const double x = rng.uniform(-3, 3);
      const std::array<Vec3, 3> M{Vec3(-1, 0, 0), Vec3(1, 0, 0), Vec3(x, collinearity * 2 * std::max(1.0, std::abs(x)), 0)};
      const std::array<Vec3, 3> b{R * M[0] + t, R * M[1] + t, R * M[2] + t};
      P3PPoses fast;
      const Status status = p3p_poses(M, b, fast);
      INFO("collinearity " << collinearity << ", problem " << k << ", status " << status_name(status));
      CHECK((status == Status::ok || status == Status::degenerate_configuration));
      for (int i = 0; i < fast.count; ++i) {
        CHECK(max_ray_angle(M, b, fast.R[i], fast.t[i]) <= 2e-9);
        CHECK((fast.R[i].transpose() * fast.R[i] - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-13);
      }
      problems += status == Status::ok;
    }
  }
  CHECK(problems >= 1000);
}
