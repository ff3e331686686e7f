/** @file
 * pnpkit C ABI (C99).
 *
 * A thin layer over the C++ API in pnpkit.hpp. The rules:
 *  - every fallible call returns pnp_status_t; pnp_status_string() describes each code;
 *  - results go through out-pointers, into buffers the caller owns; a buffer that is too small
 *    is reported as PNP_ERR_BUFFER_TOO_SMALL with the required size, and is never written past;
 *  - no exception or abort crosses this boundary, and there is no global mutable state, so every
 *    function may be called from many threads at once.
 *
 * Conventions (Wu & Hu, "PnP Problem Revisited"): X_cam = R M + t; R is row-major;
 * the optical centre is O = -R^T t; depths x_i satisfy x_i m_i = R M_i + t (3.2); distances
 * X_i = |R M_i + t|.
 */
#ifndef PNPKIT_PNPKIT_H
#define PNPKIT_PNPKIT_H

#include <stddef.h>

#include "pnpkit/version.h"

/** @def PNP_API
 * Marks the functions of the C ABI, the only symbols the shared library exports. */
#if defined(_WIN32) && !defined(PNPKIT_STATIC)
#  ifdef PNPKIT_BUILDING
#    define PNP_API __declspec(dllexport)
#  else
#    define PNP_API __declspec(dllimport)
#  endif
#else
#  define PNP_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Status codes ---- */
/** The status of every fallible call: numbered explicitly, stable across versions. */
typedef enum pnp_status_t {
  PNP_OK = 0,                           /**< success */
  PNP_ERR_NULL_POINTER = 1,             /**< a required pointer is NULL */
  PNP_ERR_INVALID_COUNT = 2,            /**< n is not what the call needs */
  PNP_ERR_NOT_FINITE = 3,               /**< NaN or infinity in the input */
  PNP_ERR_INVALID_INTRINSICS = 4,       /**< fx or fy not positive */
  PNP_ERR_INVALID_TOLERANCE = 5,        /**< tolerance not positive or not finite */
  PNP_ERR_COINCIDENT_POINTS = 6,        /**< two control points coincide */
  PNP_ERR_COINCIDENT_RAYS = 7,          /**< two image rays coincide or are antipodal */
  PNP_ERR_BUFFER_TOO_SMALL = 8,         /**< a caller buffer cannot hold the result */
  PNP_ERR_INVALID_INPUT = 9,            /**< wrong shape or value, missing or conflicting fields */
  PNP_ERR_PARSE = 10,                   /**< malformed JSON (JSON layer only) */
  PNP_ERR_DEGENERATE_CONFIGURATION = 11,/**< no finite answer for this request */
  PNP_ERR_INTERNAL = 12,                /**< a bug: please report it */
  PNP_STATUS_COUNT = 13                 /**< sentinel: number of codes */
} pnp_status_t;

/** English description of a code; "unknown status" outside the range. Never NULL. */
PNP_API const char* pnp_status_string(pnp_status_t status);
/** Stable lowercase identifier such as "not_finite" (the JSON error code). Never NULL. */
PNP_API const char* pnp_status_name(pnp_status_t status);
/** "MAJOR.MINOR.PATCH", equal to PNP_VERSION_STRING of the header the library was built with. */
PNP_API const char* pnp_version(void);

/* ---- Bounds ---- */
#define PNP_MAX_SOLUTIONS 8         /**< most solutions of any one definition (P3P under Def 3) */
#define PNP_MESSAGE_CAPACITY 256    /**< size of pnp_result_t.message, including the NUL */
#define PNP_MAX_NOTES 8             /**< most entries of pnp_configuration_t.notes */
#define PNP_MAX_DEPTH_RATIOS 4      /**< most roots pnp_common_depth_ratios gives (a quartic has 4) */

/* ---- Limits on n: more is refused with PNP_ERR_INVALID_COUNT before anything of that size is
 * allocated (the README's "Limits" lists every one). ---- */
#define PNP_MAX_POINTS 1000000      /**< most points (n) of any call, and most rows of the depth-ratio
                                       calls; the O(n) calls (pnp_ransac, pnp_rays, the conversions)
                                       take up to this */
#define PNP_MAX_SOLVE_POINTS 4096   /**< most points of pnp_solve, pnp_classify and pnp_family_pose,
                                       which build n x n matrices (16 n^2 bytes) */
