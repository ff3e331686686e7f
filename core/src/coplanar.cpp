// Theorem 5 (Section 6.1): n >= 4 coplanar control points, solved linearly through a homography,
// and the second pose of the planar ambiguity.
//
// Equation. Put the points in their plane's own frame: c = the centroid, (e1, e2, e3) the right
// singular vectors of the centred points M_i - c (e3, the normal, for the smallest singular value,
// taken as e1 x e2 so the frame B = [e1 e2 e3] is a rotation), and q_i = (X_i, Y_i, 1) with
// X_i = e1.(M_i - c), Y_i = e2.(M_i - c). Then (3.2), x_i m_i = R M_i + t, becomes
//     x_i m_i = [r1 r2 t_p] q_i = H q_i,        R_p = R B = [r1 r2 r3],  t_p = R c + t,
// a homography up to the scale of the depths x_i. It is linear in H: m_i x (H q_i) = 0, two
// independent rows per point for image rays (last coordinate 1) and all three for bearings, which
// may point backwards and so are never divided by their z. H is the null vector (SVD) of the
// stacked rows, after Hartley normalization of both sides: q_i centred and scaled to a mean
// distance sqrt(2); image rays (x, y, 1) centred and scaled the same way with the 1 kept; bearings
// rotated so their mean points along z and their lateral spread scaled likewise.
//
// Scale and sign. |r1| = |r2| = 1 (the paper prints "r1.r2 = 1"; the intended conditions are
// r1.r2 = 0 and unit columns, see math-notes). For robustness to noise the scale divides H by the
// mean of |h1| and |h2| rather than by |h1| alone; on exact data the two are equal. The sign makes
// the depths x_i positive (the majority of m_i.(H q_i) > 0), since x_i m_i = R M_i + t with x_i > 0
// means the point lies along its ray, forwards or, for a backward bearing, backwards.
//
// Rotation. [r1 r2 r1 x r2] is projected onto SO(3) (SVD, U diag(1, 1, det U V^T) V^T), t_p = the
// scaled h3, and the pose maps back to the object frame: R = R_p B^T, t = t_p - R c.
//
// Assumptions. The points are coplanar (out-of-plane offsets are ignored, so deciding coplanarity
// to the caller's tolerance is classify's job; points that are plainly not coplanar are refused),
// and the homography is determined: no line holds all points but at most one (for n = 4 this is
// Theorem 5's "no three collinear"; for n >= 5 a collinear triple still leaves H unique, and the
// classification reports it as a note). On exact data the pose is exact to about 1e-12.
//
// The planar ambiguity (as in IPPE, Collins & Bartoli 2014). Let v be the unit line of sight to the
// plane's centroid, P_c = R c + t, and n_c = R e3 the plane's normal in the camera frame. Near the
// centroid the image of the plane fixes, to first order, the components of r1 and r2 orthogonal to
// v, but not the sign of their components along v: flipping those signs in v's frame (S = the
// reflection I - 2 v v^T on the left) and fixing the handedness of the frame (the reflection
// diag(1, 1, -1) of the plane frame on the right) gives the twin
//     R' = (2 v v^T - I) R (2 e3 e3^T - I),
// a rotation by pi about v after a rotation by pi about the plane normal: it keeps the image
// Jacobian at the centroid and turns the normal to n' = 2 (n_c.v) v - n_c, n_c reflected about the
// line of sight (its component orthogonal to v flips). The two coincide when n_c is parallel to v
// (fronto-parallel, |n_c x v| <= 1e-9). t' is re-solved linearly given R': the least-squares fit of
// (I - b_i b_i^T)(R' M_i + t') = 0 over the unit bearings b_i, each row weighted by 1/|R' M_i + t0|^2
// (t0 = P_c - R' c keeps the centroid in place), so the residual measured is the sine of each ray
// angle. On noisy data with an oblique view the twin is the other local minimum of the
// reprojection error, to be refined; on exact data it is not a solution.
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <string>

#include "linear_algebra.hpp"
#include "linear_pose.hpp"

