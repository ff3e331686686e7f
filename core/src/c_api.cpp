// The C ABI of pnpkit.h: a thin layer over the C++ API of pnpkit.hpp.
//
// This is the one file that converts between the C structs and the C++ types. It has no maths of
// its own: it checks pointers and counts, copies C arrays into C++ values, calls the C++ API and
// copies the answer back into the caller's buffers. Every entry point catches every exception, so
// nothing throws across the boundary, and there is no global mutable state.
#include "pnpkit/pnpkit.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "normalize.hpp"
#include "parallel.hpp"
#include "pnpkit/pnpkit.hpp"

// ---- pnp_status_t and pnpkit::Status are one enum. ----
static_assert(PNP_OK == static_cast<int>(pnpkit::Status::ok), "PNP_OK");
static_assert(PNP_ERR_NULL_POINTER == static_cast<int>(pnpkit::Status::null_pointer), "null_pointer");
static_assert(PNP_ERR_INVALID_COUNT == static_cast<int>(pnpkit::Status::invalid_count), "invalid_count");
static_assert(PNP_ERR_NOT_FINITE == static_cast<int>(pnpkit::Status::not_finite), "not_finite");
static_assert(PNP_ERR_INVALID_INTRINSICS == static_cast<int>(pnpkit::Status::invalid_intrinsics),
              "invalid_intrinsics");
static_assert(PNP_ERR_INVALID_TOLERANCE == static_cast<int>(pnpkit::Status::invalid_tolerance),
              "invalid_tolerance");
static_assert(PNP_ERR_COINCIDENT_POINTS == static_cast<int>(pnpkit::Status::coincident_points),
              "coincident_points");
static_assert(PNP_ERR_COINCIDENT_RAYS == static_cast<int>(pnpkit::Status::coincident_rays),
              "coincident_rays");
static_assert(PNP_ERR_BUFFER_TOO_SMALL == static_cast<int>(pnpkit::Status::buffer_too_small),
              "buffer_too_small");
static_assert(PNP_ERR_INVALID_INPUT == static_cast<int>(pnpkit::Status::invalid_input), "invalid_input");
static_assert(PNP_ERR_PARSE == static_cast<int>(pnpkit::Status::parse_error), "parse_error");
static_assert(PNP_ERR_DEGENERATE_CONFIGURATION ==
                  static_cast<int>(pnpkit::Status::degenerate_configuration),
              "degenerate_configuration");
static_assert(PNP_ERR_INTERNAL == static_cast<int>(pnpkit::Status::internal_error), "internal_error");
static_assert(PNP_STATUS_COUNT == pnpkit::kStatusCount, "PNP_STATUS_COUNT");

// ---- The other enums that cross the ABI by value. ----
static_assert(PNP_CASE_I == static_cast<int>(pnpkit::P3PCase::i), "case i");
static_assert(PNP_CASE_II == static_cast<int>(pnpkit::P3PCase::ii), "case ii");
static_assert(PNP_CASE_III == static_cast<int>(pnpkit::P3PCase::iii), "case iii");
static_assert(PNP_CASE_IV == static_cast<int>(pnpkit::P3PCase::iv), "case iv");
static_assert(PNP_MESSAGE_CAPACITY >= 2, "PNP_MESSAGE_CAPACITY");
static_assert(PNP_MAX_DEPTH_RATIOS == 4, "a quartic has at most 4 roots");
static_assert(PNP_P3P_MAX_POSES == 4, "P3PPoses holds 4 (Theorem 1)");
static_assert(std::numeric_limits<unsigned long long>::digits == 64, "pnp_ransac_options_t.seed is a 64-bit seed");
static_assert(PNP_MAX_POINTS == pnpkit::kMaxPoints, "PNP_MAX_POINTS");
static_assert(PNP_MAX_SOLVE_POINTS == pnpkit::kMaxSolvePoints, "PNP_MAX_SOLVE_POINTS");
static_assert(PNP_RANSAC_THRESHOLD_PX == pnpkit::kRansacThresholdPx, "PNP_RANSAC_THRESHOLD_PX");
static_assert(PNP_RANSAC_THRESHOLD_NORMALIZED == pnpkit::kRansacThresholdNormalized, "PNP_RANSAC_THRESHOLD_NORMALIZED");

