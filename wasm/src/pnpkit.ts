// The typed API over the wasm build of the C ABI: one method per PNP_API function (C_FUNCTIONS),
// plain objects of the JSON format in and out, PnpError for every failing status. No maths here.
import { PnpError } from "./errors.js";
import { CONSTANTS as C, STRUCTS } from "./generated/layout.js";
import { Heap, type Frame } from "./heap.js";
import type { PnpkitModule, Pointer, Status } from "./module.js";
import { DEFINITIONS, LIMITS, Reader, isObject, writeOptions, writeProblem, type ParsedProblem } from "./problem.js";
import { ResultReader, allocateSets, readConfiguration, type CaseTexts } from "./result.js";
import createPnpkitModule from "./pnpkit_wasm.cjs";
import type {
  Atlas, AtlasGrid, CaseName, Configuration, DefinitionName, Family, Mat3, Problem, RansacResult, Result,
  Theorem3Construction, Vec3,
} from "./types.js";

/** A pose: X_cam = R M + t. */
export interface Pose {
  R: Mat3;
  t: Vec3;
}

/** M1, M2, M3. */
export type Triangle = [Vec3, Vec3, Vec3];

/** pnp_p3p_batch's answers: problem i's count at counts[i], its poses' row-major R at R[36 i + 9 k] and
 * t at t[12 i + 3 k]; status is "ok", or the status name of the first problem that failed its checks
 * (its count is 0; the others are solved). */
export interface P3PBatch {
  counts: Uint8Array;
  R: Float64Array;
  t: Float64Array;
  status: string;
}

/** pnp_options_default, in the problem's terms. */
export interface DefaultOptions {
  tolerance: number;
  definitions: DefinitionName[];
}

/** pnp_ransac_options_default (threshold 2, in pixels) or pnp_ransac_options_for_kind. */
export interface RansacDefaults {
  threshold: number;
  confidence: number;
  max_iterations: number;
  seed: number;
}

/** The depth-ratio system (CN1) of Section 5.2. */
export interface DepthRatioQuartics {
  /** Each row's five coefficients of y2 = x2/x1, ascending. */
  coefficients: number[][];
  /** Which equation each row is (0-based): (i, i) or the cross term (i, j) of (5.4). */
  equations: [number, number][];
}

export interface LoadOptions {
  /** The bytes of pnpkit_wasm.wasm. Without them: read from beside this file under Node, fetched
   * from beside it elsewhere (a bundle must then ship the .wasm next to itself). */
  wasmBinary?: ArrayBuffer | Uint8Array;
}

/** Each C function of pnpkit.h and the method that wraps it. */
export const C_FUNCTIONS: Record<string, keyof Pnpkit> = {
  pnp_status_string: "statusString",
  pnp_status_name: "statusName",
  pnp_version: "version",
  pnp_options_default: "defaultOptions",
  pnp_case_name: "caseName",
  pnp_case_meaning: "caseMeaning",
  pnp_solve: "solve",
  pnp_classify: "classify",
  pnp_rays: "rays",
  pnp_distances_from_depths: "distancesFromDepths",
  pnp_depths_from_distances: "depthsFromDistances",
  pnp_depths_from_pose: "depthsFromPose",
  pnp_pose_from_depths: "poseFromDepths",
  pnp_mirror_pose: "mirrorPose",
  pnp_p3p: "p3p",
  pnp_p3p_batch: "p3pBatch",
  pnp_construct_theorem3: "constructTheorem3",
  pnp_family_pose: "familyPose",
  pnp_depth_ratio_quartics: "depthRatioQuartics",
  pnp_common_depth_ratios: "commonDepthRatios",
  pnp_construct_mirror_pair: "constructMirrorPair",
  pnp_solution_count_atlas: "solutionCountAtlas",
  pnp_ransac_options_default: "defaultRansacOptions",
  pnp_ransac_options_for_kind: "ransacOptionsForKind",
  pnp_ransac: "ransac",
};

// A variable, so that bundlers for the browser leave Node's fs alone: only Node takes that branch.
const NODE_FS = "node:fs/promises";

