// A search for P4P problems with 5 solutions under Def 3 (equivalently Def 1, Theorem 2): the
// bound of Theorem 4, which Hu & Wu (2002) showed is attained for non-coplanar points.
//
// By Result 3 and Fig. 6, 5 solutions need a surviving mirror pair (O, O') with M4 on the line
// O O' (between the two centres, so that both see it in front), plus 3 more of the 8 P3P Def 3
// candidates of the triple M1 M2 M3 that also fit M4. Each extra candidate (R_j, t_j) must map M4
// onto the ray m4, the vanishing direction of the plane's normal seen by the pair: 2 equations.
//
// Parametrization (6 numbers): the triangle M1 = 0, M2 = (1, 0, 0), M3 = (a, b, 0) with b > 0; the
// optical centre O = G + (dx, dy, h), G the triangle's orthocentre (Theorem 3's four-solution
// region is dx = dy = 0 with h large enough); and lambda in (0, 1), M4 = O + lambda (O' - O).
// The camera looks straight down the normal (R = diag(1, -1, -1)), so the bearings are exact.
//
// Objective for "pair + K": the candidates come from pnpkit::solve on the triple (n = 3); for each
// of the other three pairs take the smaller squared ray-angle misfit of M4 of its two members,
// and sum the K smallest of those. Nelder-Mead from seeded random starts, then a Levenberg-Marquardt
// polish of the K chosen candidates' tangent-plane misfits (2 per candidate) to full precision.
// Each polished configuration is scored by how many of the 8 candidates fit all four points
// within 1e-9 rad (ray angle, recomputed here, with positive depth).
//
// What the search finds, and why (checked at the end of every run on random triangles): every
// 5-solution configuration it converges to has O exactly over the orthocentre G (O = G + h n),
// with M4 = G + w n, w = -+ Pi / h, where Pi = (G - C_k).(M_k - G) is the power of the
// orthocentre along the altitudes M_k C_k, the same for k = 1, 2, 3 (a classical identity). In
// Theorem 3's construction the other three solutions are the triangle swung about each side
// C_k-line by phi_k, tan(phi_k / 2) = (r_k - g_k) / h (r_k = |C_k M_k|, g_k the signed |C_k G|). In
// the plane through the altitude and the normal, that rotation maps M4 = (g_k, w) to its mirror
// (g_k, -w), which is on the ray of m4, iff w = -g_k (r_k - g_k) / h = -Pi / h; and maps the mirror
// to M4 (the Def 3 twin fits) iff w = +Pi / h. So w = -Pi/h gives the pair + the three swings
// (4 rotations + 1 reflection), w = +Pi/h the pair + the three swings' mirrors. M4 lies between O
// and O' iff |w| < h, i.e. h^2 > |Pi|; with Theorem 3's h^2 > max_k (r_k^2 - g_k^2) for four P3P
// solutions, that is all it takes, for any triangle without a right angle.
//
// Usage: pnpkit_p4p_five_search [restarts] [seed] [output.jsonl]
//   Writes the best verified 5-solution configuration, if any, to the output file as one JSON
//   problem line (object_points and bearings, 17 significant digits, id "p4p-five-solutions").
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "generators.hpp"
#include "pnpkit/pnpkit.hpp"

