// Result 3 (Section 4, Appendix A): control points on the line through a mirrored pair of optical
// centres O, O' are fitted by both the rotation solution and its reflection across M1M2M3.
// construct_mirror_pair builds such problems; the checks here recompute the mirror, the rays and
// the residuals themselves, then hold solve() to Result 3 (the pair is among the Def 3 solutions,
// and for n >= 5 it is all of them). Also: P4P problems with 5 Def 3 solutions (Theorem 4's
// bound), one found by bench/p4p_five_search.cpp and stored in examples/p4p_five.jsonl, and the
// closed form behind it for any triangle without a right angle.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

// The rays m_i of a problem, from its image side: (x, y, 1), K^-1 (u, v, 1) or the bearings.
std::vector<Vec3> rays_of(const Problem& p) {
  std::vector<Vec3> rays;
  if (p.image_kind == ImageKind::bearings) return p.bearings;
  const Intrinsics& k = p.intrinsics;
  for (const Vec2& q : p.image_points) {
    if (p.image_kind == ImageKind::normalized) {
      rays.emplace_back(q.x(), q.y(), 1.0);
    } else {
      const double y = (q.y() - k.cy) / k.fy;
      rays.emplace_back((q.x() - k.cx - k.skew * y) / k.fx, y, 1.0);
    }
  }
  return rays;
}

// The reflection of a pose across the plane of the first three points, computed here:
// the centre is mirrored, R' = R H.
Pose reflected(const std::vector<Vec3>& M, const Mat3& R, const Vec3& t) {
  const Vec3 n = (M[1] - M[0]).cross(M[2] - M[0]).normalized();
  const Vec3 O = -R.transpose() * t;
  const Vec3 O_mirror = O - 2 * n.dot(O - M[0]) * n;
  const Mat3 H = Mat3::Identity() - 2 * n * n.transpose();
  const Mat3 R_mirror = R * H;
  return Pose{R_mirror, -R_mirror * O_mirror};
}

// Every point in front: R M_i + t is a positive multiple of m_i (here: positive along m_i).
bool all_in_front(const std::vector<Vec3>& M, const std::vector<Vec3>& rays, const Mat3& R, const Vec3& t) {
  for (size_t i = 0; i < M.size(); ++i)
    if (!((R * M[i] + t).dot(rays[i]) > 0)) return false;
  return true;
}

std::string describe_lambdas(const std::vector<double>& l) {
  std::ostringstream os;
  os.precision(17);
  os << "lambdas {";
  for (size_t k = 0; k < l.size(); ++k) os << (k ? ", " : "") << l[k];
  os << "}";
  return os.str();
}

// A lambda in (0, 1), away from 0, 1/2 and 1.
double random_lambda(Rng& rng) {
  const double l = rng.uniform(0.05, 0.45);
  return rng.uniform(0, 1) < 0.5 ? l : 1 - l;
}

