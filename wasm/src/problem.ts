// A problem object (types.ts) checked for shape and type as the CLI's JSON layer checks it
// (problem_from_json in cli/json_io.cpp: the same order, codes and messages), then written into
// the heap as pnp_problem_t and pnp_options_t. Value checks (NaN and infinity, focal lengths,
// coincident points or rays, n) are left to the C ABI, whose messages name the index.
import { CONSTANTS as C, STRUCTS } from "./generated/layout.js";
import type { Frame } from "./heap.js";
import type { Pointer } from "./module.js";
import type { DefinitionName, Intrinsics, RansacOptions } from "./types.js";

/** Throws the PnpError of a pnp_status_t. */
export type Fail = (status: number, message: string) => never;

/** What pnp_problem_t and pnp_options_t are made of. */
export interface ParsedProblem {
  id: string | null;
  n: number;
  /** PNP_IMAGE_* */
  kind: number;
  /** 3n doubles; none for a distance problem. */
  objectPoints: number[];
  /** 2n doubles (pixels, normalized) or 3n (bearings); none for a distance problem. */
  image: number[];
  intrinsics: Required<Intrinsics> | null;
  /** n*n doubles, row-major: distance problems only. */
  distances: number[];
  rayAngles: number[];
  /** undefined: pnp_options_default's. */
  tolerance: number | undefined;
  /** PNP_DEF_* bits. */
  definitions: number;
  /** Whether the rotation and orthogonal sets can be reported (not for a distance problem). */
  hasPoints: boolean;
  ransac: RansacOptions | null;
}

type Json = Record<string, unknown>;

export const DEFINITIONS: Record<DefinitionName, number> = {
  distance: C.PNP_DEF_DISTANCE,
  rotation: C.PNP_DEF_ROTATION,
  orthogonal: C.PNP_DEF_ORTHOGONAL,
};
const DEFINITION_LIST = '"distance", "rotation", "orthogonal"';
/** The fields a problem may have. "construction" is informational (written by `pnpkit construct`)
 * and ignored, as by the CLI. */
export const PROBLEM_FIELDS: ReadonlySet<string> = new Set(["id", "object_points", "image_points", "intrinsics", "bearings", "distances", "ray_angles",
  "definitions", "tolerance", "construction", "ransac"]);
const INTRINSICS = new Set(["fx", "fy", "cx", "cy", "skew"]);
const RANSAC = new Set(["threshold_px", "threshold", "confidence", "max_iterations", "seed"]);

/** pnpkit.h's limits on n (PNP_MAX_POINTS, PNP_MAX_SOLVE_POINTS, PNP_MAX_DISTANCE_POINTS; a test
 * holds them to the header), and the most problems one p3pBatch takes. */
export const LIMITS = {
  maxPoints: 1000000,
  maxSolvePoints: 4096,
  maxDistancePoints: 1000,
  maxBatch: 1000000,
} as const;

const quoted = (s: string) => `"${s}"`;
export const isObject = (v: unknown): v is Json => typeof v === "object" && v !== null && !Array.isArray(v);
/** A field counts as given when it is an own property that is not undefined (JSON.stringify drops those). */
const has = (o: Json, key: string) => Object.hasOwn(o, key) && o[key] !== undefined;
/** The given fields in nlohmann::json's (sorted) order, which decides which error the CLI reports first. */
const keys = (o: Json) => Object.keys(o).filter((k) => o[k] !== undefined).sort();

/**
 * A number as nlohmann::json's dump() writes it, for read_tolerance's message: integers plainly
 * (JSON cannot tell 1 from 1.0 here), other doubles in their shortest round-trip digits, in
 * exponent form (two exponent digits at least) outside [1e-4, 1e15).
 */
