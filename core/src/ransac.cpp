// RANSAC on P3P samples with local optimization (see ransac.hpp).
#include "ransac.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "geometry.hpp"
#include "normalize.hpp"
#include "p3p_depth_ratio.hpp"
#include "refine_pose.hpp"

namespace pnpkit {

namespace robust {

int uniform_index(std::mt19937_64& engine, int n) {
  const auto range = static_cast<std::uint64_t>(n);
  const std::uint64_t skip = (std::uint64_t{0} - range) % range;  // 2^64 mod n, in wrapping arithmetic
  std::uint64_t x = engine();
  while (x < skip) x = engine();
  return static_cast<int>(x % range);
}

double samples_needed(double inlier_ratio, double confidence) {
  const double w2 = inlier_ratio * inlier_ratio;
  return std::log(1 - confidence) / std::log1p(-(w2 * w2));  // log1p keeps the digits of a small w^4
}

ReprojectionError::ReprojectionError(const Normalized& p) : p_(&p) {
  if (p.image_kind == ImageKind::pixels) A_ << p.intrinsics.fx, p.intrinsics.skew, 0, p.intrinsics.fy;
}

double ReprojectionError::operator()(int i, const Pose& pose) const {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const Vec3 X = pose.R * p_->object_points[i] + pose.t;
  if (p_->image_kind == ImageKind::bearings)
    return X.squaredNorm() > 0 ? geometry::angle_between(p_->bearings[i], X) : kNever;
  if (!(X.z() > 0)) return kNever;
  const Vec3& m = p_->rays[i];
  return (A_ * Eigen::Vector2d(X.x() / X.z() - m.x() / m.z(), X.y() / X.z() - m.y() / m.z())).norm();
}

}  // namespace robust

namespace {

// Local optimization stops after this many refinements even if the inlier set still changes; it
// settles in two or three.
constexpr int kLocalSteps = 8;

Error invalid_option(const char* field, double value, const char* requirement) {
  std::ostringstream os;
  os.precision(17);
  os << "ransac " << field << " is " << value << "; it must be " << requirement;
  return {Status::invalid_input, os.str()};
}

Error check_options(const RansacOptions& o, ImageKind kind) {
  if (!(o.threshold > 0) || !std::isfinite(o.threshold))
    return invalid_option("threshold", o.threshold,
                          "a positive finite number (pixels with intrinsics, normalized image units without, radians "
                          "for bearings)");
  // An angle of pi or more admits every point, in front of the camera or behind it.
  if (kind == ImageKind::bearings && !(o.threshold < M_PI))
    return invalid_option("threshold", o.threshold, "below pi: for bearings it is an angle in radians");
  if (!(o.confidence > 0 && o.confidence < 1)) return invalid_option("confidence", o.confidence, "in (0, 1)");
  if (o.max_iterations < 1) return invalid_option("max_iterations", o.max_iterations, "at least 1");
  return {};
}

// Three distinct points and a fourth one, the test point, uniformly among n >= 4.
std::array<int, 4> draw_sample(std::mt19937_64& engine, int n) {
  std::array<int, 4> s{};
  for (auto k = s.begin(); k != s.end(); ++k) {
    do *k = robust::uniform_index(engine, n);
    while (std::find(s.begin(), k, *k) != k);
  }
  return s;
}

// The poses of the sample s[0..2] by P3P (2.1) and (3.5); none for a degenerate sample.
int sample_poses(const Normalized& p, const std::array<int, 4>& s, double tolerance, std::array<Pose, 4>& poses) {
  const Vec3 &Ma = p.object_points[s[0]], &Mb = p.object_points[s[1]], &Mc = p.object_points[s[2]];
  const Vec3 &ba = p.bearings[s[0]], &bb = p.bearings[s[1]], &bc = p.bearings[s[2]];
  Mat3 object_frame;
  if (geometry::collinearity(Ma, Mb, Mc) < robust::kMinShape || !(std::abs(ba.dot(bb.cross(bc))) > tolerance) ||
      !geometry::triangle_frame(Ma, Mb, Mc, object_frame))
    return 0;
  const p3p::DistanceSolutions found = p3p::solve_distances(
      p3p::triple_from_bearings({ba, bb, bc}, (Ma - Mb).norm(), (Ma - Mc).norm(), (Mb - Mc).norm()), tolerance);
  int count = 0;
  for (int k = 0; k < found.count; ++k) {
    const Eigen::Vector3d& X = found.X[k];
    Pose& pose = poses[count];
    if (geometry::triangle_motion(object_frame, Ma, X[0] * ba, X[1] * bb, X[2] * bc, pose.R, pose.t) &&
        pose.R.allFinite() && pose.t.allFinite())
      ++count;
  }
  return count;
}

// A pose and its inliers, ascending.
struct Hypothesis {
  Pose pose;
  std::vector<int> inliers;
};

// The inlier test and the refinement on a subset, with storage reused across hypotheses.
class Consensus {
 public:
  Consensus(const Normalized& p, double threshold) : p_(p), error_(p), threshold_(threshold) {
    subset_.has_points = true;
    subset_.image_kind = p.image_kind;
    subset_.intrinsics = p.intrinsics;
    for (std::vector<Vec3>* v : {&subset_.object_points, &subset_.rays, &subset_.bearings}) v->reserve(p.n);
    scratch_.reserve(p.n);
  }