namespace {

using namespace pnpkit;
using Params = Eigen::Matrix<double, 6, 1>;  // a, b, dx, dy, h, lambda

constexpr double kFit = 1e-9;  // the solver's default tolerance: a candidate fits M_i within this angle

double angle_of(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// The orthocentre of a triangle in z = 0: intersection of the altitudes from M1 and M2.
Vec3 orthocentre(const std::array<Vec3, 3>& M) {
  const Vec3 a = M[1] - M[0], b = M[2] - M[0], c = M[2] - M[1];
  Eigen::Matrix2d A;
  A << a.dot(c), b.dot(c), a.dot(b), b.dot(b);
  const Eigen::Vector2d ab = A.lu().solve(Eigen::Vector2d(0, a.dot(b)));
  return M[0] + ab[0] * a + ab[1] * b;
}

struct Scene {
  std::array<Vec3, 3> M;
  Vec3 G, O, O_mirror, M4;
  Mat3 R;                        // the true camera: R = diag(1, -1, -1), X_cam = R (X - O)
  std::array<Vec3, 4> bearings;  // R (M_i - O)
};

Scene make_scene(const Params& p) {
  Scene s;
  s.M = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(p[0], p[1], 0)};
  s.G = orthocentre(s.M);
  s.O = s.G + Vec3(p[2], p[3], p[4]);
  s.O_mirror = Vec3(s.O.x(), s.O.y(), -s.O.z());
  s.M4 = s.O + p[5] * (s.O_mirror - s.O);
  s.R = Vec3(1, -1, -1).asDiagonal();
  for (int i = 0; i < 3; ++i) s.bearings[i] = s.R * (s.M[i] - s.O);
  s.bearings[3] = s.R * (s.M4 - s.O);
  return s;
}

// One of the 8 Def 3 candidates of the triple.
struct Candidate {
  Pose pose;
  int det = 1;
  int pair = -1;  // index of the rotation solution it belongs to
  Vec3 centre;
};

struct Evaluation {
  bool ok = false;
  Scene scene;
  std::vector<Candidate> candidates;  // 2 per rotation solution: det +1, then its mirror
  int true_pair = -1;                 // the rotation solution that is the true camera
  std::vector<double> misfit4;        // ray angle of M4 for each candidate
};

Evaluation evaluate(const Params& p) {
  Evaluation e;
  if (!(p[1] > 0.05) || !(p[4] > 0.05) || !(p[5] > 1e-6 && p[5] < 1 - 1e-6) || std::abs(p[5] - 0.5) < 1e-6 ||
      !p.allFinite() || p.cwiseAbs().maxCoeff() > 1e3)
    return e;
  e.scene = make_scene(p);
  const Scene& s = e.scene;
  Problem prob;
  prob.image_kind = ImageKind::bearings;
  for (int i = 0; i < 3; ++i) {
    prob.object_points.push_back(s.M[i]);
    prob.bearings.push_back(s.bearings[i]);
  }
  Options opt;
  opt.distance = false;
  opt.orthogonal = false;
  const Outcome<Result> r = solve(prob, opt);
  if (!r.ok()) return e;
  double best = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < r.value.rotation.solutions.size(); ++j) {
    const PoseSolution& sol = r.value.rotation.solutions[j];
    const Pose pose{sol.R, sol.t};
    const Pose twin = mirror_pose(s.M, pose);
    e.candidates.push_back({pose, +1, static_cast<int>(j), -pose.R.transpose() * pose.t});
    e.candidates.push_back({twin, -1, static_cast<int>(j), -twin.R.transpose() * twin.t});
    const double d = (e.candidates[2 * j].centre - s.O).norm();
    if (d < best) {
      best = d;
      e.true_pair = static_cast<int>(j);
    }
  }
  if (e.true_pair < 0 || best > 1e-6 * (1 + s.O.norm())) return e;
  for (const Candidate& c : e.candidates) e.misfit4.push_back(angle_of(s.bearings[3], c.pose.R * s.M4 + c.pose.t));
  e.ok = true;
  return e;
}

// The largest ray angle over all four points, and whether every depth is positive.
double candidate_residual(const Scene& s, const Candidate& c) {
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3 X = i < 3 ? s.M[i] : s.M4;
    const Vec3 P = c.pose.R * X + c.pose.t;
    if (!(P.dot(s.bearings[i]) > 0)) return M_PI;
    worst = std::max(worst, angle_of(s.bearings[i], P));
  }
  return worst;
}

// Two candidates whose centres are closer than this (relative to the scene) are one solution
// counted twice: near the danger cylinder two P3P solutions merge, and a merged twin of the true
// camera fits M4 to within rounding without being a new solution.
double merge_distance(const Scene& s) { return 1e-2 * (1 + s.O.norm()); }

