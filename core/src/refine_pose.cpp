// Least-squares refinement of a pose: Levenberg-Marquardt on SO(3) x R^3 (see refine_pose.hpp).
//
// Parameters and update. The step is (w, dt) in R^6 with R <- exp([w]x) R (Rodrigues) and
// t <- t + dt. With P = R M the camera point X = P + t moves by dX = w x P + dt = [-[P]x | I] (w, dt).
//
// Error models (two residuals per point; a point that has no residual is "invalid"):
//   pixels      r = A (x/z - m_x/m_z, y/z - m_y/m_z), A = [[fx, skew], [0, fy]]. This is K applied to
//               the projection of X minus K applied to m_i, in pixels (the cx, cy cancel).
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
// damping does not depend on units, Nielsen's gain-ratio update of lambda. Stops with converged =
// true on a small step (|w| <= 1e-12 rad and |dt| <= 1e-12 max(|t|, object size)), on a relative
// decrease of the cost below 1e-12, or when every Jacobian column is orthogonal to the residual
// within 1e-10 (MINPACK's gtol test). Every solve of the 6x6 system counts as an iteration.
//
// Merging in least_squares. Two refinements reach the same minimum when neither is distinguishable
// from the other by the error: with Delta = (log(R_b R_a^T), t_b - t_a) and H the Gauss-Newton matrix,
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
#include <cmath>
#include <limits>

namespace pnpkit::refine {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat23 = Eigen::Matrix<double, 2, 3>;

constexpr double kInvalidPenalty = 1e20;  // per point behind the camera, in squared residual units
constexpr double kXTol = 1e-12;           // step: radians, and relative to the translation scale
constexpr double kFTol = 1e-12;           // relative decrease of the cost
constexpr double kGTol = 1e-10;           // cosine between the residual and a Jacobian column
constexpr double kMergeSigmas2 = 1e-6;    // (1e-3 sigma)^2
constexpr double kMergeRounding = 1e-10;  // relative residual treated as rounding for exact data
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
    double size = 0;
    for (int i = 0; i < m.n; ++i) size = std::max(size, (p.object_points[i] - centroid).norm());
    if (size > 0 && std::isfinite(size)) m.scale = size;
  }
  return m;
}

using Jacobian = Eigen::Matrix<double, 2, 6>;

// The residual r of point i at (R, t) and, when J is given, its Jacobian in (w, dt). Returns false
// when the point has no residual (behind the camera, or at the optical centre for bearings).
bool point_residual(const Model& m, int i, const Mat3& R, const Vec3& t, Eigen::Vector2d& r, Jacobian* J) {
  const Vec3 P = R * m.p->object_points[i];
  const Vec3 X = P + t;
  Mat23 B;  // dr / dX
  if (m.kind == ImageKind::bearings) {
    const double rho = X.norm();
    if (!(rho > 0) || !std::isfinite(rho)) return false;
    const Vec3 f = X / rho;
    const Vec3& b = m.p->bearings[i];
    const Mat23 E = tangent_basis(b);
    const Eigen::Vector2d s = E * f;  // |s| = sin(theta)
    const double h2 = 0.5 * (1 + b.dot(f));
    if (!(h2 > 1e-12)) {  // within 2e-6 rad of the antipode: |r| = 2, and no pull either way
      const double sn = s.norm();
      r = sn > 0 ? Eigen::Vector2d((2 / sn) * s) : Eigen::Vector2d(2, 0);
      if (J) J->setZero();
      return true;
    }
    const double h = std::sqrt(h2);
    r = s / h;
    if (!J) return true;
    // d(s / h) / df = E / h - s b^T / (4 h^3), and df / dX = (I - f f^T) / rho.
    const Mat23 dr_df = E / h - (s * b.transpose()) / (4 * h * h2);
    B = dr_df * ((Mat3::Identity() - f * f.transpose()) / rho);
  } else {
    const double z = X.z();
    if (!(z > 0)) return false;
    const Vec3& ray = m.p->rays[i];
    const double u = X.x() / z, v = X.y() / z;
    r = m.A * Eigen::Vector2d(u - ray.x() / ray.z(), v - ray.y() / ray.z());
    if (!J) return true;
    Mat23 dp_dX;
    dp_dX << 1 / z, 0, -u / z, 0, 1 / z, -v / z;
    B = m.A * dp_dX;
  }
  J->leftCols<3>() = -B * skew(P);  // dX / dw = -[P]x
  J->rightCols<3>() = B;            // dX / dt = I
  return true;
}