  bool inlier(int i, const Pose& pose) const { return error_(i, pose) <= threshold_; }

  void inliers_of(const Pose& pose, std::vector<int>& out) const {
    out.clear();
    for (int i = 0; i < p_.n; ++i)
      if (inlier(i, pose)) out.push_back(i);
  }

  // refine_pose on the points in index only.
  refine::Refined refine_on(const std::vector<int>& index, const Pose& start) {
    subset_.n = static_cast<int>(index.size());
    subset_.object_points.clear();
    subset_.rays.clear();
    subset_.bearings.clear();
    for (int i : index) {
      subset_.object_points.push_back(p_.object_points[i]);
      subset_.rays.push_back(p_.rays[i]);
      subset_.bearings.push_back(p_.bearings[i]);
    }
    return refine::refine_pose(subset_, start);
  }

  // Refines h on its inliers and takes the refined pose with its own inliers, until the set no
  // longer changes; a refinement that loses inliers is not taken.
  void optimize_locally(Hypothesis& h) {
    for (int step = 0; step < kLocalSteps; ++step) {
      const Pose refined = refine_on(h.inliers, h.pose).pose;
      inliers_of(refined, scratch_);
      if (scratch_.size() < h.inliers.size()) return;
      h.pose = refined;
      const bool settled = scratch_ == h.inliers;
      std::swap(h.inliers, scratch_);
      if (settled) return;
    }
  }

 private:
  const Normalized& p_;
  const robust::ReprojectionError error_;
  const double threshold_;
  Normalized subset_;
  std::vector<int> scratch_;
};

}  // namespace

Outcome<RansacResult> ransac(const Normalized& p, const RansacOptions& options, const Options& solve_options) {
  using O = Outcome<RansacResult>;
  if (Error e = check_options(options, p.image_kind); e.status != Status::ok) return O::failure(e.status, e.message);
  if (!p.has_points)
    return O::failure(Status::invalid_input,
                      "ransac needs object_points and an image side: a distance problem (distances and ray_angles) "
                      "has no poses to sample");
  if (p.n < 4)
    return O::failure(Status::invalid_count, "ransac needs at least 4 points (3 for each sample, and more to test it "
                                             "on); got " + std::to_string(p.n));
  const auto n = static_cast<std::size_t>(p.n);
  if (p.object_points.size() != n || p.rays.size() != n || p.bearings.size() != n)
    return O::failure(Status::invalid_input, "the normalized problem lacks points, rays or bearings: build it with normalize()");

  std::mt19937_64 engine(options.seed);
  Consensus consensus(p, options.threshold);
  Hypothesis best, trial;
  best.inliers.reserve(n);
  trial.inliers.reserve(n);
  std::array<Pose, 4> poses;
  int iterations = 0, degenerate = 0;
  double needed = options.max_iterations;
  while (iterations < needed) {
    ++iterations;
    const std::array<int, 4> s = draw_sample(engine, p.n);
    const int count = sample_poses(p, s, solve_options.tolerance, poses);
    degenerate += count == 0;
    for (int k = 0; k < count; ++k) {
      if (!consensus.inlier(s[3], poses[k])) continue;
      consensus.inliers_of(poses[k], trial.inliers);
      if (trial.inliers.size() <= best.inliers.size()) continue;
      trial.pose = poses[k];
      consensus.optimize_locally(trial);
      std::swap(best, trial);
      needed = std::min<double>(options.max_iterations,
                                robust::samples_needed(static_cast<double>(best.inliers.size()) / p.n, options.confidence));
    }
  }
  if (best.inliers.empty())
    return O::failure(Status::degenerate_configuration,
                      degenerate == iterations
                          ? "ransac: all " + std::to_string(iterations) +
                                " samples drawn were degenerate (nearly collinear control points, or rays that span no "
                                "volume)"
                          : "ransac: no pose from " + std::to_string(iterations) +
                                " samples fits its test point within the threshold: raise threshold or max_iterations");

  const refine::Refined refined = consensus.refine_on(best.inliers, best.pose);
  RansacResult r;
  r.pose = refined.pose;
  r.center = -(refined.pose.R.transpose() * refined.pose.t);
  r.inliers = std::move(best.inliers);
  r.iterations = iterations;
  r.residual = refined.residual;
  if (p.image_kind == ImageKind::pixels) r.rms_px = std::sqrt(refined.cost / static_cast<double>(r.inliers.size()));
  return O{std::move(r), {}};
}

RansacOptions ransac_options_for(ImageKind kind) {
  RansacOptions o;
  o.threshold = kind == ImageKind::pixels ? kRansacThresholdPx : kRansacThresholdNormalized;
  return o;
}

Outcome<RansacResult> ransac(const Problem& problem, const RansacOptions& options, const Options& solve_options) {
  // The options first, so that a bad option is named whatever the points are.
  if (Error e = check_options(options, problem.image_kind); e.status != Status::ok)
    return Outcome<RansacResult>::failure(e.status, e.message);
  const Outcome<Normalized> p = detail::normalize_rays(problem, solve_options);
  if (!p.ok()) return Outcome<RansacResult>::failure(p.error.status, p.error.message);
  return ransac(p.value, options, solve_options);
}

}  // namespace pnpkit
