// Camera conversions the page needs for display and for the generator only: building a pose from a
// look-at or an axis-angle, reading an axis-angle back off R, and projecting points. The solving is
// all pnpkit's. Conventions as in the interchange format: X_cam = R M + t, camera looks along +z,
// image y points down, R row-major as a list of rows.
import type { Intrinsics, Mat3, Vec2, Vec3 } from "pnpkit";
import { add, cross, dot, norm, scale, sub } from "./scene_triangle";

export interface Pose {
  R: Mat3;
  t: Vec3;
}

const unit = (a: Vec3): Vec3 => scale(a, 1 / norm(a));
const apply = (R: Mat3, v: Vec3): Vec3 => [dot(R[0], v), dot(R[1], v), dot(R[2], v)];

export const centroid = (points: readonly Vec3[]): Vec3 =>
  scale(points.reduce<Vec3>(add, [0, 0, 0]), 1 / points.length);

/** The pose of a camera at `center` looking at `target`, with world +z (or +y when looking along z) up. */
export function lookAt(center: Vec3, target: Vec3): Pose | null {
  const forward = sub(target, center);
  if (norm(forward) === 0) return null;
  const z = unit(forward);
  const up: Vec3 = Math.abs(z[2]) > 0.999 ? [0, 1, 0] : [0, 0, 1];
  const x = unit(cross(z, up));
  const R: Mat3 = [x, cross(z, x), z];
  return { R, t: scale(apply(R, center), -1) };
}

/** Rodrigues: the rotation by `angle` radians about `axis` (any non-zero length). */
export function fromAxisAngle(axis: Vec3, angle: number, t: Vec3): Pose | null {
  if (norm(axis) === 0) return null;
  const [x, y, z] = unit(axis);
  const c = Math.cos(angle), s = Math.sin(angle), C = 1 - c;
  const R: Mat3 = [
    [c + x * x * C, x * y * C - z * s, x * z * C + y * s],
    [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
    [z * x * C - y * s, z * y * C + x * s, c + z * z * C],
  ];
  return { R, t };
}

/**
 * The axis and angle (radians, in [0, pi]) of a rotation. A reflection (det -1) is shown as the
 * rotation -R, which the caller labels. Near pi the axis comes from the largest diagonal of R + I.
 */
export function axisAngle(R: Mat3): { axis: Vec3; angle: number } {
  const M = dot(R[0], cross(R[1], R[2])) < 0 ? (R.map((row) => scale(row, -1)) as Mat3) : R;
  const v: Vec3 = [(M[2][1] - M[1][2]) / 2, (M[0][2] - M[2][0]) / 2, (M[1][0] - M[0][1]) / 2];
  const s = norm(v), c = (M[0][0] + M[1][1] + M[2][2] - 1) / 2;
  const angle = Math.atan2(s, c);
  if (s > 1e-6) return { axis: scale(v, 1 / s), angle };
  if (c > 0) return { axis: [1, 0, 0], angle };
  const k = [0, 1, 2].reduce((best, i) => (M[i][i] > M[best][best] ? i : best), 0);
  const column: Vec3 = [M[0][k] + (k === 0 ? 1 : 0), M[1][k] + (k === 1 ? 1 : 0), M[2][k] + (k === 2 ? 1 : 0)];
  return { axis: unit(column), angle };
}


/** The camera-frame point R M + t: a bearing of M. */
export const bearingOf = (pose: Pose, M: Vec3): Vec3 => add(apply(pose.R, M), pose.t);

/** The normalized image point of M (last coordinate 1 dropped); behind the camera it is still the central projection. */
export function normalizedOf(pose: Pose, M: Vec3): Vec2 {
  const p = bearingOf(pose, M);
  return [p[0] / p[2], p[1] / p[2]];
}

/** Pixels of a normalized point: K (x, y, 1). */
export function toPixels(K: Intrinsics, [x, y]: Vec2): Vec2 {
  return [K.fx * x + (K.skew ?? 0) * y + K.cx, K.fy * y + K.cy];
}