// The distinct candidates that fit all four points within kFit, with the margins that tell a
// real fit from a tolerance artefact: the worst fitting residual, and the best non-fitting one.
struct Count {
  int fitting = 0;
  double worst_fit = 0;
  double gap = INFINITY;
};
Count count_distinct(const Evaluation& e) {
  Count c;
  std::vector<Vec3> centres;
  for (const Candidate& k : e.candidates) {
    const double r = candidate_residual(e.scene, k);
    if (!(r <= kFit)) {
      c.gap = std::min(c.gap, r);
      continue;
    }
    bool seen = false;
    for (const Vec3& o : centres) seen = seen || (o - k.centre).norm() < merge_distance(e.scene);
    if (seen) continue;
    centres.push_back(k.centre);
    c.worst_fit = std::max(c.worst_fit, r);
    ++c.fitting;
  }
  return c;
}
int count_fitting(const Evaluation& e) { return count_distinct(e).fitting; }

// Per other pair: the member with the smaller misfit of M4. Sorted by that misfit.
struct Choice {
  int candidate;
  double misfit;
};
std::vector<Choice> best_members(const Evaluation& e) {
  std::vector<Choice> out;
  const Vec3& O = e.candidates[2 * e.true_pair].centre;
  for (size_t j = 0; 2 * j < e.candidates.size(); ++j) {
    // The true pair, and any solution merging with it (not a new solution).
    if (static_cast<int>(j) == e.true_pair || (e.candidates[2 * j].centre - O).norm() < merge_distance(e.scene)) continue;
    const int a = static_cast<int>(2 * j), b = a + 1;
    out.push_back(e.misfit4[a] <= e.misfit4[b] ? Choice{a, e.misfit4[a]} : Choice{b, e.misfit4[b]});
  }
  std::sort(out.begin(), out.end(), [](const Choice& x, const Choice& y) { return x.misfit < y.misfit; });
  return out;
}

double objective(const Params& p, int K) {
  const Evaluation e = evaluate(p);
  if (!e.ok) return 1e3;
  const std::vector<Choice> c = best_members(e);
  if (static_cast<int>(c.size()) < K) return 10.0 + (K - static_cast<double>(c.size()));
  double f = 0;
  for (int k = 0; k < K; ++k) f += c[k].misfit * c[k].misfit;
  return f;
}

// Nelder-Mead (standard coefficients) on a 6-vector.
Params nelder_mead(const std::function<double(const Params&)>& f, const Params& x0, const Params& step, int max_evals,
                   double& fbest) {
  std::array<Params, 7> x;
  std::array<double, 7> fx;
  x[0] = x0;
  for (int i = 0; i < 6; ++i) {
    x[i + 1] = x0;
    x[i + 1][i] += step[i];
  }
  int evals = 0;
  for (int i = 0; i < 7; ++i) fx[i] = f(x[i]), ++evals;
  while (evals < max_evals) {
    std::array<int, 7> idx{0, 1, 2, 3, 4, 5, 6};
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    std::array<Params, 7> xs;
    std::array<double, 7> fs;
    for (int i = 0; i < 7; ++i) xs[i] = x[idx[i]], fs[i] = fx[idx[i]];
    x = xs;
    fx = fs;
    if (fx[6] - fx[0] <= 1e-30 + 1e-14 * std::abs(fx[0]) && evals > 200) break;
    Params c = Params::Zero();
    for (int i = 0; i < 6; ++i) c += x[i];
    c /= 6;
    const Params xr = c + (c - x[6]);
    const double fr = f(xr);
    ++evals;
    if (fr < fx[0]) {
      const Params xe = c + 2 * (c - x[6]);
      const double fe = f(xe);
      ++evals;
      if (fe < fr) x[6] = xe, fx[6] = fe;
      else x[6] = xr, fx[6] = fr;
    } else if (fr < fx[5]) {
      x[6] = xr, fx[6] = fr;
    } else {
      const bool outside = fr < fx[6];
      const Params xc = outside ? Params(c + 0.5 * (xr - c)) : Params(c + 0.5 * (x[6] - c));
      const double fc = f(xc);
      ++evals;
      if (fc < (outside ? fr : fx[6])) {
        x[6] = xc, fx[6] = fc;
      } else {
        for (int i = 1; i < 7; ++i) {
          x[i] = x[0] + 0.5 * (x[i] - x[0]);
          fx[i] = f(x[i]);
          ++evals;
        }
      }
    }
  }
  int b = 0;
  for (int i = 1; i < 7; ++i)
    if (fx[i] < fx[b]) b = i;
  fbest = fx[b];
  return x[b];
}

