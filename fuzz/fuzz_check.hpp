// Invariant checks shared by the fuzz targets: a failed check prints what failed and aborts, which
// libFuzzer reports as a crash and saves the input (crash-<sha1>).
#ifndef PNPKIT_FUZZ_FUZZ_CHECK_HPP
#define PNPKIT_FUZZ_FUZZ_CHECK_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"
#include "pnpkit/pnpkit.h"

namespace fuzz {

// Printed after a failed check: what the target was working on (set by the target, may be null).
inline void (*g_context)() = nullptr;

[[noreturn]] inline void fail(const char* file, int line, const char* what, const char* format, ...) {
  std::fprintf(stderr, "\n==pnpkit-fuzz== INVARIANT FAILED at %s:%d: %s\n  ", file, line, what);
  va_list args;
  va_start(args, format);
  std::vfprintf(stderr, format, args);
  va_end(args);
  std::fprintf(stderr, "\n");
  if (g_context != nullptr) g_context();
  std::fflush(stderr);
  std::abort();
}

// FUZZ_CHECK(condition, printf-format, args...): the format says which call and which values.
#define FUZZ_CHECK(cond, ...) \
  do {                                                                     \
    if (!(cond)) ::fuzz::fail(__FILE__, __LINE__, #cond, __VA_ARGS__);     \
  } while (0)

inline bool all_finite(const double* v, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Whether the environment variable PNPKIT_FUZZ_SKIP (a comma-separated list) names `what`: a way to
// step over a known finding during an exploratory run, so that the fuzzer looks for others. CI
// sets nothing, so every check runs there.
inline bool skipped(const char* what) {
  const char* list = std::getenv("PNPKIT_FUZZ_SKIP");
  if (list == nullptr) return false;
  const std::size_t len = std::strlen(what);
  for (const char* p = list; (p = std::strstr(p, what)) != nullptr; p += len)
    if ((p == list || p[-1] == ',') && (p[len] == '\0' || p[len] == ',')) return true;
  return false;
}

// ---- Caller buffers with guard canaries ----

// `size` elements the call may write, then kGuard canary elements it must never touch. The usable
// part starts as canaries too, so that "wrote nothing" can be checked (untouched()).
template <class T>
class Guarded {
 public:
  static constexpr std::size_t kGuard = 8;

  explicit Guarded(std::size_t size) : size_(size), storage_(size + kGuard) {
    for (T& v : storage_) std::memcpy(&v, canary_bytes(), sizeof(T));
  }
  T* data() { return storage_.data(); }
  const T* data() const { return storage_.data(); }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return storage_[i]; }
  const T& operator[](std::size_t i) const { return storage_[i]; }

  bool is_canary(std::size_t i) const { return std::memcmp(&storage_[i], canary_bytes(), sizeof(T)) == 0; }
  // The guard after the usable part is intact.
  bool guard_intact() const {
    for (std::size_t i = size_; i < storage_.size(); ++i)
      if (!is_canary(i)) return false;
    return true;
  }
  // Elements [from, size + guard) all still canaries: nothing was written there.
  bool untouched(std::size_t from = 0) const { return untouched(from, storage_.size()); }
  // Elements [from, to) all still canaries.
  bool untouched(std::size_t from, std::size_t to) const {
    for (std::size_t i = from; i < to && i < storage_.size(); ++i)
      if (!is_canary(i)) return false;
    return true;
  }

 private:
  // A byte pattern no call writes by chance (not 0, not a small double, a NaN with a payload).
  static const unsigned char* canary_bytes() {
    static const std::array<unsigned char, sizeof(T)> bytes = [] {
      std::array<unsigned char, sizeof(T)> b{};
      for (std::size_t k = 0; k < b.size(); ++k) b[k] = static_cast<unsigned char>(0xA5u ^ (k * 0x3Bu));
      return b;
    }();
    return bytes.data();
  }
  std::size_t size_;
  std::vector<T> storage_;
};

// ---- Status and messages ----

inline bool status_in_range(pnp_status_t s) {
  int v;
  std::memcpy(&v, &s, sizeof v);
  return v >= 0 && v < PNP_STATUS_COUNT;
}

inline bool nul_terminated(const char* text, std::size_t capacity = PNP_MESSAGE_CAPACITY) {
  return std::memchr(text, '\0', capacity) != nullptr;
}

// The message of a call with a message field: NUL-terminated inside the field, non-empty on error
// and, for the calls whose header says so, empty on success.
inline void check_message(const char* call, pnp_status_t status, const char* message, bool empty_on_success) {
  FUZZ_CHECK(status_in_range(status), "%s returned status %d", call, static_cast<int>(status));
  FUZZ_CHECK(nul_terminated(message), "%s: message not NUL-terminated within PNP_MESSAGE_CAPACITY", call);
  if (status != PNP_OK)
    FUZZ_CHECK(message[0] != '\0', "%s returned %s with an empty message", call, pnp_status_name(status));
  else if (empty_on_success)
    FUZZ_CHECK(message[0] == '\0', "%s returned PNP_OK with message \"%s\"", call, message);
}

// ---- Geometry ----

using Vec = std::array<double, 3>;

inline double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec& a) { return std::sqrt(dot(a, a)); }
inline Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec at(const double* p) { return {p[0], p[1], p[2]}; }
// The angle between two vectors, accurate for small angles (atan2, not acos).
inline double angle(const Vec& a, const Vec& b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

// The largest |R^T R - I| entry and det R, of a row-major R.
inline double orthonormality_error(const double* R) {
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += R[3 * k + i] * R[3 * k + j];
      worst = std::max(worst, std::abs(s - (i == j ? 1.0 : 0.0)));
    }
  return worst;
}
inline double determinant(const double* R) {
  return R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) + R[2] * (R[3] * R[7] - R[4] * R[6]);
}