#define PNP_MAX_DISTANCE_POINTS 1000 /**< most n of a PNP_IMAGE_NONE problem (two n x n inputs) */

/* ---- The problem ---- */
/** What pnp_problem_t.image_points holds. */
typedef enum pnp_image_kind_t {
  PNP_IMAGE_NORMALIZED = 0,  /**< image_points: 2n doubles, normalized coordinates (K = I) */
  PNP_IMAGE_PIXELS = 1,      /**< image_points: 2n doubles, pixels; intrinsics used */
  PNP_IMAGE_BEARINGS = 2,    /**< image_points: 3n doubles, any non-zero ray directions */
  PNP_IMAGE_NONE = 3         /**< distance problem: distances and ray_angles used instead */
} pnp_image_kind_t;

/** Camera intrinsics, for PNP_IMAGE_PIXELS. */
typedef struct pnp_intrinsics_t {
  /** K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] */ /**@{*/
  double fx, fy, cx, cy, skew;
  /**@}*/
} pnp_intrinsics_t;

/** A problem: n control points and their images, or (PNP_IMAGE_NONE) distances and ray angles. */
typedef struct pnp_problem_t {
  size_t n;                      /**< number of points */
  const double* object_points;   /**< 3n doubles, M_i as x y z; NULL for PNP_IMAGE_NONE */
  pnp_image_kind_t image_kind;   /**< what image_points holds */
  const double* image_points;    /**< 2n or 3n doubles, see pnp_image_kind_t */
  pnp_intrinsics_t intrinsics;   /**< PNP_IMAGE_PIXELS only */
  const double* distances;       /**< PNP_IMAGE_NONE only: n*n doubles d_ij, row-major */
  const double* ray_angles;      /**< PNP_IMAGE_NONE only: n*n doubles theta_ij (radians) */
} pnp_problem_t;

/* Bits of pnp_options_t.definitions. */
#define PNP_DEF_DISTANCE 1u    /**< Def 1: distances X_i > 0 */
#define PNP_DEF_ROTATION 2u    /**< Def 2: R a rotation */
#define PNP_DEF_ORTHOGONAL 4u  /**< Def 3: R orthogonal */
#define PNP_DEF_ALL 7u         /**< all three definitions */

/** Options of pnp_solve and pnp_classify; pnp_options_default gives the defaults. */
typedef struct pnp_options_t {
  double tolerance;          /**< largest ray-angle residual (radians) of an exact solution; also
                                the tolerance of the classification's geometric equalities */
  unsigned definitions;      /**< PNP_DEF_* bits */
} pnp_options_t;

/** Sets tolerance 1e-9, all three definitions. */
PNP_API void pnp_options_default(pnp_options_t* options);

/* ---- The result ---- */
/** How the control points lie. */
typedef enum pnp_point_configuration_t {
  PNP_POINTS_GENERAL = 0,    /**< none of the others */
  PNP_POINTS_COLLINEAR = 1,  /**< on one line (Theorem 6) */
  PNP_POINTS_COINCIDENT = 2, /**< two of them coincide */
  PNP_POINTS_COPLANAR = 3  /**< n >= 4 in one plane, no three collinear */
} pnp_point_configuration_t;

/** How the image rays lie. */
typedef enum pnp_ray_configuration_t {
  PNP_RAYS_GENERAL = 0,     /**< none of the others */
  PNP_RAYS_COPLANAR = 1,    /**< the rays of M1 M2 M3 in one plane */
  PNP_RAYS_COINCIDENT = 2   /**< two rays coincide */
} pnp_ray_configuration_t;

/** The P3P case of Section 5.1, in the caller's labelling M1 M2 M3. */
typedef enum pnp_case_t {
  PNP_CASE_I = 1,   /**< (i): ray OM3 not perpendicular to M1M2 */
  PNP_CASE_II = 2,  /**< (ii): OM3 perpendicular to M1M2; M1OM3, M2OM3 both acute or both obtuse */
  PNP_CASE_III = 3, /**< (iii): M1OM3 and M2OM3 right angles, M2M1M3 not */
  PNP_CASE_IV = 4   /**< (iv): M1OM3, M2OM3 and M2M1M3 all right angles */
} pnp_case_t;