export function jsonNumber(x: number): string {
  if (!Number.isFinite(x)) return String(x);
  if (Number.isInteger(x) && Math.abs(x) < 2 ** 63) return BigInt(x).toString();
  const [mantissa, exponent] = Math.abs(x).toExponential().split("e");
  const digits = mantissa.replace(".", "");
  const point = Number(exponent) + 1;  // digits[0 .. point) are the integer part
  let body: string;
  if (point > 0 && point <= 15) {
    body = `${digits.slice(0, point)}.${digits.slice(point)}`;
  } else if (point > -4 && point <= 0) {
    body = `0.${"0".repeat(-point)}${digits}`;
  } else {
    const e = point - 1;
    body = `${digits[0]}${digits.length > 1 ? "." + digits.slice(1) : ""}e${e < 0 ? "-" : "+"}${String(Math.abs(e)).padStart(2, "0")}`;
  }
  return (x < 0 ? "-" : "") + body;
}

/** The shape checks of one call, failing with invalid_input unless told otherwise. */
export class Reader {
  constructor(private readonly fail: Fail) {}

  invalid(message: string): never {
    return this.fail(C.PNP_ERR_INVALID_INPUT, message);
  }

  number(v: unknown, where: string): number {
    if (typeof v !== "number") this.invalid(`${where} is not a number`);
    return v;
  }

  /** A count or index for a size_t or int argument. */
  integer(v: unknown, where: string): number {
    if (!Number.isSafeInteger(v) || (v as number) < 0) this.invalid(`${where} is not a non-negative integer`);
    return v as number;
  }

  /** A list of numbers, e.g. depths. */
  numbers(v: unknown, name: string): number[] {
    if (!Array.isArray(v)) this.invalid(`${name} is not an array`);
    this.count(v, name, LIMITS.maxPoints, "entries");
    return v.map((x, i) => this.number(x, `${name}[${i}]`));
  }

  /** At most `limit` entries, checked before any is read: a huge array fails at once. */
  private count(v: unknown[], name: string, limit: number, what: string): void {
    if (v.length > limit) {
      this.fail(C.PNP_ERR_INVALID_COUNT, `${name} has ${v.length} ${what}, more than the ${limit} one call takes`);
    }
  }

  /** No NaN or infinity among flattened rows of `width` numbers (width 0: a plain list), named by index. */
  finite(xs: ArrayLike<number>, name: string, width = 0): void {
    for (let k = 0; k < xs.length; ++k) {
      const x = xs[k];
      if (Number.isFinite(x)) continue;
      const where = width > 0 ? `${name}[${Math.floor(k / width)}][${k % width}]` : `${name}[${k}]`;
      this.fail(C.PNP_ERR_NOT_FINITE, `${where} is ${Number.isNaN(x) ? "NaN" : "infinite"}`);
    }
  }

  /** A finite number. */
  finiteNumber(v: unknown, where: string): number {
    const x = this.number(v, where);
    if (!Number.isFinite(x)) this.fail(C.PNP_ERR_NOT_FINITE, `${where} is ${Number.isNaN(x) ? "NaN" : "infinite"}`);
    return x;
  }

  /** A list of rows of `width` numbers, e.g. object_points: [[x, y, z], ...], flattened. At most
   * LIMITS.maxPoints rows. */
  rows(v: unknown, name: string, width: number): number[] {
    if (!Array.isArray(v)) this.invalid(`${name} is not an array`);
    this.count(v, name, LIMITS.maxPoints, "rows");
    const out: number[] = [];
    for (let i = 0; i < v.length; ++i) {
      const row: unknown = v[i];
      // The row's name is built only for a message: this runs for every point of every solve.
      if (!Array.isArray(row)) this.invalid(`${name}[${i}] is not an array of ${width} numbers`);
      if (row.length !== width) this.invalid(`${name}[${i}] has ${row.length} entries, expected ${width}`);
      for (let k = 0; k < width; ++k) {
        const x: unknown = row[k];
        if (typeof x !== "number") this.invalid(`${name}[${i}][${k}] is not a number`);
        out.push(x);
      }
    }
    return out;
  }

