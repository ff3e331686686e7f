// OpenCV glue shared by the benchmarks that compare with it (only with PNPKIT_HAVE_OPENCV): the
// problem in OpenCV's types, and an OpenCV pose (rvec, tvec) back in pnpkit's.
#ifndef PNPKIT_BENCH_OPENCV_HPP
#define PNPKIT_BENCH_OPENCV_HPP

#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "pnpkit/pnpkit.hpp"

namespace pnpkit::bench {

struct CvInput {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  cv::Mat K, dist;  // zero distortion
};

inline CvInput to_cv(const std::vector<Vec3>& object_points, const std::vector<Vec2>& pixels, const Intrinsics& k) {
  CvInput in;
  for (const Vec3& M : object_points) in.object.emplace_back(M.x(), M.y(), M.z());
  for (const Vec2& p : pixels) in.image.emplace_back(p.x(), p.y());
  in.K = (cv::Mat_<double>(3, 3) << k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  in.dist = cv::Mat::zeros(4, 1, CV_64F);
  return in;
}

// False when OpenCV gave no 3-vector pose.
inline bool from_cv(cv::Mat rvec, cv::Mat tvec, Mat3& R, Vec3& t) {
  if (rvec.total() != 3 || tvec.total() != 3) return false;
  cv::Mat rmat;
  rvec.convertTo(rvec, CV_64F);
  tvec.convertTo(tvec, CV_64F);
  cv::Rodrigues(rvec, rmat);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = rmat.at<double>(i, j);
  t = Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  return true;
}

}  // namespace pnpkit::bench

#endif
