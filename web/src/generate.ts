// The generator: object points (random, coplanar, collinear, or the table's own), a camera pose, and
// the image points that camera sees, with optional Gaussian pixel noise and outliers. Seeded, so the
// same settings always give the same problem.
import type { Intrinsics, Vec3 } from "pnpkit";
import { bearingOf, fromAxisAngle, lookAt, normalizedOf, toPixels, type Pose } from "./camera";
import type { InputMode } from "./draft";

export type PointLayout = "general" | "coplanar" | "collinear" | "table";

export interface GenSpec {
  layout: PointLayout;
  n: number;
  /** Half-width of the box the random points are drawn from. */
  spread: number;
  camera: { kind: "look_at"; center: Vec3; target: Vec3 } | { kind: "axis_angle"; axis: Vec3; angleDeg: number; t: Vec3 };
  sigmaPx: number;
  outlierFraction: number;
  seed: number;
}

/** mulberry32: a small, fast, seedable generator of uniforms in [0, 1). */
function rng(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** A standard normal by Box-Muller. */
const gaussian = (uniform: () => number): number => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());

function randomPoints(layout: Exclude<PointLayout, "table">, n: number, spread: number, uniform: () => number): Vec3[] {
  // Rounded to 3 decimals, so the table reads well; the images are projected from the rounded points.
  const u = () => Math.round((2 * uniform() - 1) * spread * 1000) / 1000;
  // Collinear points lie on a fixed oblique line through the origin; coplanar ones in z = 0.
  const line: Vec3 = [0.8, 0.4, 0.45];
  return Array.from({ length: n }, (): Vec3 => {
    if (layout === "collinear") {
      const s = u();
      return [line[0] * s, line[1] * s, line[2] * s];
    }
    return [u(), u(), layout === "coplanar" ? 0 : u()];
  });
}

function poseOf(camera: GenSpec["camera"]): Pose | null {
  return camera.kind === "look_at"
    ? lookAt(camera.center, camera.target)
    : fromAxisAngle(camera.axis, (camera.angleDeg * Math.PI) / 180, camera.t);
}

/** The image slots of a row (u, v, bz or bx, by, bz) for M seen by `pose`, in the given mode. */
export function observe(mode: InputMode, K: Intrinsics, pose: Pose, M: Vec3): number[] {
  if (mode === "bearings") return bearingOf(pose, M);
  const m = normalizedOf(pose, M);
  return mode === "pixels" ? toPixels(K, m) : m;
}

/**
 * Object points and their pixel images. `tablePoints` are used for the "table" layout. Noise is added
 * to every point; then a seeded choice of round(fraction * n) points get uniform pixels in the image
 * (0..2cx, 0..2cy) instead.
 */
export function generate(spec: GenSpec, K: Intrinsics, tablePoints: readonly Vec3[]): { points: Vec3[]; pixels: number[][] } {
  const pose = poseOf(spec.camera);
  if (!pose) throw new Error("the camera needs a target away from its centre (or a non-zero axis)");
  const uniform = rng(spec.seed);
  const points = spec.layout === "table" ? [...tablePoints] : randomPoints(spec.layout, spec.n, spec.spread, uniform);
  const pixels = points.map((M) => observe("pixels", K, pose, M).map((x) => x + spec.sigmaPx * gaussian(uniform)));
  const order = points.map((_, i) => i);
  for (let i = order.length - 1; i > 0; --i) {
    const j = Math.floor(uniform() * (i + 1));
    [order[i], order[j]] = [order[j], order[i]];
  }
  for (const i of order.slice(0, Math.round(spec.outlierFraction * points.length)))
    pixels[i] = [uniform() * 2 * K.cx, uniform() * 2 * K.cy];
  return { points, pixels };
}