/** "i", "ii", "iii", "iv"; "" for anything else. */
PNP_API const char* pnp_case_name(pnp_case_t c);
/** The case's geometric meaning in words; "" for anything else. */
PNP_API const char* pnp_case_meaning(pnp_case_t c);

/** The classification of a problem. */
typedef struct pnp_configuration_t {
  size_t n;                                      /**< number of points */
  pnp_point_configuration_t points;              /**< how the control points lie */
  pnp_ray_configuration_t rays;                  /**< how the image rays lie */
  size_t note_count;                             /**< at most PNP_MAX_NOTES */
  char notes[PNP_MAX_NOTES][PNP_MESSAGE_CAPACITY]; /**< failed preconditions, in words */
  int ill_conditioned;       /**< 1 for near-degenerate input (almost collinear, almost coplanar, near the
                                danger cylinder): the answer is less precise, or the class is close to
                                another one; 0 otherwise */
  double condition_number;   /**< the largest condition number met on the route (1 is perfect); 0 where
                                none was computed */
  size_t triple[3];          /**< n >= 4: the three points (0-based) whose P3P solutions were the
                                candidates; {0, 1, 2} for n = 3. p3p_case is that of M1 M2 M3 */
} pnp_configuration_t;

/** One solution: a Def 1 solution (distances), a pose (Def 2 or 3) or a least-squares pose. */
typedef struct pnp_solution_t {
  double R[9];          /**< row-major; zero for Def 1 solutions */
  double t[3];          /**< zero for Def 1 solutions */
  double center[3];     /**< O = -R^T t; zero for Def 1 solutions */
  /** depth ratios x2/x1, x3/x1 */ /**@{*/
  double y2, y3;
  /**@}*/
  double residual;      /**< poses: largest ray angle (rad); Def 1: largest relative violation of (2.1) */
  int det;              /**< +1 or -1; 0 for Def 1 solutions */
  int mirror_of;        /**< index of the twin in the same set, -1 if none */
  pnp_case_t p3p_case;  /**< 0 for least-squares solutions */
  double cost;          /**< least squares: the minimized sum of squared reprojection errors;
                           0 for the exact solutions (Def 1, 2 and 3) */
  double rms_px;        /**< least squares: root mean square reprojection error in pixels, NaN without
                           intrinsics (PNP_IMAGE_PIXELS); NaN for the exact solutions */
} pnp_solution_t;

/** One definition's solutions. The caller fills the inputs; the call fills the outputs.
 * When count > capacity the call returns PNP_ERR_BUFFER_TOO_SMALL, count says how many are
 * needed, and nothing is written to the arrays. A capacity of 0 with NULL arrays is a size query.
 * The depth and distance arrays hold n doubles per solution, n the problem's number of points.
 * The same buffer carries the least-squares solutions (pnp_result_t.least_squares): there R, t,
 * center, residual, cost and rms_px are set, det is +1, mirror_of -1, p3p_case 0 and y2 = y3 = 0;
 * depths and distances are those of the pose, x_i from (3.2) and X_i = |x_i| |m_i|. */
typedef struct pnp_solution_buffer_t {
  pnp_solution_t* solutions;  /**< in: capacity entries, or NULL when capacity is 0 */
  double* depths;             /**< in, optional (NULL): capacity * n doubles, x_i of solution k at k*n */
  double* distances;          /**< in, optional (NULL): capacity * n doubles, X_i of solution k at k*n */
  size_t capacity;            /**< in: the number of entries of solutions */
  size_t count;               /**< out: number of solutions */
  int upper_bound;            /**< out: the paper's bound; -1 where the set is infinite or not requested */
  int requested;              /**< out: 1 if this definition was asked for */
} pnp_solution_buffer_t;

/** Result 3 (Section 4): a rotation solution and its reflection across M1M2M3 that both fit every
 * point. The paper proves O, O' and M_4..M_n are then collinear and the images m_4..m_n coincide,
 * and for n >= 5 the pair is the only solution. */
