#include "classify.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "geometry.hpp"

namespace pnpkit {

namespace detail {

std::optional<std::pair<int, int>> coincident_points(const Normalized& p, double tolerance) {
  const double scale = p.distances.maxCoeff();
  for (int i = 0; i < p.n; ++i)
    for (int j = i + 1; j < p.n; ++j)
      if (p.distances(i, j) <= tolerance * scale) return std::make_pair(i, j);
  return std::nullopt;
}

std::optional<std::pair<int, int>> coincident_rays(const Normalized& p, double tolerance) {
  for (int i = 0; i < p.n; ++i)
    for (int j = i + 1; j < p.n; ++j) {
      const double c = p.cosines(i, j);
      // sin theta from the bearings where there are some: accurate near 0 and pi.
      const double s = p.bearings.empty() ? std::sqrt(std::max(0.0, 1 - c * c))
                                          : p.bearings[i].cross(p.bearings[j]).norm();
      if (s <= tolerance) return std::make_pair(i, j);
    }
  return std::nullopt;
}

}  // namespace detail

namespace {

std::string label(int i) { return "M" + std::to_string(i + 1); }

// 2 area / (longest side)^2 of the first triangle, from its side lengths (Heron); negative when
// the lengths violate the triangle inequality.
double collinearity_from_distances(const Eigen::MatrixXd& d) {
  const double a = d(0, 1), b = d(0, 2), c = d(1, 2);
  const double sixteen_area2 = (a + b + c) * (-a + b + c) * (a - b + c) * (a + b - c);
  const double longest = std::max({a, b, c});
  const double s = std::sqrt(std::abs(sixteen_area2)) / (2 * longest * longest);
  return sixteen_area2 < 0 ? -s : s;
}

// The singular values of the n x 3 matrix of the points minus their mean, largest first, without
// forming it (an n x 3 SVD costs more than the rest of the least-squares route): the eigenvectors V
// of its scatter matrix, then the Gram matrix G of the centred points in that frame. G is diagonal
// but for rounding, and its entries keep the small singular values to full precision, which the
// scatter's eigenvalues would lose to eps times the largest. The two smaller directions are read
// from their 2 x 2 block, as they mix where they are close (nearly collinear points); mixing with
// the largest changes it only to second order. The scatter and the mean come from one pass, about
// M_0: S = sum (m - M_0)(m - M_0)^T - n (mean - M_0)(mean - M_0)^T, which loses at most n eps of
// the largest eigenvalue to cancellation; V needs no more, as G is formed about the mean itself.
Vec3 centred_singular_values(const std::vector<Vec3>& M) {
  const Vec3 origin = M[0];
  Vec3 sum = Vec3::Zero();
  double s00 = 0, s01 = 0, s02 = 0, s11 = 0, s12 = 0, s22 = 0;  // the upper triangle about M_0
  for (const Vec3& m : M) {
    const Vec3 d = m - origin;
    sum += d;
    s00 += d.x() * d.x();
    s01 += d.x() * d.y();
    s02 += d.x() * d.z();
    s11 += d.y() * d.y();
    s12 += d.y() * d.z();
    s22 += d.z() * d.z();
  }
  const double n = static_cast<double>(M.size());
  const Vec3 offset = sum / n;
  const Vec3 mean = origin + offset;
  Mat3 S;
  S << s00, s01, s02, s01, s11, s12, s02, s12, s22;
  S.noalias() -= n * offset * offset.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> eigen(S);
  const Vec3 lambda = eigen.eigenvalues().reverse();  // largest first
  // Well away from a line or a plane the eigenvalues are accurate enough: their rounding, at most
  // 3 n eps lambda_0 (the trace's), is then within 1e-10 of the smallest; no second pass.
  const double rounding = 3 * n * std::numeric_limits<double>::epsilon() * lambda[0];
  if (rounding <= 1e-10 * lambda[2]) return lambda.cwiseSqrt();
  const Mat3 Vt = eigen.eigenvectors().rowwise().reverse().transpose();
  double g00 = 0, a = 0, b = 0, d = 0;  // the entries of G that are read: (0, 0) and the 2 x 2 block
  for (const Vec3& m : M) {
    const Vec3 q = Vt * (m - mean);
    g00 += q.x() * q.x();
    a += q.y() * q.y();
    b += q.y() * q.z();
    d += q.z() * q.z();
  }
  const double larger = 0.5 * (a + d) + std::hypot(0.5 * (a - d), b);
  const double smaller = larger > 0 ? std::max(0.0, (a * d - b * b) / larger) : 0;
  return Vec3(std::sqrt(g00), std::sqrt(larger), std::sqrt(smaller));
}

// How a pose degrades as the points approach a line, at relative spread s off it: the distances
// lose digits as 1 / s, and the rotation about the line, fixed by offsets of relative size s, loses
// as many again (the stress suite measures pose errors of eps / s^2 on the P3P and n-point routes).
// Distances alone (a distance problem) degrade as 1 / s only.
double pose_condition(double spread) { return 1 / (spread * spread); }

// A near-degeneracy: record its condition number; past 1 / sqrt(eps) half the digits are gone.
void note_condition(Configuration& c, double condition, const char* what) {
  c.condition_number = std::max(c.condition_number, condition);
  if (condition > 1 / std::sqrt(std::numeric_limits<double>::epsilon()) && !c.ill_conditioned) {
    c.ill_conditioned = true;
    c.notes.push_back(std::string("The control points are ") + what + " (condition number " +
                      std::to_string(condition) + "): the solutions are ill-conditioned, and about half their digits are lost.");
  }
}

}  // namespace

namespace detail {

// n >= 4 points: collinear, coplanar or general, each decided to within tolerance as a ratio of
// the out-of-line or out-of-plane spread to the points' extent.
void classify_points(const Normalized& p, double tol, Configuration& c) {
  const Vec3 sv = centred_singular_values(p.object_points);
  const double line_spread = sv[1] / sv[0], plane_spread = sv[2] / sv[0];
  if (line_spread <= tol) {
    c.points = PointConfiguration::collinear;
    c.notes.push_back(
        "The control points are collinear: the distances X_i are determined, but the pose turns freely about the "
        "line, and the optical centres fill a circle around it (Theorem 6).");
    return;
  }
  note_condition(c, pose_condition(line_spread), "nearly collinear");
  if (plane_spread <= tol) {
    c.points = PointConfiguration::coplanar;
    c.notes.push_back(
        "The control points are coplanar: the pose is solved linearly and is unique under Def 2, and its reflection "
        "across the plane is a solution under Def 3 (Theorem 5). The paper's bounds for n >= 4 assume no four "
        "points coplanar.");
    if (const auto triple = detail::collinear_triple(p, tol))
      c.notes.push_back("Control points " + label((*triple)[0]) + ", " + label((*triple)[1]) + " and " +
                        label((*triple)[2]) + " are collinear; Theorem 5 assumes no three of the coplanar points are.");
    return;
  }
  note_condition(c, 1 / plane_spread, "nearly coplanar");
}

std::optional<std::array<int, 3>> collinear_triple(const Normalized& p, double tolerance) {
  if (p.n > kMaxCollinearTripleCheck) return std::nullopt;
  for (int i = 0; i < p.n; ++i)
    for (int j = i + 1; j < p.n; ++j)
      for (int k = j + 1; k < p.n; ++k)
        if (geometry::collinearity(p.object_points[i], p.object_points[j], p.object_points[k]) <= tolerance)
          return std::array<int, 3>{i, j, k};
  return std::nullopt;
}

}  // namespace detail

Configuration classify(const Normalized& p, const Options& options) {
  const double tol = options.tolerance;
  Configuration c;
  c.n = p.n;
  if (p.n < 3) return c;

  if (const auto pair = detail::coincident_points(p, tol)) {
    c.points = PointConfiguration::coincident;
    c.notes.push_back("Control points " + label(pair->first) + " and " + label(pair->second) +
                      " coincide: they give one constraint where the problem needs two.");
  } else if (p.has_points && p.n >= 4) {
    detail::classify_points(p, tol, c);
  } else {
    const double measure = p.has_points
                               ? geometry::collinearity(p.object_points[0], p.object_points[1], p.object_points[2])
                               : collinearity_from_distances(p.distances);
    if (measure > tol) note_condition(c, p.has_points ? pose_condition(measure) : 1 / measure, "nearly collinear");
    if (measure < -tol) {
      c.notes.push_back("The distances d12, d13, d23 violate the triangle inequality: no three points have them.");
    } else if (std::abs(measure) <= tol) {
      c.points = PointConfiguration::collinear;
      c.notes.push_back(
          "The control points are collinear. The paper assumes no three are (Section 2): the distances X_i are "
          "still determined, but the pose can turn freely about the line (Theorem 6).");
    }
  }

  if (const auto pair = detail::coincident_rays(p, tol)) {
    c.rays = RayConfiguration::coincident;
    const bool opposite = p.cosines(pair->first, pair->second) < 0;
    c.notes.push_back("The image rays of " + label(pair->first) + " and " + label(pair->second) +
                      (opposite ? " point in opposite directions" : " coincide") + ": the optical centre is on the line " +
                      label(pair->first) + label(pair->second) + ".");
  } else {
    // The volume spanned by the unit rays: |det[b1 b2 b3]| = sqrt(det of their Gram matrix).
    const Eigen::Matrix3d gram = p.cosines.topLeftCorner<3, 3>();
    const double g = gram.determinant();
    const double volume = p.bearings.empty()
                              ? std::sqrt(std::abs(g))
                              : std::abs(p.bearings[0].dot(p.bearings[1].cross(p.bearings[2])));
    if (p.bearings.empty() && g < 0 && volume > tol) {
      c.notes.push_back(
          "The ray angles cannot be realized by three rays from one point: each angle must be at most the sum of "
          "the other two, and all three at most 360 degrees.");
    } else if (volume <= tol) {
      c.rays = RayConfiguration::coplanar;
      // Rays to collinear points always lie in the plane through O and the line: no plane M1M2M3.
      c.notes.push_back(c.points == PointConfiguration::collinear
                            ? "The image rays are coplanar, as rays to collinear points always are: they lie in the "
                              "plane through the optical centre and the line."
                            : "The image rays are coplanar: the optical centre lies in the plane M1M2M3. The paper "
                              "assumes it does not (Section 2); each rotation solution's mirror twin then has the "
                              "same optical centre.");
    }
  }
  return c;
}

}  // namespace pnpkit