// All the Result 3 checks for one constructed problem, then solve() on it. Returns false when the
// construction was (rightly) refused because the camera sees the normal direction behind it.
bool check_construction(const Problem& p3p, int solution, const std::vector<double>& lambdas) {
  const Result r = require_ok(solve(p3p));
  REQUIRE(solution < r.rotation.count());
  const PoseSolution& s = r.rotation.solutions[solution];
  const std::vector<Vec3> M3(p3p.object_points.begin(), p3p.object_points.end());
  const Pose twin = reflected(M3, s.R, s.t);
  const Vec3 O = -s.R.transpose() * s.t, O_mirror = -twin.R.transpose() * twin.t;
  const Vec3 axis = O_mirror - O;
  INFO("solution " << solution << " of " << r.rotation.count() << ", O = " << describe(O) << ", O' = " << describe(O_mirror)
                   << ", " << describe_lambdas(lambdas));

  const Outcome<Problem> built = construct_mirror_pair(p3p, solution, lambdas);
  if (p3p.image_kind != ImageKind::bearings && !((s.R * axis).z() > 0)) {
    // The camera sees the plane's normal (the direction of every new point) behind it.
    CHECK(built.error.status == Status::invalid_input);
    CHECK(built.error.message.find("lambdas[0]") != std::string::npos);
    return false;
  }
  const Problem out = require_ok(built);
  const size_t n = 3 + lambdas.size();
  REQUIRE(out.object_points.size() == n);
  REQUIRE(out.image_kind == p3p.image_kind);
  for (int i = 0; i < 3; ++i) CHECK(out.object_points[i] == p3p.object_points[i]);
  if (p3p.image_kind == ImageKind::bearings) {
    REQUIRE(out.bearings.size() == n);
    CHECK(out.image_points.empty());
    for (int i = 0; i < 3; ++i) CHECK(out.bearings[i] == p3p.bearings[i]);
  } else {
    REQUIRE(out.image_points.size() == n);
    CHECK(out.bearings.empty());
    for (int i = 0; i < 3; ++i) CHECK(out.image_points[i] == p3p.image_points[i]);
  }

  const std::vector<Vec3> rays = rays_of(out);
  double scale = 0;
  for (const Vec3& P : out.object_points) scale = std::max(scale, (P - O).norm());
  for (size_t k = 0; k < lambdas.size(); ++k) {
    const Vec3& Mk = out.object_points[3 + k];
    INFO("new point " << 3 + k << " = " << describe(Mk));
    // On the line O O', at the parameter asked for.
    CHECK((Mk - (O + lambdas[k] * axis)).norm() <= 1e-12 * scale);
    CHECK((Mk - O).cross(axis).norm() <= 1e-12 * (Mk - O).norm() * axis.norm());
    // Its image coincides with every other new image (parallel rays, same direction).
    for (size_t j = 0; j < k; ++j) {
      const Vec3 &a = rays[3 + j], &b = rays[3 + k];
      CHECK(a.cross(b).norm() <= 1e-12 * a.norm() * b.norm());
      CHECK(a.dot(b) > 0);
    }
  }
  // Both members of the pair fit every point, in front of the camera.
  const double res = ray_angle_residual(out.object_points, rays, s.R, s.t);
  const double res_mirror = ray_angle_residual(out.object_points, rays, twin.R, twin.t);
  INFO("residuals " << res << " and " << res_mirror);
  CHECK(res < 1e-9);
  CHECK(res_mirror < 1e-9);
  CHECK(all_in_front(out.object_points, rays, s.R, s.t));
  CHECK(all_in_front(out.object_points, rays, twin.R, twin.t));
  CHECK(twin.R.determinant() < 0);

  // solve() of the new problem (n >= 4): the pair is among its Def 3 solutions, linked by
  // mirror_of and reported as Result 3's mirror pair; for n >= 5 it is the whole set.
  const Result all = require_ok(solve(out));
  const auto same = [&](const PoseSolution& a, const Pose& b) {
    return rotation_error(a.R, b.R) <= 1e-7 && (a.center + b.R.transpose() * b.t).norm() <= 1e-7 * scale;
  };
  int i = -1, j = -1;
  for (int k = 0; k < all.orthogonal.count(); ++k) {
    if (same(all.orthogonal.solutions[k], Pose{s.R, s.t})) i = k;
    if (same(all.orthogonal.solutions[k], twin)) j = k;
  }
  INFO("solve(): " << all.orthogonal.count() << " Def 3 solutions; the pair at " << i << ", " << j);
  REQUIRE(i >= 0);
  REQUIRE(j >= 0);
  CHECK(all.orthogonal.solutions[i].det == 1);
  CHECK(all.orthogonal.solutions[j].det == -1);
  CHECK(all.orthogonal.solutions[i].mirror_of == j);
  CHECK(all.orthogonal.solutions[j].mirror_of == i);
  REQUIRE(all.mirror_pair.has_value());
  CHECK(all.mirror_pair->orthogonal[0] == i);
  CHECK(all.mirror_pair->orthogonal[1] == j);
  if (lambdas.size() >= 2) {
    CHECK(all.orthogonal.count() == 2);
    CHECK(all.mirror_pair->only_solutions);
  }
  // Its indices point only into sets the result holds (fuzzing found rotation 0 without Def 2).
  for (const auto& [rotation, orthogonal] : {std::pair{false, true}, std::pair{true, false}}) {
    Options o;
    o.rotation = rotation;
    o.orthogonal = orthogonal;
    const Result some = require_ok(solve(out, o));
    REQUIRE(some.mirror_pair.has_value());
    CHECK((some.mirror_pair->rotation >= 0) == rotation);
    CHECK((some.mirror_pair->orthogonal[0] >= 0 && some.mirror_pair->orthogonal[1] >= 0) == orthogonal);
  }
  return true;
}

