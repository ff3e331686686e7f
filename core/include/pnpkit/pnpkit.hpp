/// @file
/// pnpkit C++ API.
///
/// Solves and classifies Perspective-n-Point problems following Wu & Hu, "PnP Problem Revisited"
/// (J. Math. Imaging and Vision, 2006). Notation follows the paper:
///  - M_i    control points, object frame
///  - m_i    image rays: normalized image points (last coordinate 1) or bearings as given
///  - x_i    depths,     x_i m_i = R M_i + t                       (3.2)
///  - X_i    distances,  X_i = |x_i| |m_i| = |O M_i|               (Result 1)
///  - d_ij   distances between control points, theta_ij ray angles
///
/// Three definitions (Section 2 and 3): distance-based (Def 1), rotation-based (Def 2, det R = +1)
/// and orthogonal-transformation-based (Def 3, det R = +-1).
///
/// No function throws. Fallible calls return an Outcome that carries either a value or an Error
/// with a stable Status code and a message saying which input is wrong and why.
#ifndef PNPKIT_PNPKIT_HPP
#define PNPKIT_PNPKIT_HPP

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pnpkit/version.h"

namespace pnpkit {

using Vec2 = Eigen::Vector2d;  ///< an image point
using Vec3 = Eigen::Vector3d;  ///< a point, ray or translation
using Mat3 = Eigen::Matrix3d;  ///< a rotation or orthogonal matrix

// ---------------------------------------------------------------------------------------------
/// Errors. The numbers are the C ABI's pnp_status_t; keep both in step.
enum class Status : int {
  ok = 0,                        ///< success
  null_pointer = 1,              ///< a required pointer argument is NULL (C ABI only)
  invalid_count = 2,             ///< n is not what the call needs
  not_finite = 3,                ///< a NaN or an infinity in the input
  invalid_intrinsics = 4,        ///< fx or fy not positive
  invalid_tolerance = 5,         ///< tolerance not positive or not finite
  coincident_points = 6,         ///< two control points coincide
  coincident_rays = 7,           ///< two image rays coincide or are antipodal
  buffer_too_small = 8,          ///< a caller buffer cannot hold the result (C ABI only)
  invalid_input = 9,             ///< wrong shape, wrong value, missing or conflicting fields
  parse_error = 10,              ///< malformed JSON (JSON layer only)
  degenerate_configuration = 11, ///< the configuration has no finite answer for this request
  internal_error = 12,           ///< a bug: please report it
};
inline constexpr int kStatusCount = 13;  ///< number of codes (PNP_STATUS_COUNT)

/// Stable lowercase identifier such as "not_finite". Used as the JSON error code.
const char* status_name(Status status);
/// One-line English description of the code.
const char* status_description(Status status);

// ---------------------------------------------------------------------------------------------
// Limits on n (the C ABI's PNP_MAX_POINTS and PNP_MAX_SOLVE_POINTS; the README's "Limits").
/// The most points any call takes: the O(n) routes (ransac, solve_least_squares, the conversions).
inline constexpr int kMaxPoints = 1000000;
/// The most points normalize(), solve() and classify() take: they build the n x n matrices of
/// distances and cosines (16 n^2 bytes) and classify every pair; beyond this use ransac() or
/// solve_least_squares(). More is refused with invalid_count, never an allocation that throws.
inline constexpr int kMaxSolvePoints = 4096;

/// What went wrong: a code, and which input is wrong and why.
struct Error {
  Status status = Status::ok;  ///< the code
  std::string message;         ///< names the input, as in "object_points[2][1] is NaN"
};

/// A value or an error. Check ok() before reading value.
template <class T>
struct Outcome {
  T value{};    ///< the result, when ok()
  Error error;  ///< the error, when not ok()
  bool ok() const { return error.status == Status::ok; }  ///< true when value holds the result
  /// An Outcome that carries the error (s, message).
  static Outcome failure(Status s, std::string message) {
    Outcome o;
    o.error = Error{s, std::move(message)};
    return o;
  }
};

// ---------------------------------------------------------------------------------------------
// The problem.
/// How Problem gives the image side: image_points or bearings.
enum class ImageKind {
  normalized,  ///< image_points in normalized coordinates (K = I)
  pixels,      ///< image_points in pixels, with intrinsics
  bearings,    ///< bearings: any non-zero ray direction; may point backwards
};

/// Camera intrinsics, for ImageKind::pixels.
struct Intrinsics {
  /// K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]
  ///@{
  double fx = 1, fy = 1, cx = 0, cy = 0, skew = 0;
  ///@}
};

/// A problem: n control points and their images (image_points or bearings, as image_kind says).
struct Problem {
  std::vector<Vec3> object_points;  ///< M_i
  ImageKind image_kind = ImageKind::normalized;  ///< which of image_points and bearings is used
  std::vector<Vec2> image_points;   ///< normalized or pixels
  std::vector<Vec3> bearings;       ///< bearings
  Intrinsics intrinsics;            ///< pixels only
};

/// The distance-based definition posed directly: n x n matrices d_ij and theta_ij (radians).
struct DistanceProblem {
  Eigen::MatrixXd distances;   ///< d_ij
  Eigen::MatrixXd ray_angles;  ///< theta_ij (radians)
};

/// Options of normalize(), classify() and solve().
struct Options {
  /// Largest ray-angle residual (radians) at which a pose still counts as an exact solution.
  /// It is also the tolerance of every geometric equality the classification decides
  /// (perpendicular, collinear, coplanar, coincident), taken as a sine or cosine.
  double tolerance = 1e-9;
  bool distance = true;    ///< Def 1
  bool rotation = true;    ///< Def 2
  bool orthogonal = true;  ///< Def 3
};

/// Rays m_i and distances d_ij: what every solver works on. Built once by normalize().
struct Normalized {
  int n = 0;                        ///< number of points
  bool has_points = false;          ///< false for a DistanceProblem
  ImageKind image_kind = ImageKind::normalized;  ///< how the rays were given
  Intrinsics intrinsics;            ///< pixels only
  std::vector<Vec3> object_points;  ///< M_i (empty without points)
  std::vector<Vec3> rays;           ///< m_i as the user gave them (last coordinate 1 for images)
  std::vector<Vec3> bearings;       ///< m_i / |m_i| (empty for a DistanceProblem)
  Eigen::MatrixXd distances;        ///< d_ij
  Eigen::MatrixXd cosines;          ///< cos theta_ij
};

/// A pose: X_cam = R M + t.
struct Pose {
  Mat3 R = Mat3::Identity();  ///< rotation (or, for a Def 3 twin, reflection)
  Vec3 t = Vec3::Zero();      ///< translation
};

/// Validates the input and builds the rays and distances. Errors say which entry is wrong:
///   invalid_count      n < 3, or n > kMaxSolvePoints ("object_points has 5000 points, ...");
///   invalid_input      image rows != object rows, a zero bearing, a distance matrix not square,
///                      not symmetric, with a non-zero diagonal or an entry out of range;
///   not_finite         NaN or infinity, named ("object_points[2][1] is NaN", "intrinsics.cx ..."),
///                      or coordinates so large that the rays or distances overflow;
///   invalid_intrinsics fx or fy not positive, or so small that 1/fx overflows (a denormal); skew
///                      never makes K singular (det K = fx fy), so any finite skew is accepted;
///   invalid_tolerance  tolerance not in (0, 1), NaN included;
///   invalid_input      no definition asked for.
/// Coincident points and (for n = 3) coincident or antipodal rays are solve()'s errors:
/// classify() describes them instead.
Outcome<Normalized> normalize(const Problem& problem, const Options& options = {});
/// The same, for a DistanceProblem.
Outcome<Normalized> normalize(const DistanceProblem& problem, const Options& options = {});

// ---------------------------------------------------------------------------------------------
// Classification.
/// How the control points lie.
/// coplanar: n >= 4 points in one plane, no three collinear (Theorem 5); n = 3 is never coplanar.
enum class PointConfiguration {
  general,     ///< none of the others
  collinear,   ///< on one line (Theorem 6)
  coincident,  ///< two of them coincide
  coplanar     ///< n >= 4 in one plane, no three collinear
};
/// How the image rays lie.
enum class RayConfiguration {
  general,     ///< none of the others
  coplanar,    ///< the rays of M1 M2 M3 in one plane
  coincident   ///< two rays coincide
};
/// The P3P case of Section 5.1, in the user's labelling M1 M2 M3.
enum class P3PCase {
  i = 1,    ///< (i): ray OM3 not perpendicular to M1M2
  ii = 2,   ///< (ii): OM3 perpendicular to M1M2; M1OM3, M2OM3 both acute or both obtuse
  iii = 3,  ///< (iii): M1OM3 and M2OM3 right angles, M2M1M3 not
  iv = 4    ///< (iv): M1OM3, M2OM3 and M2M1M3 all right angles
};

const char* point_configuration_name(PointConfiguration c);  ///< "general", ...
const char* ray_configuration_name(RayConfiguration c);       ///< "general", ...
const char* case_name(P3PCase c);                             ///< "i", "ii", "iii", "iv"
/// The case's geometric meaning, such as "ray OM3 is perpendicular to M1M2".
const char* case_meaning(P3PCase c);

/// The classification of a problem.
struct Configuration {
  int n = 0;                                                ///< number of points
  PointConfiguration points = PointConfiguration::general;  ///< how the control points lie
  RayConfiguration rays = RayConfiguration::general;  ///< coincident: any two; coplanar: those of M1 M2 M3
  /// Preconditions of the paper that fail here, in words a user understands.
  std::vector<std::string> notes;
  /// Near-degenerate input (almost collinear, almost coplanar, near the danger cylinder): the
  /// answer is less precise than usual, or the classification is close to another class.
  bool ill_conditioned = false;
  /// The largest condition number met on the route (1 is perfect); 0 where none was computed.
  double condition_number = 0;
  /// n >= 4: the three points whose P3P solutions are the candidates (0-based).
  std::array<int, 3> triple{0, 1, 2};
};

/// The classification alone: points, rays, the failed preconditions and the conditioning.
Configuration classify(const Normalized& problem, const Options& options = {});

// ---------------------------------------------------------------------------------------------
// Solutions.
/// A Def 1 solution: the distances X_i.
struct DistanceSolution {
  std::vector<double> distances;  ///< X_i
  /// depth ratios x2/x1, x3/x1 (for the user's rays m_i)
  ///@{
  double y2 = 0, y3 = 0;
  ///@}
  double residual = 0;            ///< largest relative violation of (2.1)
  P3PCase p3p_case = P3PCase::i;  ///< its P3P case
};

/// A Def 2 or Def 3 solution: a pose.
struct PoseSolution {
  Mat3 R = Mat3::Identity();      ///< X_cam = R M + t
  Vec3 t = Vec3::Zero();          ///< translation
  Vec3 center = Vec3::Zero();     ///< O = -R^T t
  std::vector<double> depths;     ///< x_i
  std::vector<double> distances;  ///< X_i
  /// depth ratios x2/x1, x3/x1
  ///@{
  double y2 = 0, y3 = 0;
  ///@}
  double residual = 0;            ///< largest angle (radians) between m_i and R M_i + t
  int det = 1;                    ///< +1 rotation, -1 reflection
  int mirror_of = -1;             ///< index of the twin across plane M1M2M3, -1 if none
  P3PCase p3p_case = P3PCase::i;  ///< its P3P case
};

/// One definition's solutions.
template <class S>
struct SolutionSet {
  bool requested = false;          ///< true if this definition was asked for
  std::optional<int> upper_bound;  ///< the paper's bound; empty where the set is infinite
  std::vector<S> solutions;        ///< the solutions
  int count() const { return static_cast<int>(solutions.size()); }  ///< number of solutions
};

/// Result 3 (Section 4): a rotation solution and its reflection across M1M2M3 that both fit every
/// point. The paper proves O, O' and M_4..M_n are then collinear and the images m_4..m_n coincide,
/// and for n >= 5 the pair is the only solution.
struct MirrorPair {
  std::array<int, 2> orthogonal{-1, -1};  ///< indices in Result::orthogonal (det +1 first)
  int rotation = -1;                      ///< index of the det +1 one in Result::rotation
  double line_distance = 0;               ///< largest distance of M_4..M_n from the line OO', over |OO'|
  double image_spread = 0;                ///< largest angle (rad) between the rays m_4..m_n
  bool only_solutions = false;            ///< true when the pair is the whole orthogonal set
};

/// Theorem 6: for collinear points the optical centres fill a circle around the line, in the
/// plane through circle_center orthogonal to line_direction; the distances X_i are unique.
struct Family {
  Vec3 line_point = Vec3::Zero();      ///< a point of the line of control points
  Vec3 line_direction = Vec3::UnitX(); ///< unit
  Vec3 circle_center = Vec3::Zero();   ///< the centre of the circle of optical centres
  double circle_radius = 0;            ///< its radius
  std::vector<double> distances;       ///< X_i, the same for every member
};

/// A local minimum of the reprojection error (n >= 4), from refining every candidate.
struct LeastSquaresSolution {
  Mat3 R = Mat3::Identity();       ///< X_cam = R M + t
  Vec3 t = Vec3::Zero();           ///< translation
  Vec3 center = Vec3::Zero();      ///< O = -R^T t
  double residual = 0;             ///< largest ray angle (rad), as for exact solutions
  double cost = 0;                 ///< the minimized sum of squared reprojection errors
  std::optional<double> rms_px;    ///< root mean square reprojection error, with intrinsics
};

/// What solve() gives: the classification and each definition's solutions.
struct Result {
  Configuration configuration;                           ///< the classification
  SolutionSet<DistanceSolution> distance;                ///< Def 1
  SolutionSet<PoseSolution> rotation;                    ///< Def 2
  SolutionSet<PoseSolution> orthogonal;                  ///< Def 3
  std::optional<MirrorPair> mirror_pair;                 ///< n >= 4
  std::optional<Family> family;                          ///< collinear points
  bool has_least_squares = false;                        ///< n >= 4 with points
  std::vector<LeastSquaresSolution> least_squares;       ///< best first
};

/// A member of a Family: the pose whose optical centre is at angle (radians) on the circle, from a
/// reference direction orthogonal to the line. Every angle gives an exact solution of (3.2).
Pose family_pose(const Normalized& problem, const Family& family, double angle);

/// Every solution under each requested definition, for n >= 3 (Sections 3 to 6).
Outcome<Result> solve(const Problem& problem, const Options& options = {});
/// The same, for a DistanceProblem (n = 3).
Outcome<Result> solve(const DistanceProblem& problem, const Options& options = {});
/// The same, from an already normalized problem.
Outcome<Result> solve(const Normalized& problem, const Options& options = {});
/// The least-squares route alone: the local minimum of the reprojection error reached from the
/// lowest-cost start, without the exact sets, the classification notes or the n x n matrices (O(n)
/// time and memory). It is usually solve()'s least_squares[0] (on every tested problem), but it
/// refines one start where solve() refines all, so on an ill-conditioned problem it may stop in
/// another minimum. n >= 4 points that are neither collinear nor coincident.
/// Errors: those of normalize(), invalid_count for n < 4, degenerate_configuration for collinear
/// points (a circle of minima, Theorem 6) or when no start converges.
Outcome<LeastSquaresSolution> solve_least_squares(const Problem& problem, const Options& options = {});

/// The fast P3P: the Def 2 poses alone, with no classification, no heap allocation and fixed-size
/// output (Section 5.1; core/src/p3p_poses.hpp says how). bearings are the rays m_i, any nonzero
/// length, pointing at the points. Poses are ordered by their distances (X1, then X2, then X3), as
/// solve() orders them (up to distances that tie to rounding), and agree with solve()'s rotation
/// solutions. Every pose fits each ray within Options{}.tolerance (the ray angle of R M_i + t, as
/// solve() checks its poses); one that does not is never reported, so where solve() flags the
/// problem ill-conditioned (points within about 1e-8 of a line, say) the two sets can differ by
/// poses that fit only to rounding. Triangles of any size in double's range are solved (about M1,
/// scaled by a power of 2) without overflow.
struct P3PPoses {
  int count = 0;              ///< 0 to 4 (Theorem 1's bound)
  std::array<Mat3, 4> R;      ///< X_cam = R M + t
  std::array<Vec3, 4> t;      ///< their translations
};
/// The fast P3P (P3PPoses says what it gives). Returns ok, or (nothing solved, count 0):
/// not_finite, invalid_input (a zero bearing), coincident_points,
/// coincident_rays (coincident or antipodal), degenerate_configuration (collinear points, whose
/// poses form Theorem 6's family). The equalities are decided to Options{}.tolerance as solve()
/// decides them. A Status, not an Outcome: an Error's message could allocate.
Status p3p_poses(const std::array<Vec3, 3>& object_points, const std::array<Vec3, 3>& bearings, P3PPoses& poses) noexcept;

// ---------------------------------------------------------------------------------------------
// Conversions X <-> x <-> (R, t): Result 1 and the chain of Section 3.
// rays are the m_i of the problem (Normalized::rays).
/// X_i = |x_i| |m_i|.
std::vector<double> distances_from_depths(const std::vector<Vec3>& rays, const std::vector<double>& depths);
/// x_i = X_i / |m_i| (positive depths).
std::vector<double> depths_from_distances(const std::vector<Vec3>& rays, const std::vector<double>& distances);
/// x_i from (3.2): the component of R M_i + t along m_i, divided by |m_i|^2.
std::vector<double> depths_from_pose(const std::vector<Vec3>& object_points, const std::vector<Vec3>& rays,
                                     const Mat3& R, const Vec3& t);
/// (R, t) with det R = +1 from depths of the first three points, by (3.5) mapped to the object
/// frame. Fails when M1 M2 M3 are collinear or a depth is zero.
Outcome<Pose> pose_from_depths(const std::vector<Vec3>& object_points, const std::vector<Vec3>& rays,
                               const std::vector<double>& depths);
/// The Def 3 twin of a pose: its reflection across the plane M1M2M3 (Theorem 1, Remark 1).
/// R' = R H, t' = t + 2 (n.M1) R n, with H = I - 2 n n^T.
Pose mirror_pose(const std::array<Vec3, 3>& triangle, const Pose& pose);
/// The depth-ratio system (CN1) of Section 5.2, the paper's second route for n >= 4: with M1, M2
/// fixed, each i = 3..n gives one quartic in y2 (from (C1) substituted into |y_i m_i - m1|^2 =
/// (d1i^2 / d12^2)|u|^2), and each pair 3 <= i < j <= n one more (from the cross term of (5.4)):
/// (n-1)(n-2)/2 quartics in all. Their common roots are the solutions' y2 (Quan-Lan's linear
/// method: the null space of the coefficient matrix).
struct DepthRatioQuartics {
  /// One row per quartic, ascending coefficients in y2 for the user's rays m_i, scaled to unit
  /// largest magnitude.
  std::vector<std::array<double, 5>> coefficients;
  /// Which equation each row is: (i, i) for |y_i m_i - m1|^2, (i, j) for the cross term (0-based).
  std::vector<std::pair<int, int>> equations;
};
/// The quartics of a problem with n >= 4 points.
Outcome<DepthRatioQuartics> depth_ratio_quartics(const Normalized& problem);
/// The common real roots y2 of the quartics, from the null space of their coefficient matrix
/// (its Vandermonde structure gives the roots as the eigenvalues of a shift). The m x 5 matrix
/// itself always has rank 3 (every row satisfies one extra linear condition at the complex roots
/// of |u|^2), so it is extended by the rows y2 p_i (Macaulay) until the null space holds only
/// Vandermonde vectors. Empty when there is no common root within rounding.
std::vector<double> common_depth_ratios(const DepthRatioQuartics& quartics);

/// Largest angle (radians) between m_i and R M_i + t.
double ray_angle_residual(const std::vector<Vec3>& object_points, const std::vector<Vec3>& rays,
                          const Mat3& R, const Vec3& t);

// ---------------------------------------------------------------------------------------------
// Robust estimation with outliers (n >= 4): RANSAC on P3P samples (Section 5.1), with local
// optimization by the least-squares refinement. The method is described in core/src/ransac.hpp.
/// The default inlier threshold: 2 px with intrinsics; without them the same 2 px at a typical
/// focal length of 800 px, 2 / 800 = 0.0025 normalized image units, or 0.0025 rad for bearings.
inline constexpr double kRansacThresholdPx = 2;
inline constexpr double kRansacTypicalFocalPx = 800;  ///< the focal length (px) the other defaults assume
inline constexpr double kRansacThresholdNormalized = kRansacThresholdPx / kRansacTypicalFocalPx;  ///< 0.0025

/// Options of ransac(); ransac_options_for() gives the defaults of each image kind.
struct RansacOptions {
  /// Inlier threshold on the reprojection error, in the problem's own units: pixels with intrinsics,
  /// normalized image units for normalized points, radians (the ray angle) for bearings. The
  /// default, 2, is in pixels: for the other kinds start from ransac_options_for(kind).
  /// Must be positive and finite, and for bearings below pi (an angle of pi admits every point).
  double threshold = kRansacThresholdPx;
  double confidence = 0.999;   ///< in (0, 1): the wanted probability of drawing one all-inlier sample
  int max_iterations = 10000;  ///< >= 1: the most samples drawn
  std::uint64_t seed = 0;      ///< one seed gives one answer, on every platform
};

/// What ransac() gives.
struct RansacResult {
  Pose pose;                     ///< the best pose, refined by least squares on its inliers
  Vec3 center = Vec3::Zero();    ///< O = -R^T t
  std::vector<int> inliers;      ///< the points that pose was refined on, ascending
  int iterations = 0;            ///< samples drawn, degenerate ones included
  std::optional<double> rms_px;  ///< root mean square reprojection error over the inliers, with intrinsics
  double residual = 0;           ///< largest angle (rad) between m_i and R M_i + t over the inliers
};

/// The default options for an image kind: threshold kRansacThresholdPx for pixels,
/// kRansacThresholdNormalized for normalized points and (radians) for bearings; the rest as RansacOptions{}.
RansacOptions ransac_options_for(ImageKind kind);

/// The pose most points fit within options.threshold, for n >= 4 points with object points.
/// solve_options.tolerance is that of the P3P solves; the Problem overload checks it as normalize does.
/// Errors: invalid_input for a bad option (the message names it: threshold not positive and
/// finite, or >= pi for bearings; confidence outside (0, 1); max_iterations < 1) or a problem
/// without object points, invalid_count for n < 4 or n > kMaxPoints, degenerate_configuration when no sample gave a pose that its
/// test point fits (every sample nearly collinear, or nothing within the threshold).
Outcome<RansacResult> ransac(const Problem& problem, const RansacOptions& options, const Options& solve_options = {});
/// The same from a normalized problem (the n x n matrices are not used).
Outcome<RansacResult> ransac(const Normalized& problem, const RansacOptions& options,
                             const Options& solve_options = {});

// ---------------------------------------------------------------------------------------------
/// Theorem 3: four solutions for any triangle (Section 4).
struct Theorem3Construction {
  int case_number = 1;                 ///< 1: no right angle, centre over the orthocentre
                                       ///< 2: a right angle, centre over the altitude's foot
  int right_angle_vertex = -1;         ///< 0, 1 or 2 in case 2
  Vec3 foot = Vec3::Zero();            ///< G
  Vec3 center = Vec3::Zero();          ///< O = G + h n
  std::array<Vec3, 3> object_points;   ///< the triangle as given
  Pose camera;                         ///< a camera at O looking at the triangle's centroid
  std::array<Vec3, 3> bearings;        ///< R (M_i - O): what that camera sees
  /// The four constructed solutions, each as its distances X_i and its Def 2 pose.
  /// Case 1: the triangle, then M'_1, M'_2, M'_3 swung about the opposite sides (geometric).
  /// Case 2: the triangle, the right-angle vertex swung about the hypotenuse (geometric),
  ///         then the two found from the case (ii) deflated quadratic (algebraic).
  ///@{
  std::vector<std::array<double, 3>> distances;
  std::vector<Pose> poses;
  ///@}
  int geometric_count = 0;             ///< how many of the four were built geometrically
};

/// Theorem 3's construction for a triangle, with the optical centre at height h over G.
/// Fails (invalid_input) for collinear points, h = 0, or |h| too small for four positive
/// solutions; the message gives the smallest |h| that works where it is known in closed form.
Outcome<Theorem3Construction> construct_theorem3(const std::array<Vec3, 3>& triangle, double height);

/// Result 3's configuration: adds control points M_4, M_5, ... on the line through the optical
/// centre O of rotation solution `solution` of a P3P problem and its mirror O', at the parameters
/// lambdas (M = O + lambda (O' - O); 0 and 1 are the centres themselves and are refused). The
/// problem keeps its image kind; the new images are those the true camera (solution `solution`)
/// sees. Both O and O' then fit every point.
Outcome<Problem> construct_mirror_pair(const Problem& p3p, int solution, const std::vector<double>& lambdas);

// ---------------------------------------------------------------------------------------------
// The solution-count atlas (Section 4's picture): the number of P3P solutions of a triangle as
// the optical centre O moves over a grid, O = origin + i step_u + j step_v for column
// i in [0, columns) and row j in [0, rows). The count is that of Def 1, which equals Def 2's for
// three non-collinear points (0 to 4); kAtlasUndefined where O is on the plane M1M2M3 (within
// 1e-9 of the triangle's size), where the rays are coplanar and Def 3 twins coincide.
inline constexpr std::uint8_t kAtlasUndefined = 255;  ///< the count where O is on the plane M1M2M3
inline constexpr int kMaxAtlasSide = 4096;  ///< most columns, and most rows

/// A triangle and a grid of optical centres, O = origin + i step_u + j step_v (column i, row j).
struct AtlasGrid {
  std::array<Vec3, 3> triangle;  ///< M1 M2 M3
  Vec3 origin = Vec3::Zero();    ///< O of column 0, row 0
  Vec3 step_u = Vec3::UnitX();   ///< from one column to the next
  Vec3 step_v = Vec3::UnitY();   ///< from one row to the next
  /// the grid's size, 1 to kMaxAtlasSide each
  ///@{
  int columns = 0, rows = 0;
  ///@}
  double tolerance = 1e-9;  ///< as Options::tolerance
};

/// The number of P3P solutions at each O of the grid (0 to 4, or kAtlasUndefined).
/// Counts, row-major (row j at j * columns). Fails for non-finite input, a tolerance that is not
/// positive, sides outside 1..kMaxAtlasSide, and collinear triangles.
Outcome<std::vector<std::uint8_t>> solution_count_atlas(const AtlasGrid& grid);

}  // namespace pnpkit

#endif