// The cost at (R, t) and, when H is given, the Gauss-Newton matrix J^T J and gradient g = J^T r.
Cost evaluate(const Model& m, const Mat3& R, const Vec3& t, Mat6* H = nullptr, Vec6* g = nullptr) {
  Cost c;
  if (H) {
    H->setZero();
    g->setZero();
  }
  Eigen::Vector2d r;
  Jacobian J;
  for (int i = 0; i < m.n; ++i) {
    if (!point_residual(m, i, R, t, r, H ? &J : nullptr)) {
      ++c.invalid;
      continue;
    }
    c.sum += r.squaredNorm();
    if (H) {
      // The upper triangle of J^T J only, in the order Eigen's product sums (the same bits): the
      // accumulation is most of an iteration's time at large n.
      for (int b = 0; b < 6; ++b)
        for (int a = 0; a <= b; ++a) (*H)(a, b) += J(0, a) * J(0, b) + J(1, a) * J(1, b);
      g->noalias() += J.transpose() * r;
    }
  }
  if (H) *H = H->selfadjointView<Eigen::Upper>();
  return c;
}

}  // namespace

double reprojection_cost(const Normalized& p, const Pose& pose) {
  const Model m = make_model(p);
  if (m.n == 0) return std::numeric_limits<double>::infinity();
  return evaluate(m, pose.R, pose.t).total();
}

Refined refine_pose(const Normalized& p, const Pose& start, int max_iterations) {
  Refined out;
  out.pose = start;
  const Model m = make_model(p);
  if (m.n == 0 || !start.R.allFinite() || !start.t.allFinite()) {
    out.cost = std::numeric_limits<double>::infinity();
    out.residual = ray_angle_residual(p.object_points, p.rays, start.R, start.t);
    return out;
  }
  if (!(start.R.determinant() > 0)) {  // a reflection (or singular): not a rotation to refine
    out.cost = evaluate(m, start.R, start.t).total();
    out.residual = ray_angle_residual(p.object_points, p.rays, start.R, start.t);
    return out;
  }

  Mat3 R = project_to_so3(start.R);
  Vec3 t = start.t;
  Mat6 H, H_trial;
  Vec6 g, g_trial;
  Cost cost = evaluate(m, R, t, &H, &g);
  double lambda = 1e-3, nu = 2;
  bool converged = false;
  int iterations = 0;
  while (iterations < max_iterations) {
    if (cost.sum == 0 && cost.invalid == 0) {  // exact fit
      converged = true;
      break;
    }
    Vec6 D = H.diagonal();
    const double largest = D.maxCoeff();
    if (!(largest > 0) || !std::isfinite(largest)) break;  // no point constrains the pose
    D = D.cwiseMax(1e-12 * largest);
    // Gradient test: every column of J nearly orthogonal to r.
    if ((g.cwiseAbs().array() / D.cwiseSqrt().array()).maxCoeff() <= kGTol * std::sqrt(cost.sum)) {
      converged = true;
      break;
    }

    ++iterations;
    Mat6 A = H;
    A.diagonal() += lambda * D;
    const Vec6 step = -A.ldlt().solve(g);
    if (!step.allFinite()) {
      lambda = std::min(lambda * nu, 1e32);
      nu = std::min(nu * 2, 1e8);
      continue;
    }
    const Vec3 w = step.head<3>(), dt = step.tail<3>();
    const bool small = w.norm() <= kXTol && dt.norm() <= kXTol * std::max(t.norm(), m.scale);
    const Mat3 R_trial = exp_so3(w) * R;
    const Vec3 t_trial = t + dt;
    const Cost trial = evaluate(m, R_trial, t_trial, &H_trial, &g_trial);
    if (better(trial, cost)) {
      const double predicted = -g.dot(step) + lambda * step.dot(D.cwiseProduct(step));
      const double decrease = cost.sum - trial.sum;
      const bool same_points = trial.invalid == cost.invalid;
      const double rho = (same_points && predicted > 0) ? decrease / predicted : 1.0;
      const bool flat = same_points && decrease <= kFTol * cost.sum;
      R = R_trial;
      t = t_trial;
      cost = trial;
      H = H_trial;
      g = g_trial;
      const double q = 2 * rho - 1;
      lambda = std::max(lambda * std::max(1.0 / 3.0, 1 - q * q * q), 1e-16);
      nu = 2;
      if (small || flat) {
        converged = true;
        break;
      }
    } else {
      if (small) {  // no step this short lowers the cost: a minimum to rounding
        converged = true;
        break;
      }
      lambda = std::min(lambda * nu, 1e32);
      nu = std::min(nu * 2, 1e8);
    }
  }
  // With every point behind the camera there was nothing to minimize.
  if (cost.invalid == m.n) converged = false;

  out.pose.R = project_to_so3(R);  // removes the rounding drift of the products
  out.pose.t = t;
  out.cost = evaluate(m, out.pose.R, out.pose.t).total();
  out.residual = ray_angle_residual(p.object_points, p.rays, out.pose.R, out.pose.t);
  out.iterations = iterations;
  out.converged = converged;
  return out;
}