// Tangent-plane misfit of M4 under one candidate: 2 smooth components, 0 when it fits.
Eigen::Vector2d tangent_misfit(const Scene& s, const Candidate& c) {
  const Vec3 m = s.bearings[3].normalized();
  const Vec3 helper = std::abs(m.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = m.cross(helper).normalized(), v = m.cross(u);
  const Vec3 P = (c.pose.R * s.M4 + c.pose.t).normalized();
  if (P.dot(m) <= 0) return Eigen::Vector2d(10, 10);
  return Eigen::Vector2d(P.dot(u), P.dot(v));
}

// The candidates tracked through a polish: at each step, the candidate whose centre and det are
// closest to the reference.
struct Track {
  int det;
  Vec3 centre;
};

bool tracked_residual(const Params& p, std::vector<Track>& tracks, Eigen::VectorXd& r, bool update) {
  const Evaluation e = evaluate(p);
  if (!e.ok) return false;
  r.resize(2 * static_cast<Eigen::Index>(tracks.size()));
  for (size_t k = 0; k < tracks.size(); ++k) {
    int best = -1;
    double d = std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < e.candidates.size(); ++c) {
      if (e.candidates[c].det != tracks[k].det || e.candidates[c].pair == e.true_pair) continue;
      const double dc = (e.candidates[c].centre - tracks[k].centre).norm();
      if (dc < d) d = dc, best = static_cast<int>(c);
    }
    if (best < 0 || d > 0.05 * (1 + tracks[k].centre.norm())) return false;
    r.segment<2>(2 * static_cast<Eigen::Index>(k)) = tangent_misfit(e.scene, e.candidates[best]);
    if (update) tracks[k].centre = e.candidates[best].centre;
  }
  return true;
}

// Levenberg-Marquardt on the tracked misfits, with a central-difference Jacobian. The solution
// set may be a manifold (a rank-deficient Jacobian); the damping takes care of that.
Params polish(Params p, const Evaluation& start, int K, double& final_norm) {
  std::vector<Track> tracks;
  for (const Choice& c : best_members(start)) {
    if (static_cast<int>(tracks.size()) == K) break;
    tracks.push_back({start.candidates[c.candidate].det, start.candidates[c.candidate].centre});
  }
  Eigen::VectorXd r;
  if (!tracked_residual(p, tracks, r, true)) {
    final_norm = INFINITY;
    return p;
  }
  double mu = 1e-6;
  for (int it = 0; it < 100 && r.norm() > 1e-16; ++it) {
    Eigen::MatrixXd J(r.size(), 6);
    bool good = true;
    for (int i = 0; i < 6 && good; ++i) {
      const double h = 1e-7 * std::max(1.0, std::abs(p[i]));
      Params pp = p, pm = p;
      pp[i] += h;
      pm[i] -= h;
      std::vector<Track> tp = tracks, tm = tracks;
      Eigen::VectorXd rp, rm;
      good = tracked_residual(pp, tp, rp, false) && tracked_residual(pm, tm, rm, false);
      if (good) J.col(i) = (rp - rm) / (2 * h);
    }
    if (!good) break;
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      const Eigen::MatrixXd A = J.transpose() * J + mu * Eigen::MatrixXd::Identity(6, 6);
      const Params step = A.ldlt().solve(-J.transpose() * r);
      std::vector<Track> t2 = tracks;
      Eigen::VectorXd r2;
      if (tracked_residual(p + step, t2, r2, true) && r2.norm() < r.norm()) {
        p += step;
        r = r2;
        tracks = t2;
        mu = std::max(mu / 10, 1e-15);
        accepted = true;
      } else {
        mu *= 10;
      }
    }
    if (!accepted) break;
  }
  final_norm = r.norm();
  return p;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec(const Vec3& v) { return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]"; }

