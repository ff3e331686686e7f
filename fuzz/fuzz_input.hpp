// Decoding fuzzer bytes into pnpkit inputs, shared by the fuzz targets and fuzz/make_seeds.cpp.
//
// The byte format is the same everywhere: a Reader hands out bytes, integers and doubles from the
// input and returns zeros once it runs out, so every input decodes to something. A double is one
// mode byte and then, depending on the mode, 8 raw bytes (so NaN, infinities, huge, tiny and
// denormal values happen), a "nice" value from a table, a small multiple of 1/4 (exact
// degeneracies: equal coordinates, collinear and coplanar points), a repeat of an earlier value
// (duplicates) or an earlier value moved by a few ulps (near duplicates). The Writer is the
// inverse, for the seed maker.
#ifndef PNPKIT_FUZZ_FUZZ_INPUT_HPP
#define PNPKIT_FUZZ_FUZZ_INPUT_HPP

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "pnpkit/pnpkit.h"

namespace fuzz {

// The mode byte of a double (its value modulo kModes).
enum ValueMode : std::uint8_t {
  kRaw = 0,        // 8 bytes, the double's bits (also modes 1 and 2: raw is the common case)
  kNice = 3,       // 1 byte: index into nice_values()
  kQuarter = 4,    // 1 byte: int8 / 4
  kRepeat = 5,     // 1 byte: an earlier value, counted back from the latest
  kNudge = 6,      // 2 bytes: an earlier value times (1 + k eps), k an int8
  kMilli = 7,      // 2 bytes: int16 / 1000
  kModes = 8
};

inline const std::vector<double>& nice_values() {
  static const std::vector<double> v = {
      0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, -2.0, 3.0, 10.0, -10.0, 1e-3, 1e3, 1e-6, 1e6, 1e-9, 1e9,
      1e-12, 1e12, 1e98, -1e98, 1e-98, 1e150, 1e-300, 1e300, 5e-324, 2.2250738585072014e-308,
      std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
      std::numeric_limits<double>::epsilon(), std::numeric_limits<double>::infinity(),
      -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN(),
      1.0 / 3.0, 0.8660254037844386, 0.7071067811865476, 3.141592653589793, 1.5707963267948966,
      800.0, 320.0, 240.0, 1.0 + 1e-9, 1.0 - 1e-9, 1e-10, 2e-9, 1e-8};
  return v;
}

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(byte() | (byte() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  std::uint64_t u64() { return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32); }
  // An integer in [0, bound), bound >= 1.
  std::size_t below(std::size_t bound) { return static_cast<std::size_t>(byte()) % bound; }
  bool flag() { return (byte() & 1u) != 0; }

  double raw_double() {
    const std::uint64_t bits = u64();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }

  // One double in any of the modes above.
  double value() {
    double v = 0;
    const std::uint8_t mode = static_cast<std::uint8_t>(byte() % kModes);
    switch (mode) {
      case kNice: v = nice_values()[byte() % nice_values().size()]; break;
      case kQuarter: v = static_cast<std::int8_t>(byte()) / 4.0; break;
      case kRepeat: {
        const std::size_t back = byte();
        v = history_.empty() ? 0.0 : history_[history_.size() - 1 - back % history_.size()];
        break;
      }
      case kNudge: {
        const std::size_t back = byte();
        const double base = history_.empty() ? 1.0 : history_[history_.size() - 1 - back % history_.size()];
        v = base * (1.0 + static_cast<std::int8_t>(byte()) * std::numeric_limits<double>::epsilon());
        break;
      }
      case kMilli: v = static_cast<std::int16_t>(u16()) / 1000.0; break;
      default: v = raw_double(); break;
    }
    history_.push_back(v);
    return v;
  }

  // A value that is finite and moderate whatever the bytes: for synthetic problems, whose
  // geometry must be usable (the raw values are fuzzed elsewhere).
  double moderate(double limit = 10.0) {
    const double v = value();
    if (!std::isfinite(v)) return 0.0;
    return std::fmod(v, limit);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::vector<double> history_;
};

// The inverse of Reader, for the seed maker: every double is written raw (mode 0).
class Writer {
 public:
  void byte(std::uint8_t b) { bytes_.push_back(b); }
  void u16(std::uint16_t v) { byte(static_cast<std::uint8_t>(v)); byte(static_cast<std::uint8_t>(v >> 8)); }
  void u32(std::uint32_t v) { u16(static_cast<std::uint16_t>(v)); u16(static_cast<std::uint16_t>(v >> 16)); }
  void u64(std::uint64_t v) { u32(static_cast<std::uint32_t>(v)); u32(static_cast<std::uint32_t>(v >> 32)); }
  void value(double d) {
    byte(kRaw);
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof d);
    u64(bits);
  }
  void nice(std::size_t index) { byte(kNice); byte(static_cast<std::uint8_t>(index)); }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

// ---- Problems ----

// A pnp_problem_t with its own storage. The arrays are sized exactly, so that AddressSanitizer
// sees any read past them.
struct Problem {
  pnp_problem_t p{};
  std::vector<double> object, image, distances, angles;
  // Filled for synthetic problems: the pose the image was made from. exact: no image perturbed
  // and no outlier, so that pose fits every ray.
  bool synthetic = false, exact = false;
  std::array<double, 9> R{};
  std::array<double, 3> t{};

  void bind() {
    p.object_points = p.image_kind == PNP_IMAGE_NONE ? nullptr : object.data();
    p.image_points = p.image_kind == PNP_IMAGE_NONE ? nullptr : image.data();
    p.distances = p.image_kind == PNP_IMAGE_NONE ? distances.data() : nullptr;
    p.ray_angles = p.image_kind == PNP_IMAGE_NONE ? angles.data() : nullptr;
  }
};

inline std::size_t image_stride(pnp_image_kind_t kind) { return kind == PNP_IMAGE_BEARINGS ? 3 : 2; }

// A rotation from three moderate angles (Rz(a) Ry(b) Rx(c)), row-major.
inline std::array<double, 9> rotation_from_angles(double a, double b, double c) {
  const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b), cc = std::cos(c),
               sc = std::sin(c);
  return {ca * cb, ca * sb * sc - sa * cc, ca * sb * cc + sa * sc,
          sa * cb, sa * sb * sc + ca * cc, sa * sb * cc - ca * sc,
          -sb,     cb * sc,                cb * cc};
}

inline std::array<double, 3> transform(const std::array<double, 9>& R, const std::array<double, 3>& t, const double* M) {
  return {R[0] * M[0] + R[1] * M[1] + R[2] * M[2] + t[0], R[3] * M[0] + R[4] * M[1] + R[5] * M[2] + t[1],
          R[6] * M[0] + R[7] * M[1] + R[8] * M[2] + t[2]};
}

// Writes the image of camera point X into image (2 or 3 doubles) for the problem's kind; `scale`
// is the length factor of a bearing (any nonzero length is allowed).
inline void project(const Problem& pr, const std::array<double, 3>& X, double scale, double* image) {
  switch (pr.p.image_kind) {
    case PNP_IMAGE_BEARINGS:
      for (int k = 0; k < 3; ++k) image[k] = scale * X[k];
      break;
    case PNP_IMAGE_PIXELS: {
      const pnp_intrinsics_t& K = pr.p.intrinsics;
      const double x = X[0] / X[2], y = X[1] / X[2];
      image[0] = K.fx * x + K.skew * y + K.cx;
      image[1] = K.fy * y + K.cy;
      break;
    }
    default:
      image[0] = X[0] / X[2];
      image[1] = X[1] / X[2];
      break;
  }
}

// The header of every problem the targets decode:
//   byte: image kind (low 2 bits), generator (next 2 bits: 0 and 3 every number from the bytes,
//         1 a synthetic problem projected exactly from a pose, 2 the same with perturbed images)
//   byte: n (modulo max_n + 1, plus min_n)
//   5 values: intrinsics (synthetic problems with pixels keep them only when they are usable)
// then for generator 0: 3n object values, 2n or 3n image values, or for PNP_IMAGE_NONE n*n
// distances and n*n ray angles; for generators 1 and 2: 3 rotation angles and 3 translation
// values, 3n object values (moderate), for bearings n scale values, for generator 2 the image
// perturbations (2n or 3n values, scaled down); then `outlier` selection bytes when given.
struct ProblemShape {
  std::size_t min_n = 0, max_n = 12;
  bool allow_none = true;
};

enum Generator : std::uint8_t { kFromBytes = 0, kExact = 1, kPerturbed = 2, kFromBytes2 = 3 };

inline Problem read_problem(Reader& in, const ProblemShape& shape, double outlier_fraction = 0.0) {
  Problem pr;
  const std::uint8_t head = in.byte();
  int kind = head & 3;
  if (kind == PNP_IMAGE_NONE && !shape.allow_none) kind = PNP_IMAGE_NORMALIZED;
  const auto gen = static_cast<Generator>((head >> 2) & 3);
  pr.p.image_kind = static_cast<pnp_image_kind_t>(kind);
  const std::size_t n = shape.min_n + in.below(shape.max_n - shape.min_n + 1);
  pr.p.n = n;
  pnp_intrinsics_t& K = pr.p.intrinsics;
  K.fx = in.value();
  K.fy = in.value();
  K.cx = in.value();
  K.cy = in.value();
  K.skew = in.value();
  const auto kindv = pr.p.image_kind;
  if (kindv == PNP_IMAGE_NONE) {
    pr.distances.resize(n * n);
    pr.angles.resize(n * n);
    for (double& d : pr.distances) d = in.value();
    for (double& a : pr.angles) a = in.value();
    pr.bind();
    return pr;
  }
  const std::size_t stride = image_stride(kindv);
  pr.object.resize(3 * n);
  pr.image.resize(stride * n);
  if (gen == kFromBytes || gen == kFromBytes2) {
    for (double& v : pr.object) v = in.value();
    for (double& v : pr.image) v = in.value();
    pr.bind();
    return pr;
  }
  // Synthetic: a pose, points in front of it, their exact images.
  if (kindv == PNP_IMAGE_PIXELS &&
      !(std::isfinite(K.fx) && std::isfinite(K.fy) && K.fx > 1e-3 && K.fy > 1e-3 && K.fx < 1e7 && K.fy < 1e7 &&
        std::isfinite(K.cx) && std::isfinite(K.cy) && std::isfinite(K.skew) && std::abs(K.cx) < 1e7 &&
        std::abs(K.cy) < 1e7 && std::abs(K.skew) < 1e7))
    K = pnp_intrinsics_t{800, 800, 320, 240, 0};
  pr.synthetic = true;
  pr.exact = gen == kExact;
  pr.R = rotation_from_angles(in.moderate(4), in.moderate(4), in.moderate(4));
  pr.t = {in.moderate(), in.moderate(), in.moderate()};
  for (double& v : pr.object) v = in.moderate();
  // Push the points in front of the camera: shift t along the optical axis.
  double zmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) zmin = std::min(zmin, transform(pr.R, pr.t, &pr.object[3 * i])[2]);
  if (n > 0 && zmin < 1.0) pr.t[2] += 1.0 - zmin + std::abs(in.moderate(20));
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<double, 3> X = transform(pr.R, pr.t, &pr.object[3 * i]);
    double scale = 1.0;
    if (kindv == PNP_IMAGE_BEARINGS) {
      scale = in.moderate(100);
      if (!(std::abs(scale) > 1e-6)) scale = 1.0;
      scale = std::abs(scale);
    }
    project(pr, X, scale, &pr.image[stride * i]);
  }
  if (gen == kPerturbed)
    for (double& v : pr.image) v += in.moderate(1) * 1e-3 * (kindv == PNP_IMAGE_PIXELS ? 1000.0 : 1.0);
  // Outliers: each point is replaced by a random image with probability outlier_fraction.
  if (outlier_fraction > 0)
    for (std::size_t i = 0; i < n; ++i)
      if (in.byte() < outlier_fraction * 256 && (pr.exact = false, true))
        for (std::size_t k = 0; k < stride; ++k)
          pr.image[stride * i + k] = in.moderate(kindv == PNP_IMAGE_PIXELS ? 1000 : 1) + (k == 2 ? 2.0 : 0.0);
  pr.bind();
  return pr;
}

// pnp_options_t: definitions byte (low 3 bits; 1 in 16 inputs a raw 32-bit value, unknown bits
// included), then the tolerance: the default, or (mode byte odd) a value from the bytes.
inline pnp_options_t read_options(Reader& in) {
  pnp_options_t o;
  pnp_options_default(&o);
  const std::uint8_t d = in.byte();
  o.definitions = (d & 0xF0u) == 0xF0u ? in.u32() : (d & 7u);
  if (in.byte() & 1u) o.tolerance = in.value();
  return o;
}

}  // namespace fuzz

#endif
