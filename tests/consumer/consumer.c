/* An installed pnpkit, used from C: scripts/consumer-test.sh builds this file against the
 * installed tree (find_package and pkg-config) and runs it.
 *
 * It poses a P3P problem from a known camera, solves it through the C ABI and checks that one
 * Def 2 solution is that camera. Exit status 0 when every check passes. */
#include <pnpkit/pnpkit.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

static int failures = 0;

static void check(int ok, const char* what) {
  if (!ok) {
    fprintf(stderr, "consumer: FAILED: %s\n", what);
    ++failures;
  }
}

int main(void) {
  /* The camera: a rotation of 0.3 rad about z, then the object 6 units in front. */
  const double c = cos(0.3), s = sin(0.3);
  const double R[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  const double t[3] = {0.2, -0.1, 6};
  const double M[9] = {0, 0, 0, 1, 0, 0.2, 0.1, 1.2, -0.3};
  double image[6];
  pnp_problem_t problem;
  pnp_solution_t solutions[PNP_MAX_SOLUTIONS];
  pnp_result_t result;
  pnp_options_t options;
  pnp_status_t status;
  size_t i, k;
  int found = 0;

  printf("pnpkit %s (header %s)\n", pnp_version(), PNP_VERSION_STRING);
  check(strcmp(pnp_version(), PNP_VERSION_STRING) == 0, "pnp_version() == PNP_VERSION_STRING");

  for (i = 0; i < 3; ++i) { /* normalized image point of R M_i + t */
    double X[3];
    for (k = 0; k < 3; ++k)
      X[k] = R[3 * k] * M[3 * i] + R[3 * k + 1] * M[3 * i + 1] + R[3 * k + 2] * M[3 * i + 2] + t[k];
    image[2 * i] = X[0] / X[2];
    image[2 * i + 1] = X[1] / X[2];
  }

  memset(&problem, 0, sizeof problem);
  problem.n = 3;
  problem.object_points = M;
  problem.image_kind = PNP_IMAGE_NORMALIZED;
  problem.image_points = image;
  pnp_options_default(&options);
  options.definitions = PNP_DEF_ROTATION;
  memset(&result, 0, sizeof result);
  result.rotation.solutions = solutions;
  result.rotation.capacity = PNP_MAX_SOLUTIONS;

  status = pnp_solve(&problem, &options, &result);
  if (status != PNP_OK) fprintf(stderr, "consumer: pnp_solve: %s: %s\n", pnp_status_string(status), result.message);
  check(status == PNP_OK, "pnp_solve returns PNP_OK");
  check(result.rotation.count >= 1 && result.rotation.count <= 4, "1 to 4 rotation solutions");

  for (k = 0; k < result.rotation.count && status == PNP_OK; ++k) {
    double err = 0;
    for (i = 0; i < 9; ++i) err = fmax(err, fabs(solutions[k].R[i] - R[i]));
    for (i = 0; i < 3; ++i) err = fmax(err, fabs(solutions[k].t[i] - t[i]));
    printf("solution %zu: largest difference from the camera %.3g\n", k, err);
    if (err < 1e-9) found = 1;
  }
  check(found, "one solution is the camera, to 1e-9");

  printf("consumer: %s\n", failures == 0 ? "ok" : "FAILED");
  return failures == 0 ? 0 : 1;
}