typedef struct pnp_mirror_pair_t {
  int present;            /**< 1 when the result has such a pair (n >= 4); then the fields below are set */
  int orthogonal[2];      /**< indices in the orthogonal set (det +1 first); -1 when absent */
  int rotation;           /**< index of the det +1 one in the rotation set; -1 when absent */
  double line_distance;   /**< largest distance of M_4..M_n from the line OO', over |OO'| */
  double image_spread;    /**< largest angle (rad) between the rays m_4..m_n */
  int only_solutions;     /**< 1 when the pair is the whole orthogonal set */
} pnp_mirror_pair_t;

/** Theorem 6: for collinear points the optical centres fill a circle around the line, in the plane
 * through circle_center orthogonal to line_direction. The rotation and orthogonal sets are then
 * infinite (upper_bound -1, count 0); the distances X_i, the same for every member, are the one
 * solution in result.distance. pnp_family_pose gives a member. */
typedef struct pnp_family_t {
  int present;               /**< 1 for collinear points; then the fields below are set */
  double line_point[3];      /**< a point of the line of control points */
  double line_direction[3];  /**< unit */
  double circle_center[3];   /**< the centre of the circle of optical centres */
  double circle_radius;      /**< its radius */
} pnp_family_t;

/** What pnp_solve gives: the classification and each definition's solutions. */
typedef struct pnp_result_t {
  pnp_configuration_t configuration; /**< the classification */
  pnp_solution_buffer_t distance;    /**< Def 1 */
  pnp_solution_buffer_t rotation;    /**< Def 2 */
  pnp_solution_buffer_t orthogonal;  /**< Def 3 */
  char message[PNP_MESSAGE_CAPACITY]; /**< on error: what is wrong and where; "" on success */
  /** n >= 4 with object points: the local minima of the reprojection error, best first (refined
   * from every candidate). requested is 1 when the result has this set (even if it is empty, as
   * for collinear points, whose minima form the family's circle); upper_bound is always -1. */
  pnp_solution_buffer_t least_squares;
  pnp_mirror_pair_t mirror_pair;     /**< Result 3's pair, present or not */
  pnp_family_t family;               /**< Theorem 6's family, present or not */
} pnp_result_t;

/** Every solution under each requested definition, for n >= 3 (Sections 3 to 6; a distance
 * problem, PNP_IMAGE_NONE, for n = 3 only).
 * problem, result: required. options: NULL means pnp_options_default.
 * Errors, each with result->message naming the input ("object_points[2][1] is NaN",
 * "intrinsics.fx is 0; ...", "problem->image_points is NULL ..."):
 *   PNP_ERR_NULL_POINTER     problem, an array it needs, or a buffer with capacity > 0 is NULL
 *                            (result NULL: the status alone);
 *   PNP_ERR_INVALID_COUNT    n < 3, n > PNP_MAX_SOLVE_POINTS (PNP_MAX_DISTANCE_POINTS for
 *                            PNP_IMAGE_NONE), or a distance problem with n != 3;
 *   PNP_ERR_NOT_FINITE       a NaN or an infinity in any array or in the intrinsics;
 *   PNP_ERR_INVALID_INTRINSICS fx or fy not positive (or too small to invert); skew never makes K
 *                            singular (det K = fx fy);
 *   PNP_ERR_INVALID_TOLERANCE options->tolerance not in (0, 1);
 *   PNP_ERR_COINCIDENT_POINTS two control points coincide (to the tolerance);
 *   PNP_ERR_COINCIDENT_RAYS  n = 3 and two rays coincide or are antipodal (for n >= 4 two points may
 *                            share a ray: Result 3);
 *   PNP_ERR_INVALID_INPUT    an unknown image_kind, a zero bearing, options->definitions 0 or with
 *                            unknown bits, a distance matrix that is not symmetric or out of range;
 *   PNP_ERR_BUFFER_TOO_SMALL as below.
 * Set the four buffers' inputs before the call (zero them for a size query). Every buffer is
 * checked before any is written: when one is too small, the call returns
 * PNP_ERR_BUFFER_TOO_SMALL with every count, the configuration, mirror_pair and family set, and
 * writes no array. */
PNP_API pnp_status_t pnp_solve(const pnp_problem_t* problem, const pnp_options_t* options,
                               pnp_result_t* result);

/** Classification only: fills result->configuration and result->message; the buffers, mirror_pair
 * and family are untouched. The errors of pnp_solve, but coincident points and rays are
 * classified (PNP_POINTS_COINCIDENT, PNP_RAYS_COINCIDENT), not refused. */
