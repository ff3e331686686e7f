// The depth-ratio system (CN1) of Section 5.2 and its common roots (Quan-Lan's null space).
// Every expected value is computed here from the construction: the true y2 = x2 / x1 for the
// user's rays, with x_i the component of R M_i + t along m_i over |m_i|^2.
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

struct Sample {
  Problem problem;
  std::vector<Vec3> M;   // object points
  std::vector<Vec3> m;   // the rays the user's input stands for
  Mat3 R;
  Vec3 t;
};

// n points in front of a random camera: normalized image points uniform in [-1, 1]^2, depths
// uniform in [1, 10], a rotation uniform on SO(3), a translation uniform in [-10, 10]^3. As
// bearings, each ray is scaled by a random positive factor (bearings are used as given).
Sample random_sample(Rng& rng, int n, ImageKind kind = ImageKind::normalized) {
  Sample s;
  s.R = rng.rotation();
  s.t = Vec3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10));
  s.problem.image_kind = kind;
  for (int i = 0; i < n; ++i) {
    const Vec3 ray(rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0);
    const Vec3 X = rng.uniform(1, 10) * ray;
    s.M.push_back(s.R.transpose() * (X - s.t));
    s.problem.object_points.push_back(s.M.back());
    if (kind == ImageKind::bearings) {
      s.m.push_back(rng.uniform(0.2, 5) * ray);
      s.problem.bearings.push_back(s.m.back());
    } else {
      s.m.push_back(ray);
      s.problem.image_points.push_back(ray.head<2>());
    }
  }
  return s;
}

// x_i for the rays m_i and a pose.
std::vector<double> true_depths(const Sample& s, const Mat3& R, const Vec3& t) {
  std::vector<double> x;
  for (size_t i = 0; i < s.M.size(); ++i) x.push_back((R * s.M[i] + t).dot(s.m[i]) / s.m[i].squaredNorm());
  return x;
}

