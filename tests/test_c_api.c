/* The C ABI, tested the way a C user would use it: the public header and the C standard library.
 *
 * Every failed check prints its line, the condition and the offending values. The last line is
 * "N passed, M failed"; the exit status is non-zero when any check failed. */
#include <pnpkit/pnpkit.h>

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- A tiny check harness ---- */
static int g_passed = 0;
static int g_failed = 0;
static const char* g_section = "";

#if defined(__GNUC__)
static void check_at(int ok, int line, const char* cond, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));
#endif
static void check_at(int ok, int line, const char* cond, const char* fmt, ...) {
  va_list ap;
  if (ok) {
    ++g_passed;
    return;
  }
  ++g_failed;
  fprintf(stderr, "FAILED [%s] line %d: %s\n    ", g_section, line, cond);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

/* CHECK(condition, printf-format, values...): the format describes the offending values. */
#define CHECK(cond, ...) check_at((cond) ? 1 : 0, __LINE__, #cond, __VA_ARGS__)
#define CHECK_STATUS(got, want)                                                                   \
  check_at((got) == (want), __LINE__, #got " == " #want, "got %d (%s), want %d (%s)", (int)(got), \
           pnp_status_name(got), (int)(want), pnp_status_name(want))

/* |a - b| <= tol; false on NaN. */
static int near(double a, double b, double tol) { return fabs(a - b) <= tol; }

/* ---- Small vector helpers (row-major 3x3 matrices) ---- */
static void mat_vec(const double R[9], const double v[3], double out[3]) {
  int i;
  for (i = 0; i < 3; ++i) out[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

static void mat_t_vec(const double R[9], const double v[3], double out[3]) {
  int i;
  for (i = 0; i < 3; ++i) out[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
}

static void mat_mul(const double A[9], const double B[9], double C[9]) {
  int i, j, k;
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) {
      double s = 0;
      for (k = 0; k < 3; ++k) s += A[3 * i + k] * B[3 * k + j];
      C[3 * i + j] = s;
    }
}

static double det3(const double R[9]) {
  return R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
         R[2] * (R[3] * R[7] - R[4] * R[6]);
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }
static void sub3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}
static void cross3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/* Angle between two vectors, accurate for small angles. */
static double angle3(const double a[3], const double b[3]) {
  double c[3];
  cross3(a, b, c);
  return atan2(norm3(c), dot3(a, b));
}

/* max |R R^T - I| */
static double orthonormality_error(const double R[9]) {
  double Rt[9], P[9], worst = 0;
  int i, j;
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) Rt[3 * i + j] = R[3 * j + i];
  mat_mul(R, Rt, P);
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) {
      const double e = fabs(P[3 * i + j] - (i == j ? 1.0 : 0.0));
      if (!(e <= worst)) worst = e; /* NaN propagates */
    }
  return worst;
}

/* max |a_i - b_i| over count entries; NaN if any entry is NaN. */
static double max_diff(const double* a, const double* b, size_t count) {
  double worst = 0;
  size_t i;
  for (i = 0; i < count; ++i) {
    const double e = fabs(a[i] - b[i]);
    if (!(e <= worst)) worst = e;
  }
  return worst;
}

/* Rotation about a unit axis (Rodrigues). */
static void axis_angle(const double axis[3], double angle, double R[9]) {
  const double c = cos(angle), s = sin(angle), C = 1 - c;
  const double x = axis[0], y = axis[1], z = axis[2];
  R[0] = c + x * x * C;     R[1] = x * y * C - z * s; R[2] = x * z * C + y * s;
  R[3] = y * x * C + z * s; R[4] = c + y * y * C;     R[5] = y * z * C - x * s;
  R[6] = z * x * C - y * s; R[7] = z * y * C + x * s; R[8] = c + z * z * C;
}

/* X_cam = R M + t for each of n points. */
static void transform(size_t n, const double* M, const double R[9], const double t[3], double* out) {
  size_t i;
  int k;
  for (i = 0; i < n; ++i) {
    mat_vec(R, M + 3 * i, out + 3 * i);
    for (k = 0; k < 3; ++k) out[3 * i + k] += t[k];
  }
}

/* ---- A full set of caller-owned buffers ---- */
typedef struct full_result {
  pnp_result_t result;
  pnp_solution_t dist[PNP_MAX_SOLUTIONS], rot[PNP_MAX_SOLUTIONS], orth[PNP_MAX_SOLUTIONS];
  double dist_depths[PNP_MAX_SOLUTIONS * 3], dist_distances[PNP_MAX_SOLUTIONS * 3];
  double rot_depths[PNP_MAX_SOLUTIONS * 3], rot_distances[PNP_MAX_SOLUTIONS * 3];
  double orth_depths[PNP_MAX_SOLUTIONS * 3], orth_distances[PNP_MAX_SOLUTIONS * 3];
} full_result;

static void bind(pnp_solution_buffer_t* b, pnp_solution_t* s, double* depths, double* distances) {
  b->solutions = s;
  b->depths = depths;
  b->distances = distances;
  b->capacity = PNP_MAX_SOLUTIONS;
}

static void prepare(full_result* f) {
  memset(f, 0, sizeof *f);
  bind(&f->result.distance, f->dist, f->dist_depths, f->dist_distances);
  bind(&f->result.rotation, f->rot, f->rot_depths, f->rot_distances);
  bind(&f->result.orthogonal, f->orth, f->orth_depths, f->orth_distances);
}

/* Lists the Def 1 solutions, after a failed check about them. */
static void print_distances(const full_result* fr) {
  size_t k;
  for (k = 0; k < fr->result.distance.count && k < PNP_MAX_SOLUTIONS; ++k)
    fprintf(stderr, "    got distance solution %zu: (%.17g %.17g %.17g)\n", k, fr->dist_distances[3 * k],
            fr->dist_distances[3 * k + 1], fr->dist_distances[3 * k + 2]);
}

/* ---- The fixture of (b): equilateral triangle, circumradius 1, O = (0, 0, h) ---- */
static const double kH = 2.0;
static const double kS = 2.2360679774997898;       /* sqrt(1 + h^2) */
static const double kSPrime = 0.89442719099991586; /* s (2 cos(alpha) - 1) */

typedef struct fixture {
  double M[9];        /* M1 M2 M3 */
  double R[9], t[3];  /* the true pose */
  double bearings[9]; /* R (M_i - O) */
  double normalized[6];
  double pixels[6];
  pnp_intrinsics_t K;
} fixture;

static void make_equilateral(fixture* f) {
  const double pi = acos(-1.0);
  const double O[3] = {0, 0, kH};
  int i;
  memset(f, 0, sizeof *f);
  for (i = 0; i < 3; ++i) {
    f->M[3 * i] = cos(2 * pi * i / 3);
    f->M[3 * i + 1] = sin(2 * pi * i / 3);
    f->M[3 * i + 2] = 0;
  }
  f->R[0] = 1;
  f->R[4] = -1;
  f->R[8] = -1;
  mat_vec(f->R, O, f->t); /* t = -R O */
  for (i = 0; i < 3; ++i) f->t[i] = -f->t[i];
  f->K.fx = 800;
  f->K.fy = 780;
  f->K.cx = 320;
  f->K.cy = 240;
  f->K.skew = 0.5;
  for (i = 0; i < 3; ++i) {
    double d[3];
    double* b = f->bearings + 3 * i;
    sub3(f->M + 3 * i, O, d);
    mat_vec(f->R, d, b);
    f->normalized[2 * i] = b[0] / b[2];
    f->normalized[2 * i + 1] = b[1] / b[2];
    f->pixels[2 * i] = f->K.fx * b[0] / b[2] + f->K.skew * b[1] / b[2] + f->K.cx;
    f->pixels[2 * i + 1] = f->K.fy * b[1] / b[2] + f->K.cy;
  }
}

static pnp_problem_t problem_of(const fixture* f, pnp_image_kind_t kind) {
  pnp_problem_t p;
  memset(&p, 0, sizeof p);
  p.n = 3;
  p.object_points = f->M;
  p.image_kind = kind;
  if (kind == PNP_IMAGE_BEARINGS) p.image_points = f->bearings;
  if (kind == PNP_IMAGE_NORMALIZED) p.image_points = f->normalized;
  if (kind == PNP_IMAGE_PIXELS) {
    p.image_points = f->pixels;
    p.intrinsics = f->K;
  }
  return p;
}

/* The rays m_i the solver works on: bearings as given, or normalized points with last coordinate 1. */
static void rays_of(const fixture* f, pnp_image_kind_t kind, double rays[9]) {
  int i;
  for (i = 0; i < 3; ++i) {
    if (kind == PNP_IMAGE_BEARINGS) {
      rays[3 * i] = f->bearings[3 * i];
      rays[3 * i + 1] = f->bearings[3 * i + 1];
      rays[3 * i + 2] = f->bearings[3 * i + 2];
    } else {
      rays[3 * i] = f->normalized[2 * i];
      rays[3 * i + 1] = f->normalized[2 * i + 1];
      rays[3 * i + 2] = 1;
    }
  }
}

/* Checks one pose solution against the data: R orthogonal with the stated det, residual, centre,
 * depths x_i m_i = R M_i + t with x_i > 0, distances X_i = |R M_i + t|. */
static void check_pose(const pnp_solution_t* s, const double* depths, const double* distances, const double M[9],
                       const double rays[9], int want_det, int k) {
  double X[9], c[3];
  int i;
  CHECK(s->det == want_det, "solution %d: det field %d, want %d", k, s->det, want_det);
  CHECK(orthonormality_error(s->R) < 1e-12, "solution %d: |R R^T - I| = %g", k, orthonormality_error(s->R));
  CHECK(near(det3(s->R), want_det, 1e-12), "solution %d: det R = %.17g, want %d", k, det3(s->R), want_det);
  CHECK(s->residual >= 0 && s->residual < 1e-12, "solution %d: residual %g", k, s->residual);
  CHECK(s->p3p_case >= PNP_CASE_I && s->p3p_case <= PNP_CASE_IV, "solution %d: case %d", k, (int)s->p3p_case);
  mat_t_vec(s->R, s->t, c);
  for (i = 0; i < 3; ++i) c[i] = -c[i];
  CHECK(max_diff(c, s->center, 3) < 1e-12, "solution %d: center (%.17g %.17g %.17g), -R^T t = (%.17g %.17g %.17g)",
        k, s->center[0], s->center[1], s->center[2], c[0], c[1], c[2]);
  transform(3, M, s->R, s->t, X);
  for (i = 0; i < 3; ++i) {
    const double* m = rays + 3 * i;
    const double x = depths[i];
    const double want[3] = {x * m[0], x * m[1], x * m[2]};
    const double ang = angle3(m, X + 3 * i);
    CHECK(x > 0, "solution %d: depth x_%d = %.17g", k, i + 1, x);
    CHECK(max_diff(want, X + 3 * i, 3) < 1e-9, "solution %d: x_%d m_%d = (%.17g %.17g %.17g), R M + t = (%.17g %.17g %.17g)",
          k, i + 1, i + 1, want[0], want[1], want[2], X[3 * i], X[3 * i + 1], X[3 * i + 2]);
    CHECK(near(distances[i], norm3(X + 3 * i), 1e-9), "solution %d: X_%d = %.17g, |R M + t| = %.17g", k, i + 1,
          distances[i], norm3(X + 3 * i));
    CHECK(ang < 1e-12, "solution %d: ray angle %d = %g", k, i + 1, ang);
  }
}

static int same_pose(const pnp_solution_t* s, const double R[9], const double t[3], double tol) {
  return max_diff(s->R, R, 9) <= tol && max_diff(s->t, t, 3) <= tol;
}

/* (b): all three sets for one form of the image side. */
static void check_equilateral_solutions(const fixture* f, pnp_image_kind_t kind, const char* label) {
  static full_result fr;
  pnp_problem_t p = problem_of(f, kind);
  pnp_options_t o;
  pnp_status_t st;
  double rays[9];
  const double expected[4][3] = {{kS, kS, kS}, {kSPrime, kS, kS}, {kS, kSPrime, kS}, {kS, kS, kSPrime}};
  size_t k, j;
  int e, i, matches_true = 0, plus = 0, minus = 0;

  g_section = label;
  prepare(&fr);
  pnp_options_default(&o);
  st = pnp_solve(&p, &o, &fr.result);
  CHECK_STATUS(st, PNP_OK);
  CHECK(fr.result.message[0] == '\0', "message on success: \"%s\"", fr.result.message);
  CHECK(fr.result.distance.count == 4, "distance count %zu", fr.result.distance.count);
  CHECK(fr.result.rotation.count == 4, "rotation count %zu", fr.result.rotation.count);
  CHECK(fr.result.orthogonal.count == 8, "orthogonal count %zu", fr.result.orthogonal.count);
  CHECK(fr.result.distance.requested == 1 && fr.result.rotation.requested == 1 && fr.result.orthogonal.requested == 1,
        "requested %d %d %d", fr.result.distance.requested, fr.result.rotation.requested,
        fr.result.orthogonal.requested);
  CHECK(fr.result.distance.upper_bound == 4 && fr.result.rotation.upper_bound == 4 &&
            fr.result.orthogonal.upper_bound == 8,
        "upper bounds %d %d %d", fr.result.distance.upper_bound, fr.result.rotation.upper_bound,
        fr.result.orthogonal.upper_bound);
  CHECK(fr.result.configuration.n == 3, "configuration n %zu", fr.result.configuration.n);
  CHECK(fr.result.configuration.points == PNP_POINTS_GENERAL, "points %d", (int)fr.result.configuration.points);
  CHECK(fr.result.configuration.rays == PNP_RAYS_GENERAL, "rays %d", (int)fr.result.configuration.rays);
  CHECK(fr.result.configuration.note_count <= PNP_MAX_NOTES, "note_count %zu", fr.result.configuration.note_count);
  if (st != PNP_OK) return;
  rays_of(f, kind, rays);

  /* Def 1: (s,s,s) and the three permutations of (s',s,s), each exactly once. */
  for (e = 0; e < 4; ++e) {
    int found = 0;
    for (k = 0; k < fr.result.distance.count && k < PNP_MAX_SOLUTIONS; ++k)
      if (max_diff(fr.dist_distances + 3 * k, expected[e], 3) < 1e-9) ++found;
    CHECK(found == 1, "distance solution (%.10f %.10f %.10f) found %d times", expected[e][0], expected[e][1],
          expected[e][2], found);
    if (found != 1) print_distances(&fr);
  }
  for (k = 0; k < fr.result.distance.count && k < PNP_MAX_SOLUTIONS; ++k) {
    const pnp_solution_t* s = &fr.dist[k];
    const double zeros[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    const double* X = fr.dist_distances + 3 * k;
    CHECK(s->det == 0 && s->mirror_of == -1, "Def 1 solution %zu: det %d mirror_of %d", k, s->det, s->mirror_of);
    CHECK(max_diff(s->R, zeros, 9) == 0 && max_diff(s->t, zeros, 3) == 0 && max_diff(s->center, zeros, 3) == 0,
          "Def 1 solution %zu: R, t, center not zero", k);
    CHECK(s->residual >= 0 && s->residual < 1e-12, "Def 1 solution %zu: residual %g", k, s->residual);
    CHECK(s->p3p_case >= PNP_CASE_I && s->p3p_case <= PNP_CASE_IV, "Def 1 solution %zu: case %d", k, (int)s->p3p_case);
    for (i = 0; i < 3; ++i) {
      const double xm = fr.dist_depths[3 * k + i] * norm3(rays + 3 * i);
      CHECK(near(xm, X[i], 1e-12), "Def 1 solution %zu: x_%d |m_%d| = %.17g, X_%d = %.17g", k, i + 1, i + 1, xm,
            i + 1, X[i]);
    }
    CHECK(near(s->y2, fr.dist_depths[3 * k + 1] / fr.dist_depths[3 * k], 1e-9) &&
              near(s->y3, fr.dist_depths[3 * k + 2] / fr.dist_depths[3 * k], 1e-9),
          "Def 1 solution %zu: y2 %.17g y3 %.17g, depths %.17g %.17g %.17g", k, s->y2, s->y3,
          fr.dist_depths[3 * k], fr.dist_depths[3 * k + 1], fr.dist_depths[3 * k + 2]);
  }

  /* Def 2: rotations, each solving (3.2); one is the true pose; their distances are the Def 1 set. */
  for (k = 0; k < fr.result.rotation.count && k < PNP_MAX_SOLUTIONS; ++k) {
    const pnp_solution_t* s = &fr.rot[k];
    int in_def1 = 0;
    check_pose(s, fr.rot_depths + 3 * k, fr.rot_distances + 3 * k, f->M, rays, +1, (int)k);
    CHECK(s->mirror_of == -1, "rotation solution %zu: mirror_of %d in the rotation set", k, s->mirror_of);
    if (same_pose(s, f->R, f->t, 1e-9)) ++matches_true;
    for (j = 0; j < fr.result.distance.count && j < PNP_MAX_SOLUTIONS; ++j)
      if (max_diff(fr.rot_distances + 3 * k, fr.dist_distances + 3 * j, 3) < 1e-9) ++in_def1;
    CHECK(in_def1 == 1, "rotation solution %zu: distances (%.17g %.17g %.17g) match %d Def 1 solutions", k,
          fr.rot_distances[3 * k], fr.rot_distances[3 * k + 1], fr.rot_distances[3 * k + 2], in_def1);
  }
  CHECK(matches_true == 1, "%d rotation solutions reproduce the true pose", matches_true);

  /* Def 3: four rotations (the Def 2 set) and their four reflections, paired by mirror_of. */
  for (k = 0; k < fr.result.orthogonal.count && k < PNP_MAX_SOLUTIONS; ++k) {
    const pnp_solution_t* s = &fr.orth[k];
    const int m = s->mirror_of;
    const int det = s->det;
    if (det == 1) ++plus;
    if (det == -1) ++minus;
    check_pose(s, fr.orth_depths + 3 * k, fr.orth_distances + 3 * k, f->M, rays, det == -1 ? -1 : +1, (int)k);
    CHECK(m >= 0 && (size_t)m < fr.result.orthogonal.count && (size_t)m != k,
          "orthogonal solution %zu: mirror_of %d (count %zu)", k, m, fr.result.orthogonal.count);
    if (m >= 0 && (size_t)m < fr.result.orthogonal.count && m < PNP_MAX_SOLUTIONS) {
      const pnp_solution_t* twin = &fr.orth[m];
      double Rm[9], tm[3];
      CHECK(twin->mirror_of == (int)k, "orthogonal %zu -> %d, but %d -> %d", k, m, m, twin->mirror_of);
      CHECK(twin->det == -det, "orthogonal %zu det %d, twin %d det %d", k, det, m, twin->det);
      CHECK_STATUS(pnp_mirror_pose(f->M, s->R, s->t, Rm, tm), PNP_OK);
      CHECK(same_pose(twin, Rm, tm, 1e-9), "orthogonal %zu: twin %d is not its reflection across M1M2M3 "
            "(|dR| %g, |dt| %g)", k, m, max_diff(twin->R, Rm, 9), max_diff(twin->t, tm, 3));
    }
    if (det == 1) {
      int in_def2 = 0;
      for (j = 0; j < fr.result.rotation.count && j < PNP_MAX_SOLUTIONS; ++j)
        if (same_pose(&fr.rot[j], s->R, s->t, 1e-9)) ++in_def2;
      CHECK(in_def2 == 1, "orthogonal solution %zu (det +1) matches %d rotation solutions", k, in_def2);
    }
  }
  CHECK(plus == 4 && minus == 4, "orthogonal dets: %d of +1, %d of -1", plus, minus);
}

/* (b) as a distance problem (PNP_IMAGE_NONE). */
static void check_distance_problem(const fixture* f) {
  static full_result fr;
  double d[9], theta[9];
  const double expected[4][3] = {{kS, kS, kS}, {kSPrime, kS, kS}, {kS, kSPrime, kS}, {kS, kS, kSPrime}};
  pnp_problem_t p;
  pnp_options_t o;
  pnp_status_t st;
  int i, j, e;
  size_t k;

  g_section = "distance problem";
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) {
      double diff[3];
      sub3(f->M + 3 * i, f->M + 3 * j, diff);
      d[3 * i + j] = norm3(diff);
      theta[3 * i + j] = i == j ? 0.0 : angle3(f->bearings + 3 * i, f->bearings + 3 * j);
    }
  memset(&p, 0, sizeof p);
  p.n = 3;
  p.image_kind = PNP_IMAGE_NONE;
  p.distances = d;
  p.ray_angles = theta;
  pnp_options_default(&o);
  o.definitions = PNP_DEF_DISTANCE;
  prepare(&fr);
  st = pnp_solve(&p, &o, &fr.result);
  CHECK_STATUS(st, PNP_OK);
  CHECK(fr.result.distance.count == 4 && fr.result.distance.requested == 1, "distance count %zu requested %d",
        fr.result.distance.count, fr.result.distance.requested);
  CHECK(fr.result.rotation.count == 0 && fr.result.orthogonal.count == 0, "pose counts %zu %zu",
        fr.result.rotation.count, fr.result.orthogonal.count);
  for (e = 0; e < 4; ++e) {
    int found = 0;
    for (k = 0; k < fr.result.distance.count && k < PNP_MAX_SOLUTIONS; ++k)
      if (max_diff(fr.dist_distances + 3 * k, expected[e], 3) < 1e-9) ++found;
    CHECK(found == 1, "distance solution (%.10f %.10f %.10f) found %d times", expected[e][0], expected[e][1],
          expected[e][2], found);
    if (found != 1) print_distances(&fr);
  }
  /* Without rays there are no depths x_i: the C ABI writes NaN. */
  for (k = 0; k < 3 * fr.result.distance.count && k < 3 * PNP_MAX_SOLUTIONS; ++k)
    CHECK(isnan(fr.dist_depths[k]), "distance problem: depth entry %zu is %g, not NaN", k, fr.dist_depths[k]);
}