PNP_API pnp_status_t pnp_classify(const pnp_problem_t* problem, const pnp_options_t* options,
                                  pnp_result_t* result);

/* ---- Conversions X <-> x <-> (R, t) (Result 1, Section 3) ----
 * rays: 3n doubles m_i, as in pnp_problem_t after normalization (use pnp_rays to get them). */

/** The rays m_i of a problem: 3n doubles into rays (capacity doubles available). n from 3 to
 * PNP_MAX_POINTS. No message: PNP_ERR_NULL_POINTER, PNP_ERR_INVALID_COUNT, PNP_ERR_INVALID_INPUT
 * (PNP_IMAGE_NONE, which has no rays), PNP_ERR_BUFFER_TOO_SMALL (capacity < 3n), and the input
 * errors of pnp_classify (pnp_classify on the same problem gives the message). */
PNP_API pnp_status_t pnp_rays(const pnp_problem_t* problem, double* rays, size_t capacity);
/* The conversions: n up to PNP_MAX_POINTS (n = 0 writes nothing); every array required
 * (PNP_ERR_NULL_POINTER); PNP_ERR_NOT_FINITE for a NaN or an infinity in any input;
 * PNP_ERR_INVALID_INPUT for a zero ray where the call divides by |m_i|; no message. */
/** X_i = |x_i| |m_i|. */
PNP_API pnp_status_t pnp_distances_from_depths(size_t n, const double* rays, const double* depths,
                                               double* distances);
/** x_i = X_i / |m_i| (positive depths). */
PNP_API pnp_status_t pnp_depths_from_distances(size_t n, const double* rays, const double* distances,
                                               double* depths);
/** x_i from (3.2) given a pose. */
PNP_API pnp_status_t pnp_depths_from_pose(size_t n, const double* object_points, const double* rays,
                                          const double R[9], const double t[3], double* depths);
/** (R, t), det R = +1, from the depths of the first three points (3.5). n >= 3. */
PNP_API pnp_status_t pnp_pose_from_depths(size_t n, const double* object_points, const double* rays,
                                          const double* depths, double R[9], double t[3]);
/** The reflection of a pose across the plane of three object points (Def 3 twin).
 * PNP_ERR_DEGENERATE_CONFIGURATION for a collinear triangle (it spans no plane). */
PNP_API pnp_status_t pnp_mirror_pose(const double triangle[9], const double R[9], const double t[3],
                                     double R_mirror[9], double t_mirror[3]);

/* ---- Fast P3P: the Def 2 poses alone (Section 5.1) ---- */
#define PNP_P3P_MAX_POSES 4  /**< most poses of one pnp_p3p problem (Theorem 1's bound) */
/** The Def 2 poses of a P3P problem, with no classification and no heap allocation: for the inner
 * loop of RANSAC and the like. The poses
 * agree with pnp_solve's rotation solutions: the same count, and the same order (by X1, then X2,
 * then X3) except between solutions whose distances tie to rounding. Every pose fits each ray
 * within 1e-9 rad, as pnp_solve's do; where pnp_solve flags the problem ill_conditioned the two
 * sets can differ by poses that fit only to rounding.
 * object_points: 9 doubles, M1 M2 M3. bearings: 9 doubles, the rays m_i, any nonzero length,
 * pointing at the points (normalized image points (u, v, 1) serve).
 * R: 36 doubles, pose k's row-major R at 9k; t: 12 doubles, pose k's at 3k; count: 0 to
 * PNP_P3P_MAX_POSES. Only the first count poses are written.
 * Statuses (then count is 0): PNP_ERR_NULL_POINTER, PNP_ERR_NOT_FINITE, PNP_ERR_INVALID_INPUT (a
 * zero bearing), PNP_ERR_COINCIDENT_POINTS, PNP_ERR_COINCIDENT_RAYS (coincident or antipodal),
 * PNP_ERR_DEGENERATE_CONFIGURATION (collinear points: their poses form Theorem 6's family), each
 * decided to the default tolerance (1e-9) as pnp_solve decides it. */
PNP_API pnp_status_t pnp_p3p(const double object_points[9], const double bearings[9], double R[36], double t[12],
                             size_t* count);

