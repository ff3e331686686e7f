// Writes the seed corpus of the fuzz targets: fuzz/corpus/<target>/<name>, in the byte format of
// fuzz_input.hpp (every double raw, generator 0, so the seeds are exactly the problems below), and
// for fuzz_json some lines of examples/*.jsonl.
//
//   build-fuzz/fuzz/make_seeds fuzz/corpus examples
//
// The problems come from a fixed-seed generator, so the corpus is the same on every run.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

namespace {

namespace fs = std::filesystem;

std::mt19937_64 rng(20240607);
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

struct Scene {
  pnp_image_kind_t kind = PNP_IMAGE_NORMALIZED;
  pnp_intrinsics_t K{800, 800, 320, 240, 0};
  std::vector<double> object, image;
};

// kSliver: M3 1e-8 (relative) off the line M1M2, just above the collinearity tolerance 1e-9;
// kHuge: a general scene scaled by 1e98 (the images do not change).
enum Layout { kGeneral, kCoplanar, kCollinear, kEquilateral, kSliver, kHuge };

// n points in front of a random camera, projected exactly; `outliers` of them get random images.
Scene make_scene(pnp_image_kind_t kind, std::size_t n, Layout layout, std::size_t outliers = 0) {
  Scene s;
  s.kind = kind;
  const std::array<double, 9> R = fuzz::rotation_from_angles(uniform(-3, 3), uniform(-1.5, 1.5), uniform(-3, 3));
  std::array<double, 3> t = {uniform(-1, 1), uniform(-1, 1), 0};
  for (std::size_t i = 0; i < n; ++i) {
    double M[3] = {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
    if (layout == kCoplanar) M[2] = 0;
    if (layout == kCollinear) {
      const double u = uniform(-1, 1);
      M[0] = u;
      M[1] = 0.5 * u + 0.25;
      M[2] = -0.3 * u;
    }
    if (layout == kEquilateral && i < 3) {
      const double a = 2 * M_PI * static_cast<double>(i) / 3;
      M[0] = std::cos(a);
      M[1] = std::sin(a);
      M[2] = 0;
    }
    if (layout == kSliver && i == 2) {
      const double* a = &s.object[0];
      const double* b = &s.object[3];
      for (int k = 0; k < 3; ++k) M[k] = 0.3 * a[k] + 0.7 * b[k];
      M[2] += 1e-8;  // |M2 - M1| is about 1: collinearity about 1e-8
    }
    s.object.insert(s.object.end(), M, M + 3);
  }
  // Depth: every point at z >= 2 in the camera.
  double zmin = 1e300;
  for (std::size_t i = 0; i < n; ++i) zmin = std::min(zmin, fuzz::transform(R, t, &s.object[3 * i])[2]);
  t[2] += 2 - zmin + uniform(0, 3);
  fuzz::Problem pr;
  pr.p.image_kind = kind;
  pr.p.intrinsics = s.K;
  const std::size_t stride = fuzz::image_stride(kind);
  s.image.resize(stride * n);
  for (std::size_t i = 0; i < n; ++i)
    fuzz::project(pr, fuzz::transform(R, t, &s.object[3 * i]), uniform(0.5, 3), &s.image[stride * i]);
  if (layout == kHuge) {
    for (double& v : s.object) v *= 1e98;
    if (kind == PNP_IMAGE_BEARINGS)
      for (double& v : s.image) v *= 1e98;
  }
  for (std::size_t k = 0; k < outliers && k < n; ++k) {
    const std::size_t i = (k * 7 + 3) % n;
    for (std::size_t c = 0; c < stride; ++c)
      s.image[stride * i + c] = kind == PNP_IMAGE_PIXELS ? uniform(0, 640) : uniform(-0.5, 0.5) + (c == 2 ? 1.0 : 0.0);
  }
  return s;
}

// The problem part of fuzz_input.hpp's format, generator 0. `n_byte` is what the target's
// ProblemShape turns into n (n - min_n).
void write_problem(fuzz::Writer& w, const Scene& s, std::size_t n_byte) {
  w.byte(static_cast<std::uint8_t>(s.kind));  // generator 0
  w.byte(static_cast<std::uint8_t>(n_byte));
  for (double v : {s.K.fx, s.K.fy, s.K.cx, s.K.cy, s.K.skew}) w.value(v);
  for (double v : s.object) w.value(v);
  for (double v : s.image) w.value(v);
}

// The equilateral distance problem of examples/equilateral.jsonl.
void write_distance_problem(fuzz::Writer& w) {
  w.byte(PNP_IMAGE_NONE);
  w.byte(3);
  for (int k = 0; k < 5; ++k) w.value(0);
  const double d = 1.7320508075688772, a = 0.7953988301841436;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w.value(i == j ? 0 : d);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) w.value(i == j ? 0 : a);
}

void save(const fs::path& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

struct Case {
  std::string name;
  pnp_image_kind_t kind;
  std::size_t n;
  Layout layout;
};

const std::vector<Case>& pnp_cases() {
  static const std::vector<Case> cases = {
      {"p3p-normalized", PNP_IMAGE_NORMALIZED, 3, kGeneral},  {"p3p-equilateral", PNP_IMAGE_NORMALIZED, 3, kEquilateral},
      {"p3p-pixels", PNP_IMAGE_PIXELS, 3, kGeneral},          {"p3p-bearings", PNP_IMAGE_BEARINGS, 3, kGeneral},
      {"p3p-collinear", PNP_IMAGE_NORMALIZED, 3, kCollinear}, {"p4p-general", PNP_IMAGE_NORMALIZED, 4, kGeneral},
      {"p4p-coplanar", PNP_IMAGE_PIXELS, 4, kCoplanar},       {"p5p-collinear", PNP_IMAGE_BEARINGS, 5, kCollinear},
      {"p6p-pixels", PNP_IMAGE_PIXELS, 6, kGeneral},          {"p8p-coplanar", PNP_IMAGE_NORMALIZED, 8, kCoplanar},
      {"p12p-bearings", PNP_IMAGE_BEARINGS, 12, kGeneral},     {"p3p-sliver", PNP_IMAGE_NORMALIZED, 3, kSliver},
      {"p3p-huge-1e98", PNP_IMAGE_BEARINGS, 3, kHuge},
  };
  return cases;
}

void solve_seeds(const fs::path& root) {
  for (const Case& c : pnp_cases()) {
    fuzz::Writer w;
    write_problem(w, make_scene(c.kind, c.n, c.layout), c.n);
    w.byte(7);  // definitions: all
    w.byte(0);  // default tolerance
    w.byte(0);  // options given
    for (int k = 0; k < 4; ++k) w.byte(8 | 16 | 32);  // capacity 8, depths and distances
    w.value(0.5);  // the family angle
    save(root / "fuzz_solve", c.name, w.bytes());
  }
  fuzz::Writer w;
  write_distance_problem(w);
  w.byte(1);  // Def 1 only
  w.byte(0);
  w.byte(0);
  for (int k = 0; k < 4; ++k) w.byte(4 | 16 | 32);
  w.value(0);
  save(root / "fuzz_solve", "p3p-distances", w.bytes());
  // Too small buffers, and a tolerance of 1e-6.
  fuzz::Writer small;
  write_problem(small, make_scene(PNP_IMAGE_NORMALIZED, 3, kEquilateral), 3);
  small.byte(7);
  small.byte(1);
  small.value(1e-6);
  small.byte(0);
  for (int k = 0; k < 4; ++k) small.byte(1 | 16);
  small.value(0);
  save(root / "fuzz_solve", "p3p-small-buffers", small.bytes());
}

void p3p_seeds(const fs::path& root) {
  const std::vector<Case> cases = {{"normalized", PNP_IMAGE_NORMALIZED, 3, kGeneral},
                                   {"equilateral", PNP_IMAGE_NORMALIZED, 3, kEquilateral},
                                   {"pixels", PNP_IMAGE_PIXELS, 3, kGeneral},
                                   {"bearings", PNP_IMAGE_BEARINGS, 3, kGeneral},
                                   {"collinear", PNP_IMAGE_BEARINGS, 3, kCollinear},
                                   {"sliver", PNP_IMAGE_BEARINGS, 3, kSliver},
                                   {"huge-1e98", PNP_IMAGE_BEARINGS, 3, kHuge}};
  for (const Case& c : cases) {
    fuzz::Writer w;
    w.byte(0);  // one problem, one thread
    write_problem(w, make_scene(c.kind, 3, c.layout), 0);
    save(root / "fuzz_p3p", c.name, w.bytes());
  }
  for (std::size_t problems : {4, 8}) {
    fuzz::Writer w;
    w.byte(static_cast<std::uint8_t>((problems - 1) | 16));  // two threads
    for (std::size_t i = 0; i < problems; ++i)
      write_problem(w, make_scene(i % 2 ? PNP_IMAGE_BEARINGS : PNP_IMAGE_NORMALIZED, 3, i == 2 ? kCollinear : kGeneral), 0);
    save(root / "fuzz_p3p", "batch-" + std::to_string(problems), w.bytes());
  }
}

void ransac_seeds(const fs::path& root) {
  struct R {
    std::string name;
    pnp_image_kind_t kind;
    std::size_t n, outliers;
    double threshold;
  };
  const std::vector<R> cases = {{"pixels-20-clean", PNP_IMAGE_PIXELS, 20, 0, 2.0},
                                {"pixels-40-30pct", PNP_IMAGE_PIXELS, 40, 12, 2.0},
                                {"pixels-60-50pct", PNP_IMAGE_PIXELS, 60, 30, 1.0},
                                {"normalized-12-25pct", PNP_IMAGE_NORMALIZED, 12, 3, 1e-3},
                                {"bearings-30-40pct", PNP_IMAGE_BEARINGS, 30, 12, 1e-3},
                                {"normalized-4", PNP_IMAGE_NORMALIZED, 4, 0, 1e-3}};
  for (const R& c : cases) {
    fuzz::Writer w;
    w.byte(0);  // no outliers added by the decoder: the scene has its own
    w.byte(0);  // PNP_IMAGE_NONE not allowed
    write_problem(w, make_scene(c.kind, c.n, kGeneral, c.outliers), c.n);
    w.byte(0);  // options given
    w.byte(1);
    w.value(c.threshold);
    w.byte(0);  // default confidence
    w.byte(199);  // max_iterations 200
    w.u64(c.n);  // seed
    w.byte(0);  // with a mask
    save(root / "fuzz_ransac", c.name, w.bytes());
  }
}

void conversion_seeds(const fs::path& root) {
  const std::vector<Case> cases = {{"p3p-normalized", PNP_IMAGE_NORMALIZED, 3, kGeneral},
                                   {"p4p-pixels", PNP_IMAGE_PIXELS, 4, kGeneral},
                                   {"p5p-bearings", PNP_IMAGE_BEARINGS, 5, kCoplanar},
                                   {"p6p-normalized", PNP_IMAGE_NORMALIZED, 6, kGeneral}};
  for (const Case& c : cases) {
    fuzz::Writer w;
    write_problem(w, make_scene(c.kind, c.n, c.layout), c.n);
    w.byte(static_cast<std::uint8_t>(3 * c.n));  // pnp_rays capacity 3n
    for (std::size_t i = 0; i < 2 * c.n; ++i) w.value(uniform(1, 5));  // depths, distances
    const std::array<double, 9> R = fuzz::rotation_from_angles(0.3, -0.2, 1.1);
    for (double v : R) w.value(v);
    for (double v : {0.1, -0.2, 4.0}) w.value(v);
    for (double v : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) w.value(v);  // mirror triangle
    w.value(2.0);  // Theorem 3 height
    w.byte(40);    // quartic rows capacity
    w.byte(2);     // common roots: 2 rows
    for (int k = 0; k < 10; ++k) w.value(k % 5 == 4 ? 1.0 : -static_cast<double>(k % 5));
    w.byte(4);
    for (double v : {-2.0, -2.0, 3.0, 0.5, 0.0, 0.0, 0.0, 0.5, 0.0}) w.value(v);  // atlas grid
    w.byte(8);
    w.byte(8);
    w.byte(64);
    w.byte(0);
    w.byte(1);  // mirror pair: solution 0
    w.byte(2);
    w.value(0.25);
    w.value(0.75);
    w.byte(8);
    save(root / "fuzz_conversions", c.name, w.bytes());
  }
}

void json_seeds(const fs::path& root, const fs::path& examples) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(examples))
    if (e.path().extension() == ".jsonl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::ifstream in(f);
    std::string line;
    // bad.jsonl: every line (each is a different error); the others: the first four.
    const std::size_t most = f.stem() == "bad" ? 100 : 4;
    for (std::size_t k = 0; k < most && std::getline(in, line); ++k) {
      if (line.empty()) continue;
      save(root / "fuzz_json", f.stem().string() + "-" + std::to_string(k + 1),
           std::vector<std::uint8_t>(line.begin(), line.end()));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_seeds CORPUS_DIR EXAMPLES_DIR\n";
    return 2;
  }
  const fs::path root = argv[1];
  solve_seeds(root);
  p3p_seeds(root);
  ransac_seeds(root);
  conversion_seeds(root);
  json_seeds(root, argv[2]);
  return 0;
}