/* (c): size queries and buffers that are too small. */
static void check_buffers(const fixture* f) {
  static full_result fr;
  static pnp_result_t r;
  static pnp_solution_t rot[3], pattern[3], dist[PNP_MAX_SOLUTIONS], orth[PNP_MAX_SOLUTIONS];
  static pnp_solution_t dist_pattern[PNP_MAX_SOLUTIONS];
  double rot_depths[3 * 3], depth_pattern[3 * 3];
  pnp_problem_t p = problem_of(f, PNP_IMAGE_BEARINGS);
  pnp_options_t o;
  pnp_status_t st;

  g_section = "buffers";
  /* A size query for all three sets at once. */
  memset(&r, 0, sizeof r);
  st = pnp_solve(&p, NULL, &r);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(r.distance.count == 4 && r.rotation.count == 4 && r.orthogonal.count == 8, "size query counts %zu %zu %zu",
        r.distance.count, r.rotation.count, r.orthogonal.count);
  CHECK(r.distance.upper_bound == 4 && r.rotation.upper_bound == 4 && r.orthogonal.upper_bound == 8,
        "size query upper bounds %d %d %d", r.distance.upper_bound, r.rotation.upper_bound, r.orthogonal.upper_bound);
  CHECK(r.distance.requested == 1 && r.rotation.requested == 1 && r.orthogonal.requested == 1,
        "size query requested %d %d %d", r.distance.requested, r.rotation.requested, r.orthogonal.requested);
  CHECK(r.message[0] != '\0', "%s", "no message for a too-small buffer");
  CHECK(r.configuration.n == 3, "size query configuration n %zu", r.configuration.n);

  /* Rotation capacity 2 (needs 4): nothing is written, in particular not the canary slot after it. */
  memset(rot, 0xA5, sizeof rot);
  memset(pattern, 0xA5, sizeof pattern);
  memset(dist, 0x5A, sizeof dist);
  memset(dist_pattern, 0x5A, sizeof dist_pattern);
  memset(rot_depths, 0xA5, sizeof rot_depths);
  memset(depth_pattern, 0xA5, sizeof depth_pattern);
  memset(&r, 0, sizeof r);
  r.distance.solutions = dist;
  r.distance.capacity = PNP_MAX_SOLUTIONS;
  r.rotation.solutions = rot;
  r.rotation.depths = rot_depths;
  r.rotation.capacity = 2;
  r.orthogonal.solutions = orth;
  r.orthogonal.capacity = PNP_MAX_SOLUTIONS;
  st = pnp_solve(&p, NULL, &r);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(r.rotation.count == 4, "rotation count %zu after a too-small buffer", r.rotation.count);
  CHECK(r.rotation.capacity == 2, "capacity changed to %zu", r.rotation.capacity);
  CHECK(memcmp(&rot[2], &pattern[2], sizeof rot[2]) == 0, "%s", "the canary slot after the rotation buffer was written");
  CHECK(memcmp(rot, pattern, 2 * sizeof rot[0]) == 0, "%s", "the too-small rotation buffer was written");
  CHECK(memcmp(rot_depths, depth_pattern, sizeof rot_depths) == 0, "%s", "the rotation depths were written");
  CHECK(memcmp(dist, dist_pattern, sizeof dist) == 0, "%s", "the distance buffer was written on error");
  CHECK(strstr(r.message, "rotation") != NULL, "message \"%s\" does not name the rotation buffer", r.message);

  /* Capacity without an array. */
  memset(&r, 0, sizeof r);
  r.rotation.capacity = 4;
  st = pnp_solve(&p, NULL, &r);
  CHECK_STATUS(st, PNP_ERR_NULL_POINTER);
  CHECK(r.message[0] != '\0', "%s", "no message for a NULL solutions array");

  /* One short of enough room. */
  memset(&r, 0, sizeof r);
  r.distance.solutions = dist;
  r.distance.capacity = 4;
  r.rotation.solutions = rot;
  r.rotation.capacity = 3;
  r.orthogonal.solutions = orth;
  r.orthogonal.capacity = 8;
  st = pnp_solve(&p, NULL, &r);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(strstr(r.message, "rotation") != NULL && strstr(r.message, "orthogonal") == NULL,
        "message \"%s\" should name the rotation buffer only", r.message);

  /* Exactly enough room, the optional arrays left out; the canary slot stays untouched. */
  r.rotation.capacity = 2;
  r.orthogonal.capacity = 7;
  r.distance.capacity = 3;
  st = pnp_solve(&p, NULL, &r);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(strstr(r.message, "rotation") != NULL && strstr(r.message, "orthogonal") != NULL &&
            strstr(r.message, "distance") != NULL,
        "message \"%s\" should name all three buffers", r.message);
  {
    static pnp_solution_t rot5[5], pattern5[5];
    memset(rot5, 0xA5, sizeof rot5);
    memset(pattern5, 0xA5, sizeof pattern5);
    r.distance.capacity = 4;
    r.orthogonal.capacity = 8;
    r.rotation.solutions = rot5;
    r.rotation.capacity = 4;
    st = pnp_solve(&p, NULL, &r);
    CHECK_STATUS(st, PNP_OK);
    CHECK(r.rotation.count == 4, "rotation count %zu", r.rotation.count);
    CHECK(memcmp(&rot5[4], &pattern5[4], sizeof rot5[4]) == 0, "%s", "the canary slot after a full buffer was written");
    CHECK(rot5[0].det == 1 && orthonormality_error(rot5[0].R) < 1e-12, "first rotation solution det %d, |RR^T-I| %g",
          rot5[0].det, orthonormality_error(rot5[0].R));
  }

  /* One definition only: the others are not requested and have no solutions. */
  prepare(&fr);
  pnp_options_default(&o);
  o.definitions = PNP_DEF_ROTATION;
  fr.result.distance.capacity = 0;
  fr.result.distance.solutions = NULL;
  fr.result.distance.depths = NULL;
  fr.result.distance.distances = NULL;
  st = pnp_solve(&p, &o, &fr.result);
  CHECK_STATUS(st, PNP_OK);
  CHECK(fr.result.rotation.requested == 1 && fr.result.rotation.count == 4, "rotation requested %d count %zu",
        fr.result.rotation.requested, fr.result.rotation.count);
  CHECK(fr.result.distance.requested == 0 && fr.result.distance.count == 0, "distance requested %d count %zu",
        fr.result.distance.requested, fr.result.distance.count);
  CHECK(fr.result.orthogonal.requested == 0 && fr.result.orthogonal.count == 0, "orthogonal requested %d count %zu",
        fr.result.orthogonal.requested, fr.result.orthogonal.count);
}

/* (d): one bad input; the status and a non-empty message. */
static void expect_error(const pnp_problem_t* p, const pnp_options_t* o, pnp_status_t want, const char* what,
                         const char* mentions, int line) {
  static full_result fr;
  pnp_status_t st;
  prepare(&fr);
  st = pnp_solve(p, o, &fr.result);
  check_at(st == want, line, what, "got %d (%s), want %d (%s); message \"%s\"", (int)st, pnp_status_name(st),
           (int)want, pnp_status_name(want), fr.result.message);
  check_at(fr.result.message[0] != '\0', line, what, "%s", "empty message");
  check_at(strlen(fr.result.message) < PNP_MESSAGE_CAPACITY, line, what, "%s", "message not terminated");
  if (mentions != NULL)
    check_at(strstr(fr.result.message, mentions) != NULL, line, what, "message \"%s\" does not mention \"%s\"",
             fr.result.message, mentions);
  check_at(fr.result.rotation.count == 0 && fr.result.distance.count == 0 && fr.result.orthogonal.count == 0, line,
           what, "counts %zu %zu %zu after an error", fr.result.distance.count, fr.result.rotation.count,
           fr.result.orthogonal.count);
}

