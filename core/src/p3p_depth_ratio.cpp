#include "p3p_depth_ratio.hpp"

#include <cmath>

#include "quartic.hpp"

namespace pnpkit::p3p {

namespace {

// Collects candidates: polishes, verifies, and merges those that coincide.
class Collector {
 public:
  Collector(const TripleData& data, double tolerance) : q_(data), tolerance_(tolerance) {}

  // A candidate y2 = 1 + z, y3 = 1 + w: x1 from (5.2), then X = x1 (1, y2, y3) along unit rays.
  void add(double z, double w, const Elimination& e) {
    if (!(z > -1) || !(w > -1)) return;
    const double x1 = q_.d12 / std::sqrt(e.u2(z));
    const Polished p = polish_distances(q_, Eigen::Vector3d(x1, x1 + z * x1, x1 + w * x1));
    // X_i > 0 (Def 1), to the tolerance: an optical centre on a control point leaves its ray
    // undetermined, and no pose can be checked against it.
    if (!(p.X.minCoeff() > tolerance_ * p.X.maxCoeff()) || !(p.residual <= tolerance_)) return;
    // Two candidates are one solution when they agree within tolerance or within their estimated
    // errors. Near a double solution those errors are O(sqrt eps): two candidates closer than that
    // are roundings of one solution, not two that double precision can tell apart.
    for (int i = 0; i < count_; ++i) {
      const double gap = (p.X - found_[i].X).cwiseAbs().maxCoeff();
      if (gap <= tolerance_ * p.X.cwiseAbs().maxCoeff() + 2 * (p.error_estimate + found_[i].error_estimate)) {
        if (p.residual < found_[i].residual) found_[i] = p;
        return;
      }
    }
    if (count_ < kCapacity) found_[count_++] = p;
  }

  // Case (ii) (C2): both roots y3 of y3^2 - 2 c13 y3 + 1 - k|u|^2 = 0 at this y2; in w = y3 - 1,
  // w^2 + q13 w + q13 - k|u|^2 = 0.
  void add_shared_ratio(double z, const Elimination& e) {
    std::array<double, 2> w{};
    const int n = poly::quadratic_roots(1.0, q_.q13, q_.q13 - e.k * e.u2(z), w);
    for (int i = 0; i < n; ++i) add(z, w[i], e);
  }

  // Case (i): a root of E. Its y3 is a root of the same quadratic (|w|^2 = k|u|^2 at this y2);
  // (C1) would pick one as N / (m3.u), but that quotient is 0/0 at case (ii) and loses digits
  // near it and wherever the roots of E cluster. Both roots are polished instead, and the
  // residual test keeps the solutions.
  void add_case_i(double z, const Elimination& e) { add_shared_ratio(z, e); }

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
      if (q.c12 != 0) collector.add_shared_ratio(q.q12 / (2 * q.c12), e);  // (C4) y2 = 1/c12; Remark 2: c12 != 0
    } else {
      const auto n = e.N_coefficients();
      std::array<double, 2> z{};
      const int count = poly::quadratic_roots(n[2], n[1], n[0], z);  // (C3) N = 0
      for (int i = 0; i < count; ++i) collector.add_shared_ratio(z[i], e);
    }
    return collector.result();
  }

  const poly::Quartic E = e.E();
  if (std::abs(q.c23) > tolerance) {
    // Case (ii) when N vanishes where m3.u does, at y2 = c13 / c23: a double root of E, two
    // solutions share y2.
    const double z_shared = -(q.q13 - q.q23) / (2 * q.c23);
    if (z_shared > -1 && std::abs(e.N(z_shared)) <= tolerance * e.u2(z_shared)) {
      collector.add_shared_ratio(z_shared, e);
      const std::array<double, 3> rest = poly::deflate_double_root(E, z_shared);
      std::array<double, 2> z{};
      const int n = poly::quadratic_roots(rest[2], rest[1], rest[0], z);
      for (int i = 0; i < n; ++i) collector.add_case_i(z[i], e);
      return collector.result();
    }
  }

  std::array<double, 4> z{};
  const int n = poly::root_candidates(E, z);
  for (int i = 0; i < n; ++i) collector.add_case_i(z[i], e);
  return collector.result();
}

P3PCase solution_case(const TripleData& q, const Eigen::Vector3d& X, double tolerance) {
  if (std::abs(q.c13) <= tolerance && std::abs(q.c23) <= tolerance)
    return std::abs(cos_angle_at_M1(q)) <= tolerance ? P3PCase::iv : P3PCase::iii;
  // cos of the angle between ray OM3 and M1M2: m3.(X2 m2 - X1 m1) / d12, unit rays, written
  // (X2 - X1) c23 + X1 (c23 - c13) to keep its digits when the rays are close.
  const double cos_m3_m1m2 = ((X[1] - X[0]) * q.c23 + X[0] * (q.q13 - q.q23) / 2) / q.d12;
  return std::abs(cos_m3_m1m2) <= tolerance ? P3PCase::ii : P3PCase::i;
}

}  // namespace pnpkit::p3p