// |p(y)| over sum_j |c_j| |y|^j: the residual relative to the size of the terms.
double relative_residual(const std::array<double, 5>& c, double y) {
  double value = 0, size = 0, p = 1;
  for (double a : c) {
    value += a * p;
    size += std::abs(a * p);
    p *= y;
  }
  return size > 0 ? std::abs(value) / size : 0;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// The distance to the nearest element of a set, relative to y; infinite when the set is empty.
double nearest(const std::vector<double>& set, double y) {
  double best = INFINITY;
  for (double r : set) best = std::min(best, rel(r, y));
  return best;
}

std::string list(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(17);
  os << "{";
  for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  os << "}";
  return os.str();
}

// The checks every noise-free problem passes: the row count and order, unit max-abs rows, the
// true y2 a root of every row, and a common root.
void check_sample(const Sample& s, const DepthRatioQuartics& q, double y2) {
  const int n = static_cast<int>(s.M.size());
  REQUIRE(static_cast<int>(q.coefficients.size()) == (n - 1) * (n - 2) / 2);
  REQUIRE(q.equations.size() == q.coefficients.size());
  size_t row = 0;
  for (int i = 2; i < n; ++i) CHECK(q.equations[row++] == std::make_pair(i, i));
  for (int i = 2; i < n; ++i)
    for (int j = i + 1; j < n; ++j) CHECK(q.equations[row++] == std::make_pair(i, j));
  for (size_t r = 0; r < q.coefficients.size(); ++r) {
    const auto& c = q.coefficients[r];
    double big = 0;
    for (double a : c) big = std::max(big, std::abs(a));
    INFO("row " << r << " (" << q.equations[r].first << ", " << q.equations[r].second << "), y2 = " << y2);
    CHECK(big == 1.0);
    CHECK(relative_residual(c, y2) < 1e-9);
  }
  const std::vector<double> roots = common_depth_ratios(q);
  INFO("y2 = " << y2 << ", common roots " << list(roots));
  CHECK(nearest(roots, y2) < 1e-8);
  CHECK(std::is_sorted(roots.begin(), roots.end()));
}

TEST_CASE("cn1: random noise-free problems, n = 4, 5, 8", "[cn1]") {
  Rng rng("cn1: random noise-free problems");
  for (int n : {4, 5, 8}) {
    for (ImageKind kind : {ImageKind::normalized, ImageKind::bearings}) {
      for (int trial = 0; trial < 100; ++trial) {
        const Sample s = random_sample(rng, n, kind);
        const Normalized p = require_ok(normalize(s.problem));
        const auto x = true_depths(s, s.R, s.t);
        INFO("n = " << n << ", kind " << static_cast<int>(kind) << ", trial " << trial);
        check_sample(s, require_ok(depth_ratio_quartics(p)), x[1] / x[0]);
      }
    }
  }
}

TEST_CASE("cn1: a distance problem uses unit rays, so its root is X2 / X1", "[cn1]") {
  Rng rng("cn1: distance problems");
  for (int n : {4, 5, 8}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Sample s = random_sample(rng, n);
      DistanceProblem dp;
      dp.distances.resize(n, n);
      dp.ray_angles.resize(n, n);
      std::vector<double> X;
      for (int i = 0; i < n; ++i) X.push_back((s.R * s.M[i] + s.t).norm());
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          dp.distances(i, j) = (s.M[i] - s.M[j]).norm();
          dp.ray_angles(i, j) = i == j ? 0.0 : std::atan2(s.m[i].cross(s.m[j]).norm(), s.m[i].dot(s.m[j]));
        }
      const Normalized p = require_ok(normalize(dp));
      const DepthRatioQuartics q = require_ok(depth_ratio_quartics(p));
      INFO("n = " << n << ", trial " << trial);
      REQUIRE(static_cast<int>(q.coefficients.size()) == (n - 1) * (n - 2) / 2);
      const double y2 = X[1] / X[0];
      for (const auto& c : q.coefficients) CHECK(relative_residual(c, y2) < 1e-9);
      const auto roots = common_depth_ratios(q);
      INFO("X2/X1 = " << y2 << ", common roots " << list(roots));
      CHECK(nearest(roots, y2) < 1e-8);
    }
  }
}

// Result 3's configuration, built here: a camera at O, the plane of M1 M2 M3 in front of it, O'
// the mirror of O across that plane and M4 = O + lambda (O' - O) with 0 < lambda < 1 (then M4 is
// in front of both cameras). The reflected camera fits all four points, with the same distances to
// M1, M2, M3 and hence the same y2; only x4 differs. At that y2 both N_4 and m4.u vanish (OM4 is
// orthogonal to the plane, hence to M1M2), so the (4, 4) quartic has a double root there.
struct MirrorSample {
  Sample s;
  Mat3 R2;  // the reflected camera, det -1
  Vec3 t2;
};

MirrorSample mirror_sample(Rng& rng, double lambda) {
  for (;;) {
    std::vector<Vec3> C;  // camera-frame points, camera at the origin looking along +z
    for (int i = 0; i < 3; ++i) C.push_back(Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(4, 8)));
    const Vec3 nrm = (C[1] - C[0]).cross(C[2] - C[0]).normalized();
    const Vec3 Oprime = 2 * nrm.dot(C[0]) * nrm;
    const Vec3 M4 = lambda * Oprime;
    if (!(M4.z() > 0.5) || (C[1] - C[0]).cross(C[2] - C[0]).norm() < 1) continue;
    C.push_back(M4);
    // Object frame: M = R^T (P - t) for a random pose (R, t), the true camera.
    MirrorSample out;
    out.s.R = rng.rotation();
    out.s.t = Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3));
    out.s.problem.image_kind = ImageKind::normalized;
    for (const Vec3& P : C) {
      out.s.M.push_back(out.s.R.transpose() * (P - out.s.t));
      out.s.m.push_back(P / P.z());
      out.s.problem.object_points.push_back(out.s.M.back());
      out.s.problem.image_points.push_back(out.s.m.back().head<2>());
    }
    // The reflected camera, in the first camera's frame: X' = H (P - O') with H = I - 2 n n^T.
    // H (P_i - O') = P_i - O for P_i in the plane (O = 0), so it sees M1, M2, M3 where the first
    // camera does, and M4 = lambda O' at H (M4 - O') = (1 - lambda) O', on the same ray. With
    // P = R M + t and H O' = -O': X' = H R M + H t + O'.
    const Mat3 H = Mat3::Identity() - 2 * nrm * nrm.transpose();
    out.R2 = H * out.s.R;
    out.t2 = H * out.s.t + Oprime;
    return out;
  }
}