/** Most problems of one pnp_p3p_batch call: more would not fit the R array's size in a size_t. */
#define PNP_P3P_MAX_BATCH (((size_t)-1) / (36 * sizeof(double)))
/** pnp_p3p over many problems in one call. Problem i reads object_points[9i..9i+8] and
 * bearings[9i..9i+8] and writes R[36i..], t[12i..] (as pnp_p3p) and counts[i].
 * threads: 0 = the hardware's concurrency, 1 = the caller's thread only; a wasm build without
 * pthreads runs every request on the caller's thread. A problem that fails pnp_p3p's checks gets
 * counts[i] = 0 and the others are still solved; the call returns the status of the first such
 * problem (lowest i), PNP_OK when there is none. PNP_ERR_NULL_POINTER (nothing written) when an
 * array is NULL and problems > 0; PNP_ERR_INVALID_COUNT (nothing written) when problems exceeds
 * PNP_P3P_MAX_BATCH, where the R array's size in bytes would not fit a size_t. The call cannot see the
 * sizes of the arrays: each must hold what problems asks for (R 36, t 12 doubles, counts 1 byte
 * per problem). */
PNP_API pnp_status_t pnp_p3p_batch(size_t problems, const double* object_points, const double* bearings, double* R,
                                   double* t, unsigned char* counts, unsigned threads);

/* ---- Theorem 3 constructor (Section 4) ---- */
/** A camera and the four P3P solutions Theorem 3 builds for a triangle (pnp_construct_theorem3). */
typedef struct pnp_theorem3_t {
  int case_number;            /**< 1: no right angle; 2: a right angle */
  int right_angle_vertex;     /**< 0..2 in case 2, -1 in case 1 */
  double foot[3];             /**< G: orthocentre (case 1) or foot of the altitude (case 2) */
  double center[3];           /**< O = G + h n */
  double camera_R[9];         /**< a camera at O looking at the centroid: X_cam = R M + t */
  double camera_t[3];         /**< that camera's t */
  double bearings[9];         /**< R (M_i - O), what that camera sees */
  size_t solution_count;      /**< 4 */
  double distances[4][3];     /**< the constructed solutions' X_i */
  double R[4][9];             /**< and their Def 2 poses: R */
  double t[4][3];             /**< and t */
  int geometric_count;        /**< how many were built geometrically (4 in case 1, 2 in case 2) */
  char message[PNP_MESSAGE_CAPACITY]; /**< on error: what is wrong; "" on success */
} pnp_theorem3_t;

/** Theorem 3's construction. triangle: 9 doubles M1 M2 M3; height h != 0. */
PNP_API pnp_status_t pnp_construct_theorem3(const double triangle[9], double height, pnp_theorem3_t* out);

/* ---- n >= 4 ---- */

/** A member of a collinear problem's family (Theorem 6): the pose whose optical centre is at angle
 * (radians) on the family's circle, from a reference direction orthogonal to the line. Every angle
 * gives an exact solution of (3.2). problem: the collinear problem that gave family (result.family
 * of pnp_solve); family->present must be 1 and its numbers finite. R (row-major) and t are written
 * on success only. */
PNP_API pnp_status_t pnp_family_pose(const pnp_problem_t* problem, const pnp_family_t* family, double angle,
                                     double R[9], double t[3]);

/** The depth-ratio system (CN1) of Section 5.2: with M1, M2 fixed, each i = 3..n gives one quartic in
 * y2 = x2/x1 and each pair 3 <= i < j <= n one more, (n-1)(n-2)/2 rows in all (n >= 4).
 * coefficients: capacity_rows * 5 doubles, row k's five ascending coefficients at 5k.
 * equations (optional, NULL): capacity_rows * 2 ints, which equation row k is, 0-based: (i, i) for
 * |y_i m_i - m1|^2 = (d1i^2 / d12^2) |u|^2, (i, j) for the cross term of (5.4).
 * rows (required): the number of rows. When it exceeds capacity_rows the call returns
 * PNP_ERR_BUFFER_TOO_SMALL and writes nothing else; capacity_rows 0 with NULL arrays is a size
 * query. A distance problem (PNP_IMAGE_NONE) gives the quartics in X2/X1.
 * PNP_ERR_INVALID_COUNT for n < 4 or more than PNP_MAX_POINTS rows (n > 1415); the input errors of
 * pnp_classify otherwise (no message: pnp_classify gives it). */