  /** Exactly `count` rows of `width` numbers, e.g. a triangle. */
  fixedRows(v: unknown, name: string, count: number, width: number): number[] {
    const out = this.rows(v, name, width);
    if (out.length !== count * width) this.invalid(`${name} has ${out.length / width} rows, expected ${count}`);
    return out;
  }

  /** Rows (flattened, `width` each) as many as object_points has (n). */
  matchRows(xs: number[], name: string, width: number, n: number): number[] {
    if (xs.length !== n * width) this.invalid(`${name} has ${xs.length / width} rows but object_points has ${n}`);
    return xs;
  }

  /** A list of exactly `width` numbers, e.g. t. */
  vector(v: unknown, name: string, width: number): number[] {
    const xs = this.numbers(v, name);
    if (xs.length !== width) this.invalid(`${name} has ${xs.length} entries, expected ${width}`);
    return xs;
  }

  /** A square n x n matrix given as a list of n rows of n numbers, flattened row-major. */
  square(v: unknown, name: string): number[] {
    if (!Array.isArray(v)) this.invalid(`${name} is not an array`);
    this.count(v, name, LIMITS.maxDistancePoints, "rows");
    const n = v.length;
    const out: number[] = [];
    v.forEach((row: unknown, i) => {
      const rowName = `${name}[${i}]`;
      if (!Array.isArray(row)) this.invalid(`${rowName} is not an array`);
      if (row.length !== n) this.invalid(`${rowName} has ${row.length} entries but ${name} has ${n} rows`);
      row.forEach((x: unknown, j) => out.push(this.number(x, `${rowName}[${j}]`)));
    });
    return out;
  }

  intrinsics(v: unknown): Required<Intrinsics> {
    if (!isObject(v)) this.invalid("intrinsics is not an object");
    for (const k of keys(v)) if (!INTRINSICS.has(k)) this.invalid(`unknown field ${quoted(`intrinsics.${k}`)}`);
    const required = (name: "fx" | "fy" | "cx" | "cy") => {
      if (!has(v, name)) this.invalid(`intrinsics.${name} is missing`);
      return this.number(v[name], `intrinsics.${name}`);
    };
    const fx = required("fx"), fy = required("fy"), cx = required("cx"), cy = required("cy");
    const skew = has(v, "skew") ? this.number(v.skew, "intrinsics.skew") : 0;
    return { fx, fy, cx, cy, skew };
  }

  /** "definitions": a non-empty list of "distance", "rotation", "orthogonal", as PNP_DEF_* bits. */
  definitions(v: unknown): number {
    if (!Array.isArray(v)) this.invalid("definitions is not an array");
    if (v.length === 0) this.invalid(`definitions is empty: give one or more of ${DEFINITION_LIST}`);
    let bits = 0;
    v.forEach((d: unknown, i) => {
      const where = `definitions[${i}]`;
      if (typeof d !== "string") this.invalid(`${where} is not a string`);
      if (!Object.hasOwn(DEFINITIONS, d)) this.invalid(`${where} ${quoted(d)} is not one of ${DEFINITION_LIST}`);
      bits |= DEFINITIONS[d as DefinitionName];
    });
    return bits;
  }

  tolerance(v: unknown): number {
    const tolerance = this.number(v, "tolerance");
    if (!(tolerance > 0) || !Number.isFinite(tolerance)) {
      this.fail(C.PNP_ERR_INVALID_TOLERANCE, `tolerance must be a positive finite number, got ${jsonNumber(tolerance)}`);
    }
    return tolerance;
  }

  /** An integer that fits a C int. */
  int(v: unknown, where: string): number {
    if (!Number.isInteger(v)) this.invalid(`${where} is not an integer`);
    const x = v as number;
    if (x < -(2 ** 31) || x >= 2 ** 31) this.invalid(`${where} is ${jsonNumber(x)}, out of range`);
    return x;
  }

