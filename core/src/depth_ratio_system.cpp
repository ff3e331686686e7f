// The depth-ratio system (CN1) of Section 5.2: the paper's second route for n >= 4.
//
// With y_i = x_i / x_1 and u = y2 m2 - m1, every equation of (CN1) involves the rays only through
// their dot products g_ab = m_a . m_b, so the quartics are built from the Gram matrix of the rays:
//   |u|^2   = g22 y2^2 - 2 g12 y2 + g11          (U, quadratic)
//   m1.u    = g12 y2 - g11
//   m_i.u   = g2i y2 - g1i                        (S_i, linear)
//   N_i     = A_i |u|^2 + m1.u,  A_i = (d12^2 + d1i^2 - d2i^2) / (2 d12^2)       (C1) with M3 -> M_i
//   y_i     = N_i / S_i
// Single i (3 <= i <= n, 1-based), from |y_i m_i - m1|^2 = k_i |u|^2, k_i = d1i^2 / d12^2, times S_i^2:
//   N_i^2 g_ii - 2 N_i S_i g1i + S_i^2 g11 - k_i U S_i^2 = 0
// Pair i < j, from (y_i m_i - m1).(y_j m_j - m1) = B_ij |u|^2 (the corrected (5.4)),
// B_ij = (d1i^2 + d1j^2 - dij^2) / (2 d12^2), times S_i S_j:
//   N_i N_j g_ij - N_i S_j g1i - N_j S_i g1j + S_i S_j g11 - B_ij U S_i S_j = 0
// Each is a polynomial of degree <= 4 in y2. Rows come in the order of the header: the singles
// i = 3..n, then the pairs (i, j) in lexicographic order; each row is divided by its largest
// coefficient in absolute value (unit max-abs; a row that vanishes identically, e.g. when m_i is
// orthogonal to m1 and m2 so that m_i.u = 0 for every y2, stays all zero: (CN1) says nothing
// there, the paper's case (iii) for that point). For a DistanceProblem there are no rays: the
// rows are built from the cosines as the Gram matrix of unit rays, so they are in y2 = X2 / X1.
//
// The common roots (Quan and Lan's linear method). Every common root r makes the Vandermonde
// vector v(r) = (1, r, ..., r^4) a null vector of the stacked m x 5 coefficient matrix C. But C
// has a second null vector for every n >= 4, which is not a Vandermonde vector: its rank is 3,
// not 4, however many rows it has. The reason: at a root y_c of |u|^2 (complex, u isotropic),
// N_i = m1.u and (m_i.u)(y_i m_i - m1) = (m1.u) m_i - (m_i.u) m1 = u x (m_i x m1), so every row
// of (CN1), where the |u|^2 term drops out, takes the value
//   p(y_c) = (u x a_i).(u x a_j) = |u|^2 a_i.a_j - (u.a_i)(u.a_j) = -y_c^2 [m2, m_i, m1] [m2, m_j, m1]
// (a_i = m_i x m1, u.a_i = y_c [m2, m_i, m1]). So p(y_c) / y_c^2 is real for every row: one real
// linear condition Im(p(y_c) / y_c^2) = 0 that all the rows share, a phantom null vector of C.
// (Measured on 2000 random problems each: sigma_4 / sigma_1 <= 2e-12 for n = 5 and 8, with
// sigma_3 / sigma_1 typically 1e-2 to 1e-1.)
// So C is extended to the Macaulay matrix of degree D: the rows y^s p_i(y), s = 0..D-4, in the
// columns 1, y, ..., y^D. The phantom does not survive the shift (Im(p(y_c) / y_c) is not 0),
// and the null space is spanned by the v_D(r) of the common roots (with derivatives for
// multiple ones) once D reaches the degree of regularity, which is at most 8 for polynomials of
// degree 4. The nullity can only decrease with D and stops decreasing exactly there, so D runs
// from 4 upwards until the nullity repeats, and the smallest such D is used: D = 5 for (CN1) in
// general position (nullity 2, 1, 1 at D = 4, 5, 6), for every n >= 4.
//
// The roots from the null space N (a basis, (D+1) x k): rows 1..D of N equal rows 0..D-1 of N
// times a k x k matrix T whose eigenvalues are the roots (the shift structure of Vandermonde
// vectors). The code solves the equivalent k x k pencil (Q^T N1) - lambda (Q^T N0), Q the leading
// k left singular vectors of [N0 N1], by the QZ algorithm, which also handles a root at infinity
// (N0 singular) by giving it beta = 0. For k = 1 this is y = (q . N1) / (q . N0), q the unit vector
// nearest both N0 and N1: N[1] / N[0] using every power, and the second singular value of
// [N0 N1] checks that the higher powers are consistent.
//
// Limits. The rows are in powers of y2 (the API's representation), and for a small, distant
// object every root is close to |m1| / |m2|, where that representation has lost the digits that
// separate them (the P3P route shifts to z = y2 - 1 for this reason). Measured on 5000 random
// problems with an object of size ~2 at distance 100 (rays within 0.01 rad): for n = 4 no common
// root is found in 35% of them, and where one is, its median relative error is 3e-9; for n = 5
// and 8 a root is found in 99.9%, median error 3e-9, but the 90th percentile is 1e-5 (n = 5)
// and 1e-7 (n = 8), and the worst is 2e-2 off. At distance 10 (rays within 0.1 rad): roots found
// in 99.7% or more, median error 4e-12, worst 1e-6 (and one 6e-3 for n = 5). solve() is the
// accurate route there.
//
// Roots are reported whatever their sign: (CN1) does not know that depths are positive, so a
// common root can also belong to a configuration with some x_i < 0 (none was met on random
// problems, where the roots were exactly the y2 of solve()'s solutions).
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include "pnpkit/pnpkit.hpp"
#include "quartic.hpp"