PNP_API pnp_status_t pnp_depth_ratio_quartics(const pnp_problem_t* problem, double* coefficients, int* equations,
                                              size_t capacity_rows, size_t* rows);

/** The common real roots y2 of quartics (rows * 5 ascending coefficients, as pnp_depth_ratio_quartics
 * gives them), in ascending order, from the null space of their coefficient matrix. There are at most
 * PNP_MAX_DEPTH_RATIOS (4) of them; none when the rows have no common root within rounding.
 * count (required): the number of roots. When it exceeds capacity the call returns
 * PNP_ERR_BUFFER_TOO_SMALL and writes no root; a capacity of PNP_MAX_DEPTH_RATIOS always suffices.
 * coefficients may be NULL when rows is 0 (no roots). PNP_ERR_INVALID_COUNT for rows > PNP_MAX_POINTS,
 * PNP_ERR_NOT_FINITE for a NaN or an infinity among the coefficients. */
PNP_API pnp_status_t pnp_common_depth_ratios(const double* coefficients, size_t rows, double* roots, size_t capacity,
                                             size_t* count);

/** Result 3's configuration: adds lambda_count control points M_{3+k} = O + lambda_k (O' - O) to a
 * P3P problem, on the line through the optical centre O of rotation solution `solution` (an index
 * into the rotation set pnp_solve gives for p3p with default options) and its mirror O' across
 * M1M2M3. Each lambda must lie in (0, 1), and not be 1/2 (that point is in the plane M1M2M3); then
 * both O and O' fit every point. The problem keeps its image kind and intrinsics; the new images
 * are those camera `solution` sees.
 * object_points: 3 * capacity_points doubles; image_points: 2 * capacity_points doubles (normalized
 * or pixels) or 3 * capacity_points (bearings), as p3p's image_kind. The first three points are
 * p3p's own. n_out (required): 3 + lambda_count, the number of points. When it exceeds
 * capacity_points the call returns PNP_ERR_BUFFER_TOO_SMALL and writes nothing else;
 * capacity_points 0 with NULL arrays is a size query. */
PNP_API pnp_status_t pnp_construct_mirror_pair(const pnp_problem_t* p3p, int solution, const double* lambdas,
                                               size_t lambda_count, double* object_points, double* image_points,
                                               size_t capacity_points, size_t* n_out);

/* ---- The solution-count atlas (Section 4) ---- */
#define PNP_ATLAS_UNDEFINED 255  /**< the count where O lies on the plane M1M2M3 */
#define PNP_MAX_ATLAS_SIDE 4096  /**< most columns, and most rows, of the atlas */
/** How many P3P solutions the triangle M1 M2 M3 has as the optical centre O moves over a grid:
 * O = origin + i * step_u + j * step_v for column i in [0, columns) and row j in [0, rows).
 * counts[j * columns + i] gets the number of Def 2 solutions there (0 to 4; it equals the Def 1
 * count), or PNP_ATLAS_UNDEFINED where O lies on the plane M1M2M3 (within 1e-9 of the triangle's
 * size). The count changes across the danger cylinder through M1, M2, M3.
 * triangle: 9 doubles; origin, step_u, step_v: 3 doubles each; tolerance as pnp_options_t's.
 * columns and rows: 1 to PNP_MAX_ATLAS_SIDE each. counts: capacity bytes; when capacity is less
 * than columns * rows the call returns PNP_ERR_BUFFER_TOO_SMALL and writes nothing (capacity 0 with
 * counts NULL is a size query). Collinear triangles give PNP_ERR_DEGENERATE_CONFIGURATION;
 * PNP_ERR_NOT_FINITE for a NaN or infinity in any vector, PNP_ERR_INVALID_TOLERANCE, and
 * PNP_ERR_INVALID_COUNT for a side outside 1..PNP_MAX_ATLAS_SIDE. No message. */
PNP_API pnp_status_t pnp_solution_count_atlas(const double triangle[9], const double origin[3], const double step_u[3],
                                              const double step_v[3], size_t columns, size_t rows, double tolerance,
                                              unsigned char* counts, size_t capacity);

