// The three.js objects of the 3D view, built from display geometry only (no pose maths here).
import * as THREE from "three";
import type { Family, Mat3, Vec3 } from "pnpkit";
import type { MarkerKind } from "./scene_markers";
import { add, combine, cross, dot, norm, scale, sub, type TriangleFrame } from "./scene_triangle";

export const COLORS = {
  points: "#1f2328",
  rotation: "#e4572e",
  mirror: "#2e86de",
  least_squares: "#2a9d55",
  ransac: "#8e44ad",
  family: "#d6267a",
  plane: "#7fb3d5",
  emphasis: "#111111",
} as const;

const v3 = (p: Vec3) => new THREE.Vector3(p[0], p[1], p[2]);

function segments(pairs: Vec3[], material: THREE.LineBasicMaterial): THREE.LineSegments {
  const geometry = new THREE.BufferGeometry().setAttribute("position", new THREE.Float32BufferAttribute(pairs.flat(), 3));
  return new THREE.LineSegments(geometry, material);
}

/** A round dot texture, so that THREE.Points draws discs instead of squares. */
function discTexture(): THREE.Texture {
  const size = 64;
  const canvas = document.createElement("canvas");
  canvas.width = canvas.height = size;
  const ctx = canvas.getContext("2d");
  if (ctx) {
    ctx.fillStyle = "#fff";
    ctx.beginPath();
    ctx.arc(size / 2, size / 2, size / 2 - 2, 0, 2 * Math.PI);
    ctx.fill();
  }
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  return texture;
}

/** Control points as fixed-size screen discs: they stay visible however far the centres are. */
export function controlPoints(points: Vec3[]): THREE.Points {
  const geometry = new THREE.BufferGeometry().setAttribute("position", new THREE.Float32BufferAttribute(points.flat(), 3));
  const material = new THREE.PointsMaterial({
    color: COLORS.points,
    size: 9,
    sizeAttenuation: false,
    map: discTexture(),
    alphaTest: 0.5,
  });
  return new THREE.Points(geometry, material);
}

/** The plane M1M2M3: the triangle itself, and a faint square of the plane around the scene. */
export function planeOf(points: [Vec3, Vec3, Vec3], frame: TriangleFrame, around: Vec3, halfSize: number): THREE.Group {
  const group = new THREE.Group();
  const fill = (corners: Vec3[], opacity: number) =>
    new THREE.Mesh(
      new THREE.BufferGeometry()
        .setAttribute("position", new THREE.Float32BufferAttribute(corners.flat(), 3))
        .setIndex(corners.length === 3 ? [0, 1, 2] : [0, 1, 2, 0, 2, 3]),
      new THREE.MeshBasicMaterial({
        color: COLORS.plane,
        transparent: true,
        opacity,
        side: THREE.DoubleSide,
        depthWrite: false,
      }),
    );
  // The square is centred on the scene's middle dropped onto the plane.
  const c = sub(around, scale(frame.normal, dot(sub(around, frame.centroid), frame.normal)));
  const corner = (s: number, r: number) => combine(c, frame.e1, s * halfSize, frame.e2, r * halfSize);
  group.add(fill([corner(-1, -1), corner(1, -1), corner(1, 1), corner(-1, 1)], 0.08));
  group.add(fill(points, 0.35));
  group.add(
    segments([points[0], points[1], points[1], points[2], points[2], points[0]], new THREE.LineBasicMaterial({ color: COLORS.plane })),
  );
  return group;
}

const markerGeometry: Record<MarkerKind, () => THREE.BufferGeometry> = {
  rotation: () => new THREE.IcosahedronGeometry(1, 2),
  mirror: () => new THREE.OctahedronGeometry(1.15),
  least_squares: () => new THREE.BoxGeometry(1.5, 1.5, 1.5),
  ransac: () => new THREE.TetrahedronGeometry(1.4),
};

export function markerMesh(kind: MarkerKind, center: Vec3, radius: number): THREE.Mesh {
  const mesh = new THREE.Mesh(markerGeometry[kind](), new THREE.MeshLambertMaterial({ color: COLORS[kind] }));
  mesh.position.copy(v3(center));
  mesh.scale.setScalar(radius);
  return mesh;
}

