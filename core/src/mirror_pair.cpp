// Result 3's configuration (Section 4, proof in Appendix A): a P3P problem plus control points on
// the line through a pair of mirrored optical centres.
//
// Take rotation solution (R, t) of the P3P problem M1 M2 M3, with centre O = -R^T t, and its
// Def 3 twin (R', t') = mirror_pose(): the reflection across the plane M1M2M3, R' = R H,
// t' = t + 2 (n.M1) R n, H = I - 2 n n^T, whose centre O' is the mirror image of O. The new points
//     M_{3+k} = O + lambda_k (O' - O),   k = 1, 2, ...
// lie on the normal of the plane through O. The true camera sees each one along
//     R M + t = R (M - O) = lambda_k R (O' - O),
// the direction of the plane's normal (the vanishing point r3 of Appendix A, up to sign), so all
// the new images coincide. The twin sees M as the true camera sees its mirror image
//     R' M + t' = R (refl(M) - O) = (1 - lambda_k) R (O' - O),
// and both are positive multiples of one ray exactly when 0 < lambda_k < 1, i.e. M lies between
// O and O'. With lambda_k < 0 or > 1 the twin sees M behind it (the antipodal ray), so only one of
// the pair would fit; those lambdas are refused. lambda_k = 1/2 puts M in the plane M1M2M3, which
// Result 3 excludes (no four points coplanar; then c_j = 0 in (A)), and is refused too, as is
// any lambda that puts M within tolerance of that plane, or of another point.
//
// Assumptions: the P3P problem is solvable by pnpkit::solve (n = 3, non-collinear points, distinct
// rays) and `solution` indexes Result::rotation; O is off the plane (else O' = O and the line is
// undefined). For normalized and pixel images the camera must see every new point in front of
// it (z > 0), or (x/z, y/z) would be the image of a point behind the camera; bearings carry the
// direction itself. The new images are computed from the stored points M (R M + t), so they are
// what the camera sees of the numbers returned.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string lambda_label(size_t k, double lambda) {
  return "lambdas[" + std::to_string(k) + "] = " + number(lambda);
}

// Points closer than this, relative to the largest distance, are taken to coincide: the solver's
// default tolerance (Options::tolerance), so that it would refuse what is refused here.
constexpr double kCoincidence = 1e-9;

}  // namespace