namespace {

using pnpkit::Mat3;
using pnpkit::Vec2;
using pnpkit::Vec3;

// The largest n any call accepts (PNP_MAX_POINTS), checked before vectors are built: it also catches
// a garbage or negative n converted to size_t. The calls that build n x n matrices are limited
// further by the C++ API (PNP_MAX_SOLVE_POINTS), with its message.
constexpr std::size_t kMaxPoints = PNP_MAX_POINTS;
// A distance problem reads two n x n matrices, so its guard is on the number of entries.
constexpr std::size_t kMaxDistancePoints = PNP_MAX_DISTANCE_POINTS;

// A failure on its way to the caller: a status and, where the call has one, a message.
struct Failure {
  pnp_status_t status;
  std::string message;
};

// The value a C caller stored in an enum object, read without assuming it is one of the
// enumerators: C lets any int be stored there, but in C++ loading an out-of-range value through the
// enum type is undefined.
template <class E>
int raw_enum(const E& e) {
  static_assert(sizeof(E) == sizeof(int), "C enums are int-sized");
  int v;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

pnp_status_t to_c(pnpkit::Status s) {
  const int code = static_cast<int>(s);
  if (code < 0 || code >= PNP_STATUS_COUNT) return PNP_ERR_INTERNAL;
  return static_cast<pnp_status_t>(code);
}

// Copies text into a PNP_MESSAGE_CAPACITY buffer, truncating to capacity - 1 bytes and ending with
// a NUL. A truncation never cuts a UTF-8 sequence in half.
void copy_text(char* dst, const char* src, std::size_t length) {
  std::size_t len = length;
  if (len > PNP_MESSAGE_CAPACITY - 1) {
    len = PNP_MESSAGE_CAPACITY - 1;
    while (len > 0 && (static_cast<unsigned char>(src[len]) & 0xC0u) == 0x80u) --len;
  }
  if (len > 0) std::memcpy(dst, src, len);
  dst[len] = '\0';
}

void copy_text(char* dst, const std::string& src) { copy_text(dst, src.data(), src.size()); }

void copy_text(char* dst, const char* src) {
  if (src == nullptr) src = "";
  copy_text(dst, src, std::strlen(src));
}

// Returns status after writing message into msg (if there is one to write into).
pnp_status_t report(char* msg, pnp_status_t status, const char* message) {
  if (msg != nullptr) copy_text(msg, message);
  return status;
}

pnp_status_t report(char* msg, const Failure& f) {
  if (msg != nullptr) copy_text(msg, f.message);
  return f.status;
}

// The body of every entry point that can fail: runs f, and turns any exception into
// PNP_ERR_INTERNAL. The messages written here allocate nothing.
template <class F>
pnp_status_t guarded(char* msg, F&& f) noexcept {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return report(msg, PNP_ERR_INTERNAL, "internal error: out of memory");
  } catch (const std::exception& e) {
    if (msg != nullptr) {
      static const char prefix[] = "internal error: ";
      constexpr std::size_t used = sizeof prefix - 1;
      static_assert(used < PNP_MESSAGE_CAPACITY, "prefix fits");
      std::memcpy(msg, prefix, used);
      const char* what = e.what() != nullptr ? e.what() : "";
      const std::size_t len = std::strlen(what);
      // Room for PNP_MESSAGE_CAPACITY - 1 - used bytes after the prefix, then the NUL.
      std::size_t room = PNP_MESSAGE_CAPACITY - 1 - used;
      if (len <= room) room = len;
      else while (room > 0 && (static_cast<unsigned char>(what[room]) & 0xC0u) == 0x80u) --room;
      std::memcpy(msg + used, what, room);
      msg[used + room] = '\0';
    }
    return PNP_ERR_INTERNAL;
  } catch (...) {
    return report(msg, PNP_ERR_INTERNAL, "internal error: unknown exception");
  }
}

std::string count_text(std::size_t n) { return std::to_string(n); }

// ---- C -> C++ ----

// 3n doubles -> n points.
std::vector<Vec3> to_vec3s(const double* p, std::size_t n) {
  std::vector<Vec3> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return out;
}

// 2n doubles -> n points.
std::vector<Vec2> to_vec2s(const double* p, std::size_t n) {
  std::vector<Vec2> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.emplace_back(p[2 * i], p[2 * i + 1]);
  return out;
}

std::vector<double> to_doubles(const double* p, std::size_t n) { return std::vector<double>(p, p + n); }

Mat3 to_mat3(const double* r) {  // row-major
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[3 * i + j];
  return m;
}

Vec3 to_vec3(const double* v) { return Vec3(v[0], v[1], v[2]); }

Eigen::MatrixXd to_square_matrix(const double* p, std::size_t n) {  // row-major n x n
  const auto en = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd m(en, en);
  for (Eigen::Index i = 0; i < en; ++i)
    for (Eigen::Index j = 0; j < en; ++j) m(i, j) = p[static_cast<std::size_t>(i) * n + static_cast<std::size_t>(j)];
  return m;
}

// ---- C++ -> C ----

void from_mat3(const Mat3& m, double* r) {  // row-major
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = m(i, j);
}

void from_vec3(const Vec3& v, double* out) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

pnp_point_configuration_t from_points(pnpkit::PointConfiguration c) {
  switch (c) {
    case pnpkit::PointConfiguration::general: return PNP_POINTS_GENERAL;
    case pnpkit::PointConfiguration::collinear: return PNP_POINTS_COLLINEAR;
    case pnpkit::PointConfiguration::coincident: return PNP_POINTS_COINCIDENT;
    case pnpkit::PointConfiguration::coplanar: return PNP_POINTS_COPLANAR;
  }
  return PNP_POINTS_GENERAL;
}

pnp_ray_configuration_t from_rays(pnpkit::RayConfiguration c) {
  switch (c) {
    case pnpkit::RayConfiguration::general: return PNP_RAYS_GENERAL;
    case pnpkit::RayConfiguration::coplanar: return PNP_RAYS_COPLANAR;
    case pnpkit::RayConfiguration::coincident: return PNP_RAYS_COINCIDENT;
  }
  return PNP_RAYS_GENERAL;
}

pnp_case_t from_case(pnpkit::P3PCase c) { return static_cast<pnp_case_t>(static_cast<int>(c)); }

void from_configuration(const pnpkit::Configuration& c, pnp_configuration_t& out) {
  std::memset(&out, 0, sizeof out);
  out.n = c.n > 0 ? static_cast<std::size_t>(c.n) : 0;
  out.points = from_points(c.points);
  out.rays = from_rays(c.rays);
  const std::size_t notes = c.notes.size() < PNP_MAX_NOTES ? c.notes.size() : PNP_MAX_NOTES;
  out.note_count = notes;
  for (std::size_t i = 0; i < notes; ++i) copy_text(out.notes[i], c.notes[i]);
  out.ill_conditioned = c.ill_conditioned ? 1 : 0;
  out.condition_number = c.condition_number;
  for (std::size_t i = 0; i < 3; ++i) out.triple[i] = c.triple[i] > 0 ? static_cast<std::size_t>(c.triple[i]) : 0;
}

// Absent: present 0, indices -1, numbers 0.
void reset_mirror_pair(pnp_mirror_pair_t& out) {
  std::memset(&out, 0, sizeof out);
  out.orthogonal[0] = out.orthogonal[1] = -1;
  out.rotation = -1;
}

void from_mirror_pair(const std::optional<pnpkit::MirrorPair>& pair, pnp_mirror_pair_t& out) {
  reset_mirror_pair(out);
  if (!pair) return;
  out.present = 1;
  out.orthogonal[0] = pair->orthogonal[0];
  out.orthogonal[1] = pair->orthogonal[1];
  out.rotation = pair->rotation;
  out.line_distance = pair->line_distance;
  out.image_spread = pair->image_spread;
  out.only_solutions = pair->only_solutions ? 1 : 0;
}

void from_family(const std::optional<pnpkit::Family>& family, pnp_family_t& out) {
  std::memset(&out, 0, sizeof out);
  if (!family) return;
  out.present = 1;
  from_vec3(family->line_point, out.line_point);
  from_vec3(family->line_direction, out.line_direction);
  from_vec3(family->circle_center, out.circle_center);
  out.circle_radius = family->circle_radius;
}

// ---- Arguments ----

// A C image kind with images (not PNP_IMAGE_NONE) as the C++ one; nullopt for any other value.
std::optional<pnpkit::ImageKind> image_kind_of(int kind) {
  switch (kind) {
    case PNP_IMAGE_NORMALIZED: return pnpkit::ImageKind::normalized;
    case PNP_IMAGE_PIXELS: return pnpkit::ImageKind::pixels;
    case PNP_IMAGE_BEARINGS: return pnpkit::ImageKind::bearings;
    default: return std::nullopt;
  }
}

bool all_finite(const double* v, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// No ray of 3n doubles is the zero vector.
bool no_zero_ray(const double* rays, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (rays[3 * i] == 0 && rays[3 * i + 1] == 0 && rays[3 * i + 2] == 0) return false;
  return true;
}

pnp_status_t check_count(std::size_t n, const char* what, std::string& message) {
  if (n > kMaxPoints) {
    message = std::string(what) + " is " + count_text(n) + ", more than the " + count_text(kMaxPoints) +
              " points any call accepts";
    return PNP_ERR_INVALID_COUNT;
  }
  return PNP_OK;
}

// options (NULL: the defaults) -> pnpkit::Options.
bool to_options(const pnp_options_t* options, pnpkit::Options& out, Failure& failure) {
  pnp_options_t o;
  pnp_options_default(&o);
  if (options != nullptr) o = *options;
  if (o.definitions == 0u) {
    failure = {PNP_ERR_INVALID_INPUT,
               "options->definitions is 0: ask for at least one of PNP_DEF_DISTANCE, PNP_DEF_ROTATION "
               "and PNP_DEF_ORTHOGONAL"};
    return false;
  }
  if ((o.definitions & ~PNP_DEF_ALL) != 0u) {
    failure = {PNP_ERR_INVALID_INPUT, "options->definitions has unknown bits " +
                                          std::to_string(o.definitions & ~PNP_DEF_ALL) +
                                          " (only PNP_DEF_ALL = 7 is defined)"};
    return false;
  }
  out = pnpkit::Options{};
  out.tolerance = o.tolerance;
  out.distance = (o.definitions & PNP_DEF_DISTANCE) != 0u;
  out.rotation = (o.definitions & PNP_DEF_ROTATION) != 0u;
  out.orthogonal = (o.definitions & PNP_DEF_ORTHOGONAL) != 0u;
  return true;
}

// The C problem as one of the two C++ problems.
struct CxxProblem {
  bool distance_only = false;
  pnpkit::Problem problem;
  pnpkit::DistanceProblem distance_problem;
};

bool to_problem(const pnp_problem_t* p, CxxProblem& out, Failure& failure) {
  if (p == nullptr) {
    failure = {PNP_ERR_NULL_POINTER, "problem is NULL"};
    return false;
  }
  const std::size_t n = p->n;
  std::string message;
  if (check_count(n, "problem->n", message) != PNP_OK) {
    failure = {PNP_ERR_INVALID_COUNT, message};
    return false;
  }
  // Read as an int: a C caller may store any value in the enum.
  const int kind = raw_enum(p->image_kind);
  switch (kind) {
    case PNP_IMAGE_NORMALIZED:
    case PNP_IMAGE_PIXELS:
    case PNP_IMAGE_BEARINGS: {
      const bool bearings = kind == PNP_IMAGE_BEARINGS;
      if (n > 0 && p->object_points == nullptr) {
        failure = {PNP_ERR_NULL_POINTER, "problem->object_points is NULL (3n doubles expected)"};
        return false;
      }
      if (n > 0 && p->image_points == nullptr) {
        failure = {PNP_ERR_NULL_POINTER, bearings ? "problem->image_points is NULL (3n doubles of bearings expected)"
                                                  : "problem->image_points is NULL (2n doubles expected)"};
        return false;
      }
      out.distance_only = false;
      out.problem = pnpkit::Problem{};
      if (n > 0) out.problem.object_points = to_vec3s(p->object_points, n);
      if (bearings) {
        out.problem.image_kind = pnpkit::ImageKind::bearings;
        if (n > 0) out.problem.bearings = to_vec3s(p->image_points, n);
      } else {
        out.problem.image_kind =
            kind == PNP_IMAGE_PIXELS ? pnpkit::ImageKind::pixels : pnpkit::ImageKind::normalized;
        if (n > 0) out.problem.image_points = to_vec2s(p->image_points, n);
      }
      if (kind == PNP_IMAGE_PIXELS) {
        out.problem.intrinsics.fx = p->intrinsics.fx;
        out.problem.intrinsics.fy = p->intrinsics.fy;
        out.problem.intrinsics.cx = p->intrinsics.cx;
        out.problem.intrinsics.cy = p->intrinsics.cy;
        out.problem.intrinsics.skew = p->intrinsics.skew;
      }
      return true;
    }
    case PNP_IMAGE_NONE: {
      if (n > kMaxDistancePoints) {
        failure = {PNP_ERR_INVALID_COUNT, "problem->n is " + count_text(n) + ", more than the " +
                                              count_text(kMaxDistancePoints) +
                                              " points a distance problem (PNP_IMAGE_NONE) accepts"};
        return false;
      }
      if (n > 0 && p->distances == nullptr) {
        failure = {PNP_ERR_NULL_POINTER, "problem->distances is NULL (n*n doubles expected)"};
        return false;
      }
      if (n > 0 && p->ray_angles == nullptr) {
        failure = {PNP_ERR_NULL_POINTER, "problem->ray_angles is NULL (n*n doubles expected)"};
        return false;
      }
      out.distance_only = true;
      out.distance_problem = pnpkit::DistanceProblem{};
      out.distance_problem.distances = n > 0 ? to_square_matrix(p->distances, n) : Eigen::MatrixXd(0, 0);
      out.distance_problem.ray_angles = n > 0 ? to_square_matrix(p->ray_angles, n) : Eigen::MatrixXd(0, 0);
      return true;
    }
  }
  failure = {PNP_ERR_INVALID_INPUT,
             "problem->image_kind is " + std::to_string(kind) +
                 "; expected PNP_IMAGE_NORMALIZED, PNP_IMAGE_PIXELS, PNP_IMAGE_BEARINGS or PNP_IMAGE_NONE"};
  return false;
}

bool normalize_problem(const CxxProblem& p, const pnpkit::Options& options, pnpkit::Normalized& out,
                       Failure& failure) {
  pnpkit::Outcome<pnpkit::Normalized> o =
      p.distance_only ? pnpkit::normalize(p.distance_problem, options) : pnpkit::normalize(p.problem, options);
  if (!o.ok()) {
    failure = {to_c(o.error.status), o.error.message};
    return false;
  }
  out = std::move(o.value);
  return true;
}

// ---- Solution buffers ----

void reset_outputs(pnp_solution_buffer_t& b) {
  b.count = 0;
  b.upper_bound = 0;
  b.requested = 0;
}

template <class S>
void set_outputs(const pnpkit::SolutionSet<S>& set, pnp_solution_buffer_t& b) {
  b.count = set.solutions.size();
  b.upper_bound = set.upper_bound ? *set.upper_bound : -1;
  b.requested = set.requested ? 1 : 0;
}

bool check_buffer_pointer(const pnp_solution_buffer_t& b, const char* name, Failure& failure) {
  if (b.capacity > 0 && b.solutions == nullptr) {
    failure = {PNP_ERR_NULL_POINTER, std::string("result->") + name + ".solutions is NULL but its capacity is " +
                                         count_text(b.capacity)};
    return false;
  }
  return true;
}

// Checks that every solution has n depths and distances, before anything is written.
bool check_sizes(const pnpkit::Result& r, std::size_t n, Failure& failure) {
  for (const pnpkit::DistanceSolution& s : r.distance.solutions)
    if (s.distances.size() != n) {
      failure = {PNP_ERR_INTERNAL, "internal error: a distance solution has " + count_text(s.distances.size()) +
                                       " distances for n = " + count_text(n)};
      return false;
    }
  for (const auto* set : {&r.rotation, &r.orthogonal})
    for (const pnpkit::PoseSolution& s : set->solutions)
      if (s.depths.size() != n || s.distances.size() != n) {
        failure = {PNP_ERR_INTERNAL, "internal error: a pose solution has " + count_text(s.depths.size()) +
                                         " depths and " + count_text(s.distances.size()) +
                                         " distances for n = " + count_text(n)};
        return false;
      }
  return true;
}

// Def 1 depths x_i = X_i / |m_i|, from the C++ conversion; empty where the caller did not ask for
// them or the problem has no rays (PNP_IMAGE_NONE: those depths are written as NaN).
bool distance_depths(const pnpkit::Result& r, const pnpkit::Normalized& normalized, std::size_t n, bool wanted,
                     std::vector<std::vector<double>>& depths, Failure& failure) {
  depths.assign(r.distance.solutions.size(), {});
  if (!wanted || normalized.rays.size() != n) return true;
  for (std::size_t k = 0; k < depths.size(); ++k) {
    depths[k] = pnpkit::depths_from_distances(normalized.rays, r.distance.solutions[k].distances);
    if (depths[k].size() != n) {
      failure = {PNP_ERR_INTERNAL, "internal error: depths_from_distances returned the wrong size"};
      return false;
    }
  }
  return true;
}

// Def 1: R, t and center zero, det 0, no twin.
void write_distance_solutions(const std::vector<pnpkit::DistanceSolution>& sols,
                              const std::vector<std::vector<double>>& depths, std::size_t n,
                              pnp_solution_buffer_t& b) {
  for (std::size_t k = 0; k < sols.size(); ++k) {
    const pnpkit::DistanceSolution& s = sols[k];
    pnp_solution_t& c = b.solutions[k];
    std::memset(&c, 0, sizeof c);  // R, t, center = 0
    c.y2 = s.y2;
    c.y3 = s.y3;
    c.residual = s.residual;
    c.det = 0;
    c.mirror_of = -1;
    c.p3p_case = from_case(s.p3p_case);
    c.cost = 0;
    c.rms_px = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      if (b.distances != nullptr) b.distances[k * n + i] = s.distances[i];
      if (b.depths != nullptr)
        b.depths[k * n + i] = depths[k].empty() ? std::numeric_limits<double>::quiet_NaN() : depths[k][i];
    }
  }
}

// The fields every pose entry carries; the rest of the entry is zeroed.
template <class S>
pnp_solution_t& start_pose_entry(const S& s, pnp_solution_t& c) {
  std::memset(&c, 0, sizeof c);
  from_mat3(s.R, c.R);
  from_vec3(s.t, c.t);
  from_vec3(s.center, c.center);
  c.residual = s.residual;
  return c;
}

// Def 2 and Def 3.
void write_pose_solutions(const std::vector<pnpkit::PoseSolution>& sols, std::size_t n, pnp_solution_buffer_t& b) {
  for (std::size_t k = 0; k < sols.size(); ++k) {
    const pnpkit::PoseSolution& s = sols[k];
    pnp_solution_t& c = start_pose_entry(s, b.solutions[k]);
    c.y2 = s.y2;
    c.y3 = s.y3;
    c.det = s.det;
    c.mirror_of = s.mirror_of;
    c.p3p_case = from_case(s.p3p_case);
    c.cost = 0;
    c.rms_px = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      if (b.depths != nullptr) b.depths[k * n + i] = s.depths[i];
      if (b.distances != nullptr) b.distances[k * n + i] = s.distances[i];
    }
  }
}