  /** The problem's ransac object: "threshold_px" with intrinsics, "threshold" without (read_ransac). */
  ransac(v: unknown, hasIntrinsics: boolean): RansacOptions {
    if (!isObject(v)) this.invalid("ransac is not an object");
    for (const k of keys(v)) if (!RANSAC.has(k)) this.invalid(`unknown field ${quoted(`ransac.${k}`)}`);
    const px = has(v, "threshold_px"), plain = has(v, "threshold");
    if (px && plain) {
      this.invalid("ransac.threshold_px and ransac.threshold are both given: give threshold_px (pixels) with " +
                   "intrinsics, threshold (normalized image units, radians for bearings) without");
    }
    if (hasIntrinsics && plain) this.invalid("ransac.threshold is given with intrinsics: give ransac.threshold_px, in pixels");
    if (!hasIntrinsics && px) {
      this.invalid("ransac.threshold_px is given without intrinsics: give ransac.threshold, in normalized image " +
                   "units (radians for bearings)");
    }
    const field = hasIntrinsics ? "threshold_px" : "threshold";
    if (!has(v, field)) {
      this.invalid(`ransac.${field} is missing: the inlier threshold in ` +
                   (hasIntrinsics ? "pixels" : "normalized image units (radians for bearings)"));
    }
    const out: RansacOptions = { [field]: this.number(v[field], `ransac.${field}`) };
    if (has(v, "confidence")) out.confidence = this.number(v.confidence, "ransac.confidence");
    if (has(v, "max_iterations")) {
      // A size_t in the C struct: what a negative int would wrap to is refused as ransac() refuses it.
      const x = this.int(v.max_iterations, "ransac.max_iterations");
      if (x < 0) this.invalid(`ransac max_iterations is ${x}; it must be at least 1`);
      out.max_iterations = x;
    }
    if (has(v, "seed")) out.seed = this.integer(v.seed, "ransac.seed");
    return out;
  }

  /** problem_from_json. */
  problem(j: unknown): ParsedProblem {
    if (!isObject(j)) this.invalid("a problem must be a JSON object");
    let id: string | null = null;
    if (has(j, "id")) {
      if (typeof j.id !== "string") this.invalid("id is not a string");
      id = j.id;
    }
    for (const k of keys(j)) if (!PROBLEM_FIELDS.has(k)) this.invalid(`unknown field ${quoted(k)}`);

    const hasDefinitions = has(j, "definitions");
    let definitions = hasDefinitions ? this.definitions(j.definitions) : C.PNP_DEF_ALL;
    const tolerance = has(j, "tolerance") ? this.tolerance(j.tolerance) : undefined;
    const ransac = has(j, "ransac") ? this.ransac(j.ransac, has(j, "intrinsics")) : null;

    // Exactly one image side.
    const hasImage = has(j, "image_points"), hasBearings = has(j, "bearings");
    const hasDistances = has(j, "distances") || has(j, "ray_angles");
    const sides: string[] = [];
    if (hasImage) sides.push("image_points");
    if (hasBearings) sides.push("bearings");
    if (hasDistances) sides.push(has(j, "distances") ? "distances" : "ray_angles");
    if (sides.length === 0) {
      this.invalid("no image side: give image_points (with or without intrinsics), bearings, or distances with ray_angles");
    }
    if (sides.length > 1) {
      const all = sides.slice(0, -1).join(", ") + " and " + sides[sides.length - 1];
      this.invalid(`${all} ${sides.length === 2 ? "are both given" : "are all given"}: give exactly one image side ` +
                   "(image_points, bearings, or distances with ray_angles)");
    }
    if (has(j, "intrinsics") && !hasImage) this.invalid("intrinsics is given without image_points");

    const empty: number[] = [];
    if (hasDistances) {
      const { n, distances, rayAngles } = this.distanceSide(j);
      // Only distance solutions are asked of a distance problem.
      if (!hasDefinitions) {
        definitions = C.PNP_DEF_DISTANCE;
      } else if (definitions !== C.PNP_DEF_DISTANCE) {
        const asked = definitions & C.PNP_DEF_ROTATION ? "rotation" : "orthogonal";
        this.invalid(`definitions asks for "${asked}", which needs object_points: a distance problem has only "distance" solutions`);
      }
      return { id, n, kind: C.PNP_IMAGE_NONE, objectPoints: empty, image: empty, intrinsics: null, distances, rayAngles,
               tolerance, definitions, hasPoints: false, ransac };
    }
    const { n, objectPoints, kind, image, intrinsics } = this.imageSide(j, hasImage);
    return { id, n, kind, objectPoints, image, intrinsics, distances: empty, rayAngles: empty, tolerance, definitions,
             hasPoints: true, ransac };
  }

