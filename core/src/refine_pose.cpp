// Least-squares refinement of a pose: Levenberg-Marquardt on SO(3) x R^3 (see refine_pose.hpp).
//
// Parameters and update. The step is (w, dt) in R^6, a motion of the camera frame: R <- exp([w]x) R
// (Rodrigues) and t <- exp([w]x) t + dt, so every camera point X = R M + t moves to exp([w]x) X + dt,
// by dX = w x X + dt = [-[X]x | I] (w, dt) to first order: the Jacobian depends on X alone.
//
// Error models (two residuals per point; a point that has no residual is "invalid"):
//   pixels      r = A (x/z - m_x/m_z, y/z - m_y/m_z), A = [[fx, skew], [0, fy]]. This is K applied to
//               the projection of X minus K applied to m_i, in pixels (the cx, cy cancel). With
//               (u, v) = (x/z, y/z), d(u, v) / d(w, dt) is the interaction matrix of visual servoing,
//                 [-u v, 1 + u^2, -v, 1/z, 0, -u/z; -(1 + v^2), u v, u, 0, 1/z, -v/z],
//               and the pixel rows are A times it.
//   normalized  the same with A = I: the error on the normalized image plane.
//   bearings    r = E^T f / h with f = X / |X|, b the unit bearing, E = [e1 e2] an orthonormal basis
//               of the plane orthogonal to b, c = b.f and h = cos(theta/2) = sqrt((1 + c) / 2).
//               To first order r is the tangent-plane residual E^T f; the 1/h makes |r| the chord
//               |f - b| = 2 sin(theta/2), so |r|^2 = 2 (1 - c) increases with the angle all the way to
//               the antipode. (The bare E^T f would vanish again when f = -b: a backward direction
//               would fit a forward bearing perfectly.) Nothing divides by z, so bearings may point
//               backwards. A point exactly antipodal to its bearing gets |r| = 2 and no Jacobian.
// Points behind the camera (pixels, normalized: z <= 0), or at the optical centre (bearings: X = 0),
// have no residual. They are counted, not summed: the iteration compares costs as (number of
// invalid points, sum of squares over the others) lexicographically, so a step that moves a point
// behind the camera is always rejected, and a step that brings one back in front is always taken.
// reprojection_cost reports the pair as one number, adding kInvalidPenalty per invalid point: large,
// finite, and never hiding the real part in rounding inside the iteration.
//
// Iteration. Gauss-Newton normal equations J^T J (6x6) and J^T r accumulated point by point in
// fixed-size types (no heap allocation per iteration), Marquardt's scaling (H + lambda diag(H)) so the
// damping does not depend on units, Nielsen's gain-ratio update of lambda. Every solve of the 6x6
// system counts as an iteration. The iteration stops with converged = true
//   - when every Jacobian column is orthogonal to the residual within 1e-10 (MINPACK's gtol test),
//   - on a small step, its size s = max(|w|, |dt| / max(|t|, object size)) at most 1e-12; on one
//     whose predicted decrease p is at most ftol = 1e-12 of the cost; or on one after which the
//     next step would be both: within 1e-9 (rad, and relative; far below any noise's effect) and
//     gaining at most ftol. The next step is estimated from the rate of the last two, as
//     s_k^2 / s_(k-1) and p_k^2 / p_(k-1), with J^T J fresh at this point and the previous step
//     taken; when convergence is quadratic the rate only improves, so the estimate errs high.
//     Exact data keeps iterating to the small step (its cost is rounding). That step is the last:
//     its pass computes the cost and the residual only, and it is taken unless it raises the cost
//     by more than ftol of it plus rounding (n (1e-10 u)^2, u as for merging below), which is all
//     that a step this short can change;
//   - on an actual relative decrease below ftol.
// Each trial point costs one pass over the points. Two rules keep the passes few and cheap, which
// is what the time goes on at large n:
//   - A step whose predicted decrease is below 1e-6 of the cost is too short to change J^T J
//     noticeably (the pose moves by about 1e-3 of the noise's effect): its pass forms J^T r only and
//     the iteration keeps J^T J, still converging much faster than the noise can be resolved.
//   - For n > 64 a first stage runs on a sample of 32 points spread over the index range by the
//     golden-ratio sequence frac(k / phi) (so no ordering of the input, grid rows or scan lines,
//     lines them up) with ftol = 1e-4: it brings the pose to within a fraction of the sample's noise
//     of the minimum at 32 points' cost a pass; the second stage, on every point, then needs two or
//     three passes. The second stage starts undamped (lambda at its floor, 1e-16): it starts within
//     the sample's noise of the minimum, where Gauss-Newton converges fastest, and a step that fails
//     raises lambda as usual. A first stage that leaves a point behind the camera is discarded.
// The residual (largest ray angle) is found in the last pass by a key that orders the angles,
// sin^2 theta forwards and 2 - sin^2 theta backwards, and one atan2 at the largest.
//
// Merging in least_squares. Two refinements reach the same minimum when neither is distinguishable
// from the other by the error: with dR = R_b R_a^T, Delta = (log dR, t_b - dR t_a) (the motion from
// one to the other in the step's coordinates) and H the Gauss-Newton matrix,
// Delta^T H Delta is the cost increase the quadratic model predicts for moving from one to the other.
// They merge when that (at both ends) and the difference of their costs are below
//   1e-6 sigma^2 + n (1e-10 u)^2,   sigma^2 = cost / max(1, 2n - 6),
// i.e. they are 1e-3 standard deviations of the noise apart (sigma^2 being the usual estimate of the
// noise variance), or rounding apart for exact data (u = max(fx, fy) in pixels, 1 otherwise). The
// quadratic model is trusted only nearby: poses more than 0.01 rad or 1% of the scene scale apart
// are never merged. This scales with the noise and with the conditioning of the problem. A fixed
// 1e-9 on rotations and centres would not: along the flat directions of a poorly conditioned
// minimum the stopping tests leave copies further apart than that (1e-5 for some spurious P3P
// minima of the image error in the tests), and it ignores how far apart the noise makes poses
// indistinguishable.
#include "refine_pose.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "geometry.hpp"