// The depths x_i (3.2) and distances X_i = |x_i| |m_i| of each least-squares pose, from the C++
// conversions; empty where the caller asked for neither.
bool least_squares_arrays(const pnpkit::Result& r, const pnpkit::Normalized& normalized, std::size_t n, bool wanted,
                          std::vector<std::vector<double>>& depths, std::vector<std::vector<double>>& distances,
                          Failure& failure) {
  depths.assign(r.least_squares.size(), {});
  distances.assign(r.least_squares.size(), {});
  if (!wanted || r.least_squares.empty()) return true;
  if (normalized.rays.size() != n || normalized.object_points.size() != n) {
    failure = {PNP_ERR_INTERNAL, "internal error: least-squares solutions for a problem without points and rays"};
    return false;
  }
  for (std::size_t k = 0; k < depths.size(); ++k) {
    const pnpkit::LeastSquaresSolution& s = r.least_squares[k];
    depths[k] = pnpkit::depths_from_pose(normalized.object_points, normalized.rays, s.R, s.t);
    distances[k] = pnpkit::distances_from_depths(normalized.rays, depths[k]);
    if (depths[k].size() != n || distances[k].size() != n) {
      failure = {PNP_ERR_INTERNAL, "internal error: the least-squares depths have the wrong size"};
      return false;
    }
    const auto finite = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
    };
    if (!finite(depths[k]) || !finite(distances[k])) {
      failure = {PNP_ERR_NOT_FINITE, "the depths of least-squares solution " + std::to_string(k) +
                                         " overflow: the input's magnitudes are too extreme for double precision; "
                                         "scale the coordinates towards 1"};
      return false;
    }
  }
  return true;
}