// The power of the orthocentre along the altitudes, |G M_k| |G C_k| (signed: negative when G is
// outside the triangle), the same for k = 1, 2, 3.
double orthocentre_power(const std::array<Vec3, 3>& M, const Vec3& G, int k) {
  const Vec3 A = M[(k + 1) % 3], B = M[(k + 2) % 3];
  const Vec3 d = (B - A).normalized();
  const Vec3 C = A + d * d.dot(M[k] - A);
  return (M[k] - G).dot(G - C);
}

struct Found {
  Params p;
  int count = 0;
  double objective = INFINITY;
  double separation = 0;  // smallest distance between the fitting candidates' centres
  double worst_fit = 0;   // largest residual among the fitting candidates
  double gap = 0;         // smallest residual among the others
};

double separation(const Evaluation& e) {
  std::vector<Vec3> centres;
  for (const Candidate& c : e.candidates)
    if (candidate_residual(e.scene, c) <= kFit) centres.push_back(c.centre);
  double d = INFINITY;
  for (size_t i = 0; i < centres.size(); ++i)
    for (size_t j = i + 1; j < centres.size(); ++j) d = std::min(d, (centres[i] - centres[j]).norm());
  return d;
}

// A start near Theorem 3's four-solution region: O over the orthocentre at a height that gives 4
// P3P solutions, moved sideways by up to `spread` h.
Params random_start(testing::Rng& rng, double spread) {
  for (;;) {
    Params p;
    p[0] = rng.uniform(-0.6, 1.6);
    p[1] = rng.uniform(0.3, 1.8);
    const std::array<Vec3, 3> M{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(p[0], p[1], 0)};
    // Keep away from right angles (Theorem 3's case 2 has no orthocentre above the plane's interior).
    bool right = false;
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = (M[(i + 1) % 3] - M[i]).normalized(), v = (M[(i + 2) % 3] - M[i]).normalized();
      right = right || std::abs(u.dot(v)) < 0.05;
    }
    if (right) continue;
    const Vec3 G = orthocentre(M);
    double hmin2 = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 A = M[(i + 1) % 3], B = M[(i + 2) % 3], d = (B - A).normalized();
      const Vec3 C = A + d * d.dot(M[i] - A);
      hmin2 = std::max(hmin2, (M[i] - C).squaredNorm() - (G - C).squaredNorm());
    }
    if (G.norm() > 3) continue;
    const double hmin = std::sqrt(hmin2);
    p[4] = hmin * rng.uniform(1.05, 2.5) + 0.05;
    p[2] = rng.uniform(-spread, spread) * p[4];
    p[3] = rng.uniform(-spread, spread) * p[4];
    p[5] = rng.uniform(0.03, 0.97);
    if (std::abs(p[5] - 0.5) < 0.02) continue;
    return p;
  }
}

std::string describe(const Params& p) {
  std::ostringstream os;
  os.precision(17);
  os << "a = " << p[0] << ", b = " << p[1] << ", dx = " << p[2] << ", dy = " << p[3] << ", h = " << p[4]
     << ", lambda = " << p[5];
  return os.str();
}