namespace pnpkit {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Coefficient errors of a normalized row, relative to its largest coefficient, that the rank
// decision allows. Each coefficient is a sum of a few dozen rounded products, so its error is
// ~10 eps relative to the largest term in the sum; but the rows have unit max-abs, and a row
// whose terms cancel has errors larger by the cancellation factor. That happens for an equation
// that is nearly an identity: M_i close to M2 seen along a ray close to m2 (or close to M1 along
// m1) makes row (i, i) nearly |u|^2 = |u|^2. Measured against the rows formed in long double on
// 20000 random problems, the largest coefficient error among a problem's rows: n = 8 median
// 13 eps, 99th percentile 370 eps, worst 9.5e4 eps (M5 0.15 from M2, d12 = 9.4, 0.011 rad between
// their rays); n = 4: 3, 140, 1e4 eps. The largest rounding-level singular value of the Macaulay
// matrix reached 2.7 sqrt(rows cols) 1e3 eps. Hence 1e4 eps: with it no common root was lost
// on 120000 random problems (n = 4, 5, 8, images and bearings), while the smallest true singular
// value seen stayed above 60 times the threshold.
constexpr double kRowError = 1e4 * kEps;

// out += f * p, p of degree <= 4.
template <size_t P>
void add_scaled(std::array<double, 5>& out, double f, const std::array<double, P>& p) {
  static_assert(P <= 5, "degree at most 4");
  for (size_t a = 0; a < P; ++a) out[a] += f * p[a];
}

// Divides a row by its largest coefficient in absolute value; an all-zero row stays zero.
void normalize_row(std::array<double, 5>& row) {
  double big = 0;
  for (double c : row) big = std::max(big, std::abs(c));
  if (big > 0)
    for (double& c : row) c /= big;
}

// The singular values and right singular vectors of a small matrix, with the numerical nullity
// at threshold tau. Rows fewer than columns count as zero singular values.
struct NullSpace {
  int nullity = 0;
  Eigen::MatrixXd basis;   // (cols x nullity), orthonormal
  double largest = 0;      // sigma_max
  double smallest_kept = 0;  // the smallest singular value above the threshold
  double largest_null = 0;   // the largest singular value at or below it (0 if none measured)
};

NullSpace null_space(const Eigen::MatrixXd& M) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const Eigen::VectorXd& s = svd.singularValues();
  const int cols = static_cast<int>(M.cols());
  NullSpace out;
  out.largest = s.size() > 0 ? s[0] : 0;
  // Perturbation of the exact matrix: each row has errors <= kRowError (max-abs, the rows having
  // unit max-abs), so |E|_2 <= |E|_F <= sqrt(rows * cols) kRowError. A singular value that small
  // is indistinguishable from zero.
  const double tau = kRowError * std::sqrt(static_cast<double>(M.rows() * M.cols()));
  int rank = 0;
  for (int a = 0; a < s.size(); ++a) {
    if (s[a] > tau) {
      ++rank;
      out.smallest_kept = s[a];
    } else {
      out.largest_null = std::max(out.largest_null, s[a]);
    }
  }
  out.nullity = cols - rank;
  out.basis = svd.matrixV().rightCols(out.nullity);
  return out;
}

