// The numerical stress suite (issue 6): the families of configurations.hpp's stress_scene, from far
// to near each degeneracy (the danger cylinder, the case boundaries (ii)-(iv), nearly collinear and
// nearly coplanar points), over wide fields of view, both hemispheres, and scales and distances up
// to 1e6. bench/stress_report.cpp prints the same cells' figures against OpenCV.
//
// The promises checked, for solve() and the fast p3p_poses():
// - no incorrect solution: every pose solve() reports fits every ray within the tolerance it
//   claims (Options::tolerance, 1e-9 rad, beyond the rounding of recomputing the angle), its
//   residual field is that fit, and R is a rotation (or a reflection, as det says) to the same
//   tolerance, or to 1e-7 where the result is flagged ill_conditioned ("about half the digits");
//   p3p_poses() states no residual, so its bound is the one bench/p3p_speed counts incorrect
//   poses by, 1e-8 (ray angle and R^T R - I);
// - a truth lost or imprecise (rotation error above 1e-8) is flagged ill_conditioned, or the
//   points are classified collinear (Theorem 6's family, whose distances must be the truth's), or
//   the condition number accounts for it (error at most 1e4 condition_number eps);
// - the condition number rises as each ill-conditioned limit is approached, until flagged;
// - the truth is found in every problem of the cells away from a degeneracy, by both solvers;
// - p3p_poses() finds the truth wherever solve() finds it to full precision (it claims solve()'s
//   poses).
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "configurations.hpp"
#include "test_helpers.hpp"

namespace {

using namespace pnpkit;
using namespace pnpkit::testing;

constexpr int kSamples = 100;  // problems per family and parameter
constexpr double kEps = std::numeric_limits<double>::epsilon();
const double kTolerance = Options{}.tolerance;
// Where solve() sets ill_conditioned: past 1 / sqrt(eps), half the digits are gone.
const double kFlagged = 1 / std::sqrt(kEps);
// R^T R - I allowed of a pose flagged ill_conditioned: half the digits, sqrt(eps), with room for
// the products that form R.
constexpr double kFlaggedOrthogonality = 1e-7;
constexpr double kFastBound = 1e-8;
// Rotation errors above this are a loss of precision: these configurations reach 1e-13 or better
// away from degeneracies (the distant ones eps times distance / size, 2e-10 at 1e6).
constexpr double kPrecise = 1e-8;
// How far beyond condition_number eps a rotation error may go before the condition number no
// longer accounts for it: (2.1)'s Jacobian bounds the distances' relative error, and the pose
// inherits it through the triangle's frame, an O(1)-O(100) factor in these families.
constexpr double kConditionSlack = 1e4;

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

std::string parameter_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", p);
  return buf;
}

// Problems that broke one promise: how many, and the first one, described for replay.
struct Broken {
  int count = 0;
  std::string first;
  void add(bool broken, const std::string& reproducer, const std::string& what) {
    if (!broken) return;
    if (count++ == 0) first = reproducer + "\n" + what;
  }
};

struct Cell {
  int general = 0;  // problems whose points solve() classified general
  int found = 0, fast_found = 0;
  std::vector<double> conditions;  // solve()'s condition_number, general problems only
  Broken incorrect, twin_incorrect, residual_field, least_squares_field, family_distances, unflagged_loss, fast_status,
      fast_incorrect, fast_lost;
};

std::string pose_text(const Mat3& R, const Vec3& t) {
  std::ostringstream os;
  os.precision(17);
  os << "R =\n" << R << "\nt = " << describe(t);
  return os.str();
}

// One pose solve() reported, against its claims.
void check_reported_pose(const StressScene& s, const PoseSolution& p, bool flagged, const std::string& reproducer, Cell& cell) {
  const double residual = max_ray_angle(s.M, s.bearings, p.R, p.t), rounding = ray_angle_rounding(s.M, p.R, p.t);
  const double orthogonality = (p.R.transpose() * p.R - Mat3::Identity()).cwiseAbs().maxCoeff();
  std::ostringstream what;
  what << "reported pose: det field " << p.det << ", residual field " << p.residual << ", recomputed " << residual
       << " (rounding " << rounding << "), R^T R - I " << orthogonality << "\n" << pose_text(p.R, p.t);
  (p.det > 0 ? cell.incorrect : cell.twin_incorrect)
      .add(!(residual <= kTolerance + rounding) || !(p.R.determinant() * p.det > 0) ||
               !(orthogonality <= (flagged ? kFlaggedOrthogonality : kTolerance)),
           reproducer, what.str());
  cell.residual_field.add(!(std::abs(residual - p.residual) <= rounding), reproducer, what.str());
}