// Least squares: a pose, its cost and rms; det +1, no twin, no case, no ratios.
void write_least_squares(const std::vector<pnpkit::LeastSquaresSolution>& sols,
                         const std::vector<std::vector<double>>& depths,
                         const std::vector<std::vector<double>>& distances, std::size_t n, pnp_solution_buffer_t& b) {
  for (std::size_t k = 0; k < sols.size(); ++k) {
    const pnpkit::LeastSquaresSolution& s = sols[k];
    pnp_solution_t& c = start_pose_entry(s, b.solutions[k]);
    c.det = 1;
    c.mirror_of = -1;
    c.p3p_case = static_cast<pnp_case_t>(0);
    c.cost = s.cost;
    c.rms_px = s.rms_px ? *s.rms_px : std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      if (b.depths != nullptr) b.depths[k * n + i] = depths[k][i];
      if (b.distances != nullptr) b.distances[k * n + i] = distances[k][i];
    }
  }
}

pnp_status_t solve_impl(const pnp_problem_t* problem, const pnp_options_t* options, pnp_result_t& result) {
  std::memset(&result.configuration, 0, sizeof result.configuration);
  reset_outputs(result.distance);
  reset_outputs(result.rotation);
  reset_outputs(result.orthogonal);
  reset_outputs(result.least_squares);
  result.least_squares.upper_bound = -1;
  reset_mirror_pair(result.mirror_pair);
  from_family(std::nullopt, result.family);

  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  pnpkit::Options opts;
  if (!to_problem(problem, cxx, failure) || !to_options(options, opts, failure) ||
      !check_buffer_pointer(result.distance, "distance", failure) ||
      !check_buffer_pointer(result.rotation, "rotation", failure) ||
      !check_buffer_pointer(result.orthogonal, "orthogonal", failure) ||
      !check_buffer_pointer(result.least_squares, "least_squares", failure))
    return report(result.message, failure);

  pnpkit::Normalized normalized;
  if (!normalize_problem(cxx, opts, normalized, failure)) return report(result.message, failure);
  const pnpkit::Outcome<pnpkit::Result> solved = pnpkit::solve(normalized, opts);
  if (!solved.ok()) return report(result.message, Failure{to_c(solved.error.status), solved.error.message});
  const pnpkit::Result& r = solved.value;

  from_configuration(r.configuration, result.configuration);
  set_outputs(r.distance, result.distance);
  set_outputs(r.rotation, result.rotation);
  set_outputs(r.orthogonal, result.orthogonal);
  result.least_squares.count = r.least_squares.size();
  result.least_squares.upper_bound = -1;
  result.least_squares.requested = r.has_least_squares ? 1 : 0;
  from_mirror_pair(r.mirror_pair, result.mirror_pair);
  from_family(r.family, result.family);

  // Size check for all four sets before anything is written to any array.
  std::string too_small;
  const struct {
    const char* name;
    const pnp_solution_buffer_t* buffer;
  } sets[] = {{"distance", &result.distance},
              {"rotation", &result.rotation},
              {"orthogonal", &result.orthogonal},
              {"least_squares", &result.least_squares}};
  for (const auto& s : sets) {
    if (s.buffer->count > s.buffer->capacity) {
      if (!too_small.empty()) too_small += "; ";
      too_small += std::string("result->") + s.name + " needs " + count_text(s.buffer->count) +
                   " solutions but its capacity is " + count_text(s.buffer->capacity);
    }
  }
  if (!too_small.empty()) return report(result.message, Failure{PNP_ERR_BUFFER_TOO_SMALL, too_small});

  const std::size_t n = problem->n;
  if (normalized.n < 0 || static_cast<std::size_t>(normalized.n) != n)
    return report(result.message, PNP_ERR_INTERNAL, "internal error: normalize changed n");
  std::vector<std::vector<double>> depths, ls_depths, ls_distances;
  const bool ls_wanted = result.least_squares.depths != nullptr || result.least_squares.distances != nullptr;
  if (!check_sizes(r, n, failure) ||
      !distance_depths(r, normalized, n, result.distance.depths != nullptr, depths, failure) ||
      !least_squares_arrays(r, normalized, n, ls_wanted, ls_depths, ls_distances, failure))
    return report(result.message, failure);
  write_distance_solutions(r.distance.solutions, depths, n, result.distance);
  write_pose_solutions(r.rotation.solutions, n, result.rotation);
  write_pose_solutions(r.orthogonal.solutions, n, result.orthogonal);
  write_least_squares(r.least_squares, ls_depths, ls_distances, n, result.least_squares);
  result.message[0] = '\0';
  return PNP_OK;
}