TEST_CASE("cn1: a mirror pair (Result 3) shares y2, a common root and a double root of (4, 4)", "[cn1]") {
  Rng rng("cn1: mirror pair");
  for (double lambda : {0.3, 0.7}) {
    for (int trial = 0; trial < 20; ++trial) {
      const MirrorSample ms = mirror_sample(rng, lambda);
      const Sample& s = ms.s;
      INFO("lambda = " << lambda << ", trial " << trial);
      const auto x = true_depths(s, s.R, s.t);
      const auto x2 = true_depths(s, ms.R2, ms.t2);
      // Both poses fit every point with positive depths.
      for (int i = 0; i < 4; ++i) {
        CHECK(x[i] > 0);
        CHECK(x2[i] > 0);
        CHECK((x2[i] * s.m[i] - (ms.R2 * s.M[i] + ms.t2)).norm() <= 1e-12 * x2[i] * s.m[i].norm());
      }
      CHECK(ms.R2.determinant() < 0);
      const double y2 = x[1] / x[0], y2b = x2[1] / x2[0];
      CHECK(rel(y2, y2b) < 1e-12);
      CHECK(rel(x[3], x2[3]) > 1e-3);  // the twins differ in x4
      const Normalized p = require_ok(normalize(s.problem));
      const DepthRatioQuartics q = require_ok(depth_ratio_quartics(p));
      check_sample(s, q, y2);
      // The (4, 4) row (0-based (3, 3), the second single) has a double root at y2.
      REQUIRE(q.equations[1] == std::make_pair(3, 3));
      const auto& c = q.coefficients[1];
      const std::array<double, 5> dc{c[1], 2 * c[2], 3 * c[3], 4 * c[4], 0.0};
      CHECK(relative_residual(dc, y2) < 1e-8);
    }
  }
}

// Two different poses that fit n points: two rotation solutions (R_a, t_a), (R_b, t_b) of a random
// P3P problem, and extra points M on the curve where both cameras see M along one ray:
// R_a (M - O_a) parallel to R_b (M - O_b). With M = O_a + lambda d that needs
// [R_a d, R_b (O_a - O_b), R_b d] = 0, a quadratic cone d^T R_a^T R_b [O_a - O_b]_x d = 0, and
// then lambda from R_a d x (R_b (O_a - O_b) + lambda R_b d) = 0. The P3P solutions come from
// solve() on the triangle; the test checks for itself that both poses fit every point.
struct TwoPoseSample {
  Sample s;
  Mat3 Rb;
  Vec3 tb;
};

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

