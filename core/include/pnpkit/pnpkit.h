/* pnpkit C ABI (C99).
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

/* ---- Status codes: numbered explicitly, stable across versions. ---- */
typedef enum pnp_status_t {
  PNP_OK = 0,
  PNP_ERR_NULL_POINTER = 1,             /* a required pointer is NULL */
  PNP_ERR_INVALID_COUNT = 2,            /* n is not what the call needs */
  PNP_ERR_NOT_FINITE = 3,               /* NaN or infinity in the input */
  PNP_ERR_INVALID_INTRINSICS = 4,       /* fx or fy not positive */
  PNP_ERR_INVALID_TOLERANCE = 5,        /* tolerance not positive or not finite */
  PNP_ERR_COINCIDENT_POINTS = 6,        /* two control points coincide */
  PNP_ERR_COINCIDENT_RAYS = 7,          /* two image rays coincide or are antipodal */
  PNP_ERR_BUFFER_TOO_SMALL = 8,         /* a caller buffer cannot hold the result */
  PNP_ERR_INVALID_INPUT = 9,            /* wrong shape or value, missing or conflicting fields */
  PNP_ERR_PARSE = 10,                   /* malformed JSON (JSON layer only) */
  PNP_ERR_DEGENERATE_CONFIGURATION = 11,/* no finite answer for this request */
  PNP_ERR_INTERNAL = 12,                /* a bug: please report it */
  PNP_STATUS_COUNT = 13                 /* sentinel: number of codes */
} pnp_status_t;

/* English description of a code; "unknown status" outside the range. Never NULL. */
PNP_API const char* pnp_status_string(pnp_status_t status);
/* Stable lowercase identifier, e.g. "not_finite" (the JSON error code). Never NULL. */
PNP_API const char* pnp_status_name(pnp_status_t status);
/* "MAJOR.MINOR.PATCH", equal to PNP_VERSION_STRING of the header the library was built with. */
PNP_API const char* pnp_version(void);

/* ---- Bounds ---- */
#define PNP_MAX_SOLUTIONS 8         /* most solutions of any one definition (P3P under Def 3) */
#define PNP_MESSAGE_CAPACITY 256    /* size of pnp_result_t.message, including the NUL */
#define PNP_MAX_NOTES 8             /* most entries of pnp_configuration_t.notes */

/* ---- The problem ---- */
typedef enum pnp_image_kind_t {
  PNP_IMAGE_NORMALIZED = 0,  /* image_points: 2n doubles, normalized coordinates (K = I) */
  PNP_IMAGE_PIXELS = 1,      /* image_points: 2n doubles, pixels; intrinsics used */
  PNP_IMAGE_BEARINGS = 2,    /* image_points: 3n doubles, any non-zero ray directions */
  PNP_IMAGE_NONE = 3         /* distance problem: distances and ray_angles used instead */
} pnp_image_kind_t;

typedef struct pnp_intrinsics_t {
  double fx, fy, cx, cy, skew;  /* K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] */
} pnp_intrinsics_t;

typedef struct pnp_problem_t {
  size_t n;                      /* number of points */
  const double* object_points;   /* 3n doubles, M_i as x y z; NULL for PNP_IMAGE_NONE */
  pnp_image_kind_t image_kind;
  const double* image_points;    /* 2n or 3n doubles, see pnp_image_kind_t */
  pnp_intrinsics_t intrinsics;   /* PNP_IMAGE_PIXELS only */
  const double* distances;       /* PNP_IMAGE_NONE only: n*n doubles d_ij, row-major */
  const double* ray_angles;      /* PNP_IMAGE_NONE only: n*n doubles theta_ij (radians) */
} pnp_problem_t;

/* Bits of pnp_options_t.definitions. */
#define PNP_DEF_DISTANCE 1u    /* Def 1: distances X_i > 0 */
#define PNP_DEF_ROTATION 2u    /* Def 2: R a rotation */
#define PNP_DEF_ORTHOGONAL 4u  /* Def 3: R orthogonal */
#define PNP_DEF_ALL 7u

typedef struct pnp_options_t {
  double tolerance;          /* largest ray-angle residual (radians) of an exact solution; also
                                the tolerance of the classification's geometric equalities */
  unsigned definitions;      /* PNP_DEF_* bits */
} pnp_options_t;

/* tolerance 1e-9, all three definitions. */
PNP_API void pnp_options_default(pnp_options_t* options);

/* ---- The result ---- */
typedef enum pnp_point_configuration_t {
  PNP_POINTS_GENERAL = 0, PNP_POINTS_COLLINEAR = 1, PNP_POINTS_COINCIDENT = 2,
  PNP_POINTS_COPLANAR = 3  /* n >= 4 in one plane, no three collinear */
} pnp_point_configuration_t;

typedef enum pnp_ray_configuration_t {
  PNP_RAYS_GENERAL = 0, PNP_RAYS_COPLANAR = 1, PNP_RAYS_COINCIDENT = 2
} pnp_ray_configuration_t;

/* The P3P case of Section 5.1, in the caller's labelling M1 M2 M3. */
typedef enum pnp_case_t { PNP_CASE_I = 1, PNP_CASE_II = 2, PNP_CASE_III = 3, PNP_CASE_IV = 4 } pnp_case_t;

/* "i", "ii", "iii", "iv"; "" for anything else. */
PNP_API const char* pnp_case_name(pnp_case_t c);
/* The case's geometric meaning in words; "" for anything else. */
PNP_API const char* pnp_case_meaning(pnp_case_t c);