// Random P3P problems with two or more rotation solutions, in all three image kinds: Theorem 3
// constructions (bearings) and Lambda Twist samples (normalized and pixels).
std::vector<Problem> random_p3p_problems(Rng& rng) {
  std::vector<Problem> out;
  for (int k = 0; k < 6; ++k) {
    const std::array<Vec3, 3> M = random_triangle(rng, k % 2 == 0);
    const double h = std::sqrt(std::max(theorem3_hmin2(M), 0.0)) * rng.uniform(1.1, 2.0) + 0.2;
    const Theorem3Construction c = require_ok(construct_theorem3(M, h));
    out.push_back(bearing_problem(c.object_points, c.bearings));
  }
  int normalized = 0, pixels = 0;
  while (normalized < 6 || pixels < 6) {
    const P3PSample s = lambda_twist_sample(rng);
    Problem p = normalized_problem(s);
    const Outcome<Result> r = solve(p);
    if (!r.ok() || r.value.rotation.count() < 2) continue;
    if (normalized < 6) {
      out.push_back(p);
      ++normalized;
      continue;
    }
    p.image_kind = ImageKind::pixels;
    p.intrinsics = Intrinsics{800, 780, 320, 240, 0.5};
    for (Vec2& q : p.image_points)
      q = Vec2(p.intrinsics.fx * q.x() + p.intrinsics.skew * q.y() + p.intrinsics.cx, p.intrinsics.fy * q.y() + p.intrinsics.cy);
    if (!solve(p).ok() || solve(p).value.rotation.count() < 2) continue;
    out.push_back(p);
    ++pixels;
  }
  return out;
}

}  // namespace

TEST_CASE("construct_mirror_pair: both members of the pair fit every point (n = 4 and 5)", "[mirror]") {
  Rng rng("construct_mirror_pair: both members of the pair fit every point (n = 4 and 5)");
  int built = 0, refused = 0;
  for (const Problem& p : random_p3p_problems(rng)) {
    const int count = require_ok(solve(p)).rotation.count();
    for (int s = 0; s < count; ++s) {
      const double l1 = random_lambda(rng);
      double l2;
      do { l2 = random_lambda(rng); } while (std::abs(l2 - l1) < 0.05);
      for (const std::vector<double>& lambdas : {std::vector<double>{l1}, std::vector<double>{l1, l2}}) {
        if (check_construction(p, s, lambdas)) ++built;
        else ++refused;
      }
    }
  }
  INFO("built " << built << ", refused (normal behind the camera) " << refused);
  CHECK(built >= 40);
}

TEST_CASE("construct_mirror_pair: a camera that sees the normal behind it", "[mirror]") {
  // O above the plane z = 0, looking almost horizontally: the triangle is in front, the
  // direction towards the plane (the normal) behind.
  const std::array<Vec3, 3> M{Vec3(10, -1, 0), Vec3(10, 1, 0), Vec3(12, 0.3, 0)};
  const Vec3 O(0, 0, 1);
  const Vec3 z = Vec3(1, 0, 0.1).normalized(), x = Vec3(0, 1, 0).cross(z).normalized(), y = z.cross(x);
  Mat3 R;
  R.row(0) = x;
  R.row(1) = y;
  R.row(2) = z;
  Problem p = bearing_problem(M, bearings_from(M, R, O));
  const Result r = require_ok(solve(p));
  int truth = -1;
  for (int s = 0; s < r.rotation.count(); ++s)
    if ((r.rotation.solutions[s].center - O).norm() < 1e-9) truth = s;
  REQUIRE(truth >= 0);

  // Bearings may point backwards: the construction works and both fit.
  CHECK(check_construction(p, truth, {0.3, 0.8}));

  // Normalized images cannot show a point behind the camera.
  Problem q;
  q.image_kind = ImageKind::normalized;
  q.object_points = p.object_points;
  for (const Vec3& b : p.bearings) q.image_points.emplace_back(b.x() / b.z(), b.y() / b.z());
  const Outcome<Problem> o = construct_mirror_pair(q, truth, {0.3, 0.8});
  CHECK(o.error.status == Status::invalid_input);
  CHECK(o.error.message.find("lambdas[0] = 0.29999999999999999") != std::string::npos);
  CHECK(o.error.message.find("depth") != std::string::npos);
}