std::optional<TwoPoseSample> two_pose_sample(Rng& rng, int n) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    TwoPoseSample out;
    out.s = random_sample(rng, 3);
    const Result p3p = require_ok(solve(out.s.problem));
    const auto xa = true_depths(out.s, out.s.R, out.s.t);
    const PoseSolution* other = nullptr;
    for (const PoseSolution& x : p3p.rotation.solutions) {
      const auto xb = true_depths(out.s, x.R, x.t);
      if (rel(xb[1] / xb[0], xa[1] / xa[0]) > 1e-2) other = &x;
    }
    if (!other) continue;
    out.Rb = other->R;
    out.tb = other->t;
    const Mat3& Ra = out.s.R;
    const Vec3 Oa = -Ra.transpose() * out.s.t, Ob = -out.Rb.transpose() * out.tb;
    const Mat3 K0 = Ra.transpose() * out.Rb * skew(Oa - Ob);
    const Mat3 K = (K0 + K0.transpose()) / 2;
    const Vec3 n3 = (out.s.M[1] - out.s.M[0]).cross(out.s.M[2] - out.s.M[0]).normalized();
    const double size = (out.s.M[1] - out.s.M[0]).norm() + (out.s.M[2] - out.s.M[0]).norm();
    for (int tries = 0; tries < 200 && static_cast<int>(out.s.M.size()) < n; ++tries) {
      // d = d0 + tau e on the cone: a tau^2 + 2 b tau + c = 0.
      const Vec3 d0 = Ra.transpose() * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), 1.0);
      const Vec3 e = rng.unit_vector();
      const double a = e.dot(K * e), b = d0.dot(K * e), c = d0.dot(K * d0);
      const double disc = b * b - a * c;
      if (!(disc > 0) || a == 0) continue;
      const double tau = (-b + (rng.uniform(0, 1) < 0.5 ? 1 : -1) * std::sqrt(disc)) / a;
      const Vec3 d = d0 + tau * e;
      const Vec3 c1 = (Ra * d).cross(out.Rb * (Oa - Ob)), c2 = (Ra * d).cross(out.Rb * d);
      const double lambda = -c1.dot(c2) / c2.squaredNorm();
      const Vec3 M = Oa + lambda * d;
      const Vec3 Xa = Ra * M + out.s.t, Xb = out.Rb * M + out.tb;
      if (!(Xa.z() > 0.5) || !(Xb.dot(Xa) > 0) || Xa.norm() > 30) continue;
      if (Xa.head<2>().cwiseAbs().maxCoeff() > 1.5 * Xa.z()) continue;
      if (Xa.cross(Xb).norm() > 1e-12 * Xa.norm() * Xb.norm()) continue;
      if (std::abs(n3.dot(M - out.s.M[0])) < 0.05 * size) continue;  // not coplanar with M1 M2 M3
      bool separate = true;  // and not close to an earlier point or ray
      for (size_t i = 0; i < out.s.M.size(); ++i)
        separate = separate && (M - out.s.M[i]).norm() > 0.05 * size &&
                   (Xa / Xa.z() - out.s.m[i]).norm() > 1e-2;
      if (!separate) continue;
      out.s.M.push_back(M);
      out.s.m.push_back(Xa / Xa.z());
      out.s.problem.object_points.push_back(M);
      out.s.problem.image_points.push_back(out.s.m.back().head<2>());
    }
    if (static_cast<int>(out.s.M.size()) == n) return out;
  }
  return std::nullopt;
}

TEST_CASE("cn1: two poses fit all points: both y2 are common roots (nullity 2)", "[cn1]") {
  Rng rng("cn1: two poses");
  for (int n : {4, 5}) {
    int built = 0;
    for (int trial = 0; trial < 20; ++trial) {
      const auto ts = two_pose_sample(rng, n);
      if (!ts) continue;
      ++built;
      const Sample& s = ts->s;
      const auto xa = true_depths(s, s.R, s.t), xb = true_depths(s, ts->Rb, ts->tb);
      INFO("n = " << n << ", trial " << trial);
      for (int i = 0; i < n; ++i) {
        REQUIRE(xa[i] > 0);
        REQUIRE(xb[i] > 0);
        CHECK((xb[i] * s.m[i] - (ts->Rb * s.M[i] + ts->tb)).norm() <= 1e-9 * xb[i] * s.m[i].norm());
      }
      const double ya = xa[1] / xa[0], yb = xb[1] / xb[0];
      const Normalized p = require_ok(normalize(s.problem));
      const DepthRatioQuartics q = require_ok(depth_ratio_quartics(p));
      check_sample(s, q, ya);
      for (const auto& c : q.coefficients) CHECK(relative_residual(c, yb) < 1e-9);
      const auto roots = common_depth_ratios(q);
      INFO("y2 " << ya << " and " << yb << ", common roots " << list(roots));
      CHECK(nearest(roots, yb) < 1e-8);
    }
    CHECK(built >= 10);
  }
}

