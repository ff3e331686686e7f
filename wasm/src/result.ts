// pnp_result_t read from the heap into the result object of the JSON format, key for key and in
// the order of result_to_json in cli/json_io.cpp, so that it deep-equals `pnpkit solve`'s line.
import { CONSTANTS as C, POINT_CONFIGURATIONS, RAY_CONFIGURATIONS, STRUCTS } from "./generated/layout.js";
import type { Frame, Heap } from "./heap.js";
import type { Pointer } from "./module.js";
import type { ParsedProblem } from "./problem.js";
import type {
  CaseName, Configuration, DistanceSolution, Family, LeastSquaresSolution, MirrorPair, PoseSolution, Result,
  SolutionSet,
} from "./types.js";

const S = STRUCTS.solution, B = STRUCTS.solution_buffer, R = STRUCTS.result;
/** The result's four solution buffers, in the order pnp_solve fills them. */
export const SETS = ["distance", "rotation", "orthogonal", "least_squares"] as const;

/** pnp_case_name and pnp_case_meaning of each pnp_case_t value (0 for none). */
export interface CaseTexts {
  name: CaseName[];
  meaning: string[];
}

const index = (i: number) => (i < 0 ? null : i);

/** Gives each of the result's buffers room for `capacity` solutions, or, without it, for the
 * count that a call answered with PNP_ERR_BUFFER_TOO_SMALL asked for. */
export function allocateSets(frame: Frame, result: Pointer, n: number, capacity?: number): void {
  const h = frame.heap;
  for (const set of SETS) {
    const b = result + R[set];
    const count = capacity ?? h.u32(b + B.count);
    h.setU32(b + B.solutions, frame.alloc(count * S.size));
    h.setU32(b + B.depths, frame.alloc(8 * count * n));
    h.setU32(b + B.distances, frame.alloc(8 * count * n));
    h.setU32(b + B.capacity, count);
  }
}

export function readConfiguration(h: Heap, p: Pointer): Configuration {
  const F = STRUCTS.configuration;
  const n = h.u32(p + F.n);
  const notes: string[] = [];
  for (let k = 0; k < h.u32(p + F.note_count); ++k) {
    notes.push(h.string(p + F.notes + k * C.PNP_MESSAGE_CAPACITY, C.PNP_MESSAGE_CAPACITY));
  }
  const configuration: Configuration = {
    n,
    points: POINT_CONFIGURATIONS[h.i32(p + F.points) as keyof typeof POINT_CONFIGURATIONS],
    rays: RAY_CONFIGURATIONS[h.i32(p + F.rays) as keyof typeof RAY_CONFIGURATIONS],
    notes,
    ill_conditioned: h.i32(p + F.ill_conditioned) !== 0,
    condition_number: h.f64(p + F.condition_number),
  };
  if (n >= 4) configuration.triple = [h.u32(p + F.triple), h.u32(p + F.triple + 4), h.u32(p + F.triple + 8)];
  return configuration;
}

function readFamily(h: Heap, p: Pointer): Family {
  const F = STRUCTS.family;
  return {
    line_point: h.vec3(p + F.line_point),
    line_direction: h.vec3(p + F.line_direction),
    circle_center: h.vec3(p + F.circle_center),
    circle_radius: h.f64(p + F.circle_radius),
  };
}

function readMirrorPair(h: Heap, p: Pointer): MirrorPair {
  const M = STRUCTS.mirror_pair;
  return {
    orthogonal: [index(h.i32(p + M.orthogonal)), index(h.i32(p + M.orthogonal + 4))],
    rotation: index(h.i32(p + M.rotation)),
    line_distance: h.f64(p + M.line_distance),
    image_spread: h.f64(p + M.image_spread),
    only_solutions: h.i32(p + M.only_solutions) !== 0,
  };
}

/** Reads the result of a successful pnp_solve. */
export class ResultReader {
  constructor(private readonly h: Heap, private readonly cases: CaseTexts) {}

