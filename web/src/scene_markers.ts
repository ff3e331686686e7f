// Which optical centres the 3D view draws, read off a Result: one entry per clickable marker.
import type { Mat3, Result, Vec3 } from "pnpkit";
import { norm, sub } from "./scene_triangle";

export type SolutionRef = { set: "rotation" | "orthogonal" | "least_squares" | "ransac"; index: number };

/** How a marker is drawn: rotation centres (det +1), their mirrors (det -1), and the estimates. */
export type MarkerKind = "rotation" | "mirror" | "least_squares" | "ransac";

export interface Marker {
  ref: SolutionRef;
  kind: MarkerKind;
  label: string;
  /** Hover text: which solution this is. */
  title: string;
  center: Vec3;
  /** The pose's rotation, for the frustum; absent for mirrors (det -1 is no camera). */
  R?: Mat3;
  /** The centre of the mirror twin across M1M2M3, for the line joining the pair. */
  twin?: Vec3;
}

export const sameRef = (a: SolutionRef | null, b: SolutionRef | null): boolean =>
  a === b || (a !== null && b !== null && a.set === b.set && a.index === b.index);

/**
 * The markers of a result. Rotation centres are O1, O2, ...; a mirror whose twin is a drawn rotation
 * centre is named after it (O'k, as in Fig. 6 of the paper). When only Def 3 was asked for, its
 * det +1 solutions stand in for the rotation set.
 */
export function collectMarkers(result: Result | null, sceneSize: number): Marker[] {
  if (!result) return [];
  const markers: Marker[] = [];
  const rotation = result.rotation?.solutions ?? [];
  rotation.forEach((s, index) =>
    markers.push({
      ref: { set: "rotation", index },
      kind: "rotation",
      label: `O${index + 1}`,
      title: `Rotation solution ${index + 1} (det +1)`,
      center: s.center,
      R: s.R,
    }),
  );
  const orthogonal = result.orthogonal?.solutions ?? [];
  // The rotation set and the det +1 part of the orthogonal set are the same poses; match by centre.
  const near = (a: Vec3, b: Vec3) => norm(sub(a, b)) <= 1e-7 * Math.max(1, sceneSize);
  const rotationNumber = (c: Vec3) => rotation.findIndex((s) => near(s.center, c)) + 1;
  orthogonal.forEach((s, index) => {
    const ref: SolutionRef = { set: "orthogonal", index };
    if (s.det !== -1) {
      if (!result.rotation)
        markers.push({
          ref,
          kind: "rotation",
          label: `O${index + 1}`,
          title: `Orthogonal solution ${index + 1} (det +1)`,
          center: s.center,
          R: s.R,
        });
      return;
    }
    const twin = s.mirror_of == null ? undefined : orthogonal[s.mirror_of]?.center;
    const k = twin ? rotationNumber(twin) : 0;
    markers.push({
      ref,
      kind: "mirror",
      label: k > 0 ? `O′${k}` : `O′#${index + 1}`,
      title: `Orthogonal solution ${index + 1} (det −1${twin ? ", mirror of " + (k > 0 ? `O${k}` : `#${(s.mirror_of ?? 0) + 1}`) : ""})`,
      center: s.center,
      twin,
    });
  });
  (result.least_squares?.solutions ?? []).forEach((s, index) =>
    markers.push({
      ref: { set: "least_squares", index },
      kind: "least_squares",
      label: `LS${index + 1}`,
      title: `Least-squares minimum ${index + 1}`,
      center: s.center,
      R: s.R,
    }),
  );
  if (result.ransac)
    markers.push({
      ref: { set: "ransac", index: 0 },
      kind: "ransac",
      label: "RANSAC",
      title: `RANSAC pose (${result.ransac.inliers.length} inliers)`,
      center: result.ransac.center,
      R: result.ransac.R,
    });
  return markers;
}
