// Display geometry of the triangle M1M2M3, shared by the 3D view and the atlas: a frame for drawing
// (centroid, in-plane axes, normal) and the circumcircle, the trace of the danger cylinder.
import type { Vec3 } from "pnpkit";

export const add = (a: Vec3, b: Vec3): Vec3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a: Vec3, s: number): Vec3 => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a: Vec3, b: Vec3): number => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a: Vec3, b: Vec3): Vec3 => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
export const norm = (a: Vec3): number => Math.sqrt(dot(a, a));
/** a + s*b + r*c, the usual way a point of a drawn plane is built. */
export const combine = (a: Vec3, b: Vec3, s: number, c: Vec3, r: number): Vec3 => add(add(a, scale(b, s)), scale(c, r));

export interface TriangleFrame {
  centroid: Vec3;
  /** Unit vector along M1 -> M2. */
  e1: Vec3;
  /** Unit vector in the plane, normal x e1. */
  e2: Vec3;
  /** Unit normal (M2 - M1) x (M3 - M1): "up" for heights above the plane. */
  normal: Vec3;
  circumcenter: Vec3;
  circumradius: number;
}

/** The frame of M1M2M3, or null when the three points are (nearly) collinear. */
export function triangleFrame(m1: Vec3, m2: Vec3, m3: Vec3): TriangleFrame | null {
  const a = sub(m2, m1);
  const b = sub(m3, m1);
  const n = cross(a, b);
  const area2 = norm(n);
  const size = Math.max(norm(a), norm(b), norm(sub(m3, m2)));
  if (!(size > 0) || area2 <= 1e-12 * size * size) return null;
  const normal = scale(n, 1 / area2);
  const e1 = scale(a, 1 / norm(a));
  // Circumcentre relative to M1: (|a|² b - |b|² a) x n / (2 |n|²), with n = a x b.
  const offset = scale(cross(sub(scale(b, dot(a, a)), scale(a, dot(b, b))), n), 1 / (2 * area2 * area2));
  return {
    centroid: scale(add(add(m1, m2), m3), 1 / 3),
    e1,
    e2: cross(normal, e1),
    normal,
    circumcenter: add(m1, offset),
    circumradius: norm(offset),
  };
}