/** pnpkit_wasm.wasm from beside this file. */
async function siblingWasm(): Promise<ArrayBuffer | Uint8Array> {
  const url = new URL("./pnpkit_wasm.wasm", import.meta.url);
  if (url.protocol === "file:") {
    const fs = (await import(NODE_FS)) as { readFile(path: URL): Promise<Uint8Array> };
    return fs.readFile(url);
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`pnpkit: cannot fetch ${url}: ${response.status} ${response.statusText}`);
  return response.arrayBuffer();
}

/** Instantiates the wasm module. */
export async function loadPnpkit(options: LoadOptions = {}): Promise<Pnpkit> {
  const wasmBinary = options.wasmBinary ?? (await siblingWasm());
  return new Pnpkit((await createPnpkitModule({ wasmBinary })) as PnpkitModule);
}

export class Pnpkit {
  /** The raw module, for callers that manage heap buffers themselves (see module.ts). */
  readonly module: PnpkitModule;
  private readonly heap: Heap;
  private readonly cases: CaseTexts;
  private readonly results: ResultReader;
  private readonly reader: Reader;

  /** Use loadPnpkit(). */
  constructor(module: PnpkitModule) {
    this.module = module;
    this.heap = new Heap(module);
    this.reader = new Reader((status, message) => {
      throw this.error(status, message);
    });
    this.cases = { name: [], meaning: [] };
    for (let c = 0; c <= C.PNP_CASE_IV; ++c) {
      this.cases.name.push(this.caseName(c));
      this.cases.meaning.push(this.caseMeaning(c));
    }
    this.results = new ResultReader(this.heap, this.cases);
  }

  // ---- Names ----

  /** "MAJOR.MINOR.PATCH". */
  version(): string {
    return this.heap.string(this.module._pnp_version());
  }
  /** A pnp_status_t in English. */
  statusString(status: number): string {
    return this.heap.string(this.module._pnp_status_string(status));
  }
  /** A pnp_status_t's JSON code, e.g. "not_finite". */
  statusName(status: number): string {
    return this.heap.string(this.module._pnp_status_name(status));
  }
  /** "i" to "iv" for a pnp_case_t; "" otherwise. */
  caseName(c: number): CaseName {
    return this.heap.string(this.module._pnp_case_name(c)) as CaseName;
  }
  /** A case's geometric meaning in words; "" otherwise. */
  caseMeaning(c: number): string {
    return this.heap.string(this.module._pnp_case_meaning(c));
  }

  defaultOptions(): DefaultOptions {
    return this.heap.frame((frame) => {
      const O = STRUCTS.options;
      const o = frame.alloc(O.size);
      this.module._pnp_options_default(o);
      const bits = this.heap.u32(o + O.definitions);
      const definitions = (Object.keys(DEFINITIONS) as DefinitionName[]).filter((d) => bits & DEFINITIONS[d]);
      return { tolerance: this.heap.f64(o + O.tolerance), definitions };
    });
  }

  // ---- Solving ----

  /** Every solution under each requested definition: what `pnpkit solve` prints for the problem,
   * with `ransac` when the problem asks for it. */
  solve(problem: Problem): Result {
    return this.withProblem(problem, (frame, parsed, p, o) => {
      const r = frame.alloc(STRUCTS.result.size);
      // Room for PNP_MAX_SOLUTIONS per set makes one call enough, except for a long least-squares
      // list: then the call says how many, and runs again.
      allocateSets(frame, r, parsed.n, C.PNP_MAX_SOLUTIONS);
      this.sizeQuery("pnp_solve", () => this.module._pnp_solve(p, o, r), () => allocateSets(frame, r, parsed.n),
                     () => this.heap.string(r + STRUCTS.result.message));
      const result = this.results.read(r, parsed);
      if (parsed.ransac) result.ransac = this.runRansac(frame, parsed, p);
      return result;
    });
  }

  /** The configuration alone: points, rays, notes. */
  classify(problem: Problem): Configuration {
    return this.withProblem(problem, (frame, _parsed, p, o) => {
      const r = frame.alloc(STRUCTS.result.size);
      this.check(this.module._pnp_classify(p, o, r), "pnp_classify", this.heap.string(r + STRUCTS.result.message));
      return readConfiguration(this.heap, r + STRUCTS.result.configuration);
    });
  }

  /** Robust estimation with the problem's `ransac` options; without them, the defaults for the
   * problem's image kind (ransacOptionsForKind: 2 px with intrinsics, 0.0025 without). */
  ransac(problem: Problem): RansacResult {
    return this.withProblem(problem, (frame, parsed, p) => this.runRansac(frame, parsed, p));
  }