static void check_bad_input(const fixture* f) {
  static pnp_result_t r;
  pnp_problem_t p;
  pnp_options_t o;
  double M4[12], B4[12], Mbad[9], Bbad[9], Nbad[6];
  int i;

  g_section = "bad input";
  CHECK_STATUS(pnp_solve(NULL, NULL, NULL), PNP_ERR_NULL_POINTER);
  expect_error(NULL, NULL, PNP_ERR_NULL_POINTER, "NULL problem", NULL, __LINE__);
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  CHECK_STATUS(pnp_solve(&p, NULL, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_classify(&p, NULL, NULL), PNP_ERR_NULL_POINTER);

  /* n = 2: every definition needs at least 3 points (n >= 4 goes through pnp_solve too). */
  memcpy(M4, f->M, sizeof f->M);
  memcpy(B4, f->bearings, sizeof f->bearings);
  M4[9] = 0.1;
  M4[10] = 0.2;
  M4[11] = 0.3;
  B4[9] = 0.1;
  B4[10] = -0.2;
  B4[11] = 1.7;
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.n = 4;
  p.object_points = M4;
  p.image_points = B4;
  p.n = 2;
  expect_error(&p, NULL, PNP_ERR_INVALID_COUNT, "n = 2", NULL, __LINE__);
  p.n = 0;
  expect_error(&p, NULL, PNP_ERR_INVALID_COUNT, "n = 0", NULL, __LINE__);
  p.n = SIZE_MAX;
  expect_error(&p, NULL, PNP_ERR_INVALID_COUNT, "n = SIZE_MAX", NULL, __LINE__);
  p.n = (size_t)-3;
  p.image_kind = PNP_IMAGE_NONE;
  expect_error(&p, NULL, PNP_ERR_INVALID_COUNT, "n = SIZE_MAX - 2, distance problem", NULL, __LINE__);

  /* NaN and infinity. */
  memcpy(Mbad, f->M, sizeof Mbad);
  Mbad[4] = NAN;
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.object_points = Mbad;
  expect_error(&p, NULL, PNP_ERR_NOT_FINITE, "NaN in object_points", "object_points", __LINE__);
  memcpy(Nbad, f->normalized, sizeof Nbad);
  Nbad[5] = INFINITY;
  p = problem_of(f, PNP_IMAGE_NORMALIZED);
  p.image_points = Nbad;
  expect_error(&p, NULL, PNP_ERR_NOT_FINITE, "infinity in image_points", NULL, __LINE__);

  /* Duplicate control points. */
  memcpy(Mbad, f->M, sizeof Mbad);
  for (i = 0; i < 3; ++i) Mbad[3 + i] = Mbad[i];
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.object_points = Mbad;
  expect_error(&p, NULL, PNP_ERR_COINCIDENT_POINTS, "M2 = M1", NULL, __LINE__);

  /* Coincident rays: the same bearing twice, then the same direction at another length. */
  memcpy(Bbad, f->bearings, sizeof Bbad);
  for (i = 0; i < 3; ++i) Bbad[6 + i] = Bbad[i];
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.image_points = Bbad;
  expect_error(&p, NULL, PNP_ERR_COINCIDENT_RAYS, "m3 = m1", NULL, __LINE__);
  for (i = 0; i < 3; ++i) Bbad[6 + i] = 2.5 * Bbad[i];
  expect_error(&p, NULL, PNP_ERR_COINCIDENT_RAYS, "m3 = 2.5 m1", NULL, __LINE__);
  for (i = 0; i < 3; ++i) Bbad[6 + i] = -Bbad[i];
  expect_error(&p, NULL, PNP_ERR_COINCIDENT_RAYS, "m3 = -m1 (antipodal)", NULL, __LINE__);
  memcpy(Nbad, f->normalized, sizeof Nbad);
  Nbad[2] = Nbad[0];
  Nbad[3] = Nbad[1];
  p = problem_of(f, PNP_IMAGE_NORMALIZED);
  p.image_points = Nbad;
  expect_error(&p, NULL, PNP_ERR_COINCIDENT_RAYS, "image point 2 = image point 1", NULL, __LINE__);

  /* Intrinsics. */
  p = problem_of(f, PNP_IMAGE_PIXELS);
  p.intrinsics.fx = 0;
  expect_error(&p, NULL, PNP_ERR_INVALID_INTRINSICS, "fx = 0", NULL, __LINE__);
  p = problem_of(f, PNP_IMAGE_PIXELS);
  p.intrinsics.fy = -780;
  expect_error(&p, NULL, PNP_ERR_INVALID_INTRINSICS, "fy < 0", NULL, __LINE__);

  /* Options. */
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  pnp_options_default(&o);
  o.tolerance = 0;
  expect_error(&p, &o, PNP_ERR_INVALID_TOLERANCE, "tolerance = 0", NULL, __LINE__);
  o.tolerance = -1e-9;
  expect_error(&p, &o, PNP_ERR_INVALID_TOLERANCE, "tolerance < 0", NULL, __LINE__);
  o.tolerance = NAN;
  expect_error(&p, &o, PNP_ERR_INVALID_TOLERANCE, "tolerance = NaN", NULL, __LINE__);
  pnp_options_default(&o);
  o.definitions = 0;
  expect_error(&p, &o, PNP_ERR_INVALID_INPUT, "definitions = 0", NULL, __LINE__);
  o.definitions = PNP_DEF_ROTATION | 8u;
  expect_error(&p, &o, PNP_ERR_INVALID_INPUT, "definitions with an unknown bit", NULL, __LINE__);

  /* Shapes and pointers. */
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.image_kind = (pnp_image_kind_t)7;
  expect_error(&p, NULL, PNP_ERR_INVALID_INPUT, "image_kind = 7", NULL, __LINE__);
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.image_points = NULL;
  expect_error(&p, NULL, PNP_ERR_NULL_POINTER, "image_points = NULL", "image_points", __LINE__);
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.object_points = NULL;
  expect_error(&p, NULL, PNP_ERR_NULL_POINTER, "object_points = NULL", "object_points", __LINE__);
  memset(&p, 0, sizeof p);
  p.n = 3;
  p.image_kind = PNP_IMAGE_NONE;
  expect_error(&p, NULL, PNP_ERR_NULL_POINTER, "distance problem without matrices", NULL, __LINE__);

  /* pnp_classify describes coincidences instead of failing, reports bad values, leaves the buffers alone. */
  memset(&r, 0, sizeof r);
  r.rotation.count = 77;
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  memcpy(Mbad, f->M, sizeof Mbad);
  for (i = 0; i < 3; ++i) Mbad[3 + i] = Mbad[i]; /* M2 = M1 */
  p.object_points = Mbad;
  CHECK_STATUS(pnp_classify(&p, NULL, &r), PNP_OK);
  CHECK(r.configuration.points == PNP_POINTS_COINCIDENT, "classify M2 = M1: points %d", (int)r.configuration.points);
  CHECK(r.configuration.rays == PNP_RAYS_GENERAL, "classify M2 = M1: rays %d", (int)r.configuration.rays);
  CHECK(r.configuration.note_count >= 1 && r.configuration.note_count <= PNP_MAX_NOTES &&
            r.configuration.notes[0][0] != '\0',
        "classify M2 = M1: %zu notes", r.configuration.note_count);
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  memcpy(Bbad, f->bearings, sizeof Bbad);
  for (i = 0; i < 3; ++i) Bbad[6 + i] = -Bbad[3 + i]; /* m3 = -m2 */
  p.image_points = Bbad;
  CHECK_STATUS(pnp_classify(&p, NULL, &r), PNP_OK);
  CHECK(r.configuration.rays == PNP_RAYS_COINCIDENT, "classify m3 = -m2: rays %d", (int)r.configuration.rays);
  CHECK(r.configuration.points == PNP_POINTS_GENERAL, "classify m3 = -m2: points %d", (int)r.configuration.points);
  memcpy(Mbad, f->M, sizeof Mbad);
  Mbad[8] = NAN;
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  p.object_points = Mbad;
  CHECK_STATUS(pnp_classify(&p, NULL, &r), PNP_ERR_NOT_FINITE);
  CHECK(strstr(r.message, "object_points") != NULL, "classify NaN: message \"%s\"", r.message);
  CHECK(r.rotation.count == 77, "classify touched the buffers (count %zu)", r.rotation.count);
  CHECK_STATUS(pnp_classify(NULL, NULL, &r), PNP_ERR_NULL_POINTER);
  CHECK(r.message[0] != '\0', "%s", "classify(NULL): empty message");
}

/* pnp_classify on good input. */
static void check_classify(const fixture* f) {
  static pnp_result_t r;
  pnp_problem_t p = problem_of(f, PNP_IMAGE_NORMALIZED);
  g_section = "classify";
  memset(&r, 0, sizeof r);
  r.rotation.count = 77;
  CHECK_STATUS(pnp_classify(&p, NULL, &r), PNP_OK);
  CHECK(r.configuration.n == 3, "n %zu", r.configuration.n);
  CHECK(r.configuration.points == PNP_POINTS_GENERAL, "points %d", (int)r.configuration.points);
  CHECK(r.configuration.rays == PNP_RAYS_GENERAL, "rays %d", (int)r.configuration.rays);
  CHECK(r.configuration.note_count <= PNP_MAX_NOTES, "note_count %zu", r.configuration.note_count);
  CHECK(r.rotation.count == 77, "classify touched the buffers (count %zu)", r.rotation.count);
  CHECK(r.message[0] == '\0', "message \"%s\" on success", r.message);
}

/* (a): version and status strings. */
static void check_strings(void) {
  int i, j;
  g_section = "strings";
  CHECK(strcmp(pnp_version(), PNP_VERSION_STRING) == 0, "pnp_version() \"%s\", header \"%s\"", pnp_version(),
        PNP_VERSION_STRING);
  for (i = 0; i < PNP_STATUS_COUNT; ++i) {
    const char* name = pnp_status_name((pnp_status_t)i);
    const char* text = pnp_status_string((pnp_status_t)i);
    CHECK(name != NULL && name[0] != '\0', "status %d has no name", i);
    CHECK(text != NULL && text[0] != '\0', "status %d has no description", i);
    CHECK(name != NULL && strcmp(name, "unknown") != 0, "status %d is named \"unknown\"", i);
    CHECK(text != NULL && strcmp(text, "unknown status") != 0, "status %d is described as unknown", i);
    for (j = 0; j < i; ++j) {
      const char* other = pnp_status_name((pnp_status_t)j);
      CHECK(name == NULL || other == NULL || strcmp(name, other) != 0, "statuses %d and %d share the name \"%s\"", j,
            i, name ? name : "(null)");
    }
    for (j = 0; name != NULL && name[j] != '\0'; ++j)
      if (!((name[j] >= 'a' && name[j] <= 'z') || name[j] == '_')) break;
    CHECK(name != NULL && name[j] == '\0', "status %d name \"%s\" is not lowercase_with_underscores", i,
          name ? name : "(null)");
  }
  CHECK(strcmp(pnp_status_name(PNP_OK), "ok") == 0, "PNP_OK is named \"%s\"", pnp_status_name(PNP_OK));
  CHECK(strcmp(pnp_status_name(PNP_ERR_NOT_FINITE), "not_finite") == 0, "PNP_ERR_NOT_FINITE is named \"%s\"",
        pnp_status_name(PNP_ERR_NOT_FINITE));
  CHECK(strcmp(pnp_status_string((pnp_status_t)-1), "unknown status") == 0, "status -1: \"%s\"",
        pnp_status_string((pnp_status_t)-1));
  CHECK(strcmp(pnp_status_string(PNP_STATUS_COUNT), "unknown status") == 0, "PNP_STATUS_COUNT: \"%s\"",
        pnp_status_string(PNP_STATUS_COUNT));
  CHECK(strcmp(pnp_status_name((pnp_status_t)-1), "unknown") == 0, "status -1 named \"%s\"",
        pnp_status_name((pnp_status_t)-1));
  CHECK(strcmp(pnp_status_name(PNP_STATUS_COUNT), "unknown") == 0, "PNP_STATUS_COUNT named \"%s\"",
        pnp_status_name(PNP_STATUS_COUNT));
  CHECK(strcmp(pnp_case_name(PNP_CASE_I), "i") == 0 && strcmp(pnp_case_name(PNP_CASE_II), "ii") == 0 &&
            strcmp(pnp_case_name(PNP_CASE_III), "iii") == 0 && strcmp(pnp_case_name(PNP_CASE_IV), "iv") == 0,
        "case names \"%s\" \"%s\" \"%s\" \"%s\"", pnp_case_name(PNP_CASE_I), pnp_case_name(PNP_CASE_II),
        pnp_case_name(PNP_CASE_III), pnp_case_name(PNP_CASE_IV));
  CHECK(strcmp(pnp_case_name((pnp_case_t)0), "") == 0, "case 0 named \"%s\"", pnp_case_name((pnp_case_t)0));
  for (i = PNP_CASE_I; i <= PNP_CASE_IV; ++i)
    CHECK(pnp_case_meaning((pnp_case_t)i)[0] != '\0', "case %d has no meaning", i);
  CHECK(strcmp(pnp_case_meaning((pnp_case_t)5), "") == 0, "case 5 means \"%s\"", pnp_case_meaning((pnp_case_t)5));
  {
    pnp_options_t o;
    pnp_options_default(&o);
    CHECK(o.tolerance == 1e-9 && o.definitions == PNP_DEF_ALL, "defaults: tolerance %g definitions %u", o.tolerance,
          o.definitions);
  }
}

/* (e): the conversions X <-> x <-> (R, t). */
static void check_conversions(const fixture* f) {
  /* A scalene triangle in a generic pose, seen through normalized image points. */
  const double M[9] = {0.3, -0.2, 0.1, 1.9, 0.4, -0.3, 0.6, 1.7, 0.5};
  double axis[3] = {0.3, -0.5, 0.8}, R[9], t[3] = {0.15, -0.25, 5.0}, X[9], img[6], rays[9], depths[3];
  double dist[3], depths2[3], R2[9], t2[3], Rm[9], tm[3], Rmm[9], tmm[3], Xm[9], big[10];
  const double na = norm3(axis);
  pnp_problem_t p;
  pnp_status_t st;
  int i;

  g_section = "conversions";
  for (i = 0; i < 3; ++i) axis[i] /= na;
  axis_angle(axis, 0.7, R);
  transform(3, M, R, t, X);
  for (i = 0; i < 3; ++i) {
    img[2 * i] = X[3 * i] / X[3 * i + 2];
    img[2 * i + 1] = X[3 * i + 1] / X[3 * i + 2];
  }
  memset(&p, 0, sizeof p);
  p.n = 3;
  p.object_points = M;
  p.image_kind = PNP_IMAGE_NORMALIZED;
  p.image_points = img;

  /* pnp_rays: normalized points get last coordinate 1; bearings come back as given. */
  st = pnp_rays(&p, rays, 9);
  CHECK_STATUS(st, PNP_OK);
  for (i = 0; i < 3; ++i)
    CHECK(near(rays[3 * i], img[2 * i], 1e-15) && near(rays[3 * i + 1], img[2 * i + 1], 1e-15) &&
              rays[3 * i + 2] == 1.0,
          "ray %d = (%.17g %.17g %.17g), image point (%.17g %.17g)", i, rays[3 * i], rays[3 * i + 1], rays[3 * i + 2],
          img[2 * i], img[2 * i + 1]);
  CHECK_STATUS(pnp_rays(&p, rays, 8), PNP_ERR_BUFFER_TOO_SMALL);
  CHECK_STATUS(pnp_rays(&p, NULL, 9), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_rays(NULL, rays, 9), PNP_ERR_NULL_POINTER);
  {
    pnp_problem_t pb = problem_of(f, PNP_IMAGE_BEARINGS);
    for (i = 0; i < 10; ++i) big[i] = -7;
    CHECK_STATUS(pnp_rays(&pb, big, 10), PNP_OK);
    CHECK(max_diff(big, f->bearings, 9) == 0, "bearing rays differ by %g", max_diff(big, f->bearings, 9));
    CHECK(big[9] == -7, "pnp_rays wrote past 3n: %g", big[9]);
    pb.image_kind = PNP_IMAGE_NONE;
    CHECK_STATUS(pnp_rays(&pb, big, 10), PNP_ERR_INVALID_INPUT);
  }
  if (st != PNP_OK) return;

  /* pose -> depths: x_i is the third coordinate of R M_i + t here. */
  CHECK_STATUS(pnp_depths_from_pose(3, M, rays, R, t, depths), PNP_OK);
  for (i = 0; i < 3; ++i)
    CHECK(near(depths[i], X[3 * i + 2], 1e-12), "x_%d = %.17g, want %.17g", i + 1, depths[i], X[3 * i + 2]);

  /* depths -> distances -> depths. */
  CHECK_STATUS(pnp_distances_from_depths(3, rays, depths, dist), PNP_OK);
  for (i = 0; i < 3; ++i)
    CHECK(near(dist[i], norm3(X + 3 * i), 1e-12), "X_%d = %.17g, |R M + t| = %.17g", i + 1, dist[i],
          norm3(X + 3 * i));
  CHECK_STATUS(pnp_depths_from_distances(3, rays, dist, depths2), PNP_OK);
  CHECK(max_diff(depths, depths2, 3) < 1e-12, "depths -> distances -> depths: max diff %g", max_diff(depths, depths2, 3));

  /* depths -> pose, (3.5). */
  CHECK_STATUS(pnp_pose_from_depths(3, M, rays, depths, R2, t2), PNP_OK);
  CHECK(max_diff(R, R2, 9) < 1e-12, "pose -> depths -> pose: |dR| = %g", max_diff(R, R2, 9));
  CHECK(max_diff(t, t2, 3) < 1e-12, "pose -> depths -> pose: |dt| = %g (t2 = %.17g %.17g %.17g)", max_diff(t, t2, 3),
        t2[0], t2[1], t2[2]);

  /* The mirror pose: a reflection that agrees with the pose on the triangle's plane. */
  CHECK_STATUS(pnp_mirror_pose(M, R, t, Rm, tm), PNP_OK);
  CHECK(near(det3(Rm), -1, 1e-12), "det of the mirror = %.17g", det3(Rm));
  CHECK(orthonormality_error(Rm) < 1e-12, "mirror |R R^T - I| = %g", orthonormality_error(Rm));
  transform(3, M, Rm, tm, Xm);
  CHECK(max_diff(X, Xm, 9) < 1e-12, "the mirror moves a point of the plane M1M2M3 by %g", max_diff(X, Xm, 9));
  CHECK_STATUS(pnp_mirror_pose(M, Rm, tm, Rmm, tmm), PNP_OK);
  CHECK(max_diff(R, Rmm, 9) < 1e-12 && max_diff(t, tmm, 3) < 1e-12, "mirroring twice: |dR| %g |dt| %g",
        max_diff(R, Rmm, 9), max_diff(t, tmm, 3));

  /* Pointers and counts. */
  CHECK_STATUS(pnp_depths_from_pose(3, NULL, rays, R, t, depths), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_depths_from_pose(3, M, rays, R, t, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_distances_from_depths(3, rays, NULL, dist), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_depths_from_distances(3, NULL, dist, depths2), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_pose_from_depths(3, M, rays, depths, NULL, t2), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_pose_from_depths(2, M, rays, depths, R2, t2), PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_pose_from_depths(SIZE_MAX, M, rays, depths, R2, t2), PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_distances_from_depths(SIZE_MAX, rays, depths, dist), PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_mirror_pose(NULL, R, t, Rm, tm), PNP_ERR_NULL_POINTER);
  {
    /* Collinear first three points: no pose. */
    const double L[9] = {0, 0, 0, 1, 0, 0, 2, 0, 0};
    const double ones[3] = {1, 1, 1};
    const double lr[9] = {0, 0, 1, 0.1, 0, 1, 0.2, 0, 1};
    st = pnp_pose_from_depths(3, L, lr, ones, R2, t2);
    CHECK(st != PNP_OK, "pose_from_depths on collinear points returned %s", pnp_status_name(st));
  }
}

/* (f): Theorem 3 constructions, solved back. */
static void check_theorem3_case(const double T[9], double h, int want_case, int want_vertex, const char* label) {
  static full_result fr;
  pnp_theorem3_t c;
  pnp_problem_t p;
  pnp_status_t st;
  double X[9], nrm[3], e1[3], e2[3], gap[3], cc[3];
  size_t k, j;
  int i;

  g_section = label;
  st = pnp_construct_theorem3(T, h, &c);
  CHECK_STATUS(st, PNP_OK);
  CHECK(c.message[0] == '\0', "message \"%s\" on success", c.message);
  if (st != PNP_OK) {
    fprintf(stderr, "    construct_theorem3: %s\n", c.message);
    return;
  }
  CHECK(c.case_number == want_case, "case_number %d, want %d", c.case_number, want_case);
  CHECK(c.right_angle_vertex == want_vertex, "right_angle_vertex %d, want %d", c.right_angle_vertex, want_vertex);
  CHECK(c.solution_count == 4, "solution_count %zu", c.solution_count);
  CHECK(c.geometric_count == (want_case == 1 ? 4 : 2), "geometric_count %d", c.geometric_count);

  /* O = G + h n with n the plane normal. */
  sub3(T + 3, T, e1);
  sub3(T + 6, T, e2);
  cross3(e1, e2, nrm);
  sub3(c.center, c.foot, gap);
  CHECK(near(norm3(gap), fabs(h), 1e-12), "|O - G| = %.17g, |h| = %g", norm3(gap), fabs(h));
  CHECK(angle3(gap, nrm) < 1e-12 || angle3(gap, nrm) > acos(-1.0) - 1e-12, "O - G is not normal to the plane (%g)",
        angle3(gap, nrm));

  /* The camera sits at O and sees the bearings. */
  mat_t_vec(c.camera_R, c.camera_t, cc);
  for (i = 0; i < 3; ++i) cc[i] = -cc[i];
  CHECK(max_diff(cc, c.center, 3) < 1e-12, "camera centre (%.17g %.17g %.17g), O (%.17g %.17g %.17g)", cc[0], cc[1],
        cc[2], c.center[0], c.center[1], c.center[2]);
  CHECK(orthonormality_error(c.camera_R) < 1e-12 && near(det3(c.camera_R), 1, 1e-12), "camera R not a rotation");
  transform(3, T, c.camera_R, c.camera_t, X);
  for (i = 0; i < 3; ++i)
    CHECK(angle3(X + 3 * i, c.bearings + 3 * i) < 1e-12, "bearing %d off by %g", i, angle3(X + 3 * i, c.bearings + 3 * i));

  /* Each constructed solution solves the problem. */
  for (k = 0; k < c.solution_count && k < 4; ++k) {
    CHECK(orthonormality_error(c.R[k]) < 1e-12 && near(det3(c.R[k]), 1, 1e-12), "constructed R %zu not a rotation",
          k);
    transform(3, T, c.R[k], c.t[k], X);
    for (i = 0; i < 3; ++i) {
      CHECK(angle3(X + 3 * i, c.bearings + 3 * i) < 1e-9, "constructed solution %zu: ray %d off by %g", k, i,
            angle3(X + 3 * i, c.bearings + 3 * i));
      CHECK(near(norm3(X + 3 * i), c.distances[k][i], 1e-9), "constructed solution %zu: |R M + t| %.17g, X %.17g",
            k, norm3(X + 3 * i), c.distances[k][i]);
      CHECK(c.distances[k][i] > 0, "constructed solution %zu: X_%d = %g", k, i + 1, c.distances[k][i]);
    }
  }

  /* Solving its bearings finds exactly the constructed solutions. This is case (ii), a double root. */
  memset(&p, 0, sizeof p);
  p.n = 3;
  p.object_points = T;
  p.image_kind = PNP_IMAGE_BEARINGS;
  p.image_points = c.bearings;
  prepare(&fr);
  st = pnp_solve(&p, NULL, &fr.result);
  CHECK_STATUS(st, PNP_OK);
  CHECK(fr.result.rotation.count == 4 && fr.result.distance.count == 4 && fr.result.orthogonal.count == 8,
        "counts %zu %zu %zu, want 4 4 8", fr.result.distance.count, fr.result.rotation.count,
        fr.result.orthogonal.count);
  for (k = 0; k < c.solution_count && k < 4; ++k) {
    int found = 0, found_d = 0;
    for (j = 0; j < fr.result.rotation.count && j < PNP_MAX_SOLUTIONS; ++j)
      if (same_pose(&fr.rot[j], c.R[k], c.t[k], 1e-9)) ++found;
    for (j = 0; j < fr.result.distance.count && j < PNP_MAX_SOLUTIONS; ++j)
      if (max_diff(fr.dist_distances + 3 * j, c.distances[k], 3) < 1e-9) ++found_d;
    CHECK(found == 1, "constructed pose %zu matches %d rotation solutions", k, found);
    CHECK(found_d == 1, "constructed distances %zu (%.12f %.12f %.12f) match %d distance solutions", k,
          c.distances[k][0], c.distances[k][1], c.distances[k][2], found_d);
  }
  for (j = 0; j < fr.result.rotation.count && j < PNP_MAX_SOLUTIONS; ++j)
    CHECK(fr.rot[j].residual < 1e-12, "rotation solution %zu residual %g", j, fr.rot[j].residual);
}

static void check_theorem3(void) {
  /* Scalene and acute, in a shifted plane. */
  const double acute[9] = {0.3, -0.2, 0.5, 2.3, -0.2, 0.5, 1.05, 1.3, 0.5};
  /* A right angle at M1. */
  const double right[9] = {0, 0, 0, 2, 0, 0, 0, 1.5, 0};
  const double line[9] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  pnp_theorem3_t c;
  const double pi = acos(-1.0);
  double equilateral[9];
  int i;

  check_theorem3_case(acute, 3.0, 1, -1, "theorem 3, acute");
  check_theorem3_case(right, 3.0, 2, 0, "theorem 3, right angle");

  g_section = "theorem 3, bad input";
  CHECK_STATUS(pnp_construct_theorem3(acute, 3.0, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_construct_theorem3(NULL, 3.0, &c), PNP_ERR_NULL_POINTER);
  CHECK(c.message[0] != '\0', "%s", "empty message for a NULL triangle");
  CHECK_STATUS(pnp_construct_theorem3(acute, 0.0, &c), PNP_ERR_INVALID_INPUT);
  CHECK(c.message[0] != '\0', "%s", "empty message for h = 0");
  CHECK_STATUS(pnp_construct_theorem3(line, 3.0, &c), PNP_ERR_INVALID_INPUT);
  CHECK(c.message[0] != '\0', "%s", "empty message for collinear points");
  /* Equilateral, circumradius 1: four positive solutions iff h > sqrt(2). */
  for (i = 0; i < 3; ++i) {
    equilateral[3 * i] = cos(2 * pi * i / 3);
    equilateral[3 * i + 1] = sin(2 * pi * i / 3);
    equilateral[3 * i + 2] = 0;
  }
  CHECK_STATUS(pnp_construct_theorem3(equilateral, 1.0, &c), PNP_ERR_INVALID_INPUT);
  CHECK(c.message[0] != '\0', "%s", "empty message for h too small");
  CHECK_STATUS(pnp_construct_theorem3(equilateral, 1.5, &c), PNP_OK);
  CHECK(c.solution_count == 4, "equilateral h = 1.5: %zu solutions", c.solution_count);
}

/* ---- n >= 4 ---- */
#define BIG_N 10

/* Buffers for problems of up to BIG_N points, all four sets. */
typedef struct big_result {
  pnp_result_t result;
  pnp_solution_t dist[PNP_MAX_SOLUTIONS], rot[PNP_MAX_SOLUTIONS], orth[PNP_MAX_SOLUTIONS], ls[PNP_MAX_SOLUTIONS];
  double dist_depths[PNP_MAX_SOLUTIONS * BIG_N], dist_distances[PNP_MAX_SOLUTIONS * BIG_N];
  double rot_depths[PNP_MAX_SOLUTIONS * BIG_N], rot_distances[PNP_MAX_SOLUTIONS * BIG_N];
  double orth_depths[PNP_MAX_SOLUTIONS * BIG_N], orth_distances[PNP_MAX_SOLUTIONS * BIG_N];
  double ls_depths[PNP_MAX_SOLUTIONS * BIG_N], ls_distances[PNP_MAX_SOLUTIONS * BIG_N];
} big_result;

static void prepare_big(big_result* b) {
  memset(b, 0, sizeof *b);
  bind(&b->result.distance, b->dist, b->dist_depths, b->dist_distances);
  bind(&b->result.rotation, b->rot, b->rot_depths, b->rot_distances);
  bind(&b->result.orthogonal, b->orth, b->orth_depths, b->orth_distances);
  bind(&b->result.least_squares, b->ls, b->ls_depths, b->ls_distances);
}

/* pnp_solve into fresh buffers; checks PNP_OK and prints the message when it is not. */
static int solve_big(const pnp_problem_t* p, big_result* b) {
  pnp_status_t st;
  prepare_big(b);
  st = pnp_solve(p, NULL, &b->result);
  CHECK_STATUS(st, PNP_OK);
  if (st != PNP_OK) fprintf(stderr, "    message: %s\n", b->result.message);
  return st == PNP_OK;
}

/* A problem of n points seen by the camera (R, t): normalized image points, or pixels through K. */
typedef struct pnp_sample {
  size_t n;
  double M[3 * BIG_N];
  double R[9], t[3];
  double X[3 * BIG_N];      /* R M_i + t */
  double image[2 * BIG_N];  /* normalized, or pixels */
  double rays[3 * BIG_N];   /* m_i = (u, v, 1) */
  pnp_intrinsics_t K;
  pnp_image_kind_t kind;
} pnp_sample;

static void make_sample(pnp_sample* s, size_t n, const double* M, const double R[9], const double t[3],
                        pnp_image_kind_t kind) {
  size_t i;
  memset(s, 0, sizeof *s);
  s->n = n;
  s->kind = kind;
  memcpy(s->M, M, 3 * n * sizeof *M);
  memcpy(s->R, R, sizeof s->R);
  memcpy(s->t, t, sizeof s->t);
  s->K.fx = 810;
  s->K.fy = 790;
  s->K.cx = 321;
  s->K.cy = 239;
  s->K.skew = 0.3;
  transform(n, M, R, t, s->X);
  for (i = 0; i < n; ++i) {
    const double u = s->X[3 * i] / s->X[3 * i + 2], v = s->X[3 * i + 1] / s->X[3 * i + 2];
    s->rays[3 * i] = u;
    s->rays[3 * i + 1] = v;
    s->rays[3 * i + 2] = 1;
    if (kind == PNP_IMAGE_PIXELS) {
      s->image[2 * i] = s->K.fx * u + s->K.skew * v + s->K.cx;
      s->image[2 * i + 1] = s->K.fy * v + s->K.cy;
    } else {
      s->image[2 * i] = u;
      s->image[2 * i + 1] = v;
    }
  }
}

static pnp_problem_t sample_problem(const pnp_sample* s) {
  pnp_problem_t p;
  memset(&p, 0, sizeof p);
  p.n = s->n;
  p.object_points = s->M;
  p.image_kind = s->kind;
  p.image_points = s->image;
  if (s->kind == PNP_IMAGE_PIXELS) p.intrinsics = s->K;
  return p;
}

static const double kIdentity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
static const double kZero3[3] = {0, 0, 0};

/* Ten points in general position in front of the identity camera, fixed "random" numbers. */
static const double kTen[3 * BIG_N] = {-1.2, 0.7,  5.1, 0.9,  -0.4, 6.3, 0.3,  1.1,  4.4, -0.6, -1.3, 7.2,
                                       1.5,  0.2,  5.8, -0.2, 0.4,  4.9, 0.7,  1.4,  6.9, -1.4, -0.3, 6.1,
                                       1.1,  -1.2, 4.7, 0.05, -0.6, 5.5};

/* x_i of a pose solution against the sample's depths (the z of R M_i + t), X_i against |R M_i + t|. */
static void check_n_depths(const pnp_sample* s, const double* depths, const double* distances, double tol,
                           const char* what) {
  size_t i;
  for (i = 0; i < s->n; ++i) {
    CHECK(near(depths[i], s->X[3 * i + 2], tol * s->X[3 * i + 2]), "%s: x_%zu = %.17g, want %.17g", what, i + 1,
          depths[i], s->X[3 * i + 2]);
    CHECK(near(distances[i], norm3(s->X + 3 * i), tol * norm3(s->X + 3 * i)), "%s: X_%zu = %.17g, want %.17g", what,
          i + 1, distances[i], norm3(s->X + 3 * i));
  }
}

/* A noise-free 10-point problem: size query, then n-long depth arrays, least squares. */
static void check_ten_points(pnp_image_kind_t kind, const char* label) {
  static big_result b;
  static pnp_result_t q;
  static double rot_depths[PNP_MAX_SOLUTIONS * BIG_N + 1], ls_depths[PNP_MAX_SOLUTIONS * BIG_N + 1];
  static pnp_solution_t rot_canary[PNP_MAX_SOLUTIONS], rot_pattern[PNP_MAX_SOLUTIONS];
  pnp_sample s;
  pnp_problem_t p;
  pnp_status_t st;
  size_t k, need_rot, need_ls;
  const size_t n = BIG_N;

  g_section = label;
  make_sample(&s, n, kTen, kIdentity, kZero3, kind);
  p = sample_problem(&s);

  /* The size query. */
  memset(&q, 0, sizeof q);
  st = pnp_solve(&p, NULL, &q);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(q.least_squares.count >= 1 && q.least_squares.count <= PNP_MAX_SOLUTIONS, "size query: least_squares count %zu",
        q.least_squares.count);
  CHECK(q.least_squares.requested == 1 && q.least_squares.upper_bound == -1,
        "size query: least_squares requested %d upper_bound %d", q.least_squares.requested,
        q.least_squares.upper_bound);
  CHECK(q.rotation.count == 1 && q.distance.count == 1 && q.orthogonal.count == 1, "size query: counts %zu %zu %zu",
        q.distance.count, q.rotation.count, q.orthogonal.count);
  CHECK(q.rotation.upper_bound == 4 && q.distance.upper_bound == 4 && q.orthogonal.upper_bound == 4,
        "size query: upper bounds %d %d %d (Theorem 4, n >= 5)", q.distance.upper_bound, q.rotation.upper_bound,
        q.orthogonal.upper_bound);
  CHECK(q.configuration.n == n, "size query: configuration n %zu", q.configuration.n);
  CHECK(strstr(q.message, "least_squares") != NULL, "size query message \"%s\" does not name least_squares", q.message);
  need_rot = q.rotation.count;
  need_ls = q.least_squares.count;
  if (need_rot < 1 || need_rot > PNP_MAX_SOLUTIONS || need_ls < 1 || need_ls > PNP_MAX_SOLUTIONS) return;

  /* Only least_squares too small: nothing is written to any array. */
  prepare_big(&b);
  memset(rot_canary, 0xA5, sizeof rot_canary);
  memset(rot_pattern, 0xA5, sizeof rot_pattern);
  b.result.rotation.solutions = rot_canary;
  b.result.rotation.depths = NULL;
  b.result.rotation.distances = NULL;
  b.result.least_squares.capacity = need_ls - 1;
  if (need_ls == 1) b.result.least_squares.solutions = NULL;
  st = pnp_solve(&p, NULL, &b.result);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(b.result.least_squares.count == need_ls, "least_squares count %zu after a too-small buffer",
        b.result.least_squares.count);
  CHECK(memcmp(rot_canary, rot_pattern, sizeof rot_canary) == 0, "%s",
        "the rotation buffer was written while least_squares was too small");
  CHECK(strstr(b.result.message, "least_squares") != NULL && strstr(b.result.message, "rotation") == NULL,
        "message \"%s\" should name least_squares only", b.result.message);

  /* Exactly enough room, with n-long depth arrays and a canary after each. */
  prepare_big(&b);
  for (k = 0; k < PNP_MAX_SOLUTIONS * BIG_N + 1; ++k) rot_depths[k] = ls_depths[k] = -7;
  b.result.rotation.capacity = need_rot;
  b.result.rotation.depths = rot_depths;
  b.result.least_squares.capacity = need_ls;
  b.result.least_squares.depths = ls_depths;
  st = pnp_solve(&p, NULL, &b.result);
  CHECK_STATUS(st, PNP_OK);
  CHECK(b.result.message[0] == '\0', "message on success: \"%s\"", b.result.message);
  if (st != PNP_OK) return;
  CHECK(rot_depths[need_rot * n] == -7, "rotation depths written past capacity * n: %g", rot_depths[need_rot * n]);
  CHECK(ls_depths[need_ls * n] == -7, "least-squares depths written past capacity * n: %g", ls_depths[need_ls * n]);
  CHECK(b.result.configuration.points == PNP_POINTS_GENERAL, "points %d", (int)b.result.configuration.points);
  CHECK(b.result.configuration.ill_conditioned == 0, "ill_conditioned %d", b.result.configuration.ill_conditioned);
  CHECK(b.result.configuration.condition_number >= 1 && isfinite(b.result.configuration.condition_number),
        "condition_number %g", b.result.configuration.condition_number);
  CHECK(b.result.configuration.triple[0] < b.result.configuration.triple[1] &&
            b.result.configuration.triple[1] < b.result.configuration.triple[2] && b.result.configuration.triple[2] < n,
        "triple %zu %zu %zu", b.result.configuration.triple[0], b.result.configuration.triple[1],
        b.result.configuration.triple[2]);
  CHECK(b.result.mirror_pair.present == 0, "mirror_pair present %d", b.result.mirror_pair.present);
  CHECK(b.result.family.present == 0, "family present %d", b.result.family.present);

  /* The exact rotation: the true pose, n depths and distances, cost 0, no rms. */
  CHECK(same_pose(&b.rot[0], kIdentity, kZero3, 1e-9), "rotation 0: |dR| %g |dt| %g", max_diff(b.rot[0].R, kIdentity, 9),
        max_diff(b.rot[0].t, kZero3, 3));
  CHECK(b.rot[0].det == 1 && b.rot[0].residual < 1e-9, "rotation 0: det %d residual %g", b.rot[0].det,
        b.rot[0].residual);
  CHECK(b.rot[0].cost == 0 && isnan(b.rot[0].rms_px), "rotation 0: cost %g rms_px %g", b.rot[0].cost, b.rot[0].rms_px);
  check_n_depths(&s, rot_depths, b.rot_distances, 1e-9, "rotation 0");
  CHECK(b.orth[0].det == 1 && same_pose(&b.orth[0], kIdentity, kZero3, 1e-9), "orthogonal 0: det %d", b.orth[0].det);
  check_n_depths(&s, b.orth_depths, b.orth_distances, 1e-9, "orthogonal 0");
  {
    size_t i;
    for (i = 0; i < n; ++i)
      CHECK(near(b.dist_distances[i], norm3(s.X + 3 * i), 1e-9 * norm3(s.X + 3 * i)), "distance 0: X_%zu = %.17g",
            i + 1, b.dist_distances[i]);
  }

  /* Least squares: the best minimum is the true pose, at zero cost. */
  for (k = 0; k < need_ls; ++k) {
    const pnp_solution_t* l = &b.ls[k];
    double c[3];
    mat_t_vec(l->R, l->t, c);
    c[0] = -c[0];
    c[1] = -c[1];
    c[2] = -c[2];
    CHECK(l->det == 1 && l->mirror_of == -1 && (int)l->p3p_case == 0, "least squares %zu: det %d mirror_of %d case %d", k,
          l->det, l->mirror_of, (int)l->p3p_case);
    CHECK(orthonormality_error(l->R) < 1e-12 && near(det3(l->R), 1, 1e-12), "least squares %zu: R not a rotation", k);
    CHECK(max_diff(c, l->center, 3) < 1e-9, "least squares %zu: center is not -R^T t", k);
    CHECK(l->cost >= 0 && (k == 0 || l->cost >= b.ls[k - 1].cost), "least squares %zu: cost %g (not sorted?)", k,
          l->cost);
    if (kind == PNP_IMAGE_PIXELS)
      CHECK(isfinite(l->rms_px) && l->rms_px >= 0, "least squares %zu: rms_px %g with intrinsics", k, l->rms_px);
    else
      CHECK(isnan(l->rms_px), "least squares %zu: rms_px %g without intrinsics", k, l->rms_px);
  }
  CHECK(same_pose(&b.ls[0], kIdentity, kZero3, 1e-8), "least squares 0: |dR| %g |dt| %g",
        max_diff(b.ls[0].R, kIdentity, 9), max_diff(b.ls[0].t, kZero3, 3));
  CHECK(b.ls[0].cost < 1e-16 && b.ls[0].residual < 1e-9, "least squares 0: cost %g residual %g", b.ls[0].cost,
        b.ls[0].residual);
  if (kind == PNP_IMAGE_PIXELS) CHECK(b.ls[0].rms_px < 1e-6, "least squares 0: rms_px %g", b.ls[0].rms_px);
  check_n_depths(&s, ls_depths, b.ls_distances, 1e-8, "least squares 0");
}

/* Six points in the plane Z = 0 (Theorem 5): one rotation and its reflection across the plane. */
static void check_coplanar(void) {
  static big_result b;
  const double M[18] = {-1, -0.5, 0, 1.2, -0.7, 0, 0.9, 1.1, 0, -0.8, 0.9, 0, 0.1, 0.2, 0, 0.4, -1.3, 0};
  double axis[3] = {0.2, 0.9, 0.3}, R[9], t[3] = {0.1, -0.2, 5}, Rm[9], tm[3];
  const double na = norm3(axis);
  pnp_sample s;
  pnp_problem_t p;
  size_t k;
  int plus = -1, minus = -1;

  g_section = "coplanar, 6 points";
  for (k = 0; k < 3; ++k) axis[k] /= na;
  axis_angle(axis, 0.4, R);
  make_sample(&s, 6, M, R, t, PNP_IMAGE_NORMALIZED);
  p = sample_problem(&s);
  if (!solve_big(&p, &b)) return;
  CHECK(b.result.configuration.points == PNP_POINTS_COPLANAR, "points %d, want PNP_POINTS_COPLANAR",
        (int)b.result.configuration.points);
  CHECK(b.result.rotation.count == 1, "rotation count %zu", b.result.rotation.count);
  CHECK(b.result.orthogonal.count == 2, "orthogonal count %zu", b.result.orthogonal.count);
  CHECK(b.result.distance.count == 1, "distance count %zu", b.result.distance.count);
  CHECK(b.result.rotation.upper_bound == 1 && b.result.orthogonal.upper_bound == 2 && b.result.distance.upper_bound == 1,
        "upper bounds %d %d %d", b.result.distance.upper_bound, b.result.rotation.upper_bound,
        b.result.orthogonal.upper_bound);
  CHECK(b.result.least_squares.requested == 1 && b.result.least_squares.count >= 1, "least_squares requested %d count %zu",
        b.result.least_squares.requested, b.result.least_squares.count);
  CHECK(b.result.mirror_pair.present == 0, "mirror_pair present %d for coplanar points", b.result.mirror_pair.present);
  CHECK(b.result.family.present == 0, "family present %d", b.result.family.present);
  if (b.result.rotation.count != 1 || b.result.orthogonal.count != 2) return;
  CHECK(same_pose(&b.rot[0], R, t, 1e-9), "rotation 0: |dR| %g |dt| %g", max_diff(b.rot[0].R, R, 9),
        max_diff(b.rot[0].t, t, 3));
  check_n_depths(&s, b.rot_depths, b.rot_distances, 1e-9, "rotation 0");
  for (k = 0; k < 2; ++k) {
    if (b.orth[k].det == 1) plus = (int)k;
    if (b.orth[k].det == -1) minus = (int)k;
  }
  CHECK(plus >= 0 && minus >= 0, "orthogonal dets %d %d", b.orth[0].det, b.orth[1].det);
  if (plus < 0 || minus < 0) return;
  CHECK(b.orth[plus].mirror_of == minus && b.orth[minus].mirror_of == plus, "mirror_of %d %d", b.orth[0].mirror_of,
        b.orth[1].mirror_of);
  CHECK_STATUS(pnp_mirror_pose(M, R, t, Rm, tm), PNP_OK);
  CHECK(same_pose(&b.orth[minus], Rm, tm, 1e-9), "the det -1 solution is not the reflection across the plane (|dR| %g)",
        max_diff(b.orth[minus].R, Rm, 9));
  check_n_depths(&s, b.orth_depths + (size_t)minus * s.n, b.orth_distances + (size_t)minus * s.n, 1e-9,
                 "orthogonal det -1");
}

/* Five collinear points (Theorem 6): a family of poses, one distance solution. */
static void check_collinear_family(void) {
  static big_result b;
  const double base[3] = {0.2, -0.1, 0.3}, dir[3] = {1, 0.5, 0.2}, steps[5] = {-1.5, -0.7, 0, 0.6, 1.4};
  double M[15], axis[3] = {-0.4, 0.2, 0.9}, R[9], t[3] = {0.3, 0.2, 6}, O[3], gap[3], Rf[9], tf[3], X[15];
  const double angles[3] = {0, 1, 2.5};
  const double na = norm3(axis);
  pnp_sample s;
  pnp_problem_t p;
  pnp_family_t bad;
  pnp_status_t st;
  size_t k, i;

  g_section = "collinear, 5 points";
  for (k = 0; k < 5; ++k)
    for (i = 0; i < 3; ++i) M[3 * k + i] = base[i] + steps[k] * dir[i];
  for (k = 0; k < 3; ++k) axis[k] /= na;
  axis_angle(axis, 0.3, R);
  make_sample(&s, 5, M, R, t, PNP_IMAGE_NORMALIZED);
  p = sample_problem(&s);
  if (!solve_big(&p, &b)) return;
  CHECK(b.result.configuration.points == PNP_POINTS_COLLINEAR, "points %d", (int)b.result.configuration.points);
  CHECK(b.result.family.present == 1, "family present %d", b.result.family.present);
  CHECK(b.result.distance.count == 1, "distance count %zu", b.result.distance.count);
  CHECK(b.result.rotation.upper_bound == -1 && b.result.orthogonal.upper_bound == -1,
        "rotation and orthogonal upper bounds %d %d, want -1 (infinite)", b.result.rotation.upper_bound,
        b.result.orthogonal.upper_bound);
  CHECK(b.result.least_squares.requested == 1, "least_squares requested %d", b.result.least_squares.requested);
  CHECK(b.result.mirror_pair.present == 0, "mirror_pair present %d", b.result.mirror_pair.present);
  if (b.result.family.present != 1) return;
  for (i = 0; i < 5 && b.result.distance.count == 1; ++i)
    CHECK(near(b.dist_distances[i], norm3(s.X + 3 * i), 1e-9 * norm3(s.X + 3 * i)), "X_%zu = %.17g, want %.17g", i + 1,
          b.dist_distances[i], norm3(s.X + 3 * i));

  /* The true optical centre is on the circle. */
  mat_t_vec(R, t, O);
  for (i = 0; i < 3; ++i) O[i] = -O[i];
  sub3(O, b.result.family.circle_center, gap);
  CHECK(near(norm3(gap), b.result.family.circle_radius, 1e-9 * b.result.family.circle_radius),
        "|O - circle_center| = %.17g, radius %.17g", norm3(gap), b.result.family.circle_radius);
  CHECK(fabs(dot3(gap, b.result.family.line_direction)) < 1e-9, "O is off the circle's plane by %g",
        dot3(gap, b.result.family.line_direction));
  CHECK(near(norm3(b.result.family.line_direction), 1, 1e-12), "|line_direction| = %.17g",
        norm3(b.result.family.line_direction));

  /* Every member fits every ray. */
  for (k = 0; k < 3; ++k) {
    st = pnp_family_pose(&p, &b.result.family, angles[k], Rf, tf);
    CHECK_STATUS(st, PNP_OK);
    if (st != PNP_OK) continue;
    CHECK(orthonormality_error(Rf) < 1e-12 && near(det3(Rf), 1, 1e-12), "member at %g: R not a rotation", angles[k]);
    transform(5, M, Rf, tf, X);
    for (i = 0; i < 5; ++i)
      CHECK(angle3(X + 3 * i, s.rays + 3 * i) < 1e-9 && X[3 * i + 2] > 0, "member at %g: ray %zu off by %g", angles[k],
            i + 1, angle3(X + 3 * i, s.rays + 3 * i));
  }

  /* Bad arguments. */
  CHECK_STATUS(pnp_family_pose(NULL, &b.result.family, 0, Rf, tf), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_family_pose(&p, NULL, 0, Rf, tf), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_family_pose(&p, &b.result.family, 0, NULL, tf), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_family_pose(&p, &b.result.family, NAN, Rf, tf), PNP_ERR_NOT_FINITE);
  bad = b.result.family;
  bad.present = 0;
  CHECK_STATUS(pnp_family_pose(&p, &bad, 0, Rf, tf), PNP_ERR_INVALID_INPUT);
  bad = b.result.family;
  bad.circle_radius = INFINITY;
  CHECK_STATUS(pnp_family_pose(&p, &bad, 0, Rf, tf), PNP_ERR_NOT_FINITE);
}

/* (CN1) on five points: 6 quartics whose common roots hold the true y2. */
static void check_depth_ratios(void) {
  double axis[3] = {0.3, -0.5, 0.8}, R[9], t[3] = {0.2, 0.1, 0.5};
  double coeffs[7 * 5], pattern[7 * 5], roots[PNP_MAX_DEPTH_RATIOS + 1], y2;
  int equations[7 * 2], seen[5][5];
  const double na = norm3(axis);
  pnp_sample s;
  pnp_problem_t p;
  pnp_status_t st;
  size_t rows = 99, count = 99, k, best = 0;
  int i, j;

  g_section = "depth-ratio quartics";
  for (k = 0; k < 3; ++k) axis[k] /= na;
  axis_angle(axis, 0.3, R);
  make_sample(&s, 5, kTen, R, t, PNP_IMAGE_NORMALIZED);
  y2 = s.X[5] / s.X[2]; /* x2 / x1: the depths are the z of R M + t for rays (u, v, 1) */
  p = sample_problem(&s);

  st = pnp_depth_ratio_quartics(&p, NULL, NULL, 0, &rows);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(rows == 6, "size query: %zu rows, want (n-1)(n-2)/2 = 6", rows);

  for (k = 0; k < 7 * 5; ++k) coeffs[k] = pattern[k] = -7;
  for (k = 0; k < 7 * 2; ++k) equations[k] = -7;
  rows = 99;
  st = pnp_depth_ratio_quartics(&p, coeffs, equations, 5, &rows);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(rows == 6, "capacity 5: %zu rows", rows);
  CHECK(memcmp(coeffs, pattern, sizeof coeffs) == 0, "%s", "a too-small coefficient buffer was written");
  for (k = 0; k < 7 * 2; ++k) CHECK(equations[k] == -7, "a too-small equations buffer was written at %zu", k);

  st = pnp_depth_ratio_quartics(&p, coeffs, equations, 7, &rows);
  CHECK_STATUS(st, PNP_OK);
  CHECK(rows == 6, "%zu rows", rows);
  CHECK(memcmp(coeffs + 6 * 5, pattern + 6 * 5, 5 * sizeof *coeffs) == 0, "%s", "the spare row was written");
  CHECK(equations[12] == -7 && equations[13] == -7, "%s", "the spare equation was written");
  if (st != PNP_OK || rows != 6) return;
  memset(seen, 0, sizeof seen);
  for (k = 0; k < 6; ++k) {
    i = equations[2 * k];
    j = equations[2 * k + 1];
    CHECK(i >= 2 && i <= 4 && j >= i && j <= 4, "equation %zu is (%d, %d)", k, i, j);
    if (i >= 2 && i <= 4 && j >= i && j <= 4) ++seen[i][j];
  }
  for (i = 2; i <= 4; ++i)
    for (j = i; j <= 4; ++j) CHECK(seen[i][j] == 1, "equation (%d, %d) appears %d times", i, j, seen[i][j]);
  /* Equations without the optional array. */
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, coeffs, NULL, 6, &rows), PNP_OK);

  /* The common roots: a size query, a buffer too small, then enough room. */
  st = pnp_common_depth_ratios(coeffs, rows, NULL, 0, &count);
  CHECK(count >= 1 && count <= PNP_MAX_DEPTH_RATIOS, "size query: %zu common roots", count);
  CHECK_STATUS(st, count == 0 ? PNP_OK : PNP_ERR_BUFFER_TOO_SMALL);
  if (count >= 1 && count <= PNP_MAX_DEPTH_RATIOS) {
    for (k = 0; k < PNP_MAX_DEPTH_RATIOS + 1; ++k) roots[k] = -7;
    CHECK_STATUS(pnp_common_depth_ratios(coeffs, rows, roots, count - 1, &count), PNP_ERR_BUFFER_TOO_SMALL);
    for (k = 0; k < PNP_MAX_DEPTH_RATIOS + 1; ++k) CHECK(roots[k] == -7, "a too-small root buffer was written at %zu", k);
  }
  for (k = 0; k < PNP_MAX_DEPTH_RATIOS + 1; ++k) roots[k] = -7;
  st = pnp_common_depth_ratios(coeffs, rows, roots, PNP_MAX_DEPTH_RATIOS, &count);
  CHECK_STATUS(st, PNP_OK);
  CHECK(count >= 1 && count <= PNP_MAX_DEPTH_RATIOS, "%zu common roots", count);
  CHECK(roots[PNP_MAX_DEPTH_RATIOS] == -7, "%s", "a root was written past capacity");
  for (k = 0; k < count && k < PNP_MAX_DEPTH_RATIOS; ++k) {
    if (fabs(roots[k] - y2) < fabs(roots[best] - y2)) best = k;
    if (k > 0) CHECK(roots[k] >= roots[k - 1], "roots not ascending: %.17g after %.17g", roots[k], roots[k - 1]);
  }
  CHECK(count >= 1 && near(roots[best], y2, 1e-8), "no common root near the true y2 = %.17g (nearest %.17g of %zu)", y2,
        roots[best], count);

  /* Bad arguments. */
  CHECK_STATUS(pnp_depth_ratio_quartics(NULL, coeffs, NULL, 6, &rows), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, coeffs, NULL, 6, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, NULL, NULL, 6, &rows), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_common_depth_ratios(coeffs, 6, roots, PNP_MAX_DEPTH_RATIOS, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_common_depth_ratios(NULL, 6, roots, PNP_MAX_DEPTH_RATIOS, &count), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_common_depth_ratios(coeffs, 6, NULL, PNP_MAX_DEPTH_RATIOS, &count), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_common_depth_ratios(NULL, 0, NULL, 0, &count), PNP_OK);
  CHECK(count == 0, "no rows: %zu roots", count);
  p.n = 3;
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, coeffs, NULL, 6, &rows), PNP_ERR_INVALID_COUNT);
}

