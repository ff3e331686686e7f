// The Theorem 3 constructor (Section 4): for any triangle, an optical centre with 4 P3P solutions.
//
// Case 1 (no right angle): O = G + h n over the orthocentre G. Swinging M_i about the opposite
// side, its circle meets the ray O M_i again at M'_i = O + s'_i (M_i - O) with
//     s'_i = (|O - C_i|^2 - r_i^2) / |M_i - O|^2,
// C_i the foot of M_i on the opposite side and r_i = |M_i - C_i| (the power of O with respect to
// that circle). The solutions are the triangle and the three with M_i replaced by M'_i; all are
// positive iff every s'_i > 0, i.e. h^2 > max_i (r_i^2 - |G - C_i|^2).
// Case 2 (a right angle at M_j): O = G + h n over the foot G of the altitude from M_j. The triangle
// and M'_j are built as in case 1. The paper finds the other two algebraically; here they are
// found by an independent one-dimensional search along the ray of a hypotenuse vertex (not by the
// quartic of Section 5.1), so that tests can hold the solver to them.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "geometry.hpp"
#include "polish_depths.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

namespace {

// A right angle is recognized to this cosine: exact right triangles typed by users have cos = 0.
constexpr double kRightAngleCosine = 1e-12;

Vec3 foot_on_line(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  return a + d * (d.dot(p - a) / d.squaredNorm());
}

Vec3 orthocentre(const std::array<Vec3, 3>& M) {
  // The altitudes from M1 and M2 meet at G: solve in the plane's basis.
  const Vec3 a = M[1] - M[0], b = M[2] - M[0];
  // G = M1 + alpha a + beta b with (G - M1).(M3 - M2) = 0 and (G - M2).(M3 - M1) = 0.
  const Vec3 c = M[2] - M[1];
  Eigen::Matrix2d A;
  A << a.dot(c), b.dot(c), a.dot(b), b.dot(b);
  const Eigen::Vector2d rhs(0, a.dot(b));
  const Eigen::Vector2d ab = A.inverse() * rhs;
  return M[0] + ab[0] * a + ab[1] * b;
}

// A camera at O whose optical axis points at the centroid.
Pose camera_looking_at(const Vec3& O, const Vec3& target) {
  const Vec3 z = (target - O).normalized();
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = helper.cross(z).normalized();
  const Vec3 y = z.cross(x);
  Pose cam;
  cam.R.row(0) = x;
  cam.R.row(1) = y;
  cam.R.row(2) = z;
  cam.t = -cam.R * O;
  return cam;
}

// All positive solutions X of (2.1) for the fixed rays, by scanning X_a along the ray of vertex a
// and solving the other two distances from d_ab and d_ac (two branches each); sign changes of
// the remaining equation are bisected and polished.
std::vector<Eigen::Vector3d> search_solutions(const p3p::TripleData& q) {
  // Vertex a = 0; branch signs for vertices 1 and 2.
  const double s01 = std::sqrt(std::max(0.0, 1 - q.c12 * q.c12));
  const double s02 = std::sqrt(std::max(0.0, 1 - q.c13 * q.c13));
  const double x_max = std::min(q.d12 / s01, q.d13 / s02);
  std::vector<Eigen::Vector3d> found;
  for (int sign1 : {-1, 1})
    for (int sign2 : {-1, 1}) {
      const auto others = [&](double x0, Eigen::Vector3d& X) {
        const double r1 = q.d12 * q.d12 - x0 * x0 * s01 * s01, r2 = q.d13 * q.d13 - x0 * x0 * s02 * s02;
        X = {x0, x0 * q.c12 + sign1 * std::sqrt(std::max(0.0, r1)), x0 * q.c13 + sign2 * std::sqrt(std::max(0.0, r2))};
        return X[1] * X[1] + X[2] * X[2] - 2 * q.c23 * X[1] * X[2] - q.d23 * q.d23;
      };
      constexpr int kSteps = 20000;
      Eigen::Vector3d X;
      double prev_x = x_max * 1e-9, prev_f = others(prev_x, X);
      for (int i = 1; i <= kSteps; ++i) {
        const double x = x_max * i / kSteps;
        const double f = others(x, X);
        if ((prev_f < 0) != (f < 0)) {
          double lo = prev_x, hi = x, flo = prev_f;
          for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
            const double mid = 0.5 * (lo + hi), fm = others(mid, X);
            if ((fm < 0) == (flo < 0)) { lo = mid; flo = fm; } else { hi = mid; }
          }
          others(0.5 * (lo + hi), X);
          const p3p::Polished p = p3p::polish_distances(q, X);
          if (p.X.minCoeff() > 0 && p.residual < 1e-10) found.push_back(p.X);
        }
        prev_x = x;
        prev_f = f;
      }
    }
  return found;
}