  defaultRansacOptions(): RansacDefaults {
    return this.readRansacOptions((o) => this.module._pnp_ransac_options_default(o));
  }

  /** The defaults for an image kind: threshold 2 (pixels) for "pixels", 0.0025 for "normalized"
   * (normalized image units) and "bearings" (radians), what ransac() uses without options. */
  ransacOptionsForKind(kind: "pixels" | "normalized" | "bearings"): RansacDefaults {
    const kinds: Record<string, number> = {
      pixels: C.PNP_IMAGE_PIXELS, normalized: C.PNP_IMAGE_NORMALIZED, bearings: C.PNP_IMAGE_BEARINGS,
    };
    if (typeof kind !== "string" || !Object.hasOwn(kinds, kind)) {
      this.reader.invalid(`kind ${JSON.stringify(kind)} is not one of "pixels", "normalized", "bearings"`);
    }
    return this.readRansacOptions((o) => this.check(this.module._pnp_ransac_options_for_kind(kinds[kind], o),
                                                    "pnp_ransac_options_for_kind"));
  }

  private readRansacOptions(fill: (o: Pointer) => void): RansacDefaults {
    return this.heap.frame((frame) => {
      const O = STRUCTS.ransac_options, h = this.heap;
      const o = frame.alloc(O.size);
      fill(o);
      return {
        threshold: h.f64(o + O.threshold),
        confidence: h.f64(o + O.confidence),
        max_iterations: h.u32(o + O.max_iterations),
        seed: h.u64(o + O.seed),
      };
    });
  }

  // ---- Conversions (Result 1, Section 3) ----

  /** The rays m_i of a problem. */
  rays(problem: Problem): Vec3[] {
    return this.withProblem(problem, (frame, parsed, p) => {
      const rays = frame.alloc(24 * parsed.n);
      const status = this.module._pnp_rays(p, rays, 3 * parsed.n);
      this.check(status, "pnp_rays", this.explain(p, status));
      return this.heap.rows<Vec3>(rays, parsed.n, 3);
    });
  }

  /** X_i = |x_i| |m_i|. */
  distancesFromDepths(rays: Vec3[], depths: number[]): number[] {
    return this.perPoint("pnp_distances_from_depths", this.module._pnp_distances_from_depths, rays, depths, "depths");
  }

  /** x_i = X_i / |m_i|. */
  depthsFromDistances(rays: Vec3[], distances: number[]): number[] {
    return this.perPoint("pnp_depths_from_distances", this.module._pnp_depths_from_distances, rays, distances,
                         "distances");
  }

  /** x_i from (3.2) given a pose. */
  depthsFromPose(objectPoints: Vec3[], rays: Vec3[], R: Mat3, t: Vec3): number[] {
    const { points, n, flatRays } = this.pointsAndRays(objectPoints, rays);
    const r = this.reader.fixedRows(R, "R", 3, 3), tt = this.reader.vector(t, "t", 3);
    this.reader.finite(points, "object_points", 3);
    this.reader.finite(flatRays, "rays", 3);
    this.reader.finite(r, "R", 3);
    this.reader.finite(tt, "t");
    return this.heap.frame((frame) => {
      const depths = frame.alloc(8 * n);
      this.check(this.module._pnp_depths_from_pose(n, frame.doubles(points), frame.doubles(flatRays), frame.doubles(r),
                                                   frame.doubles(tt), depths), "pnp_depths_from_pose");
      return this.heap.f64s(depths, n);
    });
  }

  /** (R, t), det R = +1, from the depths of the first three points (3.5). */
  poseFromDepths(objectPoints: Vec3[], rays: Vec3[], depths: number[]): Pose {
    const { points, n, flatRays } = this.pointsAndRays(objectPoints, rays);
    const x = this.reader.vector(depths, "depths", n);
    this.reader.finite(points, "object_points", 3);
    this.reader.finite(flatRays, "rays", 3);
    this.reader.finite(x, "depths");
    return this.heap.frame((frame) => {
      const [R, t] = [frame.alloc(72), frame.alloc(24)];
      this.check(this.module._pnp_pose_from_depths(n, frame.doubles(points), frame.doubles(flatRays), frame.doubles(x),
                                                   R, t), "pnp_pose_from_depths");
      return this.pose(R, t);
    });
  }