  /** distances and ray_angles, n x n each, without object_points. */
  private distanceSide(j: Json) {
    if (!has(j, "distances")) this.invalid("distances is missing (ray_angles is given)");
    if (!has(j, "ray_angles")) this.invalid("ray_angles is missing (distances is given)");
    if (has(j, "object_points")) {
      this.invalid("object_points is given with distances and ray_angles: a distance problem leaves it out");
    }
    const distances = this.square(j.distances, "distances");
    const rayAngles = this.square(j.ray_angles, "ray_angles");
    const n = (j.distances as unknown[]).length;
    const rows = (j.ray_angles as unknown[]).length;
    if (rows !== n) this.invalid(`ray_angles has ${rows} rows but distances has ${n}`);
    return { n, distances, rayAngles };
  }

  /** object_points, and image_points (with or without intrinsics) or bearings, one row per point. */
  private imageSide(j: Json, hasImage: boolean) {
    if (!has(j, "object_points")) this.invalid("object_points is missing");
    const objectPoints = this.rows(j.object_points, "object_points", 3);
    const n = objectPoints.length / 3;
    if (!hasImage) {
      const image = this.matchRows(this.rows(j.bearings, "bearings", 3), "bearings", 3, n);
      return { n, objectPoints, kind: C.PNP_IMAGE_BEARINGS, image, intrinsics: null };
    }
    const image = this.matchRows(this.rows(j.image_points, "image_points", 2), "image_points", 2, n);
    const intrinsics = has(j, "intrinsics") ? this.intrinsics(j.intrinsics) : null;
    return { n, objectPoints, kind: intrinsics ? C.PNP_IMAGE_PIXELS : C.PNP_IMAGE_NORMALIZED, image, intrinsics };
  }
}

/** pnp_problem_t, with its arrays, in the frame. */
export function writeProblem(frame: Frame, p: ParsedProblem): Pointer {
  const P = STRUCTS.problem, K = STRUCTS.intrinsics;
  const h = frame.heap;
  const ptr = frame.alloc(P.size);
  h.setU32(ptr + P.n, p.n);
  h.setU32(ptr + P.object_points, frame.doubles(p.objectPoints));
  h.setI32(ptr + P.image_kind, p.kind);
  h.setU32(ptr + P.image_points, frame.doubles(p.image));
  if (p.intrinsics) {
    const k = ptr + P.intrinsics;
    h.setF64(k + K.fx, p.intrinsics.fx);
    h.setF64(k + K.fy, p.intrinsics.fy);
    h.setF64(k + K.cx, p.intrinsics.cx);
    h.setF64(k + K.cy, p.intrinsics.cy);
    h.setF64(k + K.skew, p.intrinsics.skew);
  }
  h.setU32(ptr + P.distances, frame.doubles(p.distances));
  h.setU32(ptr + P.ray_angles, frame.doubles(p.rayAngles));
  return ptr;
}

/** pnp_options_t: the defaults, then the problem's tolerance and definitions. */
export function writeOptions(frame: Frame, p: ParsedProblem): Pointer {
  const O = STRUCTS.options;
  const ptr = frame.alloc(O.size);
  frame.heap.m._pnp_options_default(ptr);
  if (p.tolerance !== undefined) frame.heap.setF64(ptr + O.tolerance, p.tolerance);
  frame.heap.setU32(ptr + O.definitions, p.definitions);
  return ptr;
}
