// Where the atlas samples: a square of optical centres in a plane placed in the triangle's frame,
// and the 2D map coordinates used to draw over it.
import type { AtlasGrid, Vec3 } from "pnpkit";
import { add, combine, cross, dot, scale, sub, type TriangleFrame } from "./scene_triangle";

export interface AtlasPlane {
  /** horizontal: parallel to M1M2M3 at `height`; vertical: through the centroid, containing the normal. */
  kind: "horizontal" | "vertical";
  /** Height above the triangle's plane (along its normal) of the horizontal plane. */
  height: number;
  /** Direction, in degrees from M1->M2 towards the in-plane axis e2, of the vertical plane's u axis. */
  azimuthDeg: number;
  /** Half-width of the square. */
  extent: number;
  /** Cells per side. */
  resolution: number;
}

/** The map: its centre in 3D, unit axes u (right) and v (up), and its unit normal. */
export interface MapFrame {
  kind: AtlasPlane["kind"];
  center: Vec3;
  u: Vec3;
  v: Vec3;
  normal: Vec3;
  extent: number;
  resolution: number;
}

export function mapFrame(frame: TriangleFrame, plane: AtlasPlane): MapFrame {
  const common = { kind: plane.kind, extent: plane.extent, resolution: plane.resolution };
  if (plane.kind === "horizontal")
    return { ...common, center: add(frame.centroid, scale(frame.normal, plane.height)), u: frame.e1, v: frame.e2, normal: frame.normal };
  const phi = (plane.azimuthDeg * Math.PI) / 180;
  const d = combine([0, 0, 0], frame.e1, Math.cos(phi), frame.e2, Math.sin(phi));
  return { ...common, center: frame.centroid, u: d, v: frame.normal, normal: cross(d, frame.normal) };
}

/** The cell size of the map. */
export const cellSize = (map: MapFrame): number => (2 * map.extent) / map.resolution;

/** Row 0 is the top of the map, so the counts fill an ImageData as they come; samples at cell centres. */
export function atlasGrid(triangle: [Vec3, Vec3, Vec3], map: MapFrame): AtlasGrid {
  const s = cellSize(map);
  const corner = map.extent - s / 2;
  return {
    triangle,
    origin: combine(map.center, map.u, -corner, map.v, corner),
    step_u: scale(map.u, s),
    step_v: scale(map.v, -s),
    columns: map.resolution,
    rows: map.resolution,
  };
}

/** A 3D point in map coordinates, with its signed distance off the map's plane. */
export function toMap(map: MapFrame, p: Vec3): { u: number; v: number; off: number } {
  const d = sub(p, map.center);
  return { u: dot(d, map.u), v: dot(d, map.v), off: dot(d, map.normal) };
}

/** The optical centre sampled by cell (i, j): origin + i*step_u + j*step_v. */
export function cellCenter(grid: AtlasGrid, i: number, j: number): Vec3 {
  return combine(grid.origin, grid.step_u, i, grid.step_v, j);
}

/** Default placements following a camera centre: its height above M1M2M3 and its azimuth around the centroid. */
export function cameraPlacement(frame: TriangleFrame, center: Vec3): { height: number; azimuthDeg: number } {
  const d = sub(center, frame.centroid);
  return {
    height: dot(d, frame.normal),
    azimuthDeg: (Math.atan2(dot(d, frame.e2), dot(d, frame.e1)) * 180) / Math.PI,
  };
}