Cell run_cell(const StressFamily& family, double parameter) {
  const std::string name = std::string("stress ") + family.name + " " + parameter_text(parameter);
  Rng rng(name);
  Cell cell;
  for (int k = 0; k < kSamples; ++k) {
    const StressScene s = stress_scene(rng, family.kind, parameter);
    const Result r = require_ok(solve(bearing_problem(s)));
    const Configuration& c = r.configuration;
    std::ostringstream head;
    head << name << ", problem " << k << " (the " << k + 1 << "th stress_scene of Rng(\"" << name << "\"))\n"
         << describe_scene(s) << "\nsolve(): points " << point_configuration_name(c.points) << ", ill_conditioned "
         << c.ill_conditioned << ", condition number " << c.condition_number << ", " << r.rotation.count()
         << " rotation solution(s)";
    const std::string reproducer = head.str();

    PoseTally tally;
    for (const PoseSolution& p : r.rotation.solutions) {
      check_reported_pose(s, p, c.ill_conditioned, reproducer, cell);
      tally.add(s, p.R, p.t, kTolerance);
    }
    for (const PoseSolution& p : r.orthogonal.solutions) check_reported_pose(s, p, c.ill_conditioned, reproducer, cell);
    for (const LeastSquaresSolution& p : r.least_squares) {
      const double residual = max_ray_angle(s.M, s.bearings, p.R, p.t);
      cell.least_squares_field.add(!(std::abs(residual - p.residual) <= ray_angle_rounding(s.M, p.R, p.t) + 1e-12 * residual),
                                   reproducer, "least-squares residual field " + std::to_string(p.residual));
    }
    cell.found += tally.found();

    const bool collinear = c.points == PointConfiguration::collinear;
    if (collinear && r.family) {
      // Theorem 6: the distances are determined even though the pose is not.
      for (size_t i = 0; i < s.M.size(); ++i) {
        const double truth = (s.M[i] + s.truth.R.transpose() * s.truth.t).norm();
        cell.family_distances.add(!(std::abs(r.family->distances[i] - truth) <= 1e-6 * truth), reproducer,
                                  "family distance " + std::to_string(r.family->distances[i]) + ", true " + std::to_string(truth));
      }
    }
    if (c.points == PointConfiguration::general) {
      ++cell.general;
      cell.conditions.push_back(c.condition_number);
    }
    const double error = tally.best_rotation_error;
    const bool explained = error <= kPrecise || c.ill_conditioned || collinear ||
                           error <= kConditionSlack * c.condition_number * kEps;
    cell.unflagged_loss.add(!explained, reproducer, "best rotation error " + std::to_string(error));

    if (family.n == 3) {
      P3PPoses fast;
      const Status status = p3p_poses({s.M[0], s.M[1], s.M[2]}, {s.bearings[0], s.bearings[1], s.bearings[2]}, fast);
      PoseTally fast_tally;
      for (int j = 0; j < fast.count; ++j) fast_tally.add(s, fast.R[j], fast.t[j], kFastBound);
      std::ostringstream what;
      what << "p3p_poses(): status " << status_name(status) << ", " << fast.count << " pose(s), worst residual "
           << fast_tally.worst_residual << ", worst R^T R - I " << fast_tally.worst_orthogonality
           << ", best rotation error " << fast_tally.best_rotation_error;
      cell.fast_status.add(status != (collinear ? Status::degenerate_configuration : Status::ok), reproducer, what.str());
      cell.fast_incorrect.add(fast_tally.incorrect > 0, reproducer, what.str());
      cell.fast_lost.add(tally.best_rotation_error <= kPrecise && !fast_tally.found(), reproducer, what.str());
      cell.fast_found += fast_tally.found();
    }
  }
  return cell;
}

