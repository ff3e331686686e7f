#include "p3p_depth_ratio.hpp"

#include <cmath>

#include "quartic.hpp"

namespace pnpkit::p3p {

namespace {

// The polynomials of (5.5) in y = y2, for unit rays.
struct Elimination {
  const TripleData& q;
  double A, k;

  explicit Elimination(const TripleData& data)
      : q(data),
        A((data.d12 * data.d12 + data.d13 * data.d13 - data.d23 * data.d23) / (2 * data.d12 * data.d12)),
        k((data.d13 * data.d13) / (data.d12 * data.d12)) {}

  double u2(double y) const { return (y - 2 * q.c12) * y + 1; }            // |u|^2
  double N(double y) const { return (A * y + q.c12 * (1 - 2 * A)) * y + (A - 1); }  // A|u|^2 + m1.u

  // E(y) = N^2 - 2 N (m3.u) c13 + (1 - k|u|^2)(m3.u)^2, expanded in ascending powers of y.
  poly::Quartic E() const {
    const double n0 = A - 1, n1 = q.c12 * (1 - 2 * A), n2 = A;
    const double s0 = -q.c13, s1 = q.c23;
    const double v0 = 1 - k, v1 = 2 * k * q.c12, v2 = -k;  // 1 - k|u|^2
    const double ss0 = s0 * s0, ss1 = 2 * s0 * s1, ss2 = s1 * s1;  // (m3.u)^2
    const double ns0 = n0 * s0, ns1 = n0 * s1 + n1 * s0, ns2 = n1 * s1 + n2 * s0, ns3 = n2 * s1;
    const double c = -2 * q.c13;
    return {n0 * n0 + c * ns0 + v0 * ss0,
            2 * n0 * n1 + c * ns1 + v0 * ss1 + v1 * ss0,
            n1 * n1 + 2 * n0 * n2 + c * ns2 + v0 * ss2 + v1 * ss1 + v2 * ss0,
            2 * n1 * n2 + c * ns3 + v1 * ss2 + v2 * ss1,
            n2 * n2 + v2 * ss2};
  }
};

// Collects candidates: polishes, verifies, and merges those that coincide.
class Collector {
 public:
  Collector(const TripleData& data, double tolerance) : q_(data), tolerance_(tolerance) {}

  // A candidate (y2, y3): x1 from (5.2), then X = x1 (1, y2, y3) along unit rays.
  void add(double y2, double y3, const Elimination& e) {
    if (!(y2 > 0) || !(y3 > 0)) return;
    const double x1 = q_.d12 / std::sqrt(e.u2(y2));
    const Polished p = polish_distances(q_, Eigen::Vector3d(x1, y2 * x1, y3 * x1));
    if (!(p.X.minCoeff() > 0) || !(p.residual <= tolerance_)) return;
    // Two candidates are one solution when they agree within tolerance, or within their
    // estimated errors (Newton converges slowly near a double solution).
    for (int i = 0; i < count_; ++i) {
      const double gap = (p.X - found_[i].X).cwiseAbs().maxCoeff();
      if (gap <= tolerance_ * p.X.cwiseAbs().maxCoeff() + 2 * (p.error_estimate + found_[i].error_estimate)) {
        if (p.residual < found_[i].residual) found_[i] = p;
        return;
      }
    }
    if (count_ < kCapacity) found_[count_++] = p;
  }

  // Case (ii) (C2): both roots y3 of y3^2 - 2 c13 y3 + 1 - k|u|^2 = 0 at this y2.
  void add_shared_ratio(double y2, const Elimination& e) {
    std::array<double, 2> y3{};
    const int n = poly::quadratic_roots(1.0, -2 * q_.c13, 1 - e.k * e.u2(y2), y3);
    for (int i = 0; i < n; ++i) add(y2, y3[i], e);
  }

  // Case (i): a root y2 of E. Its y3 is a root of the same quadratic (|w|^2 = k|u|^2 at this y2);
  // (C1) would pick one as N / (m3.u), but that quotient is 0/0 at case (ii) and loses digits
  // near it and wherever the roots of E cluster. Both roots are polished instead, and the
  // residual test keeps the solutions.
  void add_case_i(double y2, const Elimination& e) { add_shared_ratio(y2, e); }

  DistanceSolutions result() const {
    // The bound is 4 (Theorem 1). Distinct candidates beyond it cannot all be solutions, so the
    // ones with the largest residual are dropped; with exact solutions this never triggers.
    DistanceSolutions out;
    for (int i = 0; i < count_; ++i) {
      int better = 0;
      for (int j = 0; j < count_; ++j)
        better += found_[j].residual < found_[i].residual || (found_[j].residual == found_[i].residual && j < i);
      if (better < 4) out.X[out.count++] = found_[i].X;
    }
    return out;
  }

 private:
  static constexpr int kCapacity = 8;
  const TripleData& q_;
  double tolerance_;
  int count_ = 0;
  std::array<Polished, kCapacity> found_{};
};

double cos_angle_at_M1(const TripleData& q) {
  return (q.d12 * q.d12 + q.d13 * q.d13 - q.d23 * q.d23) / (2 * q.d12 * q.d13);
}

}  // namespace

DistanceSolutions solve_distances(const TripleData& q, double tolerance) {
  const Elimination e(q);
  Collector collector(q, tolerance);

  if (std::abs(q.c13) <= tolerance && std::abs(q.c23) <= tolerance) {
    // Cases (iii) and (iv): m3.u vanishes for every y2, so E = N^2.
    if (std::abs(cos_angle_at_M1(q)) <= tolerance) {
      if (q.c12 != 0) collector.add_shared_ratio(1.0 / q.c12, e);  // (C4); Remark 2: c12 != 0
    } else {
      std::array<double, 2> y2{};
      const int n = poly::quadratic_roots(e.A, q.c12 * (1 - 2 * e.A), e.A - 1, y2);  // (C3)
      for (int i = 0; i < n; ++i) collector.add_shared_ratio(y2[i], e);
    }
    return collector.result();
  }

  const poly::Quartic E = e.E();
  if (std::abs(q.c23) > tolerance) {
    // Case (ii) when N vanishes where m3.u does: a double root of E, two solutions share y2.
    const double y_shared = q.c13 / q.c23;
    if (y_shared > 0 && std::abs(e.N(y_shared)) <= tolerance * e.u2(y_shared)) {
      collector.add_shared_ratio(y_shared, e);
      const std::array<double, 3> rest = poly::deflate_double_root(E, y_shared);
      std::array<double, 2> y2{};
      const int n = poly::quadratic_roots(rest[2], rest[1], rest[0], y2);
      for (int i = 0; i < n; ++i) collector.add_case_i(y2[i], e);
      return collector.result();
    }
  }

  std::array<double, 4> y2{};
  const int n = poly::root_candidates(E, y2);
  for (int i = 0; i < n; ++i) collector.add_case_i(y2[i], e);
  return collector.result();
}

P3PCase solution_case(const TripleData& q, const Eigen::Vector3d& X, double tolerance) {
  if (std::abs(q.c13) <= tolerance && std::abs(q.c23) <= tolerance)
    return std::abs(cos_angle_at_M1(q)) <= tolerance ? P3PCase::iv : P3PCase::iii;
  // cos of the angle between ray OM3 and M1M2: m3.(X2 m2 - X1 m1) / d12, unit rays.
  const double cos_m3_m1m2 = (X[1] * q.c23 - X[0] * q.c13) / q.d12;
  return std::abs(cos_m3_m1m2) <= tolerance ? P3PCase::ii : P3PCase::i;
}

}  // namespace pnpkit::p3p