// R orthonormal to 1e-6 with determinant of sign `det` (+1 or -1; 0 accepts either).
inline void check_orthogonal(const char* call, const double* R, int det) {
  FUZZ_CHECK(all_finite(R, 9), "%s: R not finite", call);
  const double e = orthonormality_error(R);
  FUZZ_CHECK(e <= 1e-6, "%s: |R^T R - I| = %.3g > 1e-6", call, e);
  const double d = determinant(R);
  if (det != 0) FUZZ_CHECK(d * det > 0, "%s: det R = %.17g, expected sign %+d", call, d, det);
}

// center = -R^T t, to rounding relative to |t|.
inline void check_center(const char* call, const double* R, const double* t, const double* center) {
  FUZZ_CHECK(all_finite(center, 3), "%s: center not finite", call);
  const double scale = std::max(1.0, norm(at(t)));
  for (int i = 0; i < 3; ++i) {
    const double c = -(R[i] * t[0] + R[3 + i] * t[1] + R[6 + i] * t[2]);
    FUZZ_CHECK(std::abs(c - center[i]) <= 1e-9 * scale, "%s: center[%d] = %.17g but -R^T t gives %.17g", call, i,
               center[i], c);
  }
}

// The ray m_i of point i, computed here (not by the library), or false when it cannot be: the
// problem's image kind without rays, or numbers that overflow. *slack (optional): the angle by
// which rounding in this computation and the library's can differ (pixels: the subtractions of
// cx, cy and skew y, over the focal lengths; |ray| >= 1 there).
inline bool ray_of(const pnp_problem_t& p, std::size_t i, Vec& ray, double* slack = nullptr) {
  constexpr double eps = 2.220446049250313e-16;
  double s = 0;
  switch (p.image_kind) {
    case PNP_IMAGE_NORMALIZED: ray = {p.image_points[2 * i], p.image_points[2 * i + 1], 1.0}; break;
    case PNP_IMAGE_PIXELS: {
      const pnp_intrinsics_t& K = p.intrinsics;
      const double u = p.image_points[2 * i], v = p.image_points[2 * i + 1];
      const double y = (v - K.cy) / K.fy;
      ray = {(u - K.cx - K.skew * y) / K.fx, y, 1.0};
      s = 16 * eps * ((std::abs(u) + std::abs(K.cx) + std::abs(K.skew * y)) / K.fx + (std::abs(v) + std::abs(K.cy)) / K.fy);
      break;
    }
    case PNP_IMAGE_BEARINGS: ray = at(p.image_points + 3 * i); break;
    default: return false;
  }
  if (slack != nullptr) *slack = s;
  return all_finite(ray.data(), 3) && norm(ray) > 0 && std::isfinite(norm(ray)) && std::isfinite(s);
}