// options (NULL: the defaults) -> pnpkit::RansacOptions. Only what the C types allow and the C++
// ones cannot hold is checked here; the value checks are ransac()'s.
bool to_ransac_options(const pnp_ransac_options_t* options, pnpkit::ImageKind kind, pnpkit::RansacOptions& out,
                       Failure& failure) {
  pnp_ransac_options_t o;
  pnp_ransac_options_default(&o);
  o.threshold = pnpkit::ransac_options_for(kind).threshold;  // NULL options: the kind's default
  if (options != nullptr) o = *options;
  constexpr auto kMostIterations = static_cast<std::size_t>(std::numeric_limits<int>::max());
  if (o.max_iterations > kMostIterations) {
    failure = {PNP_ERR_INVALID_INPUT, "options->max_iterations is " + count_text(o.max_iterations) + ", more than " +
                                          count_text(kMostIterations)};
    return false;
  }
  out.threshold = o.threshold;
  out.confidence = o.confidence;
  out.max_iterations = static_cast<int>(o.max_iterations);
  out.seed = o.seed;
  return true;
}

pnp_status_t ransac_impl(const pnp_problem_t* problem, const pnp_ransac_options_t* options, pnp_ransac_result_t& result,
                         unsigned char* inlier_mask) {
  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  pnpkit::RansacOptions opts;
  if (!to_problem(problem, cxx, failure)) return report(result.message, failure);
  if (cxx.distance_only)
    return report(result.message, PNP_ERR_INVALID_INPUT,
                  "problem->image_kind is PNP_IMAGE_NONE: ransac needs object_points and an image side");
  if (!to_ransac_options(options, cxx.problem.image_kind, opts, failure)) return report(result.message, failure);
  const pnpkit::Outcome<pnpkit::RansacResult> o = pnpkit::ransac(cxx.problem, opts);
  if (!o.ok()) return report(result.message, Failure{to_c(o.error.status), o.error.message});
  const pnpkit::RansacResult& r = o.value;
  const std::size_t n = problem->n;
  for (int i : r.inliers)
    if (i < 0 || static_cast<std::size_t>(i) >= n)
      return report(result.message, PNP_ERR_INTERNAL, "internal error: an inlier index is out of range");
  from_mat3(r.pose.R, result.R);
  from_vec3(r.pose.t, result.t);
  from_vec3(r.center, result.center);
  result.inlier_count = r.inliers.size();
  result.iterations = static_cast<std::size_t>(r.iterations);
  result.rms_px = r.rms_px ? *r.rms_px : std::numeric_limits<double>::quiet_NaN();
  result.residual = r.residual;
  if (inlier_mask != nullptr) {
    std::memset(inlier_mask, 0, n);
    for (int i : r.inliers) inlier_mask[i] = 1;
  }
  result.message[0] = '\0';
  return PNP_OK;
}

pnp_status_t classify_impl(const pnp_problem_t* problem, const pnp_options_t* options, pnp_result_t& result) {
  std::memset(&result.configuration, 0, sizeof result.configuration);
  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  pnpkit::Options opts;
  pnpkit::Normalized normalized;
  if (!to_problem(problem, cxx, failure) || !to_options(options, opts, failure) ||
      !normalize_problem(cxx, opts, normalized, failure))
    return report(result.message, failure);
  from_configuration(pnpkit::classify(normalized, opts), result.configuration);
  result.message[0] = '\0';
  return PNP_OK;
}