TEST_CASE("cn1: n = 3 and other bad input", "[cn1]") {
  Rng rng("cn1: bad input");
  const Sample s = random_sample(rng, 3);
  const Normalized p = require_ok(normalize(s.problem));
  const auto q = depth_ratio_quartics(p);
  CHECK(q.error.status == Status::invalid_count);
  CHECK(!q.error.message.empty());
  Normalized empty;
  CHECK(depth_ratio_quartics(empty).error.status == Status::invalid_count);
  // A hand-made Normalized with n = 4 but no rays and no cosines.
  Normalized broken = require_ok(normalize(random_sample(rng, 4).problem));
  broken.rays.clear();
  broken.cosines.resize(0, 0);
  CHECK(depth_ratio_quartics(broken).error.status == Status::invalid_input);
}

// common_depth_ratios on rows built from known factors, which exercises nullity 1 to 4.
std::array<double, 5> product(const std::vector<double>& roots, const std::vector<double>& extra) {
  std::vector<double> p{1.0};
  auto times = [&p](double a0, double a1) {  // p *= (a0 + a1 y)
    std::vector<double> out(p.size() + 1, 0.0);
    for (size_t i = 0; i < p.size(); ++i) {
      out[i] += a0 * p[i];
      out[i + 1] += a1 * p[i];
    }
    p = out;
  };
  for (double r : roots) times(-r, 1.0);
  // extra: coefficients of a further factor, ascending
  std::vector<double> out(p.size() + extra.size() - 1, 0.0);
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = 0; j < extra.size(); ++j) out[i + j] += p[i] * extra[j];
  std::array<double, 5> c{};
  for (size_t i = 0; i < out.size() && i < 5; ++i) c[i] = out[i];
  double big = 0;
  for (double a : c) big = std::max(big, std::abs(a));
  for (double& a : c) a /= big;
  return c;
}

TEST_CASE("cn1: common roots of hand-built quartics, one to four of them", "[cn1]") {
  Rng rng("cn1: hand-built");
  for (int trial = 0; trial < 50; ++trial) {
    for (int k = 1; k <= 4; ++k) {
      std::vector<double> roots;
      for (int a = 0; a < k; ++a) roots.push_back((rng.uniform(0, 1) < 0.5 ? 1 : -1) * std::exp(rng.uniform(-2, 2)));
      std::sort(roots.begin(), roots.end());
      bool separated = true;
      for (int a = 1; a < k; ++a) separated = separated && rel(roots[a], roots[a - 1]) > 0.05;
      if (!separated) continue;
      for (int m : {3, 6}) {
        // m rows (y - r_1)...(y - r_k) e(y), e random of degree 4 - k: the common roots are the r.
        DepthRatioQuartics q;
        for (int r = 0; r < m; ++r) {
          std::vector<double> extra;
          for (int a = k; a <= 4; ++a) extra.push_back(rng.normal());
          q.coefficients.push_back(product(roots, extra));
          q.equations.emplace_back(2, 2);
        }
        const auto found = common_depth_ratios(q);
        INFO("k = " << k << ", m = " << m << ", roots " << list(roots) << ", found " << list(found));
        REQUIRE(found.size() == roots.size());
        for (size_t a = 0; a < roots.size(); ++a) CHECK(rel(found[a], roots[a]) < 1e-9);
      }
    }
  }
  // A double common root comes out once.
  for (int trial = 0; trial < 20; ++trial) {
    const double r = rng.uniform(0.5, 2);
    DepthRatioQuartics q;
    for (int a = 0; a < 5; ++a) q.coefficients.push_back(product({r, r}, {rng.normal(), rng.normal(), rng.normal()}));
    const auto found = common_depth_ratios(q);
    INFO("double root " << r << ", found " << list(found));
    REQUIRE(found.size() == 1);
    CHECK(rel(found[0], r) < 1e-6);
  }
}