Outcome<Problem> construct_mirror_pair(const Problem& p3p, int solution, const std::vector<double>& lambdas) {
  using Out = Outcome<Problem>;
  if (p3p.object_points.size() != 3)
    return Out::failure(Status::invalid_count, "construct_mirror_pair needs a P3P problem: object_points must hold 3 points, got " +
                                                   std::to_string(p3p.object_points.size()));
  if (lambdas.empty())
    return Out::failure(Status::invalid_input, "lambdas is empty: give at least one parameter for a new point M = O + lambda (O' - O)");
  for (size_t k = 0; k < lambdas.size(); ++k) {
    const double l = lambdas[k];
    if (!std::isfinite(l))
      return Out::failure(Status::not_finite, "lambdas[" + std::to_string(k) + "] is " + (std::isnan(l) ? "NaN" : "infinite"));
    if (l == 0 || l == 1)
      return Out::failure(Status::invalid_input, lambda_label(k, l) + " puts the new point at the optical centre " +
                                                     (l == 0 ? "O" : "O'") + " itself");
    if (!(l > 0 && l < 1))
      return Out::failure(Status::invalid_input,
                          lambda_label(k, l) + " is outside (0, 1): the new point would not lie between O and O', so " +
                              (l < 0 ? "the true camera" : "the mirror camera") +
                              " would see it behind it (on the antipodal ray) and the pair would not both fit");
    if (l == 0.5)
      return Out::failure(Status::invalid_input, lambda_label(k, l) +
                                                     " puts the new point in the plane M1M2M3: Result 3 assumes no four "
                                                     "control points are coplanar");
  }

  const Outcome<Result> solved = solve(p3p);
  if (!solved.ok())
    return Out::failure(solved.error.status, "the P3P problem could not be solved: " + solved.error.message);
  const std::vector<PoseSolution>& rotations = solved.value.rotation.solutions;
  const int count = static_cast<int>(rotations.size());
  if (solution < 0 || solution >= count)
    return Out::failure(Status::invalid_input,
                        "solution " + std::to_string(solution) + " is out of range: the P3P problem has " + std::to_string(count) +
                            " rotation solution" + (count == 1 ? "" : "s") +
                            (count == 0 ? "" : " (indices 0 to " + std::to_string(count - 1) + ")"));

  const std::array<Vec3, 3> triangle{p3p.object_points[0], p3p.object_points[1], p3p.object_points[2]};
  const Pose pose{rotations[solution].R, rotations[solution].t};
  const Pose twin = mirror_pose(triangle, pose);
  const Vec3 O = -pose.R.transpose() * pose.t;
  const Vec3 O_mirror = -twin.R.transpose() * twin.t;
  const Vec3 axis = O_mirror - O;

  double scale = 0;
  for (const Vec3& M : triangle) scale = std::max(scale, (M - O).norm());
  if (!(axis.norm() > kCoincidence * scale))
    return Out::failure(Status::degenerate_configuration,
                        "the optical centre of solution " + std::to_string(solution) +
                            " lies in the plane M1M2M3: it is its own mirror image and there is no line O O'");

  // The new points, then a check that none coincides with another point (as solve() would refuse).
  std::vector<Vec3> points(triangle.begin(), triangle.end());
  for (double l : lambdas) points.push_back(O + l * axis);
  for (size_t a = 0; a < points.size(); ++a)
    for (size_t b = a + 1; b < points.size(); ++b) scale = std::max(scale, (points[a] - points[b]).norm());
  const Vec3 normal = (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]).normalized();
  for (size_t b = 3; b < points.size(); ++b)
    if (std::abs(normal.dot(points[b] - triangle[0])) <= kCoincidence * scale)
      return Out::failure(Status::invalid_input, "the point of " + lambda_label(b - 3, lambdas[b - 3]) +
                                                     " lies in the plane M1M2M3 to within tolerance: Result 3 assumes no "
                                                     "four control points are coplanar");
  for (size_t b = 3; b < points.size(); ++b)
    for (size_t a = 0; a < b; ++a)
      if ((points[a] - points[b]).norm() <= kCoincidence * scale) {
        const std::string other = a < 3 ? "control point M" + std::to_string(a + 1)
                                        : "the point of " + lambda_label(a - 3, lambdas[a - 3]);
        return Out::failure(Status::invalid_input,
                            "the point of " + lambda_label(b - 3, lambdas[b - 3]) + " coincides with " + other);
      }

  Problem out = p3p;
  const Intrinsics& K = p3p.intrinsics;
  for (size_t b = 3; b < points.size(); ++b) {
    const Vec3& M = points[b];
    const Vec3 P = pose.R * M + pose.t;  // what the true camera sees
    out.object_points.push_back(M);
    if (p3p.image_kind == ImageKind::bearings) {
      out.bearings.push_back(P);
      continue;
    }
    if (!(P.z() > 0))
      return Out::failure(Status::invalid_input,
                          "the camera of solution " + std::to_string(solution) + " sees the point of " +
                              lambda_label(b - 3, lambdas[b - 3]) + " at depth z = " + number(P.z()) +
                              ", not in front of it: it has no " +
                              (p3p.image_kind == ImageKind::pixels ? "pixel" : "normalized") +
                              " image (every lambda in (0, 1) lies in that direction, the plane's normal); pose the problem in bearings");
    const double x = P.x() / P.z(), y = P.y() / P.z();
    if (p3p.image_kind == ImageKind::normalized)
      out.image_points.emplace_back(x, y);
    else
      out.image_points.emplace_back(K.fx * x + K.skew * y + K.cx, K.fy * y + K.cy);
  }
  return Out{out, {}};
}

}  // namespace pnpkit