  /** The reflection of a pose across the plane of the triangle (the Def 3 twin). */
  mirrorPose(triangle: Triangle, R: Mat3, t: Vec3): Pose {
    const tri = this.reader.fixedRows(triangle, "triangle", 3, 3);
    const r = this.reader.fixedRows(R, "R", 3, 3), tt = this.reader.vector(t, "t", 3);
    this.reader.finite(tri, "triangle", 3);
    this.reader.finite(r, "R", 3);
    this.reader.finite(tt, "t");
    return this.heap.frame((frame) => {
      const [RMirror, tMirror] = [frame.alloc(72), frame.alloc(24)];
      this.check(this.module._pnp_mirror_pose(frame.doubles(tri), frame.doubles(r), frame.doubles(tt), RMirror, tMirror),
                 "pnp_mirror_pose");
      return this.pose(RMirror, tMirror);
    });
  }

  // ---- Fast P3P ----

  /** The Def 2 poses of a P3P problem alone (at most 4), with no classification: bearings are the
   * rays m_i, any nonzero length (normalized image points [u, v, 1] serve). */
  p3p(objectPoints: Triangle, bearings: Triangle): Pose[] {
    const M = this.reader.fixedRows(objectPoints, "object_points", 3, 3);
    const m = this.reader.fixedRows(bearings, "bearings", 3, 3);
    this.reader.finite(M, "object_points", 3);
    this.reader.finite(m, "bearings", 3);
    return this.heap.frame((frame) => {
      const [R, t, count] = [frame.alloc(8 * 36), frame.alloc(8 * 12), frame.alloc(8)];
      const status = this.module._pnp_p3p(frame.doubles(M), frame.doubles(m), R, t, count);
      // pnp_p3p has no message: pnp_solve's, on the same points, names what is wrong.
      this.check(status, "pnp_p3p", status === C.PNP_OK ? "" :
        this.explain(writeProblem(frame, this.reader.problem({ object_points: objectPoints, bearings })), status));
      return Array.from({ length: this.heap.u32(count) }, (_, k) => this.pose(R + 72 * k, t + 24 * k));
    });
  }

  /** Many P3P problems in one call: 9 doubles of object points and 9 of bearings per problem.
   * threads: 0 for the hardware's concurrency; this build has no threads and runs every value as 1. */
  p3pBatch(objectPoints: ArrayLike<number>, bearings: ArrayLike<number>, threads = 1): P3PBatch {
    const r = this.reader;
    if (objectPoints.length % 9 !== 0) r.invalid(`object_points has ${objectPoints.length} numbers, not a multiple of 9`);
    if (bearings.length !== objectPoints.length)
      r.invalid(`bearings has ${bearings.length} numbers, expected ${objectPoints.length}`);
    const n = objectPoints.length / 9, th = r.integer(threads, "threads");
    if (n > LIMITS.maxBatch) {
      this.fail(C.PNP_ERR_INVALID_COUNT, `object_points holds ${n} problems, more than the ${LIMITS.maxBatch} one call takes`);
    }
    return this.heap.frame((frame) => {
      const [R, t, counts] = [frame.alloc(8 * 36 * n), frame.alloc(8 * 12 * n), frame.alloc(n)];
      const status = this.module._pnp_p3p_batch(n, frame.doubles(objectPoints), frame.doubles(bearings), R, t, counts, th);
      if (status === C.PNP_ERR_NULL_POINTER || status === C.PNP_ERR_INTERNAL) this.check(status, "pnp_p3p_batch");
      const m = this.module;
      return {
        counts: m.HEAPU8.slice(counts, counts + n),
        R: m.HEAPF64.slice(R >> 3, (R >> 3) + 36 * n),
        t: m.HEAPF64.slice(t >> 3, (t >> 3) + 12 * n),
        status: this.statusName(status),
      };
    });
  }

  // ---- Constructors ----