TEST_CASE("cn1: no common root, and the degenerate all-zero system", "[cn1]") {
  Rng rng("cn1: no common root");
  // Distances perturbed by 1e-3: the quartics no longer share a root and C has full rank.
  int empty = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Sample s = random_sample(rng, 5);
    Normalized p = require_ok(normalize(s.problem));
    for (int i = 0; i < 5; ++i)
      for (int j = i + 1; j < 5; ++j) p.distances(i, j) = p.distances(j, i) = p.distances(i, j) * (1 + 1e-3 * rng.normal());
    empty += common_depth_ratios(require_ok(depth_ratio_quartics(p))).empty();
  }
  CHECK(empty == 50);
  DepthRatioQuartics zero;
  zero.coefficients.assign(3, std::array<double, 5>{});
  zero.equations.assign(3, {2, 2});
  CHECK(common_depth_ratios(zero).empty());
  CHECK(common_depth_ratios(DepthRatioQuartics{}).empty());
}

// The two routes for n >= 4 agree: the y2 = x2 / x1 of solve()'s exact pose solutions (Def 2 and
// Def 3; a reflection has the same depths as the pose it reflects, and Def 3 already contains
// Def 2) are exactly the common roots of (CN1). solve() works from P3P candidates of a triple it
// picks and keeps those that fit every point; the roots come from the null space of the
// quartics' coefficients.
void check_routes_agree(const Sample& s, const std::string& what) {
  const Result r = require_ok(solve(s.problem));
  std::vector<double> from_solve;
  for (const auto* set : {&r.rotation.solutions, &r.orthogonal.solutions})
    for (const PoseSolution& x : *set) {
      const auto depth = true_depths(s, x.R, x.t);
      const double y2 = depth[1] / depth[0];
      if (nearest(from_solve, y2) > 1e-7) from_solve.push_back(y2);
    }
  std::sort(from_solve.begin(), from_solve.end());
  const auto roots = common_depth_ratios(require_ok(depth_ratio_quartics(require_ok(normalize(s.problem)))));
  INFO(what << ": solve() y2 " << list(from_solve) << ", common roots " << list(roots) << " ("
            << r.rotation.count() << " rotation, " << r.orthogonal.count() << " orthogonal solutions)");
  CHECK(!from_solve.empty());
  CHECK(roots.size() == from_solve.size());
  for (double y : from_solve) CHECK(nearest(roots, y) < 1e-7);
  for (double y : roots) CHECK(nearest(from_solve, y) < 1e-7);
}

TEST_CASE("cn1: the (CN1) roots are the y2 of solve()'s solutions, n = 4 and 5", "[cn1]") {
  Rng rng("cn1: routes agree");
  for (int n : {4, 5})
    for (int trial = 0; trial < 200; ++trial)
      check_routes_agree(random_sample(rng, n), "n = " + std::to_string(n) + ", trial " + std::to_string(trial));
  Rng two("cn1: routes agree, two poses");
  for (int n : {4, 5}) {
    int built = 0;
    for (int trial = 0; trial < 10; ++trial)
      if (const auto ts = two_pose_sample(two, n)) {
        ++built;
        check_routes_agree(ts->s, "two poses, n = " + std::to_string(n) + ", trial " + std::to_string(trial));
        CHECK(common_depth_ratios(require_ok(depth_ratio_quartics(require_ok(normalize(ts->s.problem))))).size() >= 2);
      }
    CHECK(built >= 5);
  }
  Rng mirror("cn1: routes agree, mirror pair");
  for (double lambda : {0.3, 0.7})
    for (int trial = 0; trial < 10; ++trial) {
      const MirrorSample ms = mirror_sample(mirror, lambda);
      const Result r = require_ok(solve(ms.s.problem));
      // Both twins are Def 3 solutions with one y2.
      int reflections = 0;
      for (const PoseSolution& x : r.orthogonal.solutions) reflections += x.det < 0;
      CHECK(reflections >= 1);
      CHECK(r.mirror_pair.has_value());
      check_routes_agree(ms.s, "mirror pair, lambda " + std::to_string(lambda) + ", trial " + std::to_string(trial));
    }
}