bool same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).cwiseAbs().maxCoeff() <= 1e-8 * a.cwiseAbs().maxCoeff();
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

Outcome<Theorem3Construction> construct_theorem3(const std::array<Vec3, 3>& M, double h) {
  using O = Outcome<Theorem3Construction>;
  for (int i = 0; i < 3; ++i)
    if (!M[i].allFinite()) return O::failure(Status::not_finite, "triangle point " + std::to_string(i) + " is not finite");
  if (!std::isfinite(h)) return O::failure(Status::not_finite, "height is not finite");
  if (h == 0) return O::failure(Status::invalid_input, "height is 0: the optical centre would lie in the triangle's plane");
  if (geometry::collinearity(M[0], M[1], M[2]) <= 1e-9)
    return O::failure(Status::invalid_input, "the triangle's points are collinear (or coincide)");

  Theorem3Construction c;
  c.object_points = M;
  const Vec3 n = (M[1] - M[0]).cross(M[2] - M[0]).normalized();
  for (int j = 0; j < 3; ++j) {
    const Vec3 a = M[(j + 1) % 3] - M[j], b = M[(j + 2) % 3] - M[j];
    if (std::abs(a.dot(b)) <= kRightAngleCosine * a.norm() * b.norm()) c.right_angle_vertex = j;
  }
  c.case_number = c.right_angle_vertex < 0 ? 1 : 2;
  const int j = c.right_angle_vertex;
  c.foot = c.case_number == 1 ? orthocentre(M) : foot_on_line(M[j], M[(j + 1) % 3], M[(j + 2) % 3]);
  c.center = c.foot + h * n;
  const Vec3& O_ = c.center;
  c.camera = camera_looking_at(O_, (M[0] + M[1] + M[2]) / 3.0);

  std::vector<Vec3> object(M.begin(), M.end()), rays(3);
  Eigen::Vector3d X0;
  for (int i = 0; i < 3; ++i) {
    c.bearings[i] = c.camera.R * (M[i] - O_);
    rays[i] = c.bearings[i];
    X0[i] = (M[i] - O_).norm();
  }

  // Geometric solutions: the triangle, and M'_i for each vertex whose swing is used.
  std::vector<Eigen::Vector3d> solutions{X0};
  double h_min2 = 0;
  for (int i = 0; i < 3; ++i) {
    if (c.case_number == 2 && i != j) continue;
    const Vec3 C = foot_on_line(M[i], M[(i + 1) % 3], M[(i + 2) % 3]);
    const double r2 = (M[i] - C).squaredNorm();
    h_min2 = std::max(h_min2, r2 - (c.foot - C).squaredNorm());
    const double s = ((O_ - C).squaredNorm() - r2) / (M[i] - O_).squaredNorm();
    Eigen::Vector3d X = X0;
    X[i] *= s;
    solutions.push_back(X);
  }
  if (h * h <= h_min2)
    return O::failure(Status::invalid_input, "height " + number(h) + " gives fewer than four solutions for this triangle: |h| must exceed " +
                                                 number(std::sqrt(h_min2)));
  c.geometric_count = static_cast<int>(solutions.size());

  if (c.case_number == 2) {
    const p3p::TripleData q = p3p::triple_from_bearings({rays[0].normalized(), rays[1].normalized(), rays[2].normalized()},
                                                        (M[0] - M[1]).norm(), (M[0] - M[2]).norm(), (M[1] - M[2]).norm());
    for (const Eigen::Vector3d& X : search_solutions(q)) {
      bool known = false;
      for (const auto& Y : solutions) known = known || same(X, Y);
      if (!known) solutions.push_back(X);
    }
  }
  for (size_t a = 0; a < solutions.size(); ++a)
    for (size_t b = a + 1; b < solutions.size(); ++b)
      if (same(solutions[a], solutions[b]))
        return O::failure(Status::invalid_input, "at height " + number(h) + " two of the constructed solutions coincide; choose another height");
  if (solutions.size() != 4)
    return O::failure(Status::invalid_input, "at height " + number(h) + " this right triangle has " +
                                                 std::to_string(solutions.size()) + " solutions, not 4; try a larger |h|");

  for (const Eigen::Vector3d& X : solutions) {
    std::vector<double> depths(3);
    for (int i = 0; i < 3; ++i) depths[i] = X[i] / rays[i].norm();
    const Outcome<Pose> pose = pose_from_depths(object, rays, depths);
    if (!pose.ok()) return O::failure(Status::internal_error, pose.error.message);
    c.distances.push_back({X[0], X[1], X[2]});
    c.poses.push_back(pose.value);
  }
  return O{c, {}};
}

}  // namespace pnpkit