// Rows y^s p_i(y), s = 0..D-4, in the columns 1, y, ..., y^D.
Eigen::MatrixXd macaulay(const std::vector<std::array<double, 5>>& rows, int D) {
  const int shifts = D - 3;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()) * shifts, D + 1);
  Eigen::Index r = 0;
  for (int s = 0; s < shifts; ++s)
    for (const auto& p : rows) {
      for (int a = 0; a < 5; ++a) M(r, s + a) = p[a];
      ++r;
    }
  return M;
}

double sum_of_squares(const std::vector<std::array<double, 5>>& rows, double y, double* gradient_term,
                      double* curvature_term) {
  double f = 0, g = 0, h = 0;
  for (const auto& p : rows) {
    const double v = (((p[4] * y + p[3]) * y + p[2]) * y + p[1]) * y + p[0];
    const double d = ((4 * p[4] * y + 3 * p[3]) * y + 2 * p[2]) * y + p[1];
    f += v * v;
    g += v * d;
    h += d * d;
  }
  if (gradient_term) *gradient_term = g;
  if (curvature_term) *curvature_term = h;
  return f;
}

// Gauss-Newton on sum_i p_i(y)^2, kept only while it lowers the sum and stays within `reach`
// (relative) of the starting value, so it cannot wander to another root.
double polish(const std::vector<std::array<double, 5>>& rows, double y, double reach) {
  const double start = y;
  double g = 0, h = 0;
  double f = sum_of_squares(rows, y, &g, &h);
  for (int it = 0; it < 4 && f > 0 && h > 0; ++it) {
    const double next = y - g / h;
    if (!(std::abs(next - start) <= reach * std::max(std::abs(start), 1.0))) break;
    double g2 = 0, h2 = 0;
    const double f2 = sum_of_squares(rows, next, &g2, &h2);
    if (!(f2 < f)) break;
    y = next;
    f = f2;
    g = g2;
    h = h2;
  }
  return y;
}

}  // namespace