/** Faint rays from a centre to every control point; the selected marker's are drawn strong. */
export function rays(center: Vec3, points: Vec3[], kind: MarkerKind): THREE.LineSegments {
  const lines = segments(points.flatMap((p) => [center, p]), new THREE.LineBasicMaterial({ transparent: true }));
  emphasizeRays(lines, kind, false);
  return lines;
}

export function emphasizeRays(lines: THREE.LineSegments, kind: MarkerKind, on: boolean): void {
  const material = lines.material as THREE.LineBasicMaterial;
  material.opacity = on ? 0.95 : 0.22;
  material.color.set(on ? COLORS.emphasis : COLORS[kind]);
}

/**
 * A camera frustum at the optical centre. The camera's axes are the rows of R and it looks along its
 * +z; the little triangle on top marks image "up" (-y, since image y grows downwards).
 */
export function frustum(R: Mat3, center: Vec3, depth: number, color: string): THREE.LineSegments {
  const w = 0.75 * depth;
  const h = 0.5 * depth;
  const c: Vec3[] = [
    [-w, -h, depth],
    [w, -h, depth],
    [w, h, depth],
    [-w, h, depth],
  ];
  const apex: Vec3 = [0, 0, 0];
  const top: Vec3 = [0, -1.6 * h, depth];
  const lines = segments(
    [apex, c[0], apex, c[1], apex, c[2], apex, c[3], c[0], c[1], c[1], c[2], c[2], c[3], c[3], c[0], c[0], top, top, c[1]],
    new THREE.LineBasicMaterial({ color }),
  );
  // world = center + R^T p (Matrix4.set takes rows; the rows of R^T are the columns of R).
  lines.matrixAutoUpdate = false;
  lines.matrix.set(
    R[0][0], R[1][0], R[2][0], center[0],
    R[0][1], R[1][1], R[2][1], center[1],
    R[0][2], R[1][2], R[2][2], center[2],
    0, 0, 0, 1,
  );
  return lines;
}

export function mirrorLink(a: Vec3, b: Vec3, dash: number): THREE.LineSegments {
  const lines = segments([a, b], new THREE.LineDashedMaterial({ color: "#555", dashSize: dash, gapSize: dash }));
  lines.computeLineDistances();
  return lines;
}

/** Theorem 6: the circle of optical centres around the line of collinear control points. */
export function familyCircle(family: Family, points: Vec3[], margin: number): THREE.Group {
  const d = scale(family.line_direction, 1 / norm(family.line_direction));
  const helper: Vec3 = Math.abs(d[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const u = cross(d, helper);
  const a = scale(u, 1 / norm(u));
  const b = cross(d, a);
  const steps = 128;
  const ring: Vec3[] = [];
  for (let k = 0; k < steps; k++) {
    const phi = (2 * Math.PI * k) / steps;
    const r = family.circle_radius;
    ring.push(combine(family.circle_center, a, r * Math.cos(phi), b, r * Math.sin(phi)));
  }
  const material = new THREE.LineBasicMaterial({ color: COLORS.family });
  const group = new THREE.Group();
  group.add(new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(ring.map(v3)), material));
  // The line spans the control points and the circle's centre, plus a margin.
  const ts = [...points, family.circle_center].map((p) => dot(sub(p, family.line_point), d));
  const along = (t: number) => add(family.line_point, scale(d, t));
  group.add(segments([along(Math.min(...ts) - margin), along(Math.max(...ts) + margin)], material));
  return group;
}

/** Free the GPU side of everything under root. */
export function disposeTree(root: THREE.Object3D): void {
  const seen = new Set<{ dispose(): void }>();
  root.traverse((o) => {
    const withStuff = o as Partial<THREE.Mesh>;
    if (withStuff.geometry) seen.add(withStuff.geometry);
    const materials = withStuff.material === undefined ? [] : ([] as THREE.Material[]).concat(withStuff.material);
    for (const m of materials) {
      seen.add(m);
      const map = (m as THREE.PointsMaterial).map;
      if (map) seen.add(map);
    }
  });
  seen.forEach((d) => d.dispose());
  root.clear();
}