/* Result 3: the equilateral P3P problem plus two points on the line O O'. */
static void check_mirror_pair(const fixture* f) {
  static full_result fr;
  static big_result b;
  const double lambdas[2] = {0.25, 0.8}, refused[2] = {0.5, 2};
  double M[3 * 6], img[2 * 6], Mpattern[3 * 6], ipattern[2 * 6];
  pnp_problem_t p3 = problem_of(f, PNP_IMAGE_NORMALIZED), p;
  pnp_status_t st;
  size_t n_out = 99, k;
  int truth = -1, a, c;

  g_section = "mirror pair";
  prepare(&fr);
  CHECK_STATUS(pnp_solve(&p3, NULL, &fr.result), PNP_OK);
  for (k = 0; k < fr.result.rotation.count && k < PNP_MAX_SOLUTIONS; ++k)
    if (same_pose(&fr.rot[k], f->R, f->t, 1e-9)) truth = (int)k;
  CHECK(truth >= 0, "%s", "the true pose is not among the rotation solutions");
  if (truth < 0) return;

  st = pnp_construct_mirror_pair(&p3, truth, lambdas, 2, NULL, NULL, 0, &n_out);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(n_out == 5, "size query: n_out %zu, want 5", n_out);
  for (k = 0; k < 18; ++k) M[k] = Mpattern[k] = -7;
  for (k = 0; k < 12; ++k) img[k] = ipattern[k] = -7;
  st = pnp_construct_mirror_pair(&p3, truth, lambdas, 2, M, img, 4, &n_out);
  CHECK_STATUS(st, PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(n_out == 5, "capacity 4: n_out %zu", n_out);
  CHECK(memcmp(M, Mpattern, sizeof M) == 0 && memcmp(img, ipattern, sizeof img) == 0, "%s",
        "a too-small point buffer was written");
  st = pnp_construct_mirror_pair(&p3, truth, lambdas, 2, M, img, 6, &n_out);
  CHECK_STATUS(st, PNP_OK);
  CHECK(n_out == 5, "n_out %zu", n_out);
  CHECK(memcmp(M + 15, Mpattern + 15, 3 * sizeof *M) == 0 && memcmp(img + 10, ipattern + 10, 2 * sizeof *img) == 0,
        "%s", "the spare point was written");
  if (st != PNP_OK || n_out != 5) return;
  CHECK(max_diff(M, f->M, 9) == 0 && max_diff(img, f->normalized, 6) == 0, "%s", "the first three points changed");
  for (k = 3; k < 5; ++k) {
    /* O = (0, 0, 2), O' = (0, 0, -2): M = (0, 0, 2 - 4 lambda), seen at the image centre. */
    const double want[3] = {0, 0, 2 - 4 * lambdas[k - 3]};
    CHECK(max_diff(M + 3 * k, want, 3) < 1e-12, "M_%zu = (%.17g %.17g %.17g)", k + 1, M[3 * k], M[3 * k + 1],
          M[3 * k + 2]);
    CHECK(fabs(img[2 * k]) < 1e-12 && fabs(img[2 * k + 1]) < 1e-12, "m_%zu = (%g %g)", k + 1, img[2 * k],
          img[2 * k + 1]);
  }

  memset(&p, 0, sizeof p);
  p.n = n_out;
  p.object_points = M;
  p.image_kind = PNP_IMAGE_NORMALIZED;
  p.image_points = img;
  if (!solve_big(&p, &b)) return;
  CHECK(b.result.mirror_pair.present == 1, "mirror_pair present %d", b.result.mirror_pair.present);
  CHECK(b.result.mirror_pair.only_solutions == 1, "only_solutions %d", b.result.mirror_pair.only_solutions);
  CHECK(b.result.orthogonal.count == 2, "orthogonal count %zu", b.result.orthogonal.count);
  CHECK(b.result.rotation.count == 1, "rotation count %zu", b.result.rotation.count);
  CHECK(b.result.mirror_pair.line_distance >= 0 && b.result.mirror_pair.line_distance < 1e-9, "line_distance %g",
        b.result.mirror_pair.line_distance);
  CHECK(b.result.mirror_pair.image_spread >= 0 && b.result.mirror_pair.image_spread < 1e-9, "image_spread %g",
        b.result.mirror_pair.image_spread);
  a = b.result.mirror_pair.orthogonal[0];
  c = b.result.mirror_pair.orthogonal[1];
  CHECK(a >= 0 && c >= 0 && (size_t)a < b.result.orthogonal.count && (size_t)c < b.result.orthogonal.count && a != c,
        "mirror_pair.orthogonal = {%d, %d}", a, c);
  if (a >= 0 && c >= 0 && a < PNP_MAX_SOLUTIONS && c < PNP_MAX_SOLUTIONS) {
    CHECK(b.orth[a].det == 1 && b.orth[c].det == -1, "dets %d %d, want +1 first", b.orth[a].det, b.orth[c].det);
    CHECK(same_pose(&b.orth[a], f->R, f->t, 1e-9), "%s", "the det +1 one is not the true pose");
  }
  CHECK(b.result.mirror_pair.rotation == 0, "mirror_pair.rotation %d", b.result.mirror_pair.rotation);

  /* What the construction refuses, and bad arguments. */
  CHECK_STATUS(pnp_construct_mirror_pair(&p3, truth, refused, 1, M, img, 6, &n_out), PNP_ERR_INVALID_INPUT);
  CHECK_STATUS(pnp_construct_mirror_pair(&p3, truth, refused + 1, 1, M, img, 6, &n_out), PNP_ERR_INVALID_INPUT);
  CHECK_STATUS(pnp_construct_mirror_pair(&p3, 4, lambdas, 2, M, img, 6, &n_out), PNP_ERR_INVALID_INPUT);
  CHECK_STATUS(pnp_construct_mirror_pair(NULL, truth, lambdas, 2, M, img, 6, &n_out), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_construct_mirror_pair(&p3, truth, lambdas, 2, M, img, 6, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_construct_mirror_pair(&p3, truth, NULL, 2, M, img, 6, &n_out), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_construct_mirror_pair(&p3, truth, lambdas, 2, NULL, img, 6, &n_out), PNP_ERR_NULL_POINTER);
  p.n = 5; /* a P3P problem is needed */
  CHECK_STATUS(pnp_construct_mirror_pair(&p, 0, lambdas, 2, M, img, 6, &n_out), PNP_ERR_INVALID_COUNT);
}

/* ---- The solution-count atlas ---- */
static void check_atlas(void) {
  /* The equilateral triangle of circumradius 1; a column of centres on its axis, h = 0.5 .. 3. */
  const double T[9] = {1, 0, 0, -0.5, 0.8660254037844386, 0, -0.5, -0.8660254037844386, 0};
  const double origin[3] = {0, 0, 0.5}, step_u[3] = {1, 0, 0}, step_v[3] = {0, 0, 0.5};
  const double on_plane[3] = {0.2, 0.1, 0};
  unsigned char counts[7];
  int i;

  g_section = "atlas";
  memset(counts, 0xAB, sizeof counts);
  CHECK_STATUS(pnp_solution_count_atlas(T, origin, step_u, step_v, 1, 6, 1e-9, counts, 6), PNP_OK);
  for (i = 0; i < 6; ++i) {
    const double h = 0.5 * (i + 1);
    CHECK(counts[i] == (h > sqrt(2.0) ? 4 : 1), "h = %g: %d solutions", h, counts[i]);
  }
  CHECK(counts[6] == 0xAB, "%s", "wrote past columns * rows");
  CHECK_STATUS(pnp_solution_count_atlas(T, on_plane, step_u, step_v, 1, 1, 1e-9, counts, 1), PNP_OK);
  CHECK(counts[0] == PNP_ATLAS_UNDEFINED, "on the plane: %d, want PNP_ATLAS_UNDEFINED", counts[0]);

  g_section = "atlas, bad input";
  memset(counts, 0xAB, sizeof counts);
  CHECK_STATUS(pnp_solution_count_atlas(T, origin, step_u, step_v, 1, 6, 1e-9, counts, 5), PNP_ERR_BUFFER_TOO_SMALL);
  CHECK(counts[0] == 0xAB, "%s", "wrote into a buffer that is too small");
  CHECK_STATUS(pnp_solution_count_atlas(NULL, origin, step_u, step_v, 1, 1, 1e-9, counts, 1), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_solution_count_atlas(T, origin, step_u, step_v, 1, 1, 1e-9, NULL, 1), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_solution_count_atlas(T, origin, step_u, step_v, 0, 1, 1e-9, counts, 1), PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_solution_count_atlas(T, origin, step_u, step_v, PNP_MAX_ATLAS_SIDE + 1, 1, 1e-9, counts, 7),
               PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_solution_count_atlas(T, origin, step_u, step_v, 1, 1, -1, counts, 1), PNP_ERR_INVALID_TOLERANCE);
}

/* ---- RANSAC ---- */
#define RANSAC_N 40

/* A reproducible number in [0, 1): a 64-bit LCG (Knuth's MMIX constants), the top 53 bits. */
static double lcg_uniform(uint64_t* state) {
  *state = *state * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*state >> 11) * (1.0 / 9007199254740992.0);
}

/* RANSAC_N points in front of the camera (R, t), noise-free; every fourth one (i % 4 == 3) an outlier
 * whose image is a random point of the image (a random direction for bearings). */
typedef struct ransac_scene {
  double M[3 * RANSAC_N];
  double R[9], t[3];
  double image[3 * RANSAC_N]; /* 2n normalized or pixels, or 3n bearings */
  pnp_intrinsics_t K;
  pnp_image_kind_t kind;
} ransac_scene;

static int is_outlier(size_t i) { return i % 4 == 3; }

static void make_ransac_scene(ransac_scene* s, pnp_image_kind_t kind) {
  double axis[3] = {0.3, -0.5, 0.8};
  const double na = norm3(axis);
  uint64_t state = 12345;
  size_t i;
  int k;
  memset(s, 0, sizeof *s);
  for (k = 0; k < 3; ++k) axis[k] /= na;
  axis_angle(axis, 0.4, s->R);
  s->t[0] = 0.2;
  s->t[1] = -0.1;
  s->t[2] = 6;
  s->K.fx = 810;
  s->K.fy = 790;
  s->K.cx = 321;
  s->K.cy = 239;
  s->K.skew = 0.3;
  s->kind = kind;
  for (i = 0; i < RANSAC_N; ++i) {
    const double u = 0.7 * lcg_uniform(&state) - 0.35, v = 0.7 * lcg_uniform(&state) - 0.35;
    const double depth = 4 + 4 * lcg_uniform(&state);
    const double X[3] = {depth * u, depth * v, depth};
    double d[3], seen[3] = {u, v, 1};
    sub3(X, s->t, d);
    mat_t_vec(s->R, d, s->M + 3 * i); /* M = R^T (X - t) */
    if (is_outlier(i)) {
      seen[0] = 0.8 * lcg_uniform(&state) - 0.4;
      seen[1] = 0.8 * lcg_uniform(&state) - 0.4;
      seen[2] = kind == PNP_IMAGE_BEARINGS ? 2 * lcg_uniform(&state) - 1 : 1;
    }
    if (kind == PNP_IMAGE_BEARINGS) {
      for (k = 0; k < 3; ++k) s->image[3 * i + k] = 2.5 * seen[k];
    } else if (kind == PNP_IMAGE_PIXELS) {
      s->image[2 * i] = s->K.fx * seen[0] / seen[2] + s->K.skew * seen[1] / seen[2] + s->K.cx;
      s->image[2 * i + 1] = s->K.fy * seen[1] / seen[2] + s->K.cy;
    } else {
      s->image[2 * i] = seen[0] / seen[2];
      s->image[2 * i + 1] = seen[1] / seen[2];
    }
  }
}

static pnp_problem_t ransac_problem(const ransac_scene* s) {
  pnp_problem_t p;
  memset(&p, 0, sizeof p);
  p.n = RANSAC_N;
  p.object_points = s->M;
  p.image_kind = s->kind;
  p.image_points = s->image;
  if (s->kind == PNP_IMAGE_PIXELS) p.intrinsics = s->K;
  return p;
}

/* One kind of input: the true pose, exactly the inliers, the fields of a success. */
static void check_ransac_kind(pnp_image_kind_t kind, double threshold, const char* label) {
  ransac_scene s;
  pnp_problem_t p;
  pnp_ransac_options_t o;
  pnp_ransac_result_t r, again;
  unsigned char mask[RANSAC_N + 1];
  double c[3];
  size_t i, wrong = 0;
  pnp_status_t st;

  g_section = label;
  make_ransac_scene(&s, kind);
  p = ransac_problem(&s);
  pnp_ransac_options_default(&o);
  o.threshold = threshold;
  memset(mask, 0xEE, sizeof mask);
  st = pnp_ransac(&p, &o, &r, mask);
  CHECK_STATUS(st, PNP_OK);
  if (st != PNP_OK) {
    fprintf(stderr, "    message: %s\n", r.message);
    return;
  }
  CHECK(r.message[0] == '\0', "message on success: \"%s\"", r.message);
  CHECK(r.inlier_count == RANSAC_N - RANSAC_N / 4, "inlier_count %zu, want %d", r.inlier_count, RANSAC_N - RANSAC_N / 4);
  for (i = 0; i < RANSAC_N; ++i) wrong += mask[i] != (is_outlier(i) ? 0 : 1);
  CHECK(wrong == 0, "%zu mask entries wrong", wrong);
  CHECK(mask[RANSAC_N] == 0xEE, "mask written past n: %d", mask[RANSAC_N]);
  CHECK(max_diff(r.R, s.R, 9) < 1e-9 && max_diff(r.t, s.t, 3) < 1e-9, "|dR| %g |dt| %g", max_diff(r.R, s.R, 9),
        max_diff(r.t, s.t, 3));
  CHECK(orthonormality_error(r.R) < 1e-12 && near(det3(r.R), 1, 1e-12), "%s", "R is not a rotation");
  mat_t_vec(r.R, r.t, c);
  for (i = 0; i < 3; ++i) c[i] = -c[i];
  CHECK(max_diff(c, r.center, 3) < 1e-12, "center (%g %g %g) is not -R^T t", r.center[0], r.center[1], r.center[2]);
  CHECK(r.iterations >= 1 && r.iterations < 200, "iterations %zu", r.iterations);
  CHECK(r.residual >= 0 && r.residual < 1e-9, "residual %g", r.residual);
  if (kind == PNP_IMAGE_PIXELS)
    CHECK(isfinite(r.rms_px) && r.rms_px < 1e-6, "rms_px %g with intrinsics", r.rms_px);
  else
    CHECK(isnan(r.rms_px), "rms_px %g without intrinsics", r.rms_px);

  /* No mask; another seed: the same inliers, the same pose. */
  o.seed = 99;
  st = pnp_ransac(&p, &o, &again, NULL);
  CHECK_STATUS(st, PNP_OK);
  CHECK(again.inlier_count == r.inlier_count && max_diff(again.R, r.R, 9) < 1e-9, "seed 99: %zu inliers, |dR| %g",
        again.inlier_count, max_diff(again.R, r.R, 9));
}

static void check_ransac(void) {
  ransac_scene s;
  pnp_problem_t p;
  pnp_ransac_options_t o;
  pnp_ransac_result_t r, d;
  unsigned char mask[RANSAC_N];
  size_t k;
  pnp_status_t st;

  check_ransac_kind(PNP_IMAGE_PIXELS, 2, "ransac, pixels");
  check_ransac_kind(PNP_IMAGE_NORMALIZED, 2.0 / 800, "ransac, normalized");
  check_ransac_kind(PNP_IMAGE_BEARINGS, 2e-3, "ransac, bearings");

  g_section = "ransac, defaults";
  pnp_ransac_options_default(&o);
  CHECK(o.threshold == 2 && o.confidence == 0.999 && o.max_iterations == 10000 && o.seed == 0,
        "defaults %g %g %zu %llu", o.threshold, o.confidence, o.max_iterations, o.seed);
  pnp_ransac_options_default(NULL); /* no effect, no crash */
  make_ransac_scene(&s, PNP_IMAGE_PIXELS);
  p = ransac_problem(&s);
  CHECK_STATUS(pnp_ransac(&p, NULL, &r, NULL), PNP_OK);
  CHECK_STATUS(pnp_ransac(&p, &o, &d, NULL), PNP_OK);
  CHECK(memcmp(r.R, d.R, sizeof r.R) == 0 && r.iterations == d.iterations && r.inlier_count == d.inlier_count,
        "%s", "NULL options differ from pnp_ransac_options_default");

  g_section = "ransac, bad options";
  {
    const struct {
      const char* field;
      double threshold, confidence;
      size_t max_iterations;
    } bad[] = {{"threshold", 0, 0.999, 10000},      {"threshold", -1, 0.999, 10000}, {"threshold", NAN, 0.999, 10000},
               {"threshold", INFINITY, 0.999, 10000}, {"confidence", 2, 0, 10000},     {"confidence", 2, 1, 10000},
               {"max_iterations", 2, 0.999, 0},     {"max_iterations", 2, 0.999, (size_t)-1}};
    for (k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
      pnp_ransac_options_default(&o);
      o.threshold = bad[k].threshold;
      o.confidence = bad[k].confidence;
      o.max_iterations = bad[k].max_iterations;
      memset(mask, 0xEE, sizeof mask);
      st = pnp_ransac(&p, &o, &r, mask);
      CHECK_STATUS(st, PNP_ERR_INVALID_INPUT);
      CHECK(strstr(r.message, bad[k].field) != NULL, "bad option %zu: message \"%s\" does not name %s", k, r.message,
            bad[k].field);
      CHECK(r.inlier_count == 0 && r.iterations == 0 && isnan(r.rms_px) && r.R[0] == 0,
            "bad option %zu: the result is not reset", k);
      CHECK(mask[0] == 0xEE && mask[RANSAC_N - 1] == 0xEE, "bad option %zu: the mask was written", k);
    }
  }

  g_section = "ransac, bad problems";
  p.n = 3;
  CHECK_STATUS(pnp_ransac(&p, NULL, &r, NULL), PNP_ERR_INVALID_COUNT);
  CHECK(strstr(r.message, "at least 4") != NULL, "n = 3: message \"%s\"", r.message);
  p.n = RANSAC_N;
  CHECK_STATUS(pnp_ransac(NULL, NULL, &r, NULL), PNP_ERR_NULL_POINTER);
  CHECK(r.message[0] != '\0', "%s", "empty message for a NULL problem");
  CHECK_STATUS(pnp_ransac(&p, NULL, NULL, NULL), PNP_ERR_NULL_POINTER);
  p.image_kind = PNP_IMAGE_NONE;
  p.distances = s.M; /* any n*n doubles: a distance problem has no poses to sample */
  p.ray_angles = s.M;
  p.n = 4;
  CHECK_STATUS(pnp_ransac(&p, NULL, &r, NULL), PNP_ERR_INVALID_INPUT);
  CHECK(strstr(r.message, "PNP_IMAGE_NONE") != NULL, "PNP_IMAGE_NONE: message \"%s\"", r.message);
}

/* The fast P3P on Theorem 3's construction: all four constructed poses, and the batch equal to it. */
static void check_p3p_fast(void) {
  const double T[9] = {0.3, -0.2, 0.5, 2.3, -0.2, 0.5, 1.05, 1.3, 0.5};
  const double M2[18] = {0.3, -0.2, 0.5, 2.3, -0.2, 0.5, 1.05, 1.3, 0.5, 0, 0, 0, 1, 0, 0, 2, 0, 0};
  pnp_theorem3_t c;
  double R[36], t[12], b2[18], RB[72], tB[24];
  unsigned char counts[2];
  size_t count = 7, k, j, i;
  pnp_status_t st;

  g_section = "fast p3p";
  CHECK_STATUS(pnp_construct_theorem3(T, 2.0, &c), PNP_OK);
  st = pnp_p3p(T, c.bearings, R, t, &count);
  CHECK_STATUS(st, PNP_OK);
  CHECK(count == 4, "count %zu", count);
  for (k = 0; k < 4; ++k) {
    int found = 0;
    for (j = 0; j < count; ++j) {
      double gap = 0;
      for (i = 0; i < 9; ++i) gap = fmax(gap, fabs(R[9 * j + i] - c.R[k][i]));
      for (i = 0; i < 3; ++i) gap = fmax(gap, fabs(t[3 * j + i] - c.t[k][i]));
      found = found || gap < 1e-9;
    }
    CHECK(found, "constructed pose %zu not found", k);
  }
  /* Two problems: the same, then collinear points. */
  for (i = 0; i < 9; ++i) b2[i] = b2[9 + i] = c.bearings[i];
  CHECK_STATUS(pnp_p3p_batch(2, M2, b2, RB, tB, counts, 2), PNP_ERR_DEGENERATE_CONFIGURATION);
  CHECK(counts[0] == 4 && counts[1] == 0, "counts %d %d", counts[0], counts[1]);
  CHECK(memcmp(RB, R, sizeof R) == 0 && memcmp(tB, t, sizeof t) == 0, "%s", "batch differs from pnp_p3p");
  CHECK_STATUS(pnp_p3p(T, c.bearings, R, t, NULL), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_p3p(NULL, c.bearings, R, t, &count), PNP_ERR_NULL_POINTER);
  CHECK(count == 0, "count %zu after an error", count);
  CHECK_STATUS(pnp_p3p_batch(2, M2, NULL, RB, tB, counts, 1), PNP_ERR_NULL_POINTER);
}


/* ---- The validation audit (issue 6): every entry point, table-driven ---- */

/* pnp_solve and pnp_classify on one bad problem: the status, and a message that names the input. */
static void expect_both(const pnp_problem_t* p, const pnp_options_t* o, pnp_status_t want, const char* what,
                        const char* mentions, int line) {
  static pnp_result_t r;
  pnp_status_t st;
  expect_error(p, o, want, what, mentions, line);
  if (want == PNP_ERR_COINCIDENT_POINTS || want == PNP_ERR_COINCIDENT_RAYS) return; /* classified, not refused */
  memset(&r, 0, sizeof r);
  st = pnp_classify(p, o, &r);
  check_at(st == want, line, what, "pnp_classify: got %s, want %s; message \"%s\"", pnp_status_name(st),
           pnp_status_name(want), r.message);
  if (mentions != NULL)
    check_at(strstr(r.message, mentions) != NULL, line, what, "pnp_classify: message \"%s\" does not mention \"%s\"",
             r.message, mentions);
}

#define GRID_N 5000
static double g_grid_M[3 * GRID_N], g_grid_image[3 * GRID_N];

/* n points of a grid seen in normalized coordinates (or as bearings), none coincident. */
static pnp_problem_t grid_problem(size_t n, pnp_image_kind_t kind) {
  pnp_problem_t p;
  size_t i;
  memset(&p, 0, sizeof p);
  for (i = 0; i < n && i < GRID_N; ++i) {
    const double X[3] = {0.01 * (double)(i % 97) - 0.5, 0.01 * (double)((i / 97) % 97) - 0.5,
                         5 + 0.0003 * (double)(i % 7)};
    memcpy(g_grid_M + 3 * i, X, sizeof X);
    if (kind == PNP_IMAGE_BEARINGS) {
      memcpy(g_grid_image + 3 * i, X, sizeof X);
    } else {
      g_grid_image[2 * i] = X[0] / X[2];
      g_grid_image[2 * i + 1] = X[1] / X[2];
    }
  }
  p.n = n;
  p.object_points = g_grid_M;
  p.image_kind = kind;
  p.image_points = g_grid_image;
  return p;
}

static void check_validation_problems(const fixture* f) {
  static double M[9], I[9];
  static full_result fr;
  pnp_problem_t p;
  pnp_options_t o;
  size_t k, i;
  char mention[64];
  const double denormal = 4.9406564584124654e-324;

  g_section = "validation: n per call";
  {
    const struct {
      size_t n;
      pnp_image_kind_t kind;
      const char* mentions;
    } counts[] = {{0, PNP_IMAGE_NORMALIZED, "got 0"},
                  {1, PNP_IMAGE_BEARINGS, "got 1"},
                  {2, PNP_IMAGE_PIXELS, "got 2"},
                  {PNP_MAX_SOLVE_POINTS + 1, PNP_IMAGE_NORMALIZED, "object_points has 4097 points"},
                  {PNP_MAX_SOLVE_POINTS + 1, PNP_IMAGE_BEARINGS, "use ransac"},
                  {PNP_MAX_POINTS + 1, PNP_IMAGE_NORMALIZED, "problem->n is 1000001"},
                  {(size_t)-1, PNP_IMAGE_BEARINGS, "problem->n"},
                  {PNP_MAX_DISTANCE_POINTS + 1, PNP_IMAGE_NONE, "PNP_IMAGE_NONE"}};
    for (k = 0; k < sizeof counts / sizeof counts[0]; ++k) {
      p = grid_problem(counts[k].n, counts[k].kind);
      p.intrinsics = f->K;
      if (counts[k].kind == PNP_IMAGE_NONE) p.distances = p.ray_angles = g_grid_M;
      expect_both(&p, NULL, PNP_ERR_INVALID_COUNT, "n", counts[k].mentions, __LINE__);
    }
    p = grid_problem(PNP_MAX_SOLVE_POINTS, PNP_IMAGE_NORMALIZED);
    memset(&fr.result, 0, sizeof fr.result); /* a size query */
    CHECK_STATUS(pnp_classify(&p, NULL, &fr.result), PNP_OK);
    CHECK(fr.result.configuration.n == PNP_MAX_SOLVE_POINTS, "classify n %zu", fr.result.configuration.n);
  }

  g_section = "validation: NaN and infinity in every array";
  {
    const double bad[] = {NAN, INFINITY, -INFINITY};
    const pnp_image_kind_t kinds[] = {PNP_IMAGE_NORMALIZED, PNP_IMAGE_PIXELS, PNP_IMAGE_BEARINGS};
    size_t b, kk, j;
    for (b = 0; b < 3; ++b)
      for (kk = 0; kk < 3; ++kk) {
        const size_t width = kinds[kk] == PNP_IMAGE_BEARINGS ? 3 : 2;
        for (i = 0; i < 3; ++i)
          for (j = 0; j < 3; ++j) {
            p = problem_of(f, kinds[kk]);
            memcpy(M, p.object_points, sizeof M);
            M[3 * i + j] = bad[b];
            p.object_points = M;
            snprintf(mention, sizeof mention, "object_points[%zu][%zu] is %s", i, j, b == 0 ? "NaN" : "infinite");
            expect_both(&p, NULL, PNP_ERR_NOT_FINITE, "object point", mention, __LINE__);
            if (j >= width) continue;
            p = problem_of(f, kinds[kk]);
            memcpy(I, p.image_points, sizeof(double) * 3 * width);
            I[width * i + j] = bad[b];
            p.image_points = I;
            snprintf(mention, sizeof mention, "%s[%zu][%zu]", width == 3 ? "bearings" : "image_points", i, j);
            expect_both(&p, NULL, PNP_ERR_NOT_FINITE, "image point", mention, __LINE__);
          }
      }
  }

  g_section = "validation: intrinsics";
  {
    const struct {
      size_t field; /* fx fy cx cy skew */
      double value;
      pnp_status_t status;
      const char* mentions;
    } cases[] = {{0, 0, PNP_ERR_INVALID_INTRINSICS, "intrinsics.fx is 0"},
                 {0, -800, PNP_ERR_INVALID_INTRINSICS, "intrinsics.fx is -800"},
                 {1, -1, PNP_ERR_INVALID_INTRINSICS, "intrinsics.fy"},
                 {0, NAN, PNP_ERR_NOT_FINITE, "intrinsics.fx"},
                 {1, INFINITY, PNP_ERR_NOT_FINITE, "intrinsics.fy"},
                 {0, 4.9406564584124654e-324, PNP_ERR_INVALID_INTRINSICS, "intrinsics.fx"},
                 {2, INFINITY, PNP_ERR_NOT_FINITE, "intrinsics.cx"},
                 {3, -INFINITY, PNP_ERR_NOT_FINITE, "intrinsics.cy"},
                 {4, NAN, PNP_ERR_NOT_FINITE, "intrinsics.skew"}};
    for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
      double* fields[5];
      p = problem_of(f, PNP_IMAGE_PIXELS);
      fields[0] = &p.intrinsics.fx;
      fields[1] = &p.intrinsics.fy;
      fields[2] = &p.intrinsics.cx;
      fields[3] = &p.intrinsics.cy;
      fields[4] = &p.intrinsics.skew;
      *fields[cases[k].field] = cases[k].value;
      expect_both(&p, NULL, cases[k].status, "intrinsics", cases[k].mentions, __LINE__);
    }
    /* det K = fx fy: no skew makes K singular. A denormal image coordinate is a number like any other. */
    p = problem_of(f, PNP_IMAGE_PIXELS);
    p.intrinsics.skew = 1e6;
    prepare(&fr);
    CHECK_STATUS(pnp_solve(&p, NULL, &fr.result), PNP_OK);
    p = problem_of(f, PNP_IMAGE_NORMALIZED);
    memcpy(I, f->normalized, sizeof f->normalized);
    I[0] = denormal;
    p.image_points = I;
    CHECK_STATUS(pnp_classify(&p, NULL, &fr.result), PNP_OK);
  }

  g_section = "validation: tolerance";
  {
    const double tolerances[] = {0, -0.0, -1e-9, NAN, INFINITY, 1};
    for (k = 0; k < sizeof tolerances / sizeof tolerances[0]; ++k) {
      p = problem_of(f, PNP_IMAGE_BEARINGS);
      pnp_options_default(&o);
      o.tolerance = tolerances[k];
      expect_both(&p, &o, PNP_ERR_INVALID_TOLERANCE, "tolerance", "tolerance is", __LINE__);
    }
  }

  g_section = "validation: duplicates, coincident and antipodal rays, zero bearing";
  {
    const struct {
      size_t a, b;
      double scale; /* bearings b = scale * a; 0: object point b = a */
      pnp_status_t status;
      const char* mentions;
    } cases[] = {{0, 1, 0, PNP_ERR_COINCIDENT_POINTS, "object_points[0] and object_points[1] coincide"},
                 {1, 2, 0, PNP_ERR_COINCIDENT_POINTS, "object_points[1] and object_points[2]"},
                 {0, 2, 1, PNP_ERR_COINCIDENT_RAYS, "bearings[0] and bearings[2] coincide"},
                 {1, 2, 3.5, PNP_ERR_COINCIDENT_RAYS, "bearings[1] and bearings[2] coincide"},
                 {0, 1, -2, PNP_ERR_COINCIDENT_RAYS, "antipodal"}};
    for (k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
      p = problem_of(f, PNP_IMAGE_BEARINGS);
      memcpy(M, f->M, sizeof M);
      memcpy(I, f->bearings, sizeof I);
      for (i = 0; i < 3; ++i) {
        if (cases[k].scale == 0) M[3 * cases[k].b + i] = M[3 * cases[k].a + i];
        else I[3 * cases[k].b + i] = cases[k].scale * I[3 * cases[k].a + i];
      }
      p.object_points = M;
      p.image_points = I;
      expect_both(&p, NULL, cases[k].status, "coincidence", cases[k].mentions, __LINE__);
    }
    for (i = 0; i < 3; ++i) {
      p = problem_of(f, PNP_IMAGE_BEARINGS);
      memcpy(I, f->bearings, sizeof I);
      I[3 * i] = I[3 * i + 1] = I[3 * i + 2] = 0;
      p.image_points = I;
      snprintf(mention, sizeof mention, "bearings[%zu] is the zero vector", i);
      expect_both(&p, NULL, PNP_ERR_INVALID_INPUT, "zero bearing", mention, __LINE__);
    }
  }

  g_section = "validation: buffers of capacity 0 and 1 with NULL arrays";
  p = problem_of(f, PNP_IMAGE_BEARINGS);
  memset(&fr.result, 0, sizeof fr.result);
  CHECK_STATUS(pnp_solve(&p, NULL, &fr.result), PNP_ERR_BUFFER_TOO_SMALL); /* capacity 0, NULL: a size query */
  CHECK(fr.result.rotation.count == 4 && fr.result.orthogonal.count == 8, "size query counts %zu %zu",
        fr.result.rotation.count, fr.result.orthogonal.count);
  CHECK(strstr(fr.result.message, "result->rotation needs 4") != NULL, "size query message \"%s\"", fr.result.message);
  memset(&fr.result, 0, sizeof fr.result);
  fr.result.orthogonal.capacity = 1;
  CHECK_STATUS(pnp_solve(&p, NULL, &fr.result), PNP_ERR_NULL_POINTER);
  CHECK(strstr(fr.result.message, "result->orthogonal.solutions is NULL") != NULL, "capacity 1: \"%s\"",
        fr.result.message);
  CHECK_STATUS(pnp_solve(&p, NULL, NULL), PNP_ERR_NULL_POINTER);
}