  /** Theorem 3's four-solution configuration over the triangle, at height h (Section 4). */
  constructTheorem3(triangle: Triangle, height: number): Theorem3Construction {
    const tri = this.reader.fixedRows(triangle, "triangle", 3, 3);
    const h = this.reader.number(height, "height");
    return this.heap.frame((frame) => {
      const T = STRUCTS.theorem3, heap = this.heap;
      const out = frame.alloc(T.size);
      this.check(this.module._pnp_construct_theorem3(frame.doubles(tri), h, out), "pnp_construct_theorem3",
                 heap.string(out + T.message, C.PNP_MESSAGE_CAPACITY));
      const count = heap.u32(out + T.solution_count);
      const vertex = heap.i32(out + T.right_angle_vertex);
      return {
        case: heap.i32(out + T.case_number) as 1 | 2,
        right_angle_vertex: vertex < 0 ? null : vertex,
        foot: heap.vec3(out + T.foot),
        center: heap.vec3(out + T.center),
        camera_R: heap.mat3(out + T.camera_R),
        camera_t: heap.vec3(out + T.camera_t),
        problem: { object_points: triangle.map((m): Vec3 => [m[0], m[1], m[2]]), bearings: heap.rows<Vec3>(out + T.bearings, 3, 3) },
        distances: heap.rows<Vec3>(out + T.distances, count, 3),
        R: Array.from({ length: count }, (_, k) => heap.mat3(out + T.R + 72 * k)),
        t: heap.rows<Vec3>(out + T.t, count, 3),
        geometric_count: heap.i32(out + T.geometric_count),
      };
    });
  }

  /** Result 3's configuration: p3p plus points M_{3+k} = O + lambda_k (O' - O) on the line through
   * rotation solution `solution`'s optical centre O and its mirror O'. The same image side. */
  constructMirrorPair(p3p: Problem, solution: number, lambdas: number[]): Problem {
    const index = this.reader.integer(solution, "solution");
    const ls = this.reader.numbers(lambdas, "lambdas");
    this.reader.finite(ls, "lambdas");
    return this.withProblem(p3p, (frame, parsed, p) => {
      const width = parsed.kind === C.PNP_IMAGE_BEARINGS ? 3 : 2;
      const lambdaPtr = frame.doubles(ls), nOut = frame.alloc(4);
      let [capacity, objectPoints, imagePoints] = [0, frame.alloc(0), frame.alloc(0)];
      this.sizeQuery("pnp_construct_mirror_pair",
        () => this.module._pnp_construct_mirror_pair(p, index, lambdaPtr, ls.length, objectPoints, imagePoints, capacity, nOut),
        () => {
          capacity = this.heap.u32(nOut);
          [objectPoints, imagePoints] = [frame.alloc(24 * capacity), frame.alloc(8 * width * capacity)];
        }, (status) => this.explain(p, status));
      const n = this.heap.u32(nOut);
      const out: Problem = { object_points: this.heap.rows<Vec3>(objectPoints, n, 3) };
      if (width === 3) {
        out.bearings = this.heap.rows<Vec3>(imagePoints, n, 3);
      } else {
        out.image_points = this.heap.rows<[number, number]>(imagePoints, n, 2);
        if (parsed.intrinsics) out.intrinsics = { ...parsed.intrinsics };
      }
      return out;
    });
  }

  // ---- n >= 4 ----

  /** A member of a collinear problem's family (Theorem 6): the pose whose optical centre is at
   * `angle` (radians) on the family's circle. */
  familyPose(problem: Problem, family: Family, angle: number): Pose {
    if (!isObject(family)) this.reader.invalid("family is not an object");
    const F = STRUCTS.family;
    const vectors = (["line_point", "line_direction", "circle_center"] as const).map(
      (k) => [F[k], this.reader.vector(family[k], `family.${k}`, 3)] as const);
    (["line_point", "line_direction", "circle_center"] as const).forEach((k, i) => this.reader.finite(vectors[i][1], `family.${k}`));
    const radius = this.reader.finiteNumber(family.circle_radius, "family.circle_radius");
    const a = this.reader.finiteNumber(angle, "angle");
    return this.withProblem(problem, (frame, _parsed, p) => {
      const f = frame.alloc(F.size);
      this.heap.setI32(f + F.present, 1);
      for (const [offset, v] of vectors) this.heap.setF64s(f + offset, v);
      this.heap.setF64(f + F.circle_radius, radius);
      const [R, t] = [frame.alloc(72), frame.alloc(24)];
      const status = this.module._pnp_family_pose(p, f, a, R, t);
      this.check(status, "pnp_family_pose", this.explain(p, status));
      return this.pose(R, t);
    });
  }