namespace pnpkit::refine {

namespace {

using Vec2 = Eigen::Vector2d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

constexpr double kInvalidPenalty = 1e20;  // per point behind the camera, in squared residual units
constexpr double kXTol = 1e-12;           // step: radians, and relative to the translation scale
constexpr double kXTolNext = 1e-9;        // the estimated next step after the last one
constexpr double kFTol = 1e-12;           // relative decrease of the cost
constexpr double kGTol = 1e-10;           // cosine between the residual and a Jacobian column
constexpr double kKeepHessian = 1e-6;     // relative predicted decrease of a step that keeps J^T J
constexpr int kSamplePoints = 32;         // the first stage's points, for n > 2 kSamplePoints
constexpr double kSampleFTol = 1e-4;      // the first stage's ftol
constexpr double kLambdaFloor = 1e-16;    // the smallest damping
constexpr double kMergeSigmas2 = 1e-6;    // (1e-3 sigma)^2
constexpr double kRounding = 1e-10;       // relative residual treated as rounding for exact data
constexpr double kMergeLocal = 1e-2;      // trust radius of the quadratic model, rad and relative

struct Cost {
  int invalid = 0;  // points without a residual
  double sum = 0;   // sum of squared residuals over the others
  double total() const { return sum + invalid * kInvalidPenalty; }
};

// a is strictly better than b. A non-finite sum is worse than any finite one.
bool better(const Cost& a, const Cost& b) {
  if (a.invalid != b.invalid) return a.invalid < b.invalid;
  if (!std::isfinite(a.sum)) return false;
  if (!std::isfinite(b.sum)) return true;
  return a.sum < b.sum;
}

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Rodrigues: exp([w]x) = I + (sin th / th) W + ((1 - cos th) / th^2) W^2.
Mat3 exp_so3(const Vec3& w) {
  const double th2 = w.squaredNorm();
  double a, b;
  if (th2 < 1e-8) {  // Taylor series, truncated after th^4 (the next term is below 1e-24)
    a = 1 - th2 / 6 + th2 * th2 / 120;
    b = 0.5 - th2 / 24 + th2 * th2 / 720;
  } else {
    const double th = std::sqrt(th2);
    a = std::sin(th) / th;
    b = (1 - std::cos(th)) / th2;
  }
  const Mat3 W = skew(w);
  return Mat3::Identity() + a * W + b * (W * W);
}

// The rotation vector of a rotation by at most kMergeLocal-ish angles; exact enough for any angle
// below pi / 2 (only used to compare nearby poses).
Vec3 log_so3_small(const Mat3& R) {
  const Vec3 v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(th) axis
  const double s = 0.5 * v.norm();
  const double c = 0.5 * (R.trace() - 1);
  const double th = std::atan2(s, c);
  if (s < 1e-12) return 0.5 * v;  // sin th ~ th
  return (th / s) * 0.5 * v;
}

// The nearest rotation (polar factor). Requires det M > 0 for a det +1 answer.
Mat3 project_to_so3(const Mat3& M) {
  const Eigen::JacobiSVD<Mat3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {  // only when det M <= 0 to rounding
    Mat3 U = svd.matrixU();
    U.col(2) = -U.col(2);
    R = U * svd.matrixV().transpose();
  }
  return R;
}

// An orthonormal basis (rows of the result) of the plane orthogonal to the unit vector b.
Mat23 tangent_basis(const Vec3& b) {
  int k = 0;
  const Vec3 a = b.cwiseAbs();
  if (a.y() < a[k]) k = 1;
  if (a.z() < a[k]) k = 2;
  const Vec3 e1 = b.cross(Vec3::Unit(k)).normalized();
  const Vec3 e2 = b.cross(e1);
  Mat23 E;
  E.row(0) = e1.transpose();
  E.row(1) = e2.transpose();
  return E;
}

struct Model {
  const Normalized* p = nullptr;
  int n = 0;  // 0 when p has no object points
  ImageKind kind = ImageKind::normalized;
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();  // pixels: [[fx, skew], [0, fy]]
  double scale = 1;                                 // object size, for the step and merge tests
  double unit = 1;                                  // size of a residual: max(fx, fy) in pixels
  double rounding = 0;                              // n (kRounding unit)^2: a cost that is rounding
  double isotropic = 0;                             // images with A^T A = isotropic I (> 0), else 0
  std::vector<Vec2> observed;                       // pixels, normalized: m_i on the plane z = 1
};

Model make_model(const Normalized& p) {
  Model m;
  m.p = &p;
  m.kind = p.image_kind;
  size_t n = p.has_points ? std::min(p.object_points.size(), p.rays.size()) : 0;
  if (m.kind == ImageKind::bearings) n = std::min(n, p.bearings.size());
  m.n = static_cast<int>(n);
  if (m.kind == ImageKind::pixels) {
    m.A << p.intrinsics.fx, p.intrinsics.skew, 0, p.intrinsics.fy;
    m.unit = std::max(p.intrinsics.fx, p.intrinsics.fy);
  }
  if (m.n > 0) {
    Vec3 centroid = Vec3::Zero();
    for (int i = 0; i < m.n; ++i) centroid += p.object_points[i];
    centroid /= m.n;
    double size2 = 0;
    for (int i = 0; i < m.n; ++i) size2 = std::max(size2, (p.object_points[i] - centroid).squaredNorm());
    if (const double size = std::sqrt(size2); size > 0 && std::isfinite(size)) m.scale = size;
  }
  m.rounding = m.n * (kRounding * m.unit) * (kRounding * m.unit);
  if (m.kind != ImageKind::bearings && m.A(0, 1) == 0 && m.A(0, 0) == m.A(1, 1)) m.isotropic = m.A(0, 0) * m.A(0, 0);
  if (m.kind != ImageKind::bearings) {
    m.observed.resize(n);
    for (size_t i = 0; i < n; ++i) m.observed[i] = p.rays[i].head<2>() * (1 / p.rays[i].z());  // z is 1 from normalize
  }
  return m;
}

// The points a pass visits: index[0..count), or 0..count-1 without an index.
struct Points {
  const int* index = nullptr;
  int count = 0;
  int operator[](int k) const { return index ? index[k] : k; }
};

// The first stage's sample (see the header comment); count 0 where there is none.
struct Sample {
  std::array<int, kSamplePoints> index{};
  int count = 0;
  explicit Sample(int n) {
    if (n <= 2 * kSamplePoints) return;
    const double inverse_phi = 0.6180339887498949;
    for (int k = 0; k < kSamplePoints; ++k) {
      const double f = k * inverse_phi - std::floor(k * inverse_phi);
      index[k] = std::min(n - 1, static_cast<int>(f * n));
    }
    count = kSamplePoints;
  }
  Points points() const { return {index.data(), count}; }
};

// The Jacobian of a point's two residuals in (w, dt), row by row.
struct Rows {
  double j0[6], j1[6];
};

// The bearing residual of point i at camera point X and, with kJacobian, its Jacobian. Returns false
// at the optical centre, where the point has no residual.
template <bool kJacobian>
bool bearing_residual(const Model& m, int i, const Vec3& X, Vec2& r, Rows& J) {
  const double rho = X.norm();
  if (!(rho > 0) || !std::isfinite(rho)) return false;
  const Vec3 f = X / rho;
  const Vec3& b = m.p->bearings[i];
  const Mat23 E = tangent_basis(b);
  const Vec2 s = E * f;  // |s| = sin(theta)
  const double h2 = 0.5 * (1 + b.dot(f));
  if (!(h2 > 1e-12)) {  // within 2e-6 rad of the antipode: |r| = 2, and no pull either way
    const double sn = s.norm();
    r = sn > 0 ? Vec2((2 / sn) * s) : Vec2(2, 0);
    if (kJacobian) J = Rows{};
    return true;
  }
  const double h = std::sqrt(h2);
  r = s / h;
  if (!kJacobian) return true;
  // d(s / h) / df = E / h - s b^T / (4 h^3), and df / dX = (I - f f^T) / rho.
  const Mat23 dr_df = E / h - (s * b.transpose()) / (4 * h * h2);
  const Mat23 B = dr_df * ((Mat3::Identity() - f * f.transpose()) / rho);
  double* rows[2] = {J.j0, J.j1};
  for (int k = 0; k < 2; ++k) {  // dX = w x X + dt
    const Vec3 dw = X.cross(B.row(k).transpose());
    for (int c = 0; c < 3; ++c) {
      rows[k][c] = dw[c];
      rows[k][3 + c] = B(k, c);
    }
  }
  return true;
}

// The residual r of point i at camera point X and, with kJacobian, its Jacobian in (w, dt). Returns
// false when the point has no residual (behind the camera, or at the optical centre for bearings).
// Inline and in plain doubles for images: this is most of a pass's time.
template <bool kJacobian>
inline bool point_residual(const Model& m, int i, const Vec3& X, Vec2& r, Rows& J) {
  if (m.kind == ImageKind::bearings) return bearing_residual<kJacobian>(m, i, X, r, J);
  const double z = X.z();
  if (!(z > 0)) return false;
  const double inverse_z = 1 / z;
  const double u = X.x() * inverse_z, v = X.y() * inverse_z;
  const double a = m.A(0, 0), skew = m.A(0, 1), c = m.A(1, 1);  // A is upper triangular
  const double eu = u - m.observed[i].x(), ev = v - m.observed[i].y();
  r = Vec2(a * eu + skew * ev, c * ev);
  if (kJacobian) {
    // A times the interaction matrix.
    const double uv = u * v;
    const double L0[6] = {-uv, 1 + u * u, -v, inverse_z, 0, -u * inverse_z};
    const double L1[6] = {-(1 + v * v), uv, u, 0, inverse_z, -v * inverse_z};
    for (int k = 0; k < 6; ++k) {
      J.j0[k] = a * L0[k] + skew * L1[k];
      J.j1[k] = c * L1[k];
    }
  }
  return true;
}

// What one pass over the points computes besides the cost.
enum class Need { cost, residual, gradient, hessian };

struct Pass {
  Cost cost;
  Mat6 H = Mat6::Zero();  // the Gauss-Newton matrix J^T J (Need::hessian)
  Vec6 g = Vec6::Zero();  // the gradient J^T r (Need::gradient and Need::hessian)
  int worst = -1;         // the point with the largest ray angle (Need::residual)
};

// evaluate's gradient and Hessian passes for images with A^T A = c I (normalized points, or pixels
// with fx = fy and no skew), in closed form: with e = (u, v) - m_i on the plane z = 1 and L0, L1 the
// interaction matrix's rows, r^T r = c e^T e, J^T r = c L^T e and J^T J = c (L0^T L0 + L1^T L1), whose
// 21 entries, with rho = u^2 + v^2 and q = 1 / z, are
//   (w, w)   [u^2 v^2 + (1 + v^2)^2, -u v (2 + rho), -u; ., (1 + u^2)^2 + u^2 v^2, -v; ., ., rho]
//   (w, dt)  [-u v q, -(1 + v^2) q, v q (1 + rho); (1 + u^2) q, u v q, -u q (1 + rho); -v q, u q, 0]
//   (dt, dt) [q^2, 0, -u q^2; ., q^2, -v q^2; ., ., rho q^2]
// so a point costs 17 sums instead of the 21 products of pairs of J's 12 entries.
template <bool kHessian>
Pass isotropic_pass(const Model& m, Points points, const Mat3& R, const Vec3& t) {
  double sum = 0, g0 = 0, g1 = 0, g2 = 0, g3 = 0, g4 = 0, g5 = 0;
  double ww00 = 0, ww01 = 0, ww11 = 0, su = 0, sv = 0, srho = 0;  // the (w, w) block's sums
  double uvq = 0, q_1vv = 0, q_1uu = 0, vq_1rho = 0, uq_1rho = 0, sqv = 0, squ = 0;
  double qq = 0, uqq = 0, vqq = 0, rhoqq = 0;
  int invalid = 0;
  for (int k = 0; k < points.count; ++k) {
    const int i = points[k];
    const Vec3 X = R * m.p->object_points[i] + t;
    if (!(X.z() > 0)) {
      ++invalid;
      continue;
    }
    const double q = 1 / X.z();
    const double u = X.x() * q, v = X.y() * q;
    const double eu = u - m.observed[i].x(), ev = v - m.observed[i].y();
    sum += eu * eu + ev * ev;
    const double uu = u * u, vv = v * v, uv = u * v, rho = uu + vv;
    const double one_uu = 1 + uu, one_vv = 1 + vv, uq = u * q, vq = v * q;
    g0 -= uv * eu + one_vv * ev;
    g1 += one_uu * eu + uv * ev;
    g2 += u * ev - v * eu;
    g3 += q * eu;
    g4 += q * ev;
    g5 -= uq * eu + vq * ev;
    if constexpr (kHessian) {
      const double one_rho = 1 + rho;
      ww00 += uv * uv + one_vv * one_vv;
      ww01 += uv * (1 + one_rho);
      ww11 += one_uu * one_uu + uv * uv;
      su += u;
      sv += v;
      srho += rho;
      uvq += uv * q;
      q_1vv += one_vv * q;
      q_1uu += one_uu * q;
      vq_1rho += vq * one_rho;
      uq_1rho += uq * one_rho;
      sqv += vq;
      squ += uq;
      qq += q * q;
      uqq += uq * q;
      vqq += vq * q;
      rhoqq += rho * (q * q);
    }
  }
  const double c = m.isotropic;
  Pass out;
  out.cost = {invalid, c * sum};
  out.g << c * g0, c * g1, c * g2, c * g3, c * g4, c * g5;
  if constexpr (kHessian) {
    out.H << ww00, -ww01, -su, -uvq, -q_1vv, vq_1rho,  //
        -ww01, ww11, -sv, q_1uu, uvq, -uq_1rho,        //
        -su, -sv, srho, -sqv, squ, 0,                  //
        -uvq, q_1uu, -sqv, qq, 0, -uqq,                //
        -q_1vv, uvq, squ, 0, qq, -vqq,                 //
        vq_1rho, -uq_1rho, 0, -uqq, -vqq, rhoqq;
    out.H *= c;
  }
  return out;
}

template <Need kNeed>
Pass evaluate(const Model& m, Points points, const Mat3& R, const Vec3& t) {
  constexpr bool kJacobian = kNeed == Need::gradient || kNeed == Need::hessian;
  if constexpr (kJacobian)
    if (m.isotropic > 0) return isotropic_pass<kNeed == Need::hessian>(m, points, R, t);
  Pass out;
  double worst_num = -1, worst_den = 1;  // the largest key so far, as a fraction
  // Plain local sums, J^T J's upper triangle column by column: the compiler keeps them out of
  // memory that the loop's loads could alias.
  double sum = 0, g[6] = {}, H[21] = {};
  int invalid = 0;
  Vec2 r;
  Rows J;
  for (int k = 0; k < points.count; ++k) {
    const int i = points[k];
    const Vec3 X = R * m.p->object_points[i] + t;
    if constexpr (kNeed == Need::residual) {
      // Orders the angles as atan2 does, without one: the key sin^2 = |m x X|^2 / d forwards and
      // 2 - sin^2 backwards, d = |m|^2 |X|^2, compared as fractions num / d without a division; a
      // NaN stays the worst.
      const Vec3& ray = m.p->rays[i];
      double d = ray.squaredNorm() * X.squaredNorm();
      const double cross2 = ray.cross(X).squaredNorm();
      double num = ray.dot(X) >= 0 ? cross2 : 2 * d - cross2;
      if (!(d > 0) && !std::isnan(d)) num = 0, d = 1;  // m or X zero: the key 0
      if (num * worst_den > worst_num * d || std::isnan(num)) {
        worst_num = num;
        worst_den = d;
        out.worst = i;
      }
    }
    if (!point_residual<kJacobian>(m, i, X, r, J)) {
      ++invalid;
      continue;
    }
    sum += r.x() * r.x() + r.y() * r.y();
    if constexpr (kJacobian) {
      for (int a = 0; a < 6; ++a) g[a] += J.j0[a] * r.x() + J.j1[a] * r.y();
      if constexpr (kNeed == Need::hessian) {
        int e = 0;
        for (int b = 0; b < 6; ++b)
          for (int a = 0; a <= b; ++a, ++e) H[e] += J.j0[a] * J.j0[b] + J.j1[a] * J.j1[b];
      }
    }
  }
  out.cost = {invalid, sum};
  if constexpr (kJacobian)
    for (int a = 0; a < 6; ++a) out.g[a] = g[a];
  if constexpr (kNeed == Need::hessian) {
    int e = 0;
    for (int b = 0; b < 6; ++b)
      for (int a = 0; a <= b; ++a, ++e) out.H(a, b) = out.H(b, a) = H[e];
  }
  return out;
}

Points all_points(const Model& m) { return {nullptr, m.n}; }

// The Levenberg-Marquardt state: the pose, what the last pass found there, and the damping.
struct Search {
  Mat3 R;
  Vec3 t;
  Pass at;                // the cost and g at (R, t); H there or at an earlier point
  bool verified = false;  // at is a Need::residual pass at (R, t), R projected onto SO(3)
  bool fresh = true;      // at.H was computed at (R, t)
  double previous_size = 0, previous_decrease = 0;  // of the step that led to (R, t); 0 if none
  double lambda = 1e-3, nu = 2;
  int iterations = 0;
  bool converged = false;
};

// Iterates on points from s (s.at evaluated on them) for at most budget iterations, stopping as
// the header comment says with tolerance ftol. With take_last, a last step is evaluated and taken
// if it lowers the cost; without, the search stops before it.
void search(const Model& m, Points points, Search& s, int budget, double ftol, bool take_last) {
  for (int used = 0; used < budget;) {
    const Cost& cost = s.at.cost;
    if (cost.sum == 0 && cost.invalid == 0) {  // exact fit
      s.converged = true;
      return;
    }
    Vec6 D = s.at.H.diagonal();
    const double largest = D.maxCoeff();
    if (!(largest > 0) || !std::isfinite(largest)) return;  // no point constrains the pose
    D = D.cwiseMax(1e-12 * largest);
    // Gradient test: every column of J nearly orthogonal to r.
    if ((s.at.g.cwiseAbs().array() / D.cwiseSqrt().array()).maxCoeff() <= kGTol * std::sqrt(cost.sum)) {
      s.converged = true;
      return;
    }

    ++used;
    ++s.iterations;
    Mat6 A = s.at.H;
    A.diagonal() += s.lambda * D;
    const Vec6 step = -A.ldlt().solve(s.at.g);
    if (!step.allFinite()) {
      s.lambda = std::min(s.lambda * s.nu, 1e32);
      s.nu = std::min(s.nu * 2, 1e8);
      s.previous_size = 0;
      continue;
    }
    const Vec3 w = step.head<3>(), dt = step.tail<3>();
    const double size = std::max(w.norm(), dt.norm() / std::max(s.t.norm(), m.scale));
    const double predicted = -s.at.g.dot(step) + s.lambda * step.dot(D.cwiseProduct(step));
    const bool clean = cost.invalid == 0;
    const bool next_negligible = clean && s.fresh && s.previous_size > 0 && s.previous_decrease > 0 &&
                                 size * (size / s.previous_size) <= kXTolNext &&
                                 predicted * (predicted / s.previous_decrease) <= ftol * cost.sum;
    if (size <= kXTol || next_negligible || (clean && predicted <= ftol * cost.sum)) {  // the last step
      s.converged = true;
      if (!take_last) return;
      const Mat3 dR = exp_so3(w);
      const Mat3 R_last = project_to_so3(dR * s.R);
      const Vec3 t_last = dR * s.t + dt;
      const Pass last = evaluate<Need::residual>(m, points, R_last, t_last);
      if (last.cost.invalid == cost.invalid && last.cost.sum <= cost.sum + ftol * cost.sum + m.rounding) {
        s.R = R_last;
        s.t = t_last;
        s.at = last;
        s.verified = true;
      }
      return;
    }
    const Mat3 dR = exp_so3(w);
    const Mat3 R_trial = dR * s.R;
    const Vec3 t_trial = dR * s.t + dt;
    Pass trial;
    const bool keep = clean && predicted <= kKeepHessian * cost.sum;
    if (keep) {
      trial = evaluate<Need::gradient>(m, points, R_trial, t_trial);
      trial.H = s.at.H;
    } else {
      trial = evaluate<Need::hessian>(m, points, R_trial, t_trial);
    }
    if (!better(trial.cost, cost)) {
      s.lambda = std::min(s.lambda * s.nu, 1e32);
      s.nu = std::min(s.nu * 2, 1e8);
      s.previous_size = 0;
      continue;
    }
    const double decrease = cost.sum - trial.cost.sum;
    const bool same_points = trial.cost.invalid == cost.invalid;
    const double rho = (same_points && predicted > 0) ? decrease / predicted : 1.0;
    const bool flat = same_points && decrease <= ftol * cost.sum;
    s.R = R_trial;
    s.t = t_trial;
    s.at = trial;
    s.fresh = !keep;
    s.previous_size = same_points ? size : 0;
    s.previous_decrease = same_points ? predicted : 0;
    const double q = 2 * rho - 1;
    s.lambda = std::max(s.lambda * std::max(1.0 / 3.0, 1 - q * q * q), kLambdaFloor);
    s.nu = 2;
    if (flat) {
      s.converged = true;
      return;
    }
  }
}

// refine_pose on a model: the sample's stage, then every point's.
Refined refine(const Model& m, const Sample& sample, const Pose& start, int max_iterations) {
  Refined out;
  out.pose = start;
  const Normalized& p = *m.p;
  if (m.n == 0 || !start.R.allFinite() || !start.t.allFinite()) {
    out.cost = std::numeric_limits<double>::infinity();
    out.residual = ray_angle_residual(p.object_points, p.rays, start.R, start.t);
    return out;
  }
  if (!(start.R.determinant() > 0)) {  // a reflection (or singular): not a rotation to refine
    const Pass at = evaluate<Need::cost>(m, all_points(m), start.R, start.t);
    out.cost = at.cost.total();
    out.invalid = at.cost.invalid;
    out.residual = ray_angle_residual(p.object_points, p.rays, start.R, start.t);
    return out;
  }

  Search s;
  s.R = project_to_so3(start.R);
  s.t = start.t;
  if (sample.count > 0) {
    s.at = evaluate<Need::hessian>(m, sample.points(), s.R, s.t);
    search(m, sample.points(), s, max_iterations / 2, kSampleFTol, false);
    s.converged = false;
    s.lambda = kLambdaFloor;
    s.nu = 2;
    s.previous_size = 0;
  }
  s.at = evaluate<Need::hessian>(m, all_points(m), s.R, s.t);
  if (sample.count > 0 && s.at.cost.invalid > 0) {  // the sample let other points go behind
    s = Search{};
    s.R = project_to_so3(start.R);
    s.t = start.t;
    s.at = evaluate<Need::hessian>(m, all_points(m), s.R, s.t);
  }
  search(m, all_points(m), s, max_iterations - s.iterations, kFTol, true);
  if (!s.verified) {
    s.R = project_to_so3(s.R);  // removes the rounding drift of the products
    s.at = evaluate<Need::residual>(m, all_points(m), s.R, s.t);
  }
  out.pose = {s.R, s.t};
  out.cost = s.at.cost.total();
  out.invalid = s.at.cost.invalid;
  out.residual = s.at.worst < 0 ? 0
                                : geometry::angle_between(p.rays[s.at.worst], s.R * p.object_points[s.at.worst] + s.t);
  out.iterations = s.iterations;
  // With every point behind the camera there was nothing to minimize.
  out.converged = s.converged && s.at.cost.invalid < m.n;
  return out;
}

bool refinable(const Pose& start) { return start.R.allFinite() && start.t.allFinite() && start.R.determinant() > 0; }

// A converged refinement with every point in front, or nullopt.
std::optional<LeastSquaresSolution> solution(const Model& m, const Refined& r) {
  if (!r.converged || r.invalid > 0 || !std::isfinite(r.cost)) return std::nullopt;
  LeastSquaresSolution s;
  s.R = r.pose.R;
  s.t = r.pose.t;
  s.center = -(r.pose.R.transpose() * r.pose.t);
  s.residual = r.residual;
  s.cost = r.cost;
  if (m.kind == ImageKind::pixels) s.rms_px = std::sqrt(r.cost / m.n);
  return s;
}

}  // namespace

double reprojection_cost(const Normalized& p, const Pose& pose) {
  const Model m = make_model(p);
  if (m.n == 0) return std::numeric_limits<double>::infinity();
  return evaluate<Need::cost>(m, all_points(m), pose.R, pose.t).cost.total();
}

Refined refine_pose(const Normalized& p, const Pose& start, int max_iterations) {
  const Model m = make_model(p);
  return refine(m, Sample(m.n), start, max_iterations);
}

std::vector<LeastSquaresSolution> least_squares(const Normalized& p, const std::vector<Pose>& starts) {
  std::vector<LeastSquaresSolution> out;
  const Model m = make_model(p);
  if (m.n == 0) return out;
  const Sample sample(m.n);

  struct Minimum {
    LeastSquaresSolution s;
    Mat6 H;
  };
  std::vector<Minimum> minima;
  minima.reserve(starts.size());
  for (const Pose& start : starts) {
    if (!refinable(start)) continue;
    const std::optional<LeastSquaresSolution> s = solution(m, refine(m, sample, start, kMaxIterations));
    if (!s) continue;
    // H serves only to merge minima: a single start has none to merge with.
    minima.push_back({*s, starts.size() > 1 ? evaluate<Need::hessian>(m, all_points(m), s->R, s->t).H : Mat6()});
  }
  std::stable_sort(minima.begin(), minima.end(),
                   [](const Minimum& a, const Minimum& b) { return a.s.cost < b.s.cost; });

  const double dof = std::max(1, 2 * m.n - 6);
  std::vector<const Minimum*> kept;
  kept.reserve(minima.size());
  for (const Minimum& b : minima) {
    bool duplicate = false;
    for (const Minimum* a : kept) {
      const double threshold = kMergeSigmas2 * std::max(a->s.cost, b.s.cost) / dof + m.rounding;
      if (!(std::abs(b.s.cost - a->s.cost) <= threshold)) continue;
      const Mat3 dR = b.s.R * a->s.R.transpose();
      if (!((dR.trace() - 1) / 2 > std::cos(kMergeLocal))) continue;
      const Vec3 dt = b.s.t - dR * a->s.t;
      const double tscale = std::max({a->s.t.norm(), b.s.t.norm(), m.scale});
      if (!(dt.norm() <= kMergeLocal * tscale)) continue;
      Vec6 delta;
      delta << log_so3_small(dR), dt;
      const double q = std::max(delta.dot(a->H * delta), delta.dot(b.H * delta));
      if (q <= threshold) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(&b);
  }

  out.reserve(kept.size());
  for (const Minimum* k : kept) out.push_back(k->s);
  return out;
}

std::optional<LeastSquaresSolution> least_squares_from_best_start(const Normalized& p, const std::vector<Pose>& starts) {
  const Model m = make_model(p);
  if (m.n == 0) return std::nullopt;
  const Sample sample(m.n);
  const Points judged = sample.count > 0 ? sample.points() : all_points(m);
  const Pose* best = nullptr;
  Cost best_cost;
  for (const Pose& start : starts) {
    if (!refinable(start)) continue;
    const Cost cost = evaluate<Need::cost>(m, judged, start.R, start.t).cost;
    if (!best || better(cost, best_cost)) {
      best = &start;
      best_cost = cost;
    }
  }
  if (!best) return std::nullopt;
  return solution(m, refine(m, sample, *best, kMaxIterations));
}

}  // namespace pnpkit::refine