/* The calls without a message: conversions, rays, the fast P3P and its batch, the depth ratios, the atlas. */
static void check_validation_calls(const fixture* f) {
  double rays[9], depths[3], distances[3], R[36], t[12], out[9], out3[3], roots[4], coefficients[10];
  unsigned char counts[4];
  size_t count, rows, k;
  pnp_problem_t p;

  g_section = "validation: the conversions";
  rays_of(f, PNP_IMAGE_BEARINGS, rays);
  for (k = 0; k < 3; ++k) depths[k] = distances[k] = 2;
  {
    /* Each bad input in turn, for each conversion: which array, where, what value. */
    enum { RAYS, VALUES, POINTS, ROT, TRANS };
    const struct {
      int array;
      size_t index;
      double value;
      pnp_status_t status;
    } bad[] = {{RAYS, 4, NAN, PNP_ERR_NOT_FINITE},     {RAYS, 8, INFINITY, PNP_ERR_NOT_FINITE},
               {VALUES, 1, NAN, PNP_ERR_NOT_FINITE},   {VALUES, 2, -INFINITY, PNP_ERR_NOT_FINITE},
               {POINTS, 0, NAN, PNP_ERR_NOT_FINITE},   {ROT, 5, NAN, PNP_ERR_NOT_FINITE},
               {TRANS, 2, INFINITY, PNP_ERR_NOT_FINITE}};
    for (k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
      double r[9], v[3], m[9], rr[9], tt[3];
      pnp_status_t s1, s2, s3, s4;
      memcpy(r, rays, sizeof r);
      memcpy(v, depths, sizeof v);
      memcpy(m, f->M, sizeof m);
      memcpy(rr, f->R, sizeof rr);
      memcpy(tt, f->t, sizeof tt);
      if (bad[k].array == RAYS) r[bad[k].index] = bad[k].value;
      if (bad[k].array == VALUES) v[bad[k].index] = bad[k].value;
      if (bad[k].array == POINTS) m[bad[k].index] = bad[k].value;
      if (bad[k].array == ROT) rr[bad[k].index] = bad[k].value;
      if (bad[k].array == TRANS) tt[bad[k].index] = bad[k].value;
      s1 = pnp_distances_from_depths(3, r, v, out3);
      s2 = pnp_depths_from_distances(3, r, v, out3);
      s3 = pnp_depths_from_pose(3, m, r, rr, tt, out3);
      s4 = pnp_pose_from_depths(3, m, r, v, out, out3);
      if (bad[k].array == RAYS || bad[k].array == VALUES) {
        CHECK(s1 == bad[k].status && s2 == bad[k].status, "case %zu: distances_from_depths %s, depths_from_distances %s",
              k, pnp_status_name(s1), pnp_status_name(s2));
        CHECK(s4 == bad[k].status, "case %zu: pose_from_depths %s", k, pnp_status_name(s4));
      }
      if (bad[k].array != VALUES)
        CHECK(s3 == bad[k].status, "case %zu: depths_from_pose %s", k, pnp_status_name(s3));
    }
    /* A zero ray where the call divides by |m_i|; n = 0 converts nothing; n beyond the limit. */
    memcpy(out, rays, sizeof out);
    out[3] = out[4] = out[5] = 0;
    CHECK_STATUS(pnp_depths_from_distances(3, out, distances, out3), PNP_ERR_INVALID_INPUT);
    CHECK_STATUS(pnp_depths_from_pose(3, f->M, out, f->R, f->t, out3), PNP_ERR_INVALID_INPUT);
    CHECK_STATUS(pnp_distances_from_depths(3, out, depths, out3), PNP_OK); /* |x| |0| = 0 is defined */
    CHECK_STATUS(pnp_distances_from_depths(0, rays, depths, out3), PNP_OK);
    CHECK_STATUS(pnp_distances_from_depths(PNP_MAX_POINTS + 1, rays, depths, out3), PNP_ERR_INVALID_COUNT);
    CHECK_STATUS(pnp_depths_from_distances(3, rays, NULL, out3), PNP_ERR_NULL_POINTER);
    CHECK_STATUS(pnp_pose_from_depths(2, f->M, rays, depths, out, out3), PNP_ERR_INVALID_COUNT);
    /* The mirror: NaN, and a collinear triangle (no plane). */
    memcpy(out, f->M, sizeof out);
    out[7] = NAN;
    CHECK_STATUS(pnp_mirror_pose(out, f->R, f->t, R, t), PNP_ERR_NOT_FINITE);
    for (k = 0; k < 3; ++k) out[6 + k] = 2 * f->M[3 + k] - f->M[k];
    CHECK_STATUS(pnp_mirror_pose(out, f->R, f->t, R, t), PNP_ERR_DEGENERATE_CONFIGURATION);
    CHECK_STATUS(pnp_mirror_pose(f->M, f->R, f->t, R, NULL), PNP_ERR_NULL_POINTER);
  }

  g_section = "validation: pnp_rays";
  p = grid_problem(GRID_N, PNP_IMAGE_NORMALIZED); /* beyond PNP_MAX_SOLVE_POINTS: the rays are O(n) */
  {
    static double many[3 * GRID_N];
    CHECK_STATUS(pnp_rays(&p, many, 3 * GRID_N), PNP_OK);
    CHECK(many[3 * 4999 + 2] == 1, "ray 4999 z %g", many[3 * 4999 + 2]);
    CHECK_STATUS(pnp_rays(&p, many, 3 * GRID_N - 1), PNP_ERR_BUFFER_TOO_SMALL);
    CHECK_STATUS(pnp_rays(&p, NULL, 0), PNP_ERR_NULL_POINTER);
    p.n = 2;
    CHECK_STATUS(pnp_rays(&p, many, 3 * GRID_N), PNP_ERR_INVALID_COUNT);
    p.n = PNP_MAX_POINTS + 1;
    CHECK_STATUS(pnp_rays(&p, many, 3 * GRID_N), PNP_ERR_INVALID_COUNT);
    p = grid_problem(3, PNP_IMAGE_NORMALIZED);
    g_grid_image[3] = NAN;
    CHECK_STATUS(pnp_rays(&p, many, 9), PNP_ERR_NOT_FINITE);
  }

  g_section = "validation: pnp_p3p and pnp_p3p_batch";
  {
    const struct {
      size_t index; /* into the 18 doubles: M then bearings */
      double value; /* NAN, INFINITY, or 0 for a zero bearing (bearing index) */
      pnp_status_t status;
    } bad[] = {{1, NAN, PNP_ERR_NOT_FINITE}, {11, INFINITY, PNP_ERR_NOT_FINITE}, {12, 0, PNP_ERR_INVALID_INPUT}};
    double in[18];
    for (k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
      memcpy(in, f->M, sizeof f->M);
      memcpy(in + 9, f->bearings, sizeof f->bearings);
      if (bad[k].value == 0) in[bad[k].index] = in[bad[k].index + 1] = in[bad[k].index + 2] = 0;
      else in[bad[k].index] = bad[k].value;
      count = 7;
      CHECK_STATUS(pnp_p3p(in, in + 9, R, t, &count), bad[k].status);
      CHECK(count == 0, "case %zu: count %zu", k, count);
    }
    memcpy(in, f->M, sizeof f->M);
    memcpy(in + 9, f->bearings, sizeof f->bearings);
    for (k = 0; k < 3; ++k) in[9 + 6 + k] = -in[9 + k]; /* m3 = -m1 */
    CHECK_STATUS(pnp_p3p(in, in + 9, R, t, &count), PNP_ERR_COINCIDENT_RAYS);
    for (k = 0; k < 3; ++k) in[3 + k] = in[k]; /* M2 = M1 */
    CHECK_STATUS(pnp_p3p(in, in + 9, R, t, &count), PNP_ERR_COINCIDENT_POINTS);
    CHECK_STATUS(pnp_p3p_batch(0, NULL, NULL, NULL, NULL, NULL, 1), PNP_OK);
    CHECK_STATUS(pnp_p3p_batch(PNP_P3P_MAX_BATCH + 1, f->M, f->bearings, R, t, counts, 1), PNP_ERR_INVALID_COUNT);
    CHECK_STATUS(pnp_p3p_batch((size_t)-1, f->M, f->bearings, R, t, counts, 1), PNP_ERR_INVALID_COUNT);
    CHECK_STATUS(pnp_p3p_batch(1, f->M, f->bearings, R, t, NULL, 1), PNP_ERR_NULL_POINTER);
  }

  g_section = "validation: the depth ratios";
  memset(coefficients, 0, sizeof coefficients);
  coefficients[0] = -1;
  coefficients[2] = 1; /* y^2 - 1 */
  coefficients[5] = -1;
  coefficients[6] = 1; /* y - 1 */
  {
    const pnp_status_t st = pnp_common_depth_ratios(coefficients, 2, NULL, 0, &count); /* a size query */
    CHECK((st == PNP_OK && count == 0) || (st == PNP_ERR_BUFFER_TOO_SMALL && count >= 1 && count <= 4),
          "size query: %s, count %zu", pnp_status_name(st), count);
  }
  CHECK_STATUS(pnp_common_depth_ratios(coefficients, 2, roots, 4, &count), PNP_OK);
  coefficients[7] = NAN;
  CHECK_STATUS(pnp_common_depth_ratios(coefficients, 2, roots, 4, &count), PNP_ERR_NOT_FINITE);
  coefficients[7] = 0;
  CHECK_STATUS(pnp_common_depth_ratios(coefficients, PNP_MAX_POINTS + 1, roots, 4, &count), PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_common_depth_ratios(NULL, 2, roots, 4, &count), PNP_ERR_NULL_POINTER);
  CHECK_STATUS(pnp_common_depth_ratios(coefficients, 2, NULL, 1, &count), PNP_ERR_NULL_POINTER);
  p = grid_problem(1416, PNP_IMAGE_NORMALIZED); /* (n-1)(n-2)/2 = 1000405 rows */
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, NULL, NULL, 0, &rows), PNP_ERR_INVALID_COUNT);
  p = grid_problem(3, PNP_IMAGE_NORMALIZED);
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, NULL, NULL, 0, &rows), PNP_ERR_INVALID_COUNT);
  CHECK_STATUS(pnp_depth_ratio_quartics(&p, NULL, NULL, 0, NULL), PNP_ERR_NULL_POINTER);

  g_section = "validation: the atlas";
  {
    const double origin[3] = {-2, -2, 2}, su[3] = {1, 0, 0}, sv[3] = {0, 1, 0}, bad_origin[3] = {0, NAN, 2};
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, 1e-9, NULL, 0), PNP_ERR_BUFFER_TOO_SMALL);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, 1e-9, NULL, 1), PNP_ERR_NULL_POINTER);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, 1e-9, counts, 3), PNP_ERR_BUFFER_TOO_SMALL);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, 1e-9, counts, 4), PNP_OK);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 0, 2, 1e-9, counts, 4), PNP_ERR_INVALID_COUNT);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, PNP_MAX_ATLAS_SIDE + 1, 1, 1e-9, counts, 4),
                 PNP_ERR_INVALID_COUNT);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, bad_origin, su, sv, 2, 2, 1e-9, counts, 4), PNP_ERR_NOT_FINITE);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, NAN, counts, 4), PNP_ERR_INVALID_TOLERANCE);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, 0, counts, 4), PNP_ERR_INVALID_TOLERANCE);
    CHECK_STATUS(pnp_solution_count_atlas(f->M, origin, su, sv, 2, 2, 1, counts, 4), PNP_ERR_INVALID_TOLERANCE);
  }
}