// Inputs for which a geometric check of a pose is meaningful: every object coordinate at most 1e3
// in magnitude, the points pairwise at least 1e-3 apart, every ray computable and the rays
// pairwise more than 1e-3 rad apart (and not antipodal); with pixels, focal lengths in [1e-3, 1e6]
// and |cx|, |cy|, |skew| <= 1e6; at least 3 points. Outside these the checks are finiteness only.
inline bool well_scaled(const pnp_problem_t& p) {
  if (p.image_kind == PNP_IMAGE_NONE || p.n < 3) return false;
  if (p.image_kind == PNP_IMAGE_PIXELS) {
    const pnp_intrinsics_t& K = p.intrinsics;
    if (!(K.fx >= 1e-3 && K.fx <= 1e6 && K.fy >= 1e-3 && K.fy <= 1e6 && std::abs(K.cx) <= 1e6 &&
          std::abs(K.cy) <= 1e6 && std::abs(K.skew) <= 1e6))
      return false;
  }
  std::vector<Vec> rays(p.n);
  for (std::size_t i = 0; i < p.n; ++i) {
    for (int k = 0; k < 3; ++k)
      if (!(std::abs(p.object_points[3 * i + k]) <= 1e3)) return false;
    if (!ray_of(p, i, rays[i])) return false;
    for (std::size_t j = 0; j < i; ++j) {
      if (!(norm(sub(at(p.object_points + 3 * i), at(p.object_points + 3 * j))) >= 1e-3)) return false;
      const double a = angle(rays[i], rays[j]);
      if (!(a > 1e-3 && a < M_PI - 1e-3)) return false;
    }
  }
  return true;
}

// The angle between R M_i + t and ray i, and the rounding that computing it can add: the error of
// R M_i + t is about eps times the scene's scale S = |t| + max_j |M_j| (t carries the rounding of
// the largest camera-frame point), relative to |R M_i + t|.
struct RayFit {
  double angle = 0;
  double slack = 0;
};
inline RayFit ray_fit(const double* M, const Vec& ray, const double* R, const double* t, double scale) {
  const Vec X = {R[0] * M[0] + R[1] * M[1] + R[2] * M[2] + t[0], R[3] * M[0] + R[4] * M[1] + R[5] * M[2] + t[1],
                 R[6] * M[0] + R[7] * M[1] + R[8] * M[2] + t[2]};
  RayFit f;
  f.angle = angle(X, ray);
  const double nx = norm(X);
  f.slack = nx > 0 ? 64 * 2.220446049250313e-16 * scale / nx + 1e-13 : HUGE_VAL;
  return f;
}

// S above for a pose and the problem's object points.
inline double scene_scale(const pnp_problem_t& p, const double* t) {
  double largest = 0;
  for (std::size_t i = 0; i < p.n; ++i) largest = std::max(largest, norm(at(p.object_points + 3 * i)));
  return norm(at(t)) + largest;
}

// Whether a pose fits every ray of the problem within `limit` (plus the slack); the worst angle and
// its point in *worst_angle and *worst_index.
inline bool pose_fits(const pnp_problem_t& p, const double* R, const double* t, double limit, double* worst_angle,
                      std::size_t* worst_index) {
  *worst_angle = 0;
  *worst_index = 0;
  bool ok = true;
  const double scale = scene_scale(p, t);
  for (std::size_t i = 0; i < p.n; ++i) {
    Vec ray;
    double ray_slack = 0;
    if (!ray_of(p, i, ray, &ray_slack)) continue;
    RayFit f = ray_fit(p.object_points + 3 * i, ray, R, t, scale);
    f.slack += ray_slack;
    if (!(f.angle <= *worst_angle)) {
      *worst_angle = f.angle;
      *worst_index = i;
    }
    if (!(f.angle <= limit + f.slack)) ok = false;
  }
  return ok;
}

// A compact description of a problem for failure messages (the first points, %.17g).
inline void print_problem(const pnp_problem_t& p) {
  std::fprintf(stderr, "  problem: n=%zu kind=%d", p.n, static_cast<int>(p.image_kind));
  if (p.image_kind == PNP_IMAGE_PIXELS)
    std::fprintf(stderr, " K={%.17g %.17g %.17g %.17g %.17g}", p.intrinsics.fx, p.intrinsics.fy, p.intrinsics.cx,
                 p.intrinsics.cy, p.intrinsics.skew);
  std::fprintf(stderr, "\n");
  if (p.image_kind == PNP_IMAGE_NONE) return;
  const std::size_t stride = image_stride(p.image_kind);
  for (std::size_t i = 0; i < p.n && i < 12; ++i) {
    std::fprintf(stderr, "  M%zu = (%.17g, %.17g, %.17g)  m%zu = (", i, p.object_points[3 * i],
                 p.object_points[3 * i + 1], p.object_points[3 * i + 2], i);
    for (std::size_t k = 0; k < stride; ++k)
      std::fprintf(stderr, "%s%.17g", k ? ", " : "", p.image_points[stride * i + k]);
    std::fprintf(stderr, ")\n");
  }
}

}  // namespace fuzz

#endif