// Stage "pair + K": restarts of Nelder-Mead, then a polish of every promising minimum.
std::vector<Found> run_stage(int K, int restarts, double spread, testing::Rng& rng, Found& best) {
  std::vector<Found> successes;
  int histogram[9] = {0};
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < restarts; ++r) {
    const Params x0 = random_start(rng, spread);
    Params step;
    step << 0.05, 0.05, 0.05 * x0[4], 0.05 * x0[4], 0.05 * x0[4], 0.05;
    double f = 0;
    Params x = nelder_mead([K](const Params& q) { return objective(q, K); }, x0, step, 3000, f);
    // A restart of the simplex at the minimum, to escape a collapsed simplex.
    x = nelder_mead([K](const Params& q) { return objective(q, K); }, x, step * 0.1, 3000, f);
    Found found{x, 0, f, 0};
    const Evaluation e0 = evaluate(x);
    if (e0.ok && f < 1e-6) {
      double norm = 0;
      const Params xp = polish(x, e0, K, norm);
      const Evaluation e = evaluate(xp);
      if (e.ok) {
        const Count c = count_distinct(e);
        found = {xp, c.fitting, objective(xp, K), separation(e), c.worst_fit, c.gap};
      }
    } else if (e0.ok) {
      found.count = count_fitting(e0);
    }
    histogram[std::clamp(found.count, 0, 8)]++;
    if (found.count > best.count || (found.count == best.count && found.objective < best.objective)) best = found;
    if (found.count >= 2 + K) successes.push_back(found);
    if ((r + 1) % 10 == 0 || r + 1 == restarts) {
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("  [pair + %d] restart %4d/%d  %.0f s  best objective %.3e  best count %d  successes %zu\n", K, r + 1,
                  restarts, secs, best.objective, best.count, successes.size());
      std::fflush(stdout);
    }
  }
  std::printf("  [pair + %d] fitting-candidate counts after polishing:", K);
  for (int c = 0; c <= 8; ++c)
    if (histogram[c]) std::printf("  %d: %d", c, histogram[c]);
  std::printf("\n");
  return successes;
}

// Everything recomputed from the printed numbers (17 digits), independently of the search's
// bookkeeping: the 8 candidates of the triple, each one's ray angle at all 4 points.
int verify_rounded(const std::array<Vec3, 4>& M, const std::array<Vec3, 4>& bearings, bool verbose) {
  Problem prob;
  prob.image_kind = ImageKind::bearings;
  for (int i = 0; i < 3; ++i) {
    prob.object_points.push_back(M[i]);
    prob.bearings.push_back(bearings[i]);
  }
  const Outcome<Result> r = solve(prob);
  if (!r.ok()) {
    std::printf("  verify: solve failed: %s\n", r.error.message.c_str());
    return -1;
  }
  int fit = 0;
  std::vector<Pose> fitting;
  for (const PoseSolution& s : r.value.orthogonal.solutions) {
    const Mat3 RtR = s.R.transpose() * s.R;
    double worst = (RtR - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-12 ? M_PI : 0;
    bool front = true;
    for (int i = 0; i < 4; ++i) {
      const Vec3 P = s.R * M[i] + s.t;
      front = front && P.dot(bearings[i]) > 0;
      worst = std::max(worst, angle_of(bearings[i], P));
    }
    const bool ok = front && worst <= kFit;
    if (verbose)
      std::printf("    candidate det %+d  centre %s  largest ray angle %.3e%s\n", s.det, vec(s.center).c_str(), worst,
                  ok ? "  FITS" : "");
    if (ok) {
      ++fit;
      fitting.push_back({s.R, s.t});
    }
  }
  // The fitting candidates must be distinct poses, with distinct centres.
  for (size_t i = 0; i < fitting.size(); ++i)
    for (size_t j = i + 1; j < fitting.size(); ++j)
      if ((fitting[i].R.transpose() * fitting[i].t - fitting[j].R.transpose() * fitting[j].t).norm() < 1e-3) {
        std::printf("  verify: candidates %zu and %zu coincide\n", i, j);
        return -1;
      }
  return fit;
}

}  // namespace

// The residual of each of the 8 candidates at a configuration (the --check mode).
void print_candidates(const Params& p) {
  const Evaluation e = evaluate(p);
  std::printf("%s\n", describe(p).c_str());
  if (!e.ok) {
    std::printf("  not evaluable (fewer solutions, or out of range)\n");
    return;
  }
  for (const Candidate& c : e.candidates)
    std::printf("  pair %d det %+d%s  centre %s  misfit of M4 %.3e  largest ray angle %.3e\n", c.pair, c.det,
                c.pair == e.true_pair ? " (true)" : "       ", vec(c.centre).c_str(), e.misfit4[&c - &e.candidates[0]],
                candidate_residual(e.scene, c));
  std::printf("  fitting within %.0e: %d\n", kFit, count_fitting(e));
}