/* ---- Robust estimation with outliers (n >= 4): RANSAC ---- */
/** Options of pnp_ransac: RANSAC whose samples are solved by the P3P of Section 5.1, with local
 * optimization by the least-squares refinement: the pose most points fit within the threshold,
 * refined on those points.
 * A point behind the camera is never an inlier. The same seed gives the same answer on every
 * platform (the samples come from the C++ standard's mt19937_64 through a sampler of pnpkit's own). */
typedef struct pnp_ransac_options_t {
  double threshold;          /**< inlier threshold on the reprojection error: pixels for PNP_IMAGE_PIXELS,
                                normalized image units for PNP_IMAGE_NORMALIZED, radians for PNP_IMAGE_BEARINGS */
  double confidence;         /**< in (0, 1); default 0.999 */
  size_t max_iterations;     /**< >= 1; default 10000 */
  unsigned long long seed;   /**< default 0 */
} pnp_ransac_options_t;

/** What pnp_ransac gives. */
typedef struct pnp_ransac_result_t {
  double R[9];               /**< row-major, the pose refined on its inliers */
  double t[3];               /**< that pose's t */
  double center[3];          /**< O = -R^T t */
  size_t inlier_count;       /**< number of inliers */
  size_t iterations;         /**< samples drawn, degenerate (nearly collinear) ones included */
  double rms_px;             /**< rms reprojection error over the inliers in pixels; NaN without intrinsics */
  double residual;           /**< largest ray angle (rad) over the inliers */
  char message[PNP_MESSAGE_CAPACITY];  /**< on error: what and where; "" on success */
} pnp_ransac_result_t;

/* The default thresholds: 2 px with intrinsics; without them the same 2 px at a typical focal
 * length of 800 px: 0.0025 normalized image units, or 0.0025 rad (the ray angle) for bearings. */
#define PNP_RANSAC_THRESHOLD_PX 2.0             /**< default threshold with intrinsics (pixels) */
#define PNP_RANSAC_THRESHOLD_NORMALIZED 0.0025  /**< default threshold without (2 px at 800 px) */

/** Sets threshold PNP_RANSAC_THRESHOLD_PX (2, pixels: only for PNP_IMAGE_PIXELS), confidence 0.999,
 * max_iterations 10000, seed 0. For the other kinds use pnp_ransac_options_for_kind. */
PNP_API void pnp_ransac_options_default(pnp_ransac_options_t* options);
/** The defaults for an image kind: as pnp_ransac_options_default, with threshold
 * PNP_RANSAC_THRESHOLD_PX for PNP_IMAGE_PIXELS and PNP_RANSAC_THRESHOLD_NORMALIZED for
 * PNP_IMAGE_NORMALIZED and PNP_IMAGE_BEARINGS. PNP_ERR_NULL_POINTER; PNP_ERR_INVALID_INPUT for
 * PNP_IMAGE_NONE or an unknown kind (options untouched). */
PNP_API pnp_status_t pnp_ransac_options_for_kind(pnp_image_kind_t kind, pnp_ransac_options_t* options);

/** The pose most points fit, for n >= 4 points with object points (not PNP_IMAGE_NONE).
 * problem, result: required. options: NULL means pnp_ransac_options_for_kind(problem->image_kind):
 * 2 px for pixels, 0.0025 for normalized points and bearings (a threshold of 2 would accept every
 * point there). n from 4 to PNP_MAX_POINTS.
 * inlier_mask: optional (NULL), n bytes, set to 1 for inliers and 0 otherwise; written on success
 * only, and never past n bytes.
 * On error every number of result is 0 (rms_px NaN) and result->message says what is wrong:
 * PNP_ERR_INVALID_INPUT for a bad option (the message names the field: threshold not positive and
 * finite, or not below pi for bearings; confidence outside (0, 1); max_iterations 0 or above
 * INT_MAX) or PNP_IMAGE_NONE, PNP_ERR_INVALID_COUNT for n < 4 or n > PNP_MAX_POINTS, PNP_ERR_DEGENERATE_CONFIGURATION when no sample gave a pose that
 * its test point fits, and the errors of pnp_solve for bad input. */
PNP_API pnp_status_t pnp_ransac(const pnp_problem_t* problem, const pnp_ransac_options_t* options,
                                pnp_ransac_result_t* result, unsigned char* inlier_mask);

#ifdef __cplusplus
}
#endif

#endif