std::vector<LeastSquaresSolution> least_squares(const Normalized& p, const std::vector<Pose>& starts) {
  std::vector<LeastSquaresSolution> out;
  const Model m = make_model(p);
  if (m.n == 0) return out;

  struct Minimum {
    Pose pose;
    double cost = 0;
    double residual = 0;
    Mat6 H;
  };
  std::vector<Minimum> minima;
  minima.reserve(starts.size());
  for (const Pose& start : starts) {
    if (!start.R.allFinite() || !start.t.allFinite() || !(start.R.determinant() > 0)) continue;
    const Refined r = refine_pose(p, start);
    if (!r.converged) continue;
    Minimum minimum;
    Vec6 g;
    // H serves only to merge minima: a single start has none to merge with.
    const bool merging = starts.size() > 1;
    const Cost c = evaluate(m, r.pose.R, r.pose.t, merging ? &minimum.H : nullptr, merging ? &g : nullptr);
    if (c.invalid > 0 || !std::isfinite(c.sum)) continue;  // a point behind the camera
    minimum.pose = r.pose;
    minimum.cost = c.sum;
    minimum.residual = r.residual;
    minima.push_back(minimum);
  }
  std::stable_sort(minima.begin(), minima.end(),
                   [](const Minimum& a, const Minimum& b) { return a.cost < b.cost; });

  const double dof = std::max(1, 2 * m.n - 6);
  const double rounding = m.n * (kMergeRounding * m.unit) * (kMergeRounding * m.unit);
  std::vector<const Minimum*> kept;
  kept.reserve(minima.size());
  for (const Minimum& b : minima) {
    bool duplicate = false;
    for (const Minimum* a : kept) {
      const double threshold = kMergeSigmas2 * std::max(a->cost, b.cost) / dof + rounding;
      if (!(std::abs(b.cost - a->cost) <= threshold)) continue;
      const Mat3 dR = b.pose.R * a->pose.R.transpose();
      if (!((dR.trace() - 1) / 2 > std::cos(kMergeLocal))) continue;
      const Vec3 dt = b.pose.t - a->pose.t;
      const double tscale = std::max({a->pose.t.norm(), b.pose.t.norm(), m.scale});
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
  for (const Minimum* k : kept) {
    LeastSquaresSolution s;
    s.R = k->pose.R;
    s.t = k->pose.t;
    s.center = -(k->pose.R.transpose() * k->pose.t);
    s.residual = k->residual;
    s.cost = k->cost;
    if (m.kind == ImageKind::pixels) s.rms_px = std::sqrt(k->cost / m.n);
    out.push_back(s);
  }
  return out;
}

}  // namespace pnpkit::refine