  read(result: Pointer, problem: ParsedProblem): Result {
    const h = this.h;
    const out: Result = { id: problem.id, configuration: readConfiguration(h, result + R.configuration) };
    const requested = (set: (typeof SETS)[number]) => h.i32(result + R[set] + B.requested) !== 0;
    // Read for each set, so that the two sets share no object.
    const family = () => (h.i32(result + R.family) !== 0 ? readFamily(h, result + R.family) : undefined);
    const n = problem.n;
    if (requested("distance")) {
      out.distance = this.set(result + R.distance, undefined, (s, k, b): DistanceSolution => ({
        distances: h.f64s(h.u32(b + B.distances) + 8 * n * k, n),
        ...this.ratiosResidualCase(s),
      }));
    }
    if (problem.hasPoints) {
      if (requested("rotation")) {
        out.rotation = this.set(result + R.rotation, family(), (s, k, b) => this.pose(s, k, b, n, false));
      }
      if (requested("orthogonal")) {
        out.orthogonal = this.set(result + R.orthogonal, family(), (s, k, b) => this.pose(s, k, b, n, true));
      }
    }
    if (h.i32(result + R.mirror_pair) !== 0) out.mirror_pair = readMirrorPair(h, result + R.mirror_pair);
    if (requested("least_squares")) {
      const b = result + R.least_squares;
      out.least_squares = { solutions: this.solutions(b, (s) => this.leastSquares(s)) };
    }
    return out;
  }

  /** count, upper_bound (null where infinite), the family where there is one, solutions. */
  private set<T>(b: Pointer, family: Family | undefined, one: (s: Pointer, k: number, b: Pointer) => T): SolutionSet<T> {
    const bound = this.h.i32(b + B.upper_bound);
    const set = { count: this.h.u32(b + B.count), upper_bound: bound < 0 ? null : bound } as SolutionSet<T>;
    if (family) set.family = family;
    set.solutions = this.solutions(b, one);
    return set;
  }

  private solutions<T>(b: Pointer, one: (s: Pointer, k: number, b: Pointer) => T): T[] {
    const out: T[] = [];
    const first = this.h.u32(b + B.solutions);
    for (let k = 0; k < this.h.u32(b + B.count); ++k) out.push(one(first + k * S.size, k, b));
    return out;
  }

  /** The fields every exact solution carries after its unknowns. */
  private ratiosResidualCase(s: Pointer): Omit<DistanceSolution, "distances"> {
    const c = this.h.i32(s + S.p3p_case);
    return {
      y2: this.h.f64(s + S.y2),
      y3: this.h.f64(s + S.y3),
      residual: this.h.f64(s + S.residual),
      case: this.cases.name[c] ?? "",
      case_meaning: this.cases.meaning[c] ?? "",
    };
  }

  private pose(s: Pointer, k: number, b: Pointer, n: number, orthogonal: boolean): PoseSolution {
    const h = this.h;
    const o = { R: h.mat3(s + S.R), t: h.vec3(s + S.t), center: h.vec3(s + S.center) } as PoseSolution;
    if (orthogonal) {
      o.det = h.i32(s + S.det);
      o.mirror_of = index(h.i32(s + S.mirror_of));
    }
    o.depths = h.f64s(h.u32(b + B.depths) + 8 * n * k, n);
    o.distances = h.f64s(h.u32(b + B.distances) + 8 * n * k, n);
    return Object.assign(o, this.ratiosResidualCase(s));
  }

  /** rms_px only where there are intrinsics (NaN otherwise). */
  private leastSquares(s: Pointer): LeastSquaresSolution {
    const h = this.h;
    const o: LeastSquaresSolution = {
      R: h.mat3(s + S.R), t: h.vec3(s + S.t), center: h.vec3(s + S.center),
      residual: h.f64(s + S.residual), cost: h.f64(s + S.cost),
    };
    const rms = h.f64(s + S.rms_px);
    if (!Number.isNaN(rms)) o.rms_px = rms;
    return o;
  }
}