pnp_status_t rays_impl(const pnp_problem_t* problem, double* rays, std::size_t capacity) {
  if (problem == nullptr || rays == nullptr) return PNP_ERR_NULL_POINTER;
  std::string message;
  if (check_count(problem->n, "problem->n", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
  if (raw_enum(problem->image_kind) == PNP_IMAGE_NONE) return PNP_ERR_INVALID_INPUT;  // no rays to give
  if (capacity / 3 < problem->n) return PNP_ERR_BUFFER_TOO_SMALL;
  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  if (!to_problem(problem, cxx, failure)) return failure.status;
  // The rays alone, without the n x n matrices: n up to PNP_MAX_POINTS.
  const pnpkit::Outcome<pnpkit::Normalized> normalized = pnpkit::detail::normalize_rays(cxx.problem, pnpkit::Options{});
  if (!normalized.ok()) return to_c(normalized.error.status);
  const std::vector<Vec3>& rays_out = normalized.value.rays;
  if (rays_out.size() != problem->n) return PNP_ERR_INTERNAL;
  for (std::size_t i = 0; i < problem->n; ++i) from_vec3(rays_out[i], rays + 3 * i);
  return PNP_OK;
}

// Copies a C++ vector of n doubles into out, or reports a size mismatch as an internal error.
pnp_status_t copy_out(const std::vector<double>& v, std::size_t n, double* out) {
  if (v.size() != n) return PNP_ERR_INTERNAL;
  for (std::size_t i = 0; i < n; ++i) out[i] = v[i];
  return PNP_OK;
}

// A problem with object points, normalized with the default options (for the calls that take none).
pnp_status_t normalized_with_points(const pnp_problem_t* problem, pnpkit::Normalized& out) {
  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  if (!to_problem(problem, cxx, failure)) return failure.status;
  if (cxx.distance_only) return PNP_ERR_INVALID_INPUT;
  if (!normalize_problem(cxx, pnpkit::Options{}, out, failure)) return failure.status;
  return PNP_OK;
}

pnp_status_t family_pose_impl(const pnp_problem_t* problem, const pnp_family_t* family, double angle, double* R,
                              double* t) {
  if (problem == nullptr || family == nullptr || R == nullptr || t == nullptr) return PNP_ERR_NULL_POINTER;
  if (family->present != 1) return PNP_ERR_INVALID_INPUT;  // not a family
  if (!all_finite(family->line_point, 3) || !all_finite(family->line_direction, 3) ||
      !all_finite(family->circle_center, 3) || !std::isfinite(family->circle_radius) || !std::isfinite(angle))
    return PNP_ERR_NOT_FINITE;
  pnpkit::Normalized normalized;
  if (const pnp_status_t st = normalized_with_points(problem, normalized); st != PNP_OK) return st;
  pnpkit::Family f;
  f.line_point = to_vec3(family->line_point);
  f.line_direction = to_vec3(family->line_direction);
  f.circle_center = to_vec3(family->circle_center);
  f.circle_radius = family->circle_radius;
  const pnpkit::Pose pose = pnpkit::family_pose(normalized, f, angle);
  if (!pose.R.allFinite() || !pose.t.allFinite()) return PNP_ERR_INVALID_INPUT;  // e.g. a zero line_direction
  from_mat3(pose.R, R);
  from_vec3(pose.t, t);
  return PNP_OK;
}

pnp_status_t depth_ratio_quartics_impl(const pnp_problem_t* problem, double* coefficients, int* equations,
                                       std::size_t capacity_rows, std::size_t* rows) {
  if (problem == nullptr || rows == nullptr) return PNP_ERR_NULL_POINTER;
  *rows = 0;
  if (capacity_rows > 0 && coefficients == nullptr) return PNP_ERR_NULL_POINTER;
  // (n-1)(n-2)/2 rows: refuse more than PNP_MAX_POINTS before they are built.
  if (problem->n >= 4 && problem->n <= kMaxPoints && (problem->n - 1) * (problem->n - 2) / 2 > kMaxPoints)
    return PNP_ERR_INVALID_COUNT;
  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  pnpkit::Normalized normalized;
  if (!to_problem(problem, cxx, failure) || !normalize_problem(cxx, pnpkit::Options{}, normalized, failure))
    return failure.status;
  const pnpkit::Outcome<pnpkit::DepthRatioQuartics> q = pnpkit::depth_ratio_quartics(normalized);
  if (!q.ok()) return to_c(q.error.status);
  const std::size_t count = q.value.coefficients.size();
  if (q.value.equations.size() != count) return PNP_ERR_INTERNAL;
  *rows = count;
  if (count > capacity_rows) return PNP_ERR_BUFFER_TOO_SMALL;
  for (std::size_t k = 0; k < count; ++k) {
    for (std::size_t c = 0; c < 5; ++c) coefficients[5 * k + c] = q.value.coefficients[k][c];
    if (equations != nullptr) {
      equations[2 * k] = q.value.equations[k].first;
      equations[2 * k + 1] = q.value.equations[k].second;
    }
  }
  return PNP_OK;
}

pnp_status_t common_depth_ratios_impl(const double* coefficients, std::size_t rows, double* roots,
                                      std::size_t capacity, std::size_t* count) {
  if (count == nullptr) return PNP_ERR_NULL_POINTER;
  *count = 0;
  if ((rows > 0 && coefficients == nullptr) || (capacity > 0 && roots == nullptr)) return PNP_ERR_NULL_POINTER;
  std::string message;
  if (check_count(rows, "rows", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
  if (rows > 0 && !all_finite(coefficients, 5 * rows)) return PNP_ERR_NOT_FINITE;
  pnpkit::DepthRatioQuartics q;
  q.coefficients.resize(rows);
  for (std::size_t k = 0; k < rows; ++k)
    for (std::size_t c = 0; c < 5; ++c) q.coefficients[k][c] = coefficients[5 * k + c];
  const std::vector<double> found = pnpkit::common_depth_ratios(q);
  *count = found.size();
  if (found.size() > capacity) return PNP_ERR_BUFFER_TOO_SMALL;
  for (std::size_t k = 0; k < found.size(); ++k) roots[k] = found[k];
  return PNP_OK;
}

pnp_status_t construct_mirror_pair_impl(const pnp_problem_t* p3p, int solution, const double* lambdas,
                                        std::size_t lambda_count, double* object_points, double* image_points,
                                        std::size_t capacity_points, std::size_t* n_out) {
  if (p3p == nullptr || n_out == nullptr) return PNP_ERR_NULL_POINTER;
  *n_out = 0;
  if (lambda_count > 0 && lambdas == nullptr) return PNP_ERR_NULL_POINTER;
  if (capacity_points > 0 && (object_points == nullptr || image_points == nullptr)) return PNP_ERR_NULL_POINTER;
  std::string message;
  if (check_count(lambda_count, "lambda_count", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
  Failure failure{PNP_OK, {}};
  CxxProblem cxx;
  if (!to_problem(p3p, cxx, failure)) return failure.status;
  if (cxx.distance_only) return PNP_ERR_INVALID_INPUT;  // no object points to add to
  const pnpkit::Outcome<pnpkit::Problem> o =
      pnpkit::construct_mirror_pair(cxx.problem, solution, to_doubles(lambdas, lambda_count));
  if (!o.ok()) return to_c(o.error.status);
  const pnpkit::Problem& out = o.value;
  const bool bearings = out.image_kind == pnpkit::ImageKind::bearings;
  const std::size_t count = out.object_points.size();
  if ((bearings ? out.bearings.size() : out.image_points.size()) != count) return PNP_ERR_INTERNAL;
  *n_out = count;
  if (count > capacity_points) return PNP_ERR_BUFFER_TOO_SMALL;
  for (std::size_t i = 0; i < count; ++i) {
    from_vec3(out.object_points[i], object_points + 3 * i);
    if (bearings) {
      from_vec3(out.bearings[i], image_points + 3 * i);
    } else {
      image_points[2 * i] = out.image_points[i].x();
      image_points[2 * i + 1] = out.image_points[i].y();
    }
  }
  return PNP_OK;
}

}  // namespace

extern "C" {

// The C++ name functions answer for every int, in range or not, and never throw.
const char* pnp_status_string(pnp_status_t status) {
  return pnpkit::status_description(static_cast<pnpkit::Status>(raw_enum(status)));
}

const char* pnp_status_name(pnp_status_t status) { return pnpkit::status_name(static_cast<pnpkit::Status>(raw_enum(status))); }

const char* pnp_version(void) { return PNP_VERSION_STRING; }

void pnp_options_default(pnp_options_t* options) {
  if (options == nullptr) return;
  options->tolerance = pnpkit::Options{}.tolerance;
  options->definitions = PNP_DEF_ALL;
}

void pnp_ransac_options_default(pnp_ransac_options_t* options) {
  if (options == nullptr) return;
  const pnpkit::RansacOptions defaults = pnpkit::ransac_options_for(pnpkit::ImageKind::pixels);
  options->threshold = defaults.threshold;
  options->confidence = defaults.confidence;
  options->max_iterations = static_cast<size_t>(defaults.max_iterations);
  options->seed = defaults.seed;
}

pnp_status_t pnp_ransac_options_for_kind(pnp_image_kind_t kind, pnp_ransac_options_t* options) {
  if (options == nullptr) return PNP_ERR_NULL_POINTER;
  const std::optional<pnpkit::ImageKind> k = image_kind_of(raw_enum(kind));
  if (!k) return PNP_ERR_INVALID_INPUT;
  pnp_ransac_options_default(options);
  options->threshold = pnpkit::ransac_options_for(*k).threshold;
  return PNP_OK;
}

const char* pnp_case_name(pnp_case_t c) { return pnpkit::case_name(static_cast<pnpkit::P3PCase>(raw_enum(c))); }

const char* pnp_case_meaning(pnp_case_t c) { return pnpkit::case_meaning(static_cast<pnpkit::P3PCase>(raw_enum(c))); }

pnp_status_t pnp_solve(const pnp_problem_t* problem, const pnp_options_t* options, pnp_result_t* result) {
  if (result == nullptr) return PNP_ERR_NULL_POINTER;
  result->message[0] = '\0';
  return guarded(result->message, [&] { return solve_impl(problem, options, *result); });
}

pnp_status_t pnp_classify(const pnp_problem_t* problem, const pnp_options_t* options, pnp_result_t* result) {
  if (result == nullptr) return PNP_ERR_NULL_POINTER;
  result->message[0] = '\0';
  return guarded(result->message, [&] { return classify_impl(problem, options, *result); });
}

pnp_status_t pnp_ransac(const pnp_problem_t* problem, const pnp_ransac_options_t* options, pnp_ransac_result_t* result,
                        unsigned char* inlier_mask) {
  if (result == nullptr) return PNP_ERR_NULL_POINTER;
  std::memset(result, 0, sizeof *result);
  result->rms_px = std::numeric_limits<double>::quiet_NaN();
  return guarded(result->message, [&] { return ransac_impl(problem, options, *result, inlier_mask); });
}

pnp_status_t pnp_rays(const pnp_problem_t* problem, double* rays, size_t capacity) {
  return guarded(nullptr, [&] { return rays_impl(problem, rays, capacity); });
}

pnp_status_t pnp_distances_from_depths(size_t n, const double* rays, const double* depths, double* distances) {
  return guarded(nullptr, [&] {
    if (rays == nullptr || depths == nullptr || distances == nullptr) return PNP_ERR_NULL_POINTER;
    std::string message;
    if (check_count(n, "n", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
    if (!all_finite(rays, 3 * n) || !all_finite(depths, n)) return PNP_ERR_NOT_FINITE;
    return copy_out(pnpkit::distances_from_depths(to_vec3s(rays, n), to_doubles(depths, n)), n, distances);
  });
}

pnp_status_t pnp_depths_from_distances(size_t n, const double* rays, const double* distances, double* depths) {
  return guarded(nullptr, [&] {
    if (rays == nullptr || distances == nullptr || depths == nullptr) return PNP_ERR_NULL_POINTER;
    std::string message;
    if (check_count(n, "n", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
    if (!all_finite(rays, 3 * n) || !all_finite(distances, n)) return PNP_ERR_NOT_FINITE;
    if (!no_zero_ray(rays, n)) return PNP_ERR_INVALID_INPUT;  // x_i = X_i / |m_i|
    return copy_out(pnpkit::depths_from_distances(to_vec3s(rays, n), to_doubles(distances, n)), n, depths);
  });
}

pnp_status_t pnp_depths_from_pose(size_t n, const double* object_points, const double* rays, const double R[9],
                                  const double t[3], double* depths) {
  return guarded(nullptr, [&] {
    if (object_points == nullptr || rays == nullptr || R == nullptr || t == nullptr || depths == nullptr)
      return PNP_ERR_NULL_POINTER;
    std::string message;
    if (check_count(n, "n", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
    if (!all_finite(object_points, 3 * n) || !all_finite(rays, 3 * n) || !all_finite(R, 9) || !all_finite(t, 3))
      return PNP_ERR_NOT_FINITE;
    if (!no_zero_ray(rays, n)) return PNP_ERR_INVALID_INPUT;  // divides by |m_i|^2
    return copy_out(pnpkit::depths_from_pose(to_vec3s(object_points, n), to_vec3s(rays, n), to_mat3(R), to_vec3(t)),
                    n, depths);
  });
}

pnp_status_t pnp_pose_from_depths(size_t n, const double* object_points, const double* rays, const double* depths,
                                  double R[9], double t[3]) {
  return guarded(nullptr, [&] {
    if (object_points == nullptr || rays == nullptr || depths == nullptr || R == nullptr || t == nullptr)
      return PNP_ERR_NULL_POINTER;
    std::string message;
    if (check_count(n, "n", message) != PNP_OK) return PNP_ERR_INVALID_COUNT;
    if (n < 3) return PNP_ERR_INVALID_COUNT;  // (3.5) needs the first three points
    if (!all_finite(object_points, 3 * n) || !all_finite(rays, 3 * n) || !all_finite(depths, n))
      return PNP_ERR_NOT_FINITE;
    const pnpkit::Outcome<pnpkit::Pose> o =
        pnpkit::pose_from_depths(to_vec3s(object_points, n), to_vec3s(rays, n), to_doubles(depths, n));
    if (!o.ok()) return to_c(o.error.status);
    from_mat3(o.value.R, R);
    from_vec3(o.value.t, t);
    return PNP_OK;
  });
}

pnp_status_t pnp_mirror_pose(const double triangle[9], const double R[9], const double t[3], double R_mirror[9],
                             double t_mirror[3]) {
  return guarded(nullptr, [&] {
    if (triangle == nullptr || R == nullptr || t == nullptr || R_mirror == nullptr || t_mirror == nullptr)
      return PNP_ERR_NULL_POINTER;
    if (!all_finite(triangle, 9) || !all_finite(R, 9) || !all_finite(t, 3)) return PNP_ERR_NOT_FINITE;
    const std::array<Vec3, 3> tri{to_vec3(triangle), to_vec3(triangle + 3), to_vec3(triangle + 6)};
    // A collinear (or coincident) triangle spans no plane to reflect across.
    if (!((tri[1] - tri[0]).cross(tri[2] - tri[0]).norm() > 0)) return PNP_ERR_DEGENERATE_CONFIGURATION;
    pnpkit::Pose pose;
    pose.R = to_mat3(R);
    pose.t = to_vec3(t);
    const pnpkit::Pose mirrored = pnpkit::mirror_pose(tri, pose);  // inputs are copied: outputs may alias them
    if (!mirrored.R.allFinite() || !mirrored.t.allFinite()) return PNP_ERR_DEGENERATE_CONFIGURATION;
    from_mat3(mirrored.R, R_mirror);
    from_vec3(mirrored.t, t_mirror);
    return PNP_OK;
  });
}

namespace {
// One pnp_p3p problem, arrays already checked: no allocation, nothing thrown.
pnp_status_t p3p_one(const double* object_points, const double* bearings, double* R, double* t, size_t* count) {
  const std::array<Vec3, 3> M{to_vec3(object_points), to_vec3(object_points + 3), to_vec3(object_points + 6)};
  const std::array<Vec3, 3> m{to_vec3(bearings), to_vec3(bearings + 3), to_vec3(bearings + 6)};
  pnpkit::P3PPoses poses;
  const pnpkit::Status status = pnpkit::p3p_poses(M, m, poses);
  *count = static_cast<size_t>(poses.count);
  for (int k = 0; k < poses.count; ++k) {
    from_mat3(poses.R[k], R + 9 * k);
    from_vec3(poses.t[k], t + 3 * k);
  }
  return to_c(status);
}
}  // namespace

pnp_status_t pnp_p3p(const double object_points[9], const double bearings[9], double R[36], double t[12],
                     size_t* count) {
  if (count != nullptr) *count = 0;
  if (object_points == nullptr || bearings == nullptr || R == nullptr || t == nullptr || count == nullptr)
    return PNP_ERR_NULL_POINTER;
  return p3p_one(object_points, bearings, R, t, count);
}

pnp_status_t pnp_p3p_batch(size_t problems, const double* object_points, const double* bearings, double* R, double* t,
                           unsigned char* counts, unsigned threads) {
  if (problems == 0) return PNP_OK;
  if (problems > PNP_P3P_MAX_BATCH) return PNP_ERR_INVALID_COUNT;
  if (object_points == nullptr || bearings == nullptr || R == nullptr || t == nullptr || counts == nullptr)
    return PNP_ERR_NULL_POINTER;
  return guarded(nullptr, [&] {
    // Each range keeps its first failure; the lowest index over the ranges is the call's.
    constexpr size_t kNone = std::numeric_limits<size_t>::max();
    struct FirstFailure {
      size_t index = kNone;
      pnp_status_t status = PNP_OK;
    };
    std::vector<FirstFailure> failures(pnpkit::detail::batch_threads(threads, problems));
    pnpkit::detail::parallel_chunks(problems, threads, [&](size_t begin, size_t end, unsigned k) {
      for (size_t i = begin; i < end; ++i) {
        size_t count = 0;
        const pnp_status_t s = p3p_one(object_points + 9 * i, bearings + 9 * i, R + 36 * i, t + 12 * i, &count);
        counts[i] = static_cast<unsigned char>(count);
        if (s != PNP_OK && failures[k].index == kNone) failures[k] = {i, s};
      }
    });
    FirstFailure first;
    for (const FirstFailure& f : failures)
      if (f.index < first.index) first = f;
    return first.status;
  });
}

pnp_status_t pnp_construct_theorem3(const double triangle[9], double height, pnp_theorem3_t* out) {
  if (out == nullptr) return PNP_ERR_NULL_POINTER;
  std::memset(out, 0, sizeof *out);
  out->right_angle_vertex = -1;
  return guarded(out->message, [&] {
    if (triangle == nullptr) return report(out->message, PNP_ERR_NULL_POINTER, "triangle is NULL (9 doubles expected)");
    const std::array<Vec3, 3> tri{to_vec3(triangle), to_vec3(triangle + 3), to_vec3(triangle + 6)};
    const pnpkit::Outcome<pnpkit::Theorem3Construction> o = pnpkit::construct_theorem3(tri, height);
    if (!o.ok()) return report(out->message, Failure{to_c(o.error.status), o.error.message});
    const pnpkit::Theorem3Construction& c = o.value;
    const std::size_t count = c.distances.size();
    if (count > 4 || c.poses.size() != count)
      return report(out->message, PNP_ERR_INTERNAL, "internal error: Theorem 3 construction has the wrong size");
    out->case_number = c.case_number;
    out->right_angle_vertex = c.right_angle_vertex;
    from_vec3(c.foot, out->foot);
    from_vec3(c.center, out->center);
    from_mat3(c.camera.R, out->camera_R);
    from_vec3(c.camera.t, out->camera_t);
    for (std::size_t i = 0; i < 3; ++i) from_vec3(c.bearings[i], out->bearings + 3 * i);
    out->solution_count = count;
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t i = 0; i < 3; ++i) out->distances[k][i] = c.distances[k][i];
      from_mat3(c.poses[k].R, out->R[k]);
      from_vec3(c.poses[k].t, out->t[k]);
    }
    out->geometric_count = c.geometric_count;
    out->message[0] = '\0';
    return PNP_OK;
  });
}

pnp_status_t pnp_family_pose(const pnp_problem_t* problem, const pnp_family_t* family, double angle, double R[9],
                             double t[3]) {
  return guarded(nullptr, [&] { return family_pose_impl(problem, family, angle, R, t); });
}

pnp_status_t pnp_depth_ratio_quartics(const pnp_problem_t* problem, double* coefficients, int* equations,
                                      size_t capacity_rows, size_t* rows) {
  return guarded(nullptr, [&] { return depth_ratio_quartics_impl(problem, coefficients, equations, capacity_rows, rows); });
}

pnp_status_t pnp_common_depth_ratios(const double* coefficients, size_t rows, double* roots, size_t capacity,
                                     size_t* count) {
  return guarded(nullptr, [&] { return common_depth_ratios_impl(coefficients, rows, roots, capacity, count); });
}

pnp_status_t pnp_construct_mirror_pair(const pnp_problem_t* p3p, int solution, const double* lambdas,
                                       size_t lambda_count, double* object_points, double* image_points,
                                       size_t capacity_points, size_t* n_out) {
  return guarded(nullptr, [&] {
    return construct_mirror_pair_impl(p3p, solution, lambdas, lambda_count, object_points, image_points,
                                      capacity_points, n_out);
  });
}

pnp_status_t pnp_solution_count_atlas(const double triangle[9], const double origin[3], const double step_u[3],
                                      const double step_v[3], size_t columns, size_t rows, double tolerance,
                                      unsigned char* counts, size_t capacity) {
  return guarded(nullptr, [&] {
    if (triangle == nullptr || origin == nullptr || step_u == nullptr || step_v == nullptr ||
        (counts == nullptr && capacity > 0))
      return PNP_ERR_NULL_POINTER;
    if (columns == 0 || rows == 0 || columns > PNP_MAX_ATLAS_SIDE || rows > PNP_MAX_ATLAS_SIDE)
      return PNP_ERR_INVALID_COUNT;
    if (capacity < columns * rows) return PNP_ERR_BUFFER_TOO_SMALL;  // capacity 0, counts NULL: a size query
    // "tolerance as pnp_options_t's": (0, 1), as pnp_solve checks it (the C++ call takes any positive one).
    if (!(tolerance > 0 && tolerance < 1)) return PNP_ERR_INVALID_TOLERANCE;
    pnpkit::AtlasGrid grid;
    grid.triangle = {to_vec3(triangle), to_vec3(triangle + 3), to_vec3(triangle + 6)};
    grid.origin = to_vec3(origin);
    grid.step_u = to_vec3(step_u);
    grid.step_v = to_vec3(step_v);
    grid.columns = static_cast<int>(columns);
    grid.rows = static_cast<int>(rows);
    grid.tolerance = tolerance;
    const pnpkit::Outcome<std::vector<std::uint8_t>> o = pnpkit::solution_count_atlas(grid);
    if (!o.ok()) return to_c(o.error.status);
    std::copy(o.value.begin(), o.value.end(), counts);
    return PNP_OK;
  });
}

}  // extern "C"