namespace pnpkit::linear {

namespace {

// Points farther than this share of their extent from the best plane are plainly not coplanar.
constexpr double kNotCoplanar = 1e-3;
// A point within this share of the extent of a line through two others is on that line.
constexpr double kOnLine = 1e-9;
// The homography is undetermined when its second smallest singular value, relative to the largest,
// falls below this (only rounding then separates the null vector from a second one).
constexpr double kRankGap = 1e-10;
// Fronto-parallel: the sine of the angle between the plane normal and the line of sight.
constexpr double kFrontoParallel = 1e-9;

// The plane's frame: centroid, the rotation B = [e1 e2 e3] (e3 the normal) and the singular values
// of the centred points.
struct PlaneFrame {
  Vec3 centroid = Vec3::Zero();
  Mat3 basis = Mat3::Identity();
  Vec3 singular = Vec3::Zero();
};

PlaneFrame plane_frame(const std::vector<Vec3>& M) {
  PlaneFrame f;
  const Eigen::Index n = static_cast<Eigen::Index>(M.size());
  for (const Vec3& m : M) f.centroid += m;
  f.centroid /= static_cast<double>(n);
  Eigen::Matrix<double, Eigen::Dynamic, 3> centred(std::max<Eigen::Index>(n, 3), 3);
  centred.setZero();
  for (Eigen::Index i = 0; i < n; ++i) centred.row(i) = (M[static_cast<size_t>(i)] - f.centroid).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(centred, Eigen::ComputeFullV);
  f.singular = svd.singularValues();
  f.basis.col(0) = svd.matrixV().col(0);
  f.basis.col(1) = svd.matrixV().col(1);
  f.basis.col(2) = f.basis.col(0).cross(f.basis.col(1)).normalized();
  return f;
}

// The first line, among those through two of M[0], M[1], M[2], that holds at least n - 1 points:
// then the homography is not determined. Returns the points on it (empty when there is none).
std::vector<int> crowded_line(const std::vector<Vec3>& M, double extent) {
  const int n = static_cast<int>(M.size());
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& pr : pairs) {
    const Vec3 a = M[static_cast<size_t>(pr[0])];
    const Vec3 d = M[static_cast<size_t>(pr[1])] - a;
    if (!(d.norm() > kOnLine * extent)) continue;  // coincident: the rank check reports it
    const Vec3 u = d.normalized();
    std::vector<int> on;
    for (int k = 0; k < n; ++k)
      if ((M[static_cast<size_t>(k)] - a).cross(u).norm() <= kOnLine * extent) on.push_back(k);
    if (static_cast<int>(on.size()) >= n - 1) return on;
  }
  return {};
}

std::string point_list(const std::vector<int>& idx) {
  std::string s;
  for (size_t k = 0; k < idx.size(); ++k) {
    if (k > 0) s += k + 1 == idx.size() ? " and " : ", ";
    s += "M" + std::to_string(idx[k] + 1);
  }
  return s;
}

}  // namespace