// Not part of [cn1]: prints the singular values of C (m x 5) and of the degree-5 Macaulay matrix
// (rows p_i and y p_i, 6 columns) for random problems like those above: the numbers the rank
// threshold in core/src/depth_ratio_system.cpp is chosen against. C has rank 3 for every n (its
// phantom null vector, explained there); the Macaulay matrix has nullity 1. Run with
// "[cn1-stats]".
TEST_CASE("cn1 stats: singular values of the coefficient matrix", "[cn1-stats][.]") {
  Rng rng("cn1 stats");
  for (int n : {4, 5, 8}) {
    for (ImageKind kind : {ImageKind::normalized, ImageKind::bearings}) {
      double c_fourth = 0, worst_null = 0, least_kept = INFINITY, med_kept = 0;
      std::vector<double> kept;
      for (int trial = 0; trial < 2000; ++trial) {
        const Sample s = random_sample(rng, n, kind);
        auto q = require_ok(depth_ratio_quartics(require_ok(normalize(s.problem))));
        const int m = static_cast<int>(q.coefficients.size());
        // The variable scaling of common_depth_ratios: y = s z, s a power of 2 near the median
        // of (|c0| / |c4|)^(1/4), rows renormalized.
        std::vector<double> logs;
        for (const auto& r : q.coefficients) logs.push_back(std::log2(std::abs(r[0] / r[4])) / 4);
        std::nth_element(logs.begin(), logs.begin() + static_cast<std::ptrdiff_t>(logs.size() / 2), logs.end());
        const double sc = std::ldexp(1.0, static_cast<int>(std::lround(logs[logs.size() / 2])));
        for (auto& r : q.coefficients) {
          double pw = 1, big = 0;
          for (double& c : r) {
            c *= pw;
            pw *= sc;
            big = std::max(big, std::abs(c));
          }
          for (double& c : r) c /= big;
        }
        for (int D : {4, 5}) {
          Eigen::MatrixXd C = Eigen::MatrixXd::Zero(m * (D - 3), D + 1);
          for (int sh = 0; sh < D - 3; ++sh)
            for (int r = 0; r < m; ++r)
              for (int a = 0; a < 5; ++a) C(sh * m + r, sh + a) = q.coefficients[r][a];
          const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C);
          const auto& sv = svd.singularValues();
          if (D == 4) {
            if (sv.size() > 3) c_fourth = std::max(c_fourth, sv[3] / sv[0]);
          } else {
            worst_null = std::max(worst_null, sv[sv.size() - 1] / sv[0]);
            kept.push_back(sv[sv.size() - 2] / sv[0]);
          }
        }
      }
      std::sort(kept.begin(), kept.end());
      least_kept = kept.front();
      med_kept = kept[kept.size() / 2];
      WARN("n = " << n << (kind == ImageKind::bearings ? " bearings" : " normalized")
                  << ": C: largest sigma_4 / sigma_1 " << (n == 4 ? std::string("(3 rows)") : std::to_string(c_fourth)) << "; Macaulay D = 5: largest sigma_6 / sigma_1 "
                  << worst_null << ", sigma_5 / sigma_1 smallest " << least_kept << ", 1st percentile "
                  << kept[kept.size() / 100] << ", median " << med_kept);
    }
  }
}

}  // namespace