Outcome<DepthRatioQuartics> depth_ratio_quartics(const Normalized& problem) {
  using O = Outcome<DepthRatioQuartics>;
  const int n = problem.n;
  if (n < 4)
    return O::failure(Status::invalid_count,
                      "the depth-ratio system (CN1) needs n >= 4 points; got " + std::to_string(n) +
                          " (for n = 3 the system is the single P3P quartic of Section 5.1)");
  if (problem.distances.rows() != n || problem.distances.cols() != n)
    return O::failure(Status::invalid_input, "distances must be " + std::to_string(n) + " x " + std::to_string(n));

  // The Gram matrix of the rays. With points, the user's rays (last coordinate 1 for images,
  // bearings as given): the quartics are then in y2 = x2 / x1 for those rays. A DistanceProblem
  // has no rays, only the angles between them; the Gram matrix of unit rays is the matrix of
  // cosines, and the quartics are in y2 = X2 / X1 (the ratio of distances).
  Eigen::MatrixXd g(n, n);
  if (static_cast<int>(problem.rays.size()) == n) {
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) g(a, b) = problem.rays[a].dot(problem.rays[b]);
  } else if (problem.rays.empty() && problem.cosines.rows() == n && problem.cosines.cols() == n) {
    g = problem.cosines;
  } else {
    return O::failure(Status::invalid_input, "the problem has neither " + std::to_string(n) +
                                                 " rays nor an n x n matrix of ray cosines");
  }
  if (!g.allFinite() || !problem.distances.allFinite())
    return O::failure(Status::not_finite, "the rays or the distances are not finite");
  const Eigen::MatrixXd& d = problem.distances;
  const double d12s = d(0, 1) * d(0, 1);
  if (!(d12s > 0)) return O::failure(Status::coincident_points, "M1 and M2 coincide (d12 = 0): y2 is undefined");

  const std::array<double, 3> U{g(0, 0), -2 * g(0, 1), g(1, 1)};  // |u|^2
  const std::array<double, 2> m1u{-g(0, 0), g(0, 1)};            // m1.u
  std::vector<double> A(n, 0.0);
  std::vector<std::array<double, 3>> N(n);
  std::vector<std::array<double, 2>> S(n);
  for (int i = 2; i < n; ++i) {
    A[i] = (d12s + d(0, i) * d(0, i) - d(1, i) * d(1, i)) / (2 * d12s);
    N[i] = {A[i] * U[0] + m1u[0], A[i] * U[1] + m1u[1], A[i] * U[2]};
    S[i] = {-g(0, i), g(1, i)};
  }

  // The left-hand sides (m_i.u)(m_j.u) (y_i m_i - m1).(y_j m_j - m1) = P_i . P_j, with the vector
  // polynomials P_i = N_i m_i - (m_i.u) m1 (quadratic). With rays, P_i is formed as a vector,
  //   P_i = A_i |u|^2 m_i + u x a_i,  a_i = m_i x m1,  u x a_i = y2 (m2 x a_i) - m1 x a_i,
  // (from (m1.u) m_i - (m_i.u) m1 = u x (m_i x m1)). The Gram form
  // N_i N_j g_ij - N_i S_j g1i - N_j S_i g1j + S_i S_j g11 is the same polynomial, but its terms
  // cancel where the vector form's do not (measured on random problems: common roots 1.5-2x more
  // accurate, the largest rounding-level singular value 25% smaller). Without rays (a
  // DistanceProblem) only the Gram form is available.
  const bool vectors = !problem.rays.empty();
  std::vector<std::array<Vec3, 3>> P(n);
  if (vectors) {
    const Vec3& m1 = problem.rays[0];
    const Vec3& m2 = problem.rays[1];
    for (int i = 2; i < n; ++i) {
      const Vec3& mi = problem.rays[i];
      const Vec3 a = mi.cross(m1);
      P[i] = {A[i] * U[0] * mi - m1.cross(a), A[i] * U[1] * mi + m2.cross(a), A[i] * U[2] * mi};
    }
  }
  const auto left_side = [&](int i, int j) {
    std::array<double, 5> row{};
    if (vectors) {
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) row[a + b] += P[i][a].dot(P[j][b]);
    } else {
      add_scaled(row, g(i, j), poly::multiply(N[i], N[j]));
      add_scaled(row, -g(0, i), poly::multiply(N[i], S[j]));
      add_scaled(row, -g(0, j), poly::multiply(N[j], S[i]));
      add_scaled(row, g(0, 0), poly::multiply(S[i], S[j]));
    }
    return row;
  };

  DepthRatioQuartics out;
  const int rows = (n - 1) * (n - 2) / 2;
  out.coefficients.reserve(rows);
  out.equations.reserve(rows);
  // Singles: P_i . P_i - k_i |u|^2 (m_i.u)^2, k_i = d1i^2 / d12^2.
  for (int i = 2; i < n; ++i) {
    std::array<double, 5> row = left_side(i, i);
    add_scaled(row, -d(0, i) * d(0, i) / d12s, poly::multiply(U, poly::multiply(S[i], S[i])));
    normalize_row(row);
    out.coefficients.push_back(row);
    out.equations.emplace_back(i, i);
  }
  // Pairs: P_i . P_j - B_ij |u|^2 (m_i.u)(m_j.u), B_ij = (d1i^2 + d1j^2 - dij^2) / (2 d12^2).
  for (int i = 2; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      std::array<double, 5> row = left_side(i, j);
      add_scaled(row, -(d(0, i) * d(0, i) + d(0, j) * d(0, j) - d(i, j) * d(i, j)) / (2 * d12s),
                 poly::multiply(U, poly::multiply(S[i], S[j])));
      normalize_row(row);
      out.coefficients.push_back(row);
      out.equations.emplace_back(i, j);
    }
  for (const auto& row : out.coefficients)
    for (double c : row)
      if (!std::isfinite(c)) return O::failure(Status::not_finite, "the quartic coefficients overflow");
  return O{out, {}};
}