  /** The (n-1)(n-2)/2 quartics in y2 of (CN1), Section 5.2 (n >= 4). */
  depthRatioQuartics(problem: Problem): DepthRatioQuartics {
    return this.withProblem(problem, (frame, _parsed, p) => {
      const rows = frame.alloc(4);
      let [capacity, coefficients, equations] = [0, frame.alloc(0), frame.alloc(0)];
      this.sizeQuery("pnp_depth_ratio_quartics",
        () => this.module._pnp_depth_ratio_quartics(p, coefficients, equations, capacity, rows),
        () => {
          capacity = this.heap.u32(rows);
          [coefficients, equations] = [frame.alloc(40 * capacity), frame.alloc(8 * capacity)];
        }, (status) => this.explain(p, status));
      const count = this.heap.u32(rows);
      return {
        coefficients: this.heap.rows(coefficients, count, 5),
        equations: Array.from({ length: count }, (_, k): [number, number] =>
          [this.heap.i32(equations + 8 * k), this.heap.i32(equations + 8 * k + 4)]),
      };
    });
  }

  /** The common real roots y2 of quartics (rows of five ascending coefficients), ascending. */
  commonDepthRatios(coefficients: number[][]): number[] {
    const flat = this.reader.rows(coefficients, "coefficients", 5);
    this.reader.finite(flat, "coefficients", 5);
    return this.heap.frame((frame) => {
      // PNP_MAX_DEPTH_RATIOS always suffices: no size query.
      const [roots, count] = [frame.alloc(8 * C.PNP_MAX_DEPTH_RATIOS), frame.alloc(4)];
      this.check(this.module._pnp_common_depth_ratios(frame.doubles(flat), flat.length / 5, roots,
                                                      C.PNP_MAX_DEPTH_RATIOS, count), "pnp_common_depth_ratios");
      return this.heap.f64s(roots, this.heap.u32(count));
    });
  }

  // ---- The solution-count atlas (Section 4) ----

  /** The number of Def 2 P3P solutions at each optical centre of the grid; 255 where undefined. */
  solutionCountAtlas(grid: AtlasGrid): Atlas {
    const r = this.reader;
    if (!isObject(grid)) r.invalid("grid is not an object");
    const triangle = r.fixedRows(grid.triangle, "grid.triangle", 3, 3);
    const [origin, stepU, stepV] = (["origin", "step_u", "step_v"] as const).map((k) => r.vector(grid[k], `grid.${k}`, 3));
    const columns = r.integer(grid.columns, "grid.columns"), rows = r.integer(grid.rows, "grid.rows");
    const tolerance = grid.tolerance === undefined ? this.defaultOptions().tolerance : r.number(grid.tolerance, "grid.tolerance");
    r.finite(triangle, "grid.triangle", 3);
    (["origin", "step_u", "step_v"] as const).forEach((k, i) => r.finite([origin, stepU, stepV][i], `grid.${k}`));
    return this.heap.frame((frame) => {
      const points = [triangle, origin, stepU, stepV].map((xs) => frame.doubles(xs));
      let [capacity, counts] = [0, frame.alloc(0)];
      // The first call checks the grid's sides before anything of columns * rows bytes is allocated.
      this.sizeQuery("pnp_solution_count_atlas",
        () => this.module._pnp_solution_count_atlas(points[0], points[1], points[2], points[3], columns, rows, tolerance,
                                                    counts, capacity),
        () => {
          capacity = columns * rows;
          counts = frame.alloc(capacity);
        });
      return { columns, rows, counts: this.module.HEAPU8.slice(counts, counts + capacity) };
    });
  }

  // ---- Helpers ----

  private error(status: number, message: string): PnpError {
    return new PnpError(this.statusName(status), status, message);
  }

  private fail(status: number, message: string): never {
    throw this.error(status, message);
  }

  /** For a call with no message of its own that failed with `status` on the problem at p: the
   * message pnp_solve gives for it when pnp_solve fails the same way, else "". */
  private explain(p: Pointer, status: Status): string {
    if (status === C.PNP_OK || status === C.PNP_ERR_BUFFER_TOO_SMALL) return "";
    return this.heap.frame((frame) => {
      const r = frame.alloc(STRUCTS.result.size);  // zero capacities: a size query where the problem is good
      return this.module._pnp_solve(p, 0, r) === status ? this.heap.string(r + STRUCTS.result.message) : "";
    });
  }

