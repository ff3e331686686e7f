// Shared test helpers: tolerances and Eigen checks that report the offending entry.
#ifndef PNPKIT_TESTS_TEST_HELPERS_HPP
#define PNPKIT_TESTS_TEST_HELPERS_HPP

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

namespace pnpkit::testing {

// |a - b| <= tol, entry by entry; fails on NaN and names the first offending entry.
template <class A, class B>
void assert_near(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol,
                 const std::string& what = "") {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  for (Eigen::Index r = 0; r < a.rows(); ++r) {
    for (Eigen::Index c = 0; c < a.cols(); ++c) {
      const double x = a(r, c), y = b(r, c);
      if (!(std::abs(x - y) <= tol)) {  // also catches NaN
        std::ostringstream os;
        os.precision(17);
        os << what << " entry (" << r << "," << c << "): " << x << " vs " << y << ", |diff| = "
           << std::abs(x - y) << " > " << tol << "\nA =\n" << a << "\nB =\n" << b;
        FAIL(os.str());
      }
    }
  }
  SUCCEED();
}

inline void assert_near(double a, double b, double tol, const std::string& what = "") {
  if (!(std::abs(a - b) <= tol)) {
    std::ostringstream os;
    os.precision(17);
    os << what << ": " << a << " vs " << b << ", |diff| = " << std::abs(a - b) << " > " << tol;
    FAIL(os.str());
  }
}

// Unwraps an Outcome, failing with its message when it is an error. Returns a copy, so binding
// the result of require_ok(f()) to a reference is safe.
template <class T>
T require_ok(const Outcome<T>& o) {
  if (!o.ok()) FAIL(std::string(status_name(o.error.status)) + ": " + o.error.message);
  return o.value;
}

}  // namespace pnpkit::testing

#endif