/* The known gap of issue 6: NULL options used threshold 2 for every kind, 2 normalized units or 2 rad,
 * which takes every point. Now the default follows the kind. */
static void check_validation_ransac(void) {
  ransac_scene s;
  pnp_problem_t p;
  pnp_ransac_options_t o, kind_default;
  pnp_ransac_result_t r;
  unsigned char mask[RANSAC_N];
  size_t k, i;
  const pnp_image_kind_t kinds[] = {PNP_IMAGE_PIXELS, PNP_IMAGE_NORMALIZED, PNP_IMAGE_BEARINGS};
  const double thresholds[] = {PNP_RANSAC_THRESHOLD_PX, PNP_RANSAC_THRESHOLD_NORMALIZED, PNP_RANSAC_THRESHOLD_NORMALIZED};

  g_section = "validation: ransac defaults per image kind";
  CHECK(PNP_RANSAC_THRESHOLD_PX == 2.0 && PNP_RANSAC_THRESHOLD_NORMALIZED == 0.0025, "%s", "default thresholds");
  for (k = 0; k < 3; ++k) {
    size_t wrong = 0;
    CHECK_STATUS(pnp_ransac_options_for_kind(kinds[k], &kind_default), PNP_OK);
    CHECK(kind_default.threshold == thresholds[k] && kind_default.confidence == 0.999 &&
              kind_default.max_iterations == 10000 && kind_default.seed == 0,
          "kind %d: threshold %g", (int)kinds[k], kind_default.threshold);
    make_ransac_scene(&s, kinds[k]);
    p = ransac_problem(&s);
    memset(mask, 0xEE, sizeof mask);
    CHECK_STATUS(pnp_ransac(&p, NULL, &r, mask), PNP_OK);
    for (i = 0; i < RANSAC_N; ++i) wrong += (size_t)(mask[i] != !is_outlier(i));
    CHECK(wrong == 0 && r.inlier_count == RANSAC_N - RANSAC_N / 4, "kind %d, NULL options: %zu inliers, %zu wrong",
          (int)kinds[k], r.inlier_count, wrong);
    /* The pixel default of pnp_ransac_options_default, 2, on the other kinds: the trap NULL now avoids. */
    if (kinds[k] != PNP_IMAGE_PIXELS) {
      pnp_ransac_options_default(&o);
      if (pnp_ransac(&p, &o, &r, mask) == PNP_OK)
        CHECK(r.inlier_count > RANSAC_N - RANSAC_N / 4, "kind %d, threshold 2: %zu inliers", (int)kinds[k],
              r.inlier_count);
    }
  }
  CHECK_STATUS(pnp_ransac_options_for_kind(PNP_IMAGE_NONE, &o), PNP_ERR_INVALID_INPUT);
  CHECK_STATUS(pnp_ransac_options_for_kind((pnp_image_kind_t)9, &o), PNP_ERR_INVALID_INPUT);
  CHECK_STATUS(pnp_ransac_options_for_kind(PNP_IMAGE_PIXELS, NULL), PNP_ERR_NULL_POINTER);

  g_section = "validation: ransac options out of range";
  {
    const struct {
      pnp_image_kind_t kind;
      double threshold, confidence;
      size_t max_iterations;
      const char* mentions;
    } bad[] = {{PNP_IMAGE_BEARINGS, 3.2, 0.999, 100, "below pi"},
               {PNP_IMAGE_BEARINGS, 0, 0.999, 100, "threshold is 0"},
               {PNP_IMAGE_NORMALIZED, -1e-3, 0.999, 100, "threshold is -0.001"},
               {PNP_IMAGE_NORMALIZED, 0.0025, NAN, 100, "confidence is nan"},
               {PNP_IMAGE_PIXELS, 2, 1.5, 100, "confidence is 1.5"},
               {PNP_IMAGE_PIXELS, 2, 0.999, 0, "max_iterations is 0"}};
    for (k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
      make_ransac_scene(&s, bad[k].kind);
      p = ransac_problem(&s);
      CHECK_STATUS(pnp_ransac_options_for_kind(bad[k].kind, &o), PNP_OK);
      o.threshold = bad[k].threshold;
      o.confidence = bad[k].confidence;
      o.max_iterations = bad[k].max_iterations;
      CHECK_STATUS(pnp_ransac(&p, &o, &r, NULL), PNP_ERR_INVALID_INPUT);
      CHECK(strstr(r.message, bad[k].mentions) != NULL, "case %zu: message \"%s\" lacks \"%s\"", k, r.message,
            bad[k].mentions);
    }
    make_ransac_scene(&s, PNP_IMAGE_PIXELS);
    p = ransac_problem(&s);
    p.n = PNP_MAX_POINTS + 1;
    CHECK_STATUS(pnp_ransac(&p, NULL, &r, NULL), PNP_ERR_INVALID_COUNT);
    CHECK(strstr(r.message, "problem->n") != NULL, "n too large: \"%s\"", r.message);
    p.n = RANSAC_N;
    s.M[3 * 5 + 1] = NAN;
    CHECK_STATUS(pnp_ransac(&p, NULL, &r, NULL), PNP_ERR_NOT_FINITE);
    CHECK(strstr(r.message, "object_points[5][1] is NaN") != NULL, "NaN: \"%s\"", r.message);
  }
}

int main(void) {
  fixture f;
  make_equilateral(&f);
  check_strings();
  check_equilateral_solutions(&f, PNP_IMAGE_BEARINGS, "equilateral, bearings");
  check_equilateral_solutions(&f, PNP_IMAGE_NORMALIZED, "equilateral, normalized");
  check_equilateral_solutions(&f, PNP_IMAGE_PIXELS, "equilateral, pixels");
  check_distance_problem(&f);
  check_classify(&f);
  check_buffers(&f);
  check_bad_input(&f);
  check_conversions(&f);
  check_theorem3();
  check_ten_points(PNP_IMAGE_NORMALIZED, "10 points, normalized");
  check_ten_points(PNP_IMAGE_PIXELS, "10 points, pixels");
  check_coplanar();
  check_collinear_family();
  check_depth_ratios();
  check_mirror_pair(&f);
  check_atlas();
  check_ransac();
  check_p3p_fast();
  check_validation_problems(&f);
  check_validation_calls(&f);
  check_validation_ransac();
  printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed == 0 ? 0 : 1;
}