const StressFamily& family_of(Stress kind) {
  const auto& families = stress_families();
  return *std::find_if(families.begin(), families.end(), [&](const StressFamily& f) { return f.kind == kind; });
}

void check_none(const Broken& b, const char* promise) {
  INFO(promise << ": broken in " << b.count << " of " << kSamples << " problems; the first:\n" << b.first);
  CHECK(b.count == 0);
}

struct Promise {
  Broken Cell::*broken;
  const char* what;
};
const Promise kPromises[] = {
    {&Cell::incorrect, "solve() reports only rotations that fit to its tolerance"},
    {&Cell::twin_incorrect, "solve() reports only Def 3 reflections that fit to its tolerance"},
    {&Cell::residual_field, "solve()'s residual field is the fit"},
    {&Cell::least_squares_field, "the least-squares residual field is the fit"},
    {&Cell::family_distances, "the collinear family has the true distances"},
    {&Cell::unflagged_loss, "a lost or imprecise truth is flagged"},
    {&Cell::fast_status, "p3p_poses() solves what solve() solves"},
    {&Cell::fast_incorrect, "p3p_poses() reports only poses that fit"},
    {&Cell::fast_lost, "p3p_poses() finds the truth where solve() finds it precisely"},
};

// Every promise, over the family's cells.
void run_family(Stress kind) {
  const StressFamily& family = family_of(kind);
  double previous = 0;
  for (size_t j = 0; j < family.parameters.size(); ++j) {
    const double p = family.parameters[j];
    const Cell cell = run_cell(family, p);
    INFO(family.name << " at " << family.parameter << " " << parameter_text(p) << ": truth found by solve() in " << cell.found
                     << " and by p3p_poses() in " << cell.fast_found << " of " << kSamples);
    for (const Promise& promise : kPromises) check_none(cell.*promise.broken, promise.what);
    // Away from the degeneracy (the first two cells, or everywhere in a family without one) the
    // truth is always found (by p3p_poses() too, as fast_lost checks).
    if (j < 2 || !family.ill_conditioned_limit) CHECK(cell.found == kSamples);
    if (!family.ill_conditioned_limit || cell.general < kSamples) continue;
    // Towards the limit the condition number rises, 10x or more per step of 100x, until flagged.
    const double condition = median_of(cell.conditions);
    INFO("median condition number " << condition << ", the previous cell's " << previous);
    if (previous > 0 && previous < kFlagged / 100) CHECK(condition >= 10 * previous);
    previous = condition;
  }
}

}  // namespace

TEST_CASE("stress: near the danger cylinder", "[stress]") { run_family(Stress::danger_cylinder); }
TEST_CASE("stress: on and near case (ii)", "[stress]") { run_family(Stress::case_ii); }
TEST_CASE("stress: on and near case (iii)", "[stress]") { run_family(Stress::case_iii); }
TEST_CASE("stress: on and near case (iv)", "[stress]") { run_family(Stress::case_iv); }
TEST_CASE("stress: nearly collinear P3P", "[stress]") { run_family(Stress::collinear); }
TEST_CASE("stress: nearly collinear, n = 5", "[stress]") { run_family(Stress::collinear_n); }
TEST_CASE("stress: a nearly coplanar fourth point", "[stress]") { run_family(Stress::coplanar_fourth); }
TEST_CASE("stress: fields of view up to 179 degrees", "[stress]") { run_family(Stress::field_of_view); }
TEST_CASE("stress: rays in both hemispheres", "[stress]") { run_family(Stress::both_hemispheres); }
TEST_CASE("stress: coordinates scaled from 1e-6 to 1e6, P3P", "[stress]") { run_family(Stress::scale); }
TEST_CASE("stress: coordinates scaled from 1e-6 to 1e6, n = 6", "[stress]") { run_family(Stress::scale_n); }
TEST_CASE("stress: cameras up to 1e6 times the object's size away, P3P", "[stress]") { run_family(Stress::distance); }
TEST_CASE("stress: cameras up to 1e6 times the object's size away, n = 6", "[stress]") { run_family(Stress::distance_n); }
TEST_CASE("stress: the right-angle square of opencv#4854, D lifted off its plane", "[stress]") {
  run_family(Stress::right_angle);
}