  /** Throws unless PNP_OK, with the call's message, or its status in words where it gives none. */
  private check(status: Status, call: string, message = ""): void {
    if (status !== C.PNP_OK) throw this.error(status, message || `${call}: ${this.statusString(status)}`);
  }

  /** A call whose buffers may be too small (empty for a size query): run it, and on
   * PNP_ERR_BUFFER_TOO_SMALL let grow() allocate what it asked for and run it again. */
  private sizeQuery(call: string, run: () => Status, grow: () => void,
                    message: (status: Status) => string = () => ""): void {
    let status = run();
    if (status === C.PNP_ERR_BUFFER_TOO_SMALL) {
      grow();
      status = run();
    }
    if (status !== C.PNP_OK) this.check(status, call, message(status));
  }

  /** Checks the problem's shape, writes pnp_problem_t and pnp_options_t, and runs body. */
  private withProblem<T>(problem: Problem, body: (frame: Frame, parsed: ParsedProblem, p: Pointer, o: Pointer) => T): T {
    const parsed = this.reader.problem(problem);
    return this.heap.frame((frame) => body(frame, parsed, writeProblem(frame, parsed), writeOptions(frame, parsed)));
  }

  private pose(R: Pointer, t: Pointer): Pose {
    return { R: this.heap.mat3(R), t: this.heap.vec3(t) };
  }

  private pointsAndRays(objectPoints: Vec3[], rays: Vec3[]) {
    const points = this.reader.rows(objectPoints, "object_points", 3);
    const n = points.length / 3;
    return { points, n, flatRays: this.reader.matchRows(this.reader.rows(rays, "rays", 3), "rays", 3, n) };
  }

  /** A conversion of one number per point along the rays. */
  private perPoint(call: string, convert: (n: number, rays: Pointer, xs: Pointer, out: Pointer) => Status, rays: Vec3[],
                   values: number[], name: string): number[] {
    const flatRays = this.reader.rows(rays, "rays", 3);
    const n = flatRays.length / 3;
    const xs = this.reader.vector(values, name, n);
    this.reader.finite(flatRays, "rays", 3);
    this.reader.finite(xs, name);
    return this.heap.frame((frame) => {
      const out = frame.alloc(8 * n);
      this.check(convert(n, frame.doubles(flatRays), frame.doubles(xs), out), call);
      return this.heap.f64s(out, n);
    });
  }

  /** pnp_ransac with the problem's options over pnp_ransac_options_default. */
  private runRansac(frame: Frame, parsed: ParsedProblem, p: Pointer): RansacResult {
    const O = STRUCTS.ransac_options, R = STRUCTS.ransac_result, h = this.heap;
    const options = parsed.ransac ?? {};
    const o = frame.alloc(O.size);
    // Without a ransac object, the image kind's defaults, as pnp_ransac with NULL options.
    if (parsed.kind === C.PNP_IMAGE_NONE) this.module._pnp_ransac_options_default(o);  // pnp_ransac refuses the problem
    else this.check(this.module._pnp_ransac_options_for_kind(parsed.kind, o), "pnp_ransac_options_for_kind");
    const threshold = options.threshold_px ?? options.threshold;
    if (threshold !== undefined) h.setF64(o + O.threshold, threshold);
    if (options.confidence !== undefined) h.setF64(o + O.confidence, options.confidence);
    if (options.max_iterations !== undefined) h.setU32(o + O.max_iterations, options.max_iterations);
    if (options.seed !== undefined) h.setU64(o + O.seed, options.seed);
    const [out, mask] = [frame.alloc(R.size), frame.alloc(parsed.n)];
    this.check(this.module._pnp_ransac(p, o, out, mask), "pnp_ransac", h.string(out + R.message, C.PNP_MESSAGE_CAPACITY));
    const inliers: number[] = [];
    for (let i = 0; i < parsed.n; ++i) if (this.module.HEAPU8[mask + i] !== 0) inliers.push(i);
    const result = {
      inliers,
      iterations: h.u32(out + R.iterations),
      R: h.mat3(out + R.R),
      t: h.vec3(out + R.t),
      center: h.vec3(out + R.center),
    } as RansacResult;
    if (parsed.kind === C.PNP_IMAGE_PIXELS) result.rms_px = h.f64(out + R.rms_px);
    result.residual = h.f64(out + R.residual);
    return result;
  }
}