TEST_CASE("construct_mirror_pair: bad input", "[mirror]") {
  Rng rng("construct_mirror_pair: bad input");
  const std::array<Vec3, 3> M = random_triangle(rng, true);
  const double h = std::sqrt(std::max(theorem3_hmin2(M), 0.0)) * 1.5 + 0.2;
  const Theorem3Construction c = require_ok(construct_theorem3(M, h));
  const Problem p = bearing_problem(c.object_points, c.bearings);
  REQUIRE(require_ok(solve(p)).rotation.count() == 4);

  SECTION("solution out of range says how many there are") {
    for (int s : {-1, 4, 100}) {
      const Outcome<Problem> o = construct_mirror_pair(p, s, {0.3});
      CHECK(o.error.status == Status::invalid_input);
      CHECK(o.error.message.find("4 rotation solutions") != std::string::npos);
    }
  }
  SECTION("n must be 3") {
    Problem q = require_ok(construct_mirror_pair(p, 0, {0.3}));
    const Outcome<Problem> o = construct_mirror_pair(q, 0, {0.7});
    CHECK(o.error.status == Status::invalid_count);
    CHECK(o.error.message.find("got 4") != std::string::npos);
    Problem two = p;
    two.object_points.pop_back();
    two.bearings.pop_back();
    CHECK(construct_mirror_pair(two, 0, {0.3}).error.status == Status::invalid_count);
  }
  SECTION("lambdas: empty, not finite, 0, 1, outside (0, 1), 1/2, duplicates") {
    CHECK(construct_mirror_pair(p, 0, {}).error.status == Status::invalid_input);
    const Outcome<Problem> nan = construct_mirror_pair(p, 0, {0.3, std::nan("")});
    CHECK(nan.error.status == Status::not_finite);
    CHECK(nan.error.message.find("lambdas[1] is NaN") != std::string::npos);
    CHECK(construct_mirror_pair(p, 0, {INFINITY}).error.status == Status::not_finite);
    for (double l : {0.0, 1.0, -0.5, 1.5, 0.5}) {
      const Outcome<Problem> o = construct_mirror_pair(p, 0, {0.3, l});
      INFO("lambda " << l << ": " << o.error.message);
      CHECK(o.error.status == Status::invalid_input);
      CHECK(o.error.message.find("lambdas[1]") != std::string::npos);
    }
    const Outcome<Problem> dup = construct_mirror_pair(p, 0, {0.3, 0.7, 0.3});
    CHECK(dup.error.status == Status::invalid_input);
    CHECK(dup.error.message.find("lambdas[2]") != std::string::npos);
    CHECK(dup.error.message.find("lambdas[0]") != std::string::npos);
  }
  SECTION("a new point within tolerance of the plane M1M2M3") {
    // O straight above M1 (on the danger cylinder, so the solver's centre is only good to ~1e-7):
    // the line O O' passes (nearly) through M1 at lambda = 1/2.
    const Vec3 O = c.object_points[0] + h * unit_normal(c.object_points);
    const Mat3 R = rng.rotation();
    const Problem q = bearing_problem(c.object_points, bearings_from(c.object_points, R, O));
    const Result r = require_ok(solve(q));
    int truth = -1;
    for (int s = 0; s < r.rotation.count(); ++s)
      if ((r.rotation.solutions[s].center - O).norm() < 1e-5 * O.norm()) truth = s;
    REQUIRE(truth >= 0);
    const Outcome<Problem> o = construct_mirror_pair(q, truth, {0.3, 0.5 + 1e-13});
    CHECK(o.error.status == Status::invalid_input);
    CHECK(o.error.message.find("lambdas[1]") != std::string::npos);
    CHECK(o.error.message.find("plane") != std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Theorem 4's P4P bound of 5, attained. The numbers of examples/p4p_five.jsonl (found by
// bench/p4p_five_search.cpp), copied: the triangle M1 = 0, M2 = (1, 0, 0), M3 = (a, b, 0); the
// true camera at O = G + h n over the orthocentre G, looking down the normal (R = diag(1, -1, -1));
// M4 = O + lambda (O' - O), below the plane.
namespace {

const std::vector<Vec3> kFiveM{
    Vec3(0, 0, 0),
    Vec3(1, 0, 0),
    Vec3(-0.85827339207460651, 1.0059709046994358, 0),
    Vec3(-0.8582733920746084, -1.5854400958985846, -1.5879141993889077),
};
const std::vector<Vec3> kFiveBearings{
    Vec3(0.8582733920746084, -1.5854400958985846, 2.5873733649348907),
    Vec3(1.8582733920746084, -1.5854400958985846, 2.5873733649348907),
    Vec3(1.8873791418627661e-15, -2.5914110005980202, 2.5873733649348907),
    Vec3(0, 0, 4.1752875643237983),
};

// The largest ray angle of a pose over all points, or pi when a point is behind it.
double own_residual(const std::vector<Vec3>& M, const std::vector<Vec3>& rays, const Mat3& R, const Vec3& t) {
  double worst = 0;
  for (size_t i = 0; i < M.size(); ++i) {
    const Vec3 P = R * M[i] + t;
    if (!(P.dot(rays[i]) > 0)) return M_PI;
    worst = std::max(worst, angle_of(P, rays[i]));
  }
  return worst;
}

// How many of the 8 Def 3 candidates of the triple M1 M2 M3 fit all the points, each checked
// here: orthogonal R with the stated det, every ray within 1e-9, in front; the misfits must be
// clear-cut (above 1e-4), the fitting centres distinct, exactly one pair fitting both members,
// with M4 on the segment between its centres; and the fitting distances X_i = |R M_i + t|
// satisfy (2.1) for all six pairs. Returns the fitting candidates' dets.
std::vector<int> five_solution_checks(const std::vector<Vec3>& M, const std::vector<Vec3>& rays) {
  Problem triple;
  triple.image_kind = ImageKind::bearings;
  triple.object_points.assign(M.begin(), M.begin() + 3);
  triple.bearings.assign(rays.begin(), rays.begin() + 3);
  const Result r = require_ok(solve(triple));
  REQUIRE(r.orthogonal.count() == 8);
  std::vector<bool> fits;
  std::vector<int> dets;
  std::vector<Vec3> centres;
  for (const PoseSolution& s : r.orthogonal.solutions) {
    CHECK((s.R.transpose() * s.R - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(std::abs(s.R.determinant() - s.det) < 1e-12);
    const double res = own_residual(M, rays, s.R, s.t);
    INFO("candidate det " << s.det << ", centre " << describe(Vec3(-s.R.transpose() * s.t)) << ": residual " << res);
    CHECK((res <= 1e-9 || res > 1e-4));
    fits.push_back(res <= 1e-9);
    if (!fits.back()) continue;
    dets.push_back(s.det);
    centres.push_back(-s.R.transpose() * s.t);
    for (size_t i = 0; i < M.size(); ++i)
      for (size_t j = i + 1; j < M.size(); ++j) {
        const double Xi = (s.R * M[i] + s.t).norm(), Xj = (s.R * M[j] + s.t).norm();
        const double c = rays[i].normalized().dot(rays[j].normalized()), d2 = (M[i] - M[j]).squaredNorm();
        CHECK(std::abs(Xi * Xi + Xj * Xj - 2 * Xi * Xj * c - d2) <= 1e-9 * (Xi * Xi + Xj * Xj + d2));
      }
  }
  for (size_t a = 0; a < centres.size(); ++a)
    for (size_t b = a + 1; b < centres.size(); ++b) CHECK((centres[a] - centres[b]).norm() > 1e-2);
  int both = 0;
  for (int k = 0; k < r.orthogonal.count(); ++k) {
    const int twin = r.orthogonal.solutions[k].mirror_of;
    REQUIRE(twin >= 0);
    if (k < twin && fits[k] && fits[twin]) {
      ++both;
      const Vec3 O = r.orthogonal.solutions[k].center, O2 = r.orthogonal.solutions[twin].center;
      const Vec3 u = M[3] - O, v = O2 - O;
      CHECK(u.cross(v).norm() <= 1e-9 * u.norm() * v.norm());
      CHECK(u.dot(v) > 0);
      CHECK(u.norm() < v.norm());
    }
  }
  CHECK(both == 1);
  return dets;
}

}  // namespace

TEST_CASE("P4P with 5 solutions: the mirror pair and 3 more candidates fit all four points", "[mirror]") {
  const std::vector<int> dets = five_solution_checks(kFiveM, kFiveBearings);
  CHECK(dets.size() == 5);
  // This one is the w = +Pi/h kind (see below): the true camera, and four reflections.
  CHECK(std::count(dets.begin(), dets.end(), +1) == 1);

  // solve() finds them: 5 under Defs 1 and 3 (Theorem 4's bound), 1 under Def 2.
  Problem p;
  p.image_kind = ImageKind::bearings;
  p.object_points = kFiveM;
  p.bearings = kFiveBearings;
  const Result r = require_ok(solve(p));
  CHECK(r.orthogonal.count() == 5);
  CHECK(r.distance.count() == 5);
  CHECK(r.rotation.count() == 1);
  REQUIRE(r.mirror_pair.has_value());
  CHECK_FALSE(r.mirror_pair->only_solutions);

  // The file holds the same numbers.
  std::ifstream in(std::string(PNPKIT_EXAMPLES_DIR) + "/p4p_five.jsonl");
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  CHECK(line.find("\"id\": \"p4p-five-solutions\"") != std::string::npos);
  std::vector<double> numbers;
  const std::string body = line.substr(line.find("object_points"));
  for (const char* c = body.c_str(); *c;) {
    char* end = nullptr;
    const double x = std::strtod(c, &end);
    if (end != c && ((*c >= '0' && *c <= '9') || *c == '-' || *c == '.')) {
      numbers.push_back(x);
      c = end;
    } else {
      ++c;
    }
  }
  REQUIRE(numbers.size() == 24);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      CHECK(numbers[3 * i + j] == kFiveM[i][j]);
      CHECK(numbers[12 + 3 * i + j] == kFiveBearings[i][j]);
    }
}

// Why it works, and that it works for any triangle without a right angle: in Theorem 3's
// configuration (O = G + h n over the orthocentre G), the swing of M_k about the opposite side has
// tan(phi_k / 2) = (r_k - g_k) / h, and it maps M4 = G + w n onto the ray of m4 iff
// w = -g_k (r_k - g_k) / h (its mirror does iff w = +g_k (r_k - g_k) / h). The product
// g_k (r_k - g_k) = (G - C_k).(M_k - G) is the power Pi of the orthocentre, the same for every
// altitude, so w = -Pi/h gives 4 rotations and the true camera's mirror, w = +Pi/h the pair and
// three reflections, whenever h^2 > |Pi| (M4 between O and O').
TEST_CASE("P4P with 5 solutions over the orthocentre of any non-right triangle", "[mirror]") {
  Rng rng("P4P with 5 solutions over the orthocentre of any non-right triangle");
  int built = 0;
  while (built < 12) {
    const std::array<Vec3, 3> T = random_triangle(rng, built % 2 == 0);
    const Vec3 G = orthocentre_of(T);
    const double Pi = (G - foot_of(T[0], T[1], T[2])).dot(T[0] - G);
    for (int k = 1; k < 3; ++k)  // the identity behind it
      assert_near((G - foot_of(T[k], T[(k + 1) % 3], T[(k + 2) % 3])).dot(T[k] - G), Pi, 1e-12 * std::abs(Pi), "power");
    const double h2 = std::max(theorem3_hmin2(T), std::abs(Pi));
    const double h = std::sqrt(h2) * rng.uniform(1.1, 2.0);
    const Theorem3Construction c = require_ok(construct_theorem3(T, h));
    const Vec3 n = (c.center - c.foot).normalized();
    ++built;
    for (int sign : {-1, +1}) {
      const Vec3 M4 = G + sign * Pi / h * n;
      INFO("triangle " << describe(T[0]) << ", " << describe(T[1]) << ", " << describe(T[2]) << "; h = " << h
                       << ", w = " << sign << " Pi/h, Pi = " << Pi);
      std::vector<Vec3> M(T.begin(), T.end()), rays(c.bearings.begin(), c.bearings.end());
      M.push_back(M4);
      rays.push_back(c.camera.R * (M4 - c.center));
      const std::vector<int> dets = five_solution_checks(M, rays);
      CHECK(dets.size() == 5);
      const int rotations = sign < 0 ? 4 : 1;
      CHECK(std::count(dets.begin(), dets.end(), +1) == rotations);
      Problem p;
      p.image_kind = ImageKind::bearings;
      p.object_points = M;
      p.bearings = rays;
      const Result r = require_ok(solve(p));
      CHECK(r.orthogonal.count() == 5);
      CHECK(r.distance.count() == 5);
      CHECK(r.rotation.count() == rotations);
    }
  }
}