Outcome<Pose> solve_coplanar(const Normalized& p) {
  using O = Outcome<Pose>;
  if (!detail::has_points_and_rays(p))
    return O::failure(Status::invalid_input, "the coplanar route needs object points and their image rays");
  if (p.n < 4)
    return O::failure(Status::invalid_count,
                      "the coplanar route (Theorem 5) needs at least 4 points; got " + std::to_string(p.n));
  const size_t n = static_cast<size_t>(p.n);
  const PlaneFrame frame = plane_frame(p.object_points);
  const double extent = frame.singular[0];
  if (!(extent > 0)) return O::failure(Status::degenerate_configuration, "all control points coincide");
  if (frame.singular[2] > kNotCoplanar * extent)
    return O::failure(Status::degenerate_configuration,
                      "the control points are not coplanar (their spread off the best plane is " +
                          detail::number(frame.singular[2] / extent) +
                          " of their extent): Theorem 5 needs them in one plane");
  double scale = 0;
  for (const Vec3& m : p.object_points) scale = std::max(scale, (m - frame.centroid).norm());
  const std::vector<int> on_line = crowded_line(p.object_points, scale);
  if (!on_line.empty()) {
    if (static_cast<int>(on_line.size()) == p.n)
      return O::failure(Status::degenerate_configuration,
                        "the coplanar points are all collinear: the pose turns freely about their line (Theorem 6)");
    if (p.n == 4)
      return O::failure(Status::degenerate_configuration,
                        "three of the coplanar points are collinear (" + point_list(on_line) +
                            "): Theorem 5 needs no three collinear, and four such points do not determine the pose");
    return O::failure(Status::degenerate_configuration,
                      std::to_string(on_line.size()) + " of the " + std::to_string(p.n) +
                          " coplanar points are collinear: with all but one point on a line the homography, and so "
                          "the pose, is not determined");
  }

  // Plane coordinates q_i = (X_i, Y_i, 1), centred and scaled: q'_i = Tq q_i.
  std::vector<Vec3> q(n);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Vec3 local = frame.basis.transpose() * (p.object_points[i] - frame.centroid);
    q[i] = Vec3(local.x(), local.y(), 1.0);
    mean += local.head<2>() / static_cast<double>(n);
  }
  double spread = 0;
  for (size_t i = 0; i < n; ++i) spread += (q[i].head<2>() - mean).norm() / static_cast<double>(n);
  const double sq = std::sqrt(2.0) / spread;  // spread > 0: the points span a plane
  Mat3 Tq;
  Tq << sq, 0, -sq * mean.x(), 0, sq, -sq * mean.y(), 0, 0, 1;
  const detail::ConditionedRays rays = detail::condition_rays(p);

  // Rows of m'_i x (H' q'_i) = 0 in the row-major entries of H'.
  const Eigen::Matrix<double, Eigen::Dynamic, 9> A =
      detail::cross_product_rows<3>(rays, [&](size_t i) -> Vec3 { return Tq * q[i]; });
  const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 9>> svd(A, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv[7] > kRankGap * sv[0]))
    return O::failure(Status::degenerate_configuration,
                      "the points and rays do not determine a homography (coincident points or rays, or the optical "
                      "centre in the plane of the points)");
  const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Mat3 Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  Mat3 H = rays.T.inverse() * Hn * Tq;

  // Scale |r1| = |r2| = 1 (their mean, for noise), sign for positive depths.
  const double norms = 0.5 * (H.col(0).norm() + H.col(1).norm());
  if (!(norms > 0) || !std::isfinite(norms))
    return O::failure(Status::degenerate_configuration, "the homography has a vanishing rotation part");
  H /= norms;
  detail::DepthSignVote vote;
  for (size_t i = 0; i < n; ++i) vote.add(p.bearings[i], H * q[i]);
  if (vote.flip()) H = -H;

  Mat3 Rp;
  Rp.col(0) = H.col(0);
  Rp.col(1) = H.col(1);
  Rp.col(2) = H.col(0).cross(H.col(1));
  Rp = detail::nearest_rotation(Rp);
  Pose pose;
  pose.R = Rp * frame.basis.transpose();
  pose.t = H.col(2) - pose.R * frame.centroid;
  if (!pose.R.allFinite() || !pose.t.allFinite())
    return O::failure(Status::internal_error, "the coplanar pose is not finite");
  return O{pose, {}};
}

std::optional<Pose> planar_ambiguity_twin(const Normalized& p, const Pose& pose) {
  if (!p.has_points || p.n < 3 || p.object_points.size() != static_cast<size_t>(p.n) ||
      p.bearings.size() != static_cast<size_t>(p.n))
    return std::nullopt;
  const PlaneFrame frame = plane_frame(p.object_points);
  if (!(frame.singular[1] > 0)) return std::nullopt;  // no plane
  const Vec3 e3 = frame.basis.col(2);
  const Vec3 Pc = pose.R * frame.centroid + pose.t;
  if (!(Pc.norm() > 0)) return std::nullopt;
  const Vec3 v = Pc.normalized();
  const Vec3 nc = pose.R * e3;
  if (!(v.cross(nc).norm() > kFrontoParallel)) return std::nullopt;

  Pose twin;
  const Mat3 I = Mat3::Identity();
  twin.R = (2 * v * v.transpose() - I) * pose.R * (2 * e3 * e3.transpose() - I);
  twin.R = detail::nearest_rotation(twin.R);  // clears rounding only
  const Vec3 t0 = Pc - twin.R * frame.centroid;

  // t' = argmin sum_i w_i |(I - b_i b_i^T)(R' M_i + t')|^2, w_i = 1 / |R' M_i + t0|^2.
  detail::WeightedTranslation fit;
  for (size_t i = 0; i < static_cast<size_t>(p.n); ++i) {
    const Vec3 RM = twin.R * p.object_points[i];
    fit.add(p.bearings[i], RM, (RM + t0).squaredNorm());
  }
  twin.t = fit.solve().value_or(t0);
  if (!twin.t.allFinite()) twin.t = t0;
  if (!twin.R.allFinite() || !twin.t.allFinite()) return std::nullopt;
  return twin;
}

}  // namespace pnpkit::linear
