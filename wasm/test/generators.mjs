// Seeded problem generators with ground truth, for the tests and the bench. Every problem is a
// plain object of the JSON format; the same seed gives the same problems on every machine.

/** SplitMix64 on BigInt: uniform doubles in [0, 1) from a 64-bit seed. */
export class Rng {
  constructor(seed) {
    this.state = BigInt.asUintN(64, BigInt(seed));
  }
  next() {
    this.state = BigInt.asUintN(64, this.state + 0x9e3779b97f4a7c15n);
    let z = this.state;
    z = BigInt.asUintN(64, (z ^ (z >> 30n)) * 0xbf58476d1ce4e5b9n);
    z = BigInt.asUintN(64, (z ^ (z >> 27n)) * 0x94d049bb133111ebn);
    z ^= z >> 31n;
    return Number(z >> 11n) / 2 ** 53;
  }
  uniform(lo, hi) {
    return lo + (hi - lo) * this.next();
  }
  /** Standard normal (Box-Muller). */
  normal() {
    return Math.sqrt(-2 * Math.log(1 - this.next())) * Math.cos(2 * Math.PI * this.next());
  }
  /** Uniform on SO(3), row-major rows, from a uniform unit quaternion. */
  rotation() {
    const [a, b, c] = [this.next(), this.next(), this.next()];
    const [w, x, y, z] = [Math.sqrt(1 - a) * Math.sin(2 * Math.PI * b), Math.sqrt(1 - a) * Math.cos(2 * Math.PI * b),
      Math.sqrt(a) * Math.sin(2 * Math.PI * c), Math.sqrt(a) * Math.cos(2 * Math.PI * c)];
    return [
      [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ];
  }
}

const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const scale = (s, a) => a.map((x) => s * x);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => scale(1 / Math.hypot(...a), a);
const apply = (R, m) => R.map((row) => dot(row, m));
const transposeApply = (R, v) => [0, 1, 2].map((j) => R[0][j] * v[0] + R[1][j] * v[1] + R[2][j] * v[2]);

export const K = { fx: 800, fy: 780, cx: 320, cy: 240, skew: 0.5 };

/** README's worked example: an equilateral triangle seen from (0, 0, 2), four P3P solutions. */
export const TRIANGLE = [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]];
export const NORMALIZED = [[0.5, 0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]];

/** Lambda Twist's P3P sample (tests/generators.hpp): rays (u, v, 1) with u, v in [-1, 1], depths
 * in [0.1, 10], R uniform, t in [-10, 10]^3; normalized image points. */
export function lambdaTwistP3P(rng, id) {
  const R = rng.rotation();
  const t = [rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)];
  const image_points = [], object_points = [];
  for (let i = 0; i < 3; ++i) {
    const ray = [rng.uniform(-1, 1), rng.uniform(-1, 1), 1];
    image_points.push([ray[0], ray[1]]);
    object_points.push(transposeApply(R, sub(scale(rng.uniform(0.1, 10), ray), t)));
  }
  return { id, object_points, image_points };
}

/** A camera at centre C looking at the origin: rows right, down, forward (det +1). */
function lookAt(C) {
  const f = unit(scale(-1, C));
  const r = unit(cross(f, Math.abs(f[2]) < 0.9 ? [0, 0, 1] : [0, 1, 0]));
  const R = [r, cross(f, r), f];
  return { R, t: scale(-1, apply(R, C)) };
}

/**
 * n control points around the origin, `points` "general" (in [-1, 1]^3), "coplanar" (z = 0) or
 * "collinear", seen by a camera 4 to 8 away, with `image` "normalized", "pixels" (K) or "bearings"
 * (scaled rays), and Gaussian noise of `noise` pixels (normalized: noise / 800).
 */
export function scene(rng, { id, n, points = "general", image = "normalized", noise = 0 }) {
  const direction = unit([rng.normal(), rng.normal(), rng.normal()]);
  const lineDirection = unit([rng.normal(), rng.normal(), rng.normal()]);
  const object_points = Array.from({ length: n }, () => {
    if (points === "collinear") return scale(rng.uniform(-1.5, 1.5), lineDirection);
    const m = [rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)];
    if (points === "coplanar") m[2] = 0;
    return m;
  });
  const { R, t } = lookAt(scale(rng.uniform(4, 8), direction));
  const camera = object_points.map((m) => apply(R, m).map((x, k) => x + t[k]));
  const problem = { id, object_points };
  if (image === "bearings") {
    problem.bearings = camera.map((x) => scale(rng.uniform(0.5, 2), x));
  } else if (image === "pixels") {
    problem.image_points = camera.map(([x, y, z]) => [
      K.fx * (x / z) + K.skew * (y / z) + K.cx + noise * rng.normal(), K.fy * (y / z) + K.cy + noise * rng.normal()]);
    problem.intrinsics = { ...K };
  } else {
    problem.image_points = camera.map(([x, y, z]) => [x / z + (noise / 800) * rng.normal(), y / z + (noise / 800) * rng.normal()]);
  }
  return problem;
}

/** The problem with the images of every `every`-th point (from the first) moved far off: outliers. */
export function withOutliers(rng, problem, every) {
  const side = problem.bearings ? "bearings" : "image_points";
  const scale = problem.intrinsics ? 100 : 0.2;
  const moved = problem[side].map((x, i) => (i % every ? x : x.map((c) => c + scale * rng.uniform(0.5, 1) * Math.sign(rng.normal()))));
  return { ...problem, [side]: moved };
}

/** The same scene's P3P posed under Def 1: distances d_ij and ray angles theta_ij. */
export function distanceProblem(rng, id) {
  const p = scene(rng, { id, n: 3, image: "bearings" });
  const distances = p.object_points.map((a) => p.object_points.map((b) => Math.hypot(...sub(a, b))));
  const ray_angles = p.bearings.map((a) => p.bearings.map((b) => Math.atan2(Math.hypot(...cross(a, b)), dot(a, b))));
  return { id, distances, ray_angles };
}