int main(int argc, char** argv) {
  if (argc == 8 && std::string(argv[1]) == "--check") {
    Params p;
    for (int i = 0; i < 6; ++i) p[i] = std::strtod(argv[2 + i], nullptr);
    print_candidates(p);
    return 0;
  }
  const int restarts = argc > 1 ? std::atoi(argv[1]) : 200;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const std::string output = argc > 3 ? argv[3] : "";
  testing::Rng rng(seed);
  std::printf("P4P five-solution search: %d restarts per stage, seed %llu\n", restarts, seed);
  std::printf("parameters: triangle (0,0,0), (1,0,0), (a,b,0); O = orthocentre + (dx, dy, h); M4 = O + lambda (O' - O)\n");

  Found best4, best5;
  std::printf("stage 1: pair + 2 (4 solutions), starts within 0.3 h of the orthocentre\n");
  const std::vector<Found> four = run_stage(2, restarts, 0.3, rng, best4);
  std::printf("  best: count %d, objective %.3e, %s\n", best4.count, best4.objective, describe(best4.p).c_str());
  std::printf("stage 2: pair + 3 (5 solutions), starts within 0.3 h of the orthocentre\n");
  std::vector<Found> five = run_stage(3, restarts, 0.3, rng, best5);
  std::printf("  best: count %d, objective %.3e, %s\n", best5.count, best5.objective, describe(best5.p).c_str());
  std::printf("stage 3: pair + 3 (5 solutions), starts within 1.5 h of the orthocentre\n");
  Found best5w;
  const std::vector<Found> five_wide = run_stage(3, restarts, 1.5, rng, best5w);
  std::printf("  best: count %d, objective %.3e, %s\n", best5w.count, best5w.objective, describe(best5w.p).c_str());
  five.insert(five.end(), five_wide.begin(), five_wide.end());

  // Where the 5-solution configurations lie: offsets from the orthocentre, and lambda against the
  // value (1 -+ P / h^2) / 2 from the power P = |G M_k| |G C_k| of the orthocentre G along the
  // altitudes M_k C_k (the same for k = 1, 2, 3).
  int over_orthocentre = 0;
  const Found* pick = nullptr;
  for (const Found& f : five) {
    const double offset = std::hypot(f.p[2], f.p[3]) / f.p[4];
    const Scene s = make_scene(f.p);
    const double P = orthocentre_power(s.M, s.G, 0);
    const double lam_a = (1 - P / (f.p[4] * f.p[4])) / 2, lam_b = (1 + P / (f.p[4] * f.p[4])) / 2;
    const double dl = std::min(std::abs(f.p[5] - lam_a), std::abs(f.p[5] - lam_b));
    if (offset < 1e-8) ++over_orthocentre;
    std::printf("  five: %s  count %d  |offset|/h %.2e  |lambda - (1-+P/h^2)/2| %.2e  separation %.3f  worst fit %.1e  gap %.1e\n",
                describe(f.p).c_str(), f.count, offset, dl, f.separation, f.worst_fit, f.gap);
    // A clear-cut one: every fit at rounding level, every misfit far above the tolerance.
    if (f.count == 5 && f.worst_fit < 1e-12 && f.gap > 1e-4 && (!pick || f.separation > pick->separation)) pick = &f;
  }
  std::printf("stages 2 and 3 found %zu configurations with 5 fitting candidates; %d of them over the orthocentre\n",
              five.size(), over_orthocentre);
  int four_off = 0;
  for (const Found& f : four) four_off += std::hypot(f.p[2], f.p[3]) / f.p[4] > 1e-6;
  std::printf("stage 1 found %zu configurations with >= 4 fitting candidates; %d of them off the orthocentre "
              "(|offset|/h > 1e-6)\n",
              four.size(), four_off);
  for (const Found& f : four)
    if (std::hypot(f.p[2], f.p[3]) / f.p[4] > 1e-6 && f.count >= 4)
      std::printf("  four: %s  count %d  worst fit %.1e  gap %.1e\n", describe(f.p).c_str(), f.count, f.worst_fit, f.gap);

  // The closed form above, on random triangles: lambda = (1 - w / h) / 2 with w = -+ Pi / h.
  {
    int tried = 0, five_minus = 0, five_plus = 0, rotations_minus = 0, reflections_plus = 0;
    for (int k = 0; k < 1000; ++k) {
      Params p = random_start(rng, 0);
      const Scene s0 = make_scene(p);
      const double Pi = orthocentre_power(s0.M, s0.G, 0);
      if (p[4] * p[4] <= std::abs(Pi) * 1.01) continue;
      ++tried;
      for (int sign : {-1, +1}) {
        const double w = sign * Pi / p[4];
        p[5] = (1 - w / p[4]) / 2;
        const Evaluation e = evaluate(p);
        if (!e.ok) continue;
        const Count c = count_distinct(e);
        int dets = 0;
        for (const Candidate& q : e.candidates)
          if (q.pair != e.true_pair && candidate_residual(e.scene, q) <= kFit) dets += q.det;
        if (c.fitting == 5 && c.gap > 1e-6) {
          (sign < 0 ? five_minus : five_plus)++;
          if (sign < 0 && dets == 3) ++rotations_minus;
          if (sign > 0 && dets == -3) ++reflections_plus;
        }
      }
    }
    std::printf("closed form M4 = G -+ (Pi/h) n on %d random triangles with h^2 > |Pi|: 5 solutions for %d (w = -Pi/h; "
                "the 3 extra are rotations for %d) and %d (w = +Pi/h; the 3 extra are reflections for %d)\n",
                tried, five_minus, rotations_minus, five_plus, reflections_plus);
  }

  if (!pick) {
    std::printf("no 5-solution configuration found\n");
    return 1;
  }
  // Write the chosen one and verify it from the printed digits.
  const Scene s = make_scene(pick->p);
  std::array<Vec3, 4> M{s.M[0], s.M[1], s.M[2], s.M4};
  std::ostringstream line;
  line << "{\"id\": \"p4p-five-solutions\", \"object_points\": [" << vec(M[0]) << ", " << vec(M[1]) << ", " << vec(M[2])
       << ", " << vec(M[3]) << "], \"bearings\": [" << vec(s.bearings[0]) << ", " << vec(s.bearings[1]) << ", "
       << vec(s.bearings[2]) << ", " << vec(s.bearings[3]) << "]}";
  std::printf("chosen: %s\n%s\n", describe(pick->p).c_str(), line.str().c_str());
  // Parse the numbers back from the text.
  std::array<Vec3, 4> Mr, Br;
  {
    const std::string text = line.str().substr(line.str().find("object_points"));
    std::vector<double> v;
    const char* c = text.c_str();
    while (*c) {
      char* end = nullptr;
      const double x = ((*c >= '0' && *c <= '9') || *c == '-' || *c == '.') ? std::strtod(c, &end) : 0;
      if (end && end != c) {
        v.push_back(x);
        c = end;
      } else {
        ++c;
      }
    }
    if (v.size() != 24) {
      std::printf("internal: parsed %zu numbers\n", v.size());
      return 2;
    }
    for (int i = 0; i < 4; ++i) {
      Mr[i] = Vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
      Br[i] = Vec3(v[12 + 3 * i], v[12 + 3 * i + 1], v[12 + 3 * i + 2]);
    }
  }
  std::printf("verification from the printed digits:\n");
  const int fit = verify_rounded(Mr, Br, true);
  std::printf("  %d of the 8 Def 3 candidates fit all four points within %.0e rad\n", fit, kFit);
  if (fit != 5) return 1;
  if (!output.empty()) {
    std::ofstream out(output);
    out << line.str() << "\n";
    std::printf("written to %s\n", output.c_str());
  }
  return 0;
}