typedef struct pnp_configuration_t {
  size_t n;
  pnp_point_configuration_t points;
  pnp_ray_configuration_t rays;
  size_t note_count;                             /* at most PNP_MAX_NOTES */
  char notes[PNP_MAX_NOTES][PNP_MESSAGE_CAPACITY]; /* failed preconditions, in words */
} pnp_configuration_t;

typedef struct pnp_solution_t {
  double R[9];          /* row-major; zero for Def 1 solutions */
  double t[3];          /* zero for Def 1 solutions */
  double center[3];     /* O = -R^T t; zero for Def 1 solutions */
  double y2, y3;        /* depth ratios x2/x1, x3/x1 */
  double residual;      /* poses: largest ray angle (rad); Def 1: largest relative violation of (2.1) */
  int det;              /* +1 or -1; 0 for Def 1 solutions */
  int mirror_of;        /* index of the twin in the same set, -1 if none */
  pnp_case_t p3p_case;
} pnp_solution_t;

/* One definition's solutions. The caller fills the inputs; the call fills the outputs.
 * When count > capacity the call returns PNP_ERR_BUFFER_TOO_SMALL, count says how many are
 * needed, and nothing is written to the arrays. A capacity of 0 with NULL arrays is a size query. */
typedef struct pnp_solution_buffer_t {
  pnp_solution_t* solutions;  /* in: capacity entries, or NULL when capacity is 0 */
  double* depths;             /* in, optional (NULL): capacity * n doubles, x_i of solution k at k*n */
  double* distances;          /* in, optional (NULL): capacity * n doubles, X_i of solution k at k*n */
  size_t capacity;            /* in */
  size_t count;               /* out: number of solutions */
  int upper_bound;            /* out: the paper's bound; -1 where the set is infinite or not requested */
  int requested;              /* out: 1 if this definition was asked for */
} pnp_solution_buffer_t;

typedef struct pnp_result_t {
  pnp_configuration_t configuration;
  pnp_solution_buffer_t distance;    /* Def 1 */
  pnp_solution_buffer_t rotation;    /* Def 2 */
  pnp_solution_buffer_t orthogonal;  /* Def 3 */
  char message[PNP_MESSAGE_CAPACITY]; /* on error: what is wrong and where; "" on success */
} pnp_result_t;

/* Every solution under each requested definition (P3P: n = 3).
 * problem, result: required. options: NULL means pnp_options_default.
 * Set the three buffers' inputs before the call (zero them for a size query). */
PNP_API pnp_status_t pnp_solve(const pnp_problem_t* problem, const pnp_options_t* options,
                               pnp_result_t* result);

/* Classification only: fills result->configuration and result->message; the buffers are untouched. */
PNP_API pnp_status_t pnp_classify(const pnp_problem_t* problem, const pnp_options_t* options,
                                  pnp_result_t* result);

/* ---- Conversions X <-> x <-> (R, t) (Result 1, Section 3) ----
 * rays: 3n doubles m_i, as in pnp_problem_t after normalization (use pnp_rays to get them). */

/* The rays m_i of a problem: 3n doubles into rays (capacity doubles available). */
PNP_API pnp_status_t pnp_rays(const pnp_problem_t* problem, double* rays, size_t capacity);
/* X_i = |x_i| |m_i|. */
PNP_API pnp_status_t pnp_distances_from_depths(size_t n, const double* rays, const double* depths,
                                               double* distances);
/* x_i = X_i / |m_i| (positive depths). */
PNP_API pnp_status_t pnp_depths_from_distances(size_t n, const double* rays, const double* distances,
                                               double* depths);
/* x_i from (3.2) given a pose. */
PNP_API pnp_status_t pnp_depths_from_pose(size_t n, const double* object_points, const double* rays,
                                          const double R[9], const double t[3], double* depths);
/* (R, t), det R = +1, from the depths of the first three points (3.5). n >= 3. */
PNP_API pnp_status_t pnp_pose_from_depths(size_t n, const double* object_points, const double* rays,
                                          const double* depths, double R[9], double t[3]);
/* The reflection of a pose across the plane of three object points (Def 3 twin). */
PNP_API pnp_status_t pnp_mirror_pose(const double triangle[9], const double R[9], const double t[3],
                                     double R_mirror[9], double t_mirror[3]);

/* ---- Theorem 3 constructor (Section 4) ---- */
typedef struct pnp_theorem3_t {
  int case_number;            /* 1: no right angle; 2: a right angle */
  int right_angle_vertex;     /* 0..2 in case 2, -1 in case 1 */
  double foot[3];             /* G: orthocentre (case 1) or foot of the altitude (case 2) */
  double center[3];           /* O = G + h n */
  double camera_R[9];         /* a camera at O looking at the centroid: X_cam = R M + t */
  double camera_t[3];
  double bearings[9];         /* R (M_i - O), what that camera sees */
  size_t solution_count;      /* 4 */
  double distances[4][3];     /* the constructed solutions' X_i */
  double R[4][9];             /* and their Def 2 poses */
  double t[4][3];
  int geometric_count;        /* how many were built geometrically (4 in case 1, 2 in case 2) */
  char message[PNP_MESSAGE_CAPACITY];
} pnp_theorem3_t;

/* triangle: 9 doubles M1 M2 M3; height h != 0. */
PNP_API pnp_status_t pnp_construct_theorem3(const double triangle[9], double height, pnp_theorem3_t* out);

#ifdef __cplusplus
}
#endif

#endif