std::vector<double> common_depth_ratios(const DepthRatioQuartics& quartics) {
  // Rows that are identically zero say nothing (every y satisfies them); drop them. With no row
  // left every y2 is a root: a degenerate system, reported as no roots.
  std::vector<std::array<double, 5>> rows;
  for (const auto& r : quartics.coefficients) {
    bool finite = true, nonzero = false;
    for (double c : r) {
      finite = finite && std::isfinite(c);
      nonzero = nonzero || c != 0;
    }
    if (!finite) return {};
    if (nonzero) rows.push_back(r);
  }
  if (rows.empty()) return {};

  // Scale the unknown, y = s z with s a power of 2 (exact), so the roots z are of order 1: s is
  // the median over the rows of (|c0| / |c4|)^(1/4), the geometric mean of each row's roots'
  // magnitudes. Depth ratios of 100 or 0.01 would otherwise spread the Vandermonde vectors over
  // 8 to 16 orders of magnitude.
  std::vector<double> logs;
  for (const auto& r : rows)
    if (r[0] != 0 && r[4] != 0) logs.push_back(std::log2(std::abs(r[0] / r[4])) / 4);
  double s = 1;
  if (!logs.empty()) {
    std::nth_element(logs.begin(), logs.begin() + static_cast<std::ptrdiff_t>(logs.size() / 2), logs.end());
    s = std::ldexp(1.0, static_cast<int>(std::lround(logs[logs.size() / 2])));
  }
  std::vector<std::array<double, 5>> scaled = rows;
  for (auto& r : scaled) {
    double p = 1;
    for (double& c : r) {
      c *= p;
      p *= s;
    }
    normalize_row(r);
  }

  // The degree of the Macaulay matrix: the smallest D from which the nullity stops decreasing.
  int D = 4;
  NullSpace ns = null_space(macaulay(scaled, D));
  if (ns.nullity == 0) return {};
  for (int next = 5; next <= 8; ++next) {
    NullSpace nn = null_space(macaulay(scaled, next));
    if (nn.nullity == 0) return {};
    if (nn.nullity == ns.nullity) break;
    D = next;
    ns = std::move(nn);
  }

  // The relative error of the computed null space: sin of its angle to the exact one is at most
  // about sigma_null / sigma_kept (Wedin), floored at eps.
  const double delta =
      std::max(kEps, ns.smallest_kept > 0 ? ns.largest_null / ns.smallest_kept : 0.0);

  std::vector<double> roots;
  for (int k = ns.nullity; k >= 1; --k) {
    // A null space wider than the D shifted rows (degenerate rows, a vanishing leading coefficient)
    // has no k-dimensional Vandermonde structure to read: U below has only D columns.
    if (k > D) continue;
    const Eigen::MatrixXd Nb = ns.basis.rightCols(k);  // the k directions of smallest singular value
    const Eigen::MatrixXd N0 = Nb.topRows(D), N1 = Nb.bottomRows(D);
    Eigen::MatrixXd stacked(D, 2 * k);
    stacked << N0, N1;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked, Eigen::ComputeFullU);
    const Eigen::VectorXd& sv = svd.singularValues();
    // Shift consistency: for Vandermonde (or confluent Vandermonde) columns, N0 and N1 span the
    // same k-dimensional space, so the (k+1)-th singular value of [N0 N1] is at the level of the
    // null space's error. If not, the nullity was overestimated (a non-Vandermonde direction was
    // counted as null); drop the least null direction and retry.
    const double rho = sv.size() > k ? sv[k] / sv[0] : 0.0;
    if (rho > std::sqrt(std::max(delta, kEps)) && k > 1) continue;
    if (rho > std::sqrt(std::max(delta, kEps))) return {};
    const double err = std::max({delta, rho, kEps});
    const Eigen::MatrixXd Q = svd.matrixU().leftCols(k);
    const Eigen::MatrixXd A = Q.transpose() * N1, B = Q.transpose() * N0;
    Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(A, B, false);
    if (ges.info() != Eigen::Success) return {};
    const auto alphas = ges.alphas();
    const Eigen::VectorXd betas = ges.betas();
    // A real root's eigenvalue has its error ~ err times its condition number; a double root's
    // ~ sqrt(c err), c the condition of the Jordan basis, and it may come out as a complex pair
    // (Wilkinson). So an eigenvalue counts as real when its imaginary part is within
    // 100 sqrt(err) of its magnitude (c up to 1e4; 1.5e-6 at err = eps), and a pair that passes
    // is one root (its real part, reported once). Measured: 2e-8 for exact double roots.
    const double real_tol = 100 * std::sqrt(err);
    for (Eigen::Index a = 0; a < alphas.size(); ++a) {
      const double beta = betas[a];
      const std::complex<double> alpha = alphas[a];
      if (!(std::abs(beta) > kEps * std::abs(alpha))) continue;  // a root at infinity
      const std::complex<double> lambda = alpha / beta;
      if (!std::isfinite(lambda.real()) || !std::isfinite(lambda.imag())) continue;
      if (lambda.imag() < 0) continue;  // the conjugate of a pair: its partner speaks for both
      if (lambda.imag() > real_tol * std::abs(lambda)) continue;
      roots.push_back(s * lambda.real());
    }
    std::sort(roots.begin(), roots.end());
    // Distinct roots closer than sqrt(err) cannot be told apart; merge them.
    std::vector<double> merged;
    for (double r : roots) {
      if (!merged.empty() && std::abs(r - merged.back()) <= real_tol * std::max(std::abs(r), std::abs(merged.back())))
        continue;
      merged.push_back(r);
    }
    // Polish each root on the original rows (Gauss-Newton on the sum of squares), only where it
    // lowers the residual and stays near the eigenvalue.
    for (double& r : merged) r = polish(rows, r, 8 * real_tol);
    std::sort(merged.begin(), merged.end());
    return merged;
  }
  return {};
}

}  // namespace pnpkit
