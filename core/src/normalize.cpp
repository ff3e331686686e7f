// Step 2 of the pipeline: validate the input once and turn it into rays m_i and distances d_ij.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "normalize.hpp"

namespace pnpkit {

namespace {

std::string where(const char* field, size_t i, int j = -1) {
  std::ostringstream os;
  os << field << '[' << i << ']';
  if (j >= 0) os << '[' << j << ']';
  return os.str();
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// The first NaN or infinity among the rows of a list of vectors, as an Error.
template <class V>
bool check_finite(const std::vector<V>& rows, const char* field, Error& error) {
  for (size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < rows[i].size(); ++j)
      if (!std::isfinite(rows[i][j])) {
        error = {Status::not_finite, where(field, i, j) + (std::isnan(rows[i][j]) ? " is NaN" : " is infinite")};
        return false;
      }
  return true;
}

bool check_tolerance(const Options& options, Error& error) {
  if (!(options.tolerance > 0) || !(options.tolerance < 1)) {
    error = {Status::invalid_tolerance,
             "tolerance is " + number(options.tolerance) + "; it must be a number in (0, 1) (radians)"};
    return false;
  }
  if (!options.distance && !options.rotation && !options.orthogonal) {
    error = {Status::invalid_input, "definitions is empty: ask for at least one of distance, rotation, orthogonal"};
    return false;
  }
  return true;
}

void fill_point_distances(Normalized& out) {
  out.distances.resize(out.n, out.n);
  for (int i = 0; i < out.n; ++i)
    for (int j = 0; j < out.n; ++j) out.distances(i, j) = (out.object_points[i] - out.object_points[j]).norm();
}

}  // namespace

Outcome<Normalized> detail::normalize_rays(const Problem& problem, const Options& options) {
  using O = Outcome<Normalized>;
  Error error;
  if (!check_tolerance(options, error)) return O::failure(error.status, error.message);

  const size_t n = problem.object_points.size();
  const bool uses_bearings = problem.image_kind == ImageKind::bearings;
  const size_t image_rows = uses_bearings ? problem.bearings.size() : problem.image_points.size();
  const char* image_field = uses_bearings ? "bearings" : "image_points";
  if (image_rows != n) {
    std::ostringstream os;
    os << image_field << " has " << image_rows << " rows but object_points has " << n;
    return O::failure(Status::invalid_input, os.str());
  }
  if (n < 3) {
    std::ostringstream os;
    os << "PnP needs at least 3 points; got " << n;
    return O::failure(Status::invalid_count, os.str());
  }
  if (n > static_cast<size_t>(kMaxPoints)) {
    std::ostringstream os;
    os << "object_points has " << n << " points, more than the " << kMaxPoints << " any call takes";
    return O::failure(Status::invalid_count, os.str());
  }
  if (!check_finite(problem.object_points, "object_points", error) ||
      !check_finite(problem.image_points, "image_points", error) ||
      !check_finite(problem.bearings, "bearings", error))
    return O::failure(error.status, error.message);

  Normalized out;
  out.n = static_cast<int>(n);
  out.has_points = true;
  out.image_kind = problem.image_kind;
  out.intrinsics = problem.intrinsics;
  out.object_points = problem.object_points;
  out.rays.resize(n);
  if (problem.image_kind == ImageKind::pixels) {
    const Intrinsics& K = problem.intrinsics;
    const double values[] = {K.fx, K.fy, K.cx, K.cy, K.skew};
    const char* names[] = {"fx", "fy", "cx", "cy", "skew"};
    for (int i = 0; i < 5; ++i)
      if (!std::isfinite(values[i]))
        return O::failure(Status::not_finite, std::string("intrinsics.") + names[i] + " is not finite");
    if (!(K.fx > 0)) return O::failure(Status::invalid_intrinsics, "intrinsics.fx is " + number(K.fx) + "; it must be positive");
    if (!(K.fy > 0)) return O::failure(Status::invalid_intrinsics, "intrinsics.fy is " + number(K.fy) + "; it must be positive");
    // A denormal focal length: K is invertible, but not in doubles.
    if (!std::isfinite(1 / K.fx)) return O::failure(Status::invalid_intrinsics, "intrinsics.fx is " + number(K.fx) + "; it is too small to invert");
    if (!std::isfinite(1 / K.fy)) return O::failure(Status::invalid_intrinsics, "intrinsics.fy is " + number(K.fy) + "; it is too small to invert");
    // m = K^-1 (u, v, 1): K is upper triangular, so back-substitute, by the reciprocals (a division
    // per point costs more than the rest of the loop).
    const double inverse_fx = 1 / K.fx, inverse_fy = 1 / K.fy;
    for (size_t i = 0; i < n; ++i) {
      const double y = (problem.image_points[i].y() - K.cy) * inverse_fy;
      const double x = (problem.image_points[i].x() - K.cx - K.skew * y) * inverse_fx;
      out.rays[i] = Vec3(x, y, 1.0);
    }
  } else if (problem.image_kind == ImageKind::normalized) {
    for (size_t i = 0; i < n; ++i) out.rays[i] = Vec3(problem.image_points[i].x(), problem.image_points[i].y(), 1.0);
  } else {
    for (size_t i = 0; i < n; ++i) {
      if (!(problem.bearings[i].norm() > 0)) return O::failure(Status::invalid_input, where("bearings", i) + " is the zero vector");
      out.rays[i] = problem.bearings[i];
    }
  }
  out.bearings.resize(n);
  for (size_t i = 0; i < n; ++i) {
    out.bearings[i] = out.rays[i].normalized();
    if (!out.bearings[i].allFinite() || !std::isfinite(out.rays[i].squaredNorm()))
      return O::failure(Status::not_finite, "the ray of " + where(image_field, i) + " overflows: its coordinates are too large");
  }
  return O{std::move(out), {}};
}

Outcome<Normalized> normalize(const Problem& problem, const Options& options) {
  using O = Outcome<Normalized>;
  // The n x n matrices below: refuse an n they cannot be built for before anything is allocated
  // (the row-count and n < 3 checks of normalize_rays come first, as for every n).
  const size_t n = problem.object_points.size();
  const size_t image_rows = problem.image_kind == ImageKind::bearings ? problem.bearings.size() : problem.image_points.size();
  if (image_rows == n && n > static_cast<size_t>(kMaxSolvePoints)) {
    std::ostringstream os;
    os << "object_points has " << n << " points, more than the " << kMaxSolvePoints
       << " that solve and classify take (they build n x n matrices): use ransac or solve_least_squares";
    return O::failure(Status::invalid_count, os.str());
  }
  O o = detail::normalize_rays(problem, options);
  if (!o.ok()) return o;
  Normalized& out = o.value;
  out.cosines.resize(out.n, out.n);
  for (int i = 0; i < out.n; ++i)
    for (int j = 0; j < out.n; ++j) out.cosines(i, j) = std::clamp(out.bearings[i].dot(out.bearings[j]), -1.0, 1.0);
  fill_point_distances(out);
  if (!out.distances.allFinite()) return O::failure(Status::not_finite, "object_points are too large: their distances overflow");
  return o;
}

Outcome<Normalized> normalize(const DistanceProblem& problem, const Options& options) {
  using O = Outcome<Normalized>;
  Error error;
  if (!check_tolerance(options, error)) return O::failure(error.status, error.message);
  const auto& D = problem.distances;
  const auto& T = problem.ray_angles;
  if (D.rows() != D.cols() || T.rows() != T.cols() || D.rows() != T.rows()) {
    std::ostringstream os;
    os << "distances is " << D.rows() << "x" << D.cols() << " and ray_angles is " << T.rows() << "x" << T.cols()
       << "; both must be the same n x n";
    return O::failure(Status::invalid_input, os.str());
  }
  const int n = static_cast<int>(D.rows());
  if (n < 3) return O::failure(Status::invalid_count, "PnP needs at least 3 points; got " + std::to_string(n));
  if (n > kMaxSolvePoints)
    return O::failure(Status::invalid_count, "distances has " + std::to_string(n) + " rows, more than the " +
                                                 std::to_string(kMaxSolvePoints) + " points solve and classify take");
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const char* field = nullptr;
      if (!std::isfinite(D(i, j))) field = "distances";
      else if (!std::isfinite(T(i, j))) field = "ray_angles";
      if (field) return O::failure(Status::not_finite, where(field, i, j) + " is not finite");
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto check = [&](const Eigen::MatrixXd& M, const char* field, double lo, double hi) -> bool {
        if (i == j ? M(i, j) != 0 : !(M(i, j) >= lo && M(i, j) <= hi)) {
          error = {Status::invalid_input, where(field, i, j) + " is " + number(M(i, j)) +
                                              (i == j ? "; the diagonal must be 0" : "; it is out of range")};
          return false;
        }
        if (std::abs(M(i, j) - M(j, i)) > options.tolerance * std::max(std::abs(M(i, j)), std::abs(M(j, i)))) {
          error = {Status::invalid_input, std::string(field) + " is not symmetric: " + where(field, i, j) + " = " +
                                              number(M(i, j)) + " but " + where(field, j, i) + " = " + number(M(j, i))};
          return false;
        }
        return true;
      };
      if (!check(D, "distances", 0, INFINITY) || !check(T, "ray_angles", 0, M_PI))
        return O::failure(error.status, error.message);
    }
  Normalized out;
  out.n = n;
  out.has_points = false;
  out.distances = D;
  out.cosines.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) out.cosines(i, j) = i == j ? 1.0 : std::cos(T(i, j));
  return O{out, {}};
}

}  // namespace pnpkit
