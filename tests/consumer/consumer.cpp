// An installed pnpkit, used from C++ through pnpkit::static: the P3P problem of consumer.c,
// solved with the C++ API. Exit status 0 when one Def 2 solution is the camera.
#include <pnpkit/pnpkit.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstdio>

// The library is built with it, and the C++ API's Eigen types must match (the target says so).
#ifndef EIGEN_DONT_VECTORIZE
#error "pnpkit::static must carry EIGEN_DONT_VECTORIZE to its users"
#endif

int main() {
  const pnpkit::Mat3 R = Eigen::AngleAxisd(0.3, pnpkit::Vec3::UnitZ()).toRotationMatrix();
  const pnpkit::Vec3 t(0.2, -0.1, 6);
  pnpkit::Problem problem;
  problem.object_points = {{0, 0, 0}, {1, 0, 0.2}, {0.1, 1.2, -0.3}};
  for (const pnpkit::Vec3& M : problem.object_points) problem.image_points.push_back((R * M + t).hnormalized());

  const auto outcome = pnpkit::solve(problem);
  if (!outcome.ok()) {
    std::fprintf(stderr, "consumer_cpp: solve: %s: %s\n", pnpkit::status_name(outcome.error.status),
                 outcome.error.message.c_str());
    return 1;
  }
  bool found = false;
  for (const pnpkit::PoseSolution& s : outcome.value.rotation.solutions) {
    const double err = std::max((s.R - R).cwiseAbs().maxCoeff(), (s.t - t).cwiseAbs().maxCoeff());
    std::printf("solution: largest difference from the camera %.3g\n", err);
    found = found || err < 1e-9;
  }
  std::printf("consumer_cpp: %s\n", found ? "ok" : "FAILED");
  return found ? 0 : 1;
}
