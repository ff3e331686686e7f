// The plain objects the TypeScript API takes and gives. They are shaped like the interchange format
// (docs: ../shared/docs/json-format.md, and `pnpkit solve --help`), key for key, so that a result
// of `Pnpkit.solve` deep-equals the CLI's output line for the same problem.

export type Vec2 = [number, number];
export type Vec3 = [number, number, number];
/** Row-major 3x3, as a list of rows. */
export type Mat3 = [Vec3, Vec3, Vec3];

export type DefinitionName = "distance" | "rotation" | "orthogonal";
export type CaseName = "i" | "ii" | "iii" | "iv" | "";
export type PointConfigurationName = "general" | "collinear" | "coincident" | "coplanar";
export type RayConfigurationName = "general" | "coplanar" | "coincident";

export interface Intrinsics {
  fx: number;
  fy: number;
  cx: number;
  cy: number;
  skew?: number;
}

/** Robust estimation options (the problem's `ransac` object). */
export interface RansacOptions {
  /** Inlier threshold in pixels; needs intrinsics. */
  threshold_px?: number;
  /** Inlier threshold in normalized image units (radians for bearings); without intrinsics. */
  threshold?: number;
  confidence?: number;
  max_iterations?: number;
  seed?: number;
}

/**
 * A problem. Give the image side in exactly one form: `image_points` with `intrinsics` (pixels),
 * `image_points` alone (normalized), `bearings`, or `distances` with `ray_angles` (no object_points).
 */
export interface Problem {
  id?: string;
  object_points?: Vec3[];
  image_points?: Vec2[];
  intrinsics?: Intrinsics;
  bearings?: Vec3[];
  distances?: number[][];
  ray_angles?: number[][];
  definitions?: DefinitionName[];
  tolerance?: number;
  ransac?: RansacOptions;
}

export interface Configuration {
  n: number;
  points: PointConfigurationName;
  rays: RayConfigurationName;
  notes: string[];
  ill_conditioned: boolean;
  condition_number: number;
  /** n >= 4 only: the triple whose P3P solutions were the candidates. */
  triple?: [number, number, number];
}

/** The fields every exact solution carries after its unknowns. */
export interface RatiosAndCase {
  /** Depth ratios x2/x1 and x3/x1. */
  y2: number;
  y3: number;
  residual: number;
  case: CaseName;
  case_meaning: string;
}

export interface DistanceSolution extends RatiosAndCase {
  distances: number[];
}

export interface PoseSolution extends RatiosAndCase {
  R: Mat3;
  t: Vec3;
  center: Vec3;
  /** Orthogonal set only: +1 or -1. */
  det?: number;
  /** Orthogonal set only: index of the twin reflected across M1M2M3, or null. */
  mirror_of?: number | null;
  depths: number[];
  distances: number[];
}

/** Theorem 6: the optical centres of a collinear problem fill this circle. */
export interface Family {
  line_point: Vec3;
  line_direction: Vec3;
  circle_center: Vec3;
  circle_radius: number;
}

export interface SolutionSet<S> {
  count: number;
  /** null where the set is infinite (collinear points). */
  upper_bound: number | null;
  family?: Family;
  solutions: S[];
}

/** Result 3's pair: a rotation solution and its mirror across M1M2M3 that both fit every point. */
export interface MirrorPair {
  orthogonal: [number | null, number | null];
  rotation: number | null;
  line_distance: number;
  image_spread: number;
  only_solutions: boolean;
}

export interface LeastSquaresSolution {
  R: Mat3;
  t: Vec3;
  center: Vec3;
  residual: number;
  cost: number;
  /** Present with intrinsics. */
  rms_px?: number;
}

export interface RansacResult {
  inliers: number[];
  iterations: number;
  R: Mat3;
  t: Vec3;
  center: Vec3;
  /** Present with intrinsics. */
  rms_px?: number;
  /** The largest ray angle (rad) over the inliers. */
  residual: number;
}

export interface Result {
  id: string | null;
  configuration: Configuration;
  distance?: SolutionSet<DistanceSolution>;
  rotation?: SolutionSet<PoseSolution>;
  orthogonal?: SolutionSet<PoseSolution>;
  mirror_pair?: MirrorPair;
  least_squares?: { solutions: LeastSquaresSolution[] };
  ransac?: RansacResult;
}

/** What a bad problem gives in the JSON format; the API throws PnpError instead. */
export interface ErrorResult {
  id: string | null;
  error: { code: string; message: string };
}

/** Theorem 3's four-solution construction (Section 4). */
export interface Theorem3Construction {
  case: 1 | 2;
  /** 0-based vertex with the right angle (case 2), or null. */
  right_angle_vertex: number | null;
  foot: Vec3;
  center: Vec3;
  camera_R: Mat3;
  camera_t: Vec3;
  /** What that camera sees: a P3P problem ready for solve(). */
  problem: Problem;
  /** The constructed solutions' distances X_i. */
  distances: Vec3[];
  R: Mat3[];
  t: Vec3[];
  geometric_count: number;
}

/**
 * The solution-count atlas: the number of Def 2 (rotation) P3P solutions for a camera whose optical
 * centre is at origin + i*step_u + j*step_v, column i in [0, columns), row j in [0, rows).
 */
export interface AtlasGrid {
  triangle: [Vec3, Vec3, Vec3];
  origin: Vec3;
  step_u: Vec3;
  step_v: Vec3;
  columns: number;
  rows: number;
  tolerance?: number;
}

export interface Atlas {
  columns: number;
  rows: number;
  /** Row-major (row j at j*columns): the count 0..4, or 255 where undefined (on the plane M1M2M3 or at a control point). */
  counts: Uint8Array;
}
