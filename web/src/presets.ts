// The presets: configurations from the paper and the test suite, each either a problem given as data
// (or built by pnpkit's constructors) or a generator setting that the page runs.
import type { Intrinsics, Problem, Theorem3Construction, Vec3 } from "pnpkit";
import { generate, type GenSpec } from "./generate";

/** The part of the Pnpkit API the presets use. */
export interface PresetTools {
  constructTheorem3(triangle: [Vec3, Vec3, Vec3], h: number): Theorem3Construction;
  constructMirrorPair(p3p: Problem, solution: number, lambdas: number[]): Problem;
}

export type PresetSource = { kind: "problem"; problem: Problem } | { kind: "generate"; spec: GenSpec; threshold?: number };

export interface Preset {
  id: string;
  label: string;
  /** What the preset shows, for the page's note under the select. */
  note: string;
  source(tools: PresetTools): PresetSource;
}

export const DEFAULT_INTRINSICS: Intrinsics = { fx: 800, fy: 800, cx: 320, cy: 240, skew: 0 };

const camera = (center: Vec3): GenSpec["camera"] => ({ kind: "look_at", center, target: [0, 0, 0] });
const spec = (layout: GenSpec["layout"], n: number, extra: Partial<GenSpec> = {}): GenSpec => ({
  layout,
  n,
  spread: 1,
  camera: camera([3, -4, 2.5]),
  sigmaPx: 0,
  outlierFraction: 0,
  seed: 1,
  ...extra,
});
const problem = (p: Problem): PresetSource => ({ kind: "problem", problem: p });

// Case (iii): seen from O = 0 with R = I, the rays m1 = (-1, 0.5, 1), m2 = (-1, -0.5, 1) are both
// perpendicular to m3 = (1, 0, 1); the points are M_i = x_i m_i. Case (iv) picks x2 m1.m2 = x1 |m1|^2
// so that O M1 is perpendicular to M1 M2, which makes the angle at M1 right. All values are exact in binary.
const CASE_RAYS: [number, number][] = [[-1, 0.5], [-1, -0.5], [1, 0]];

export const PRESETS: Preset[] = [
  {
    id: "equilateral-h2",
    label: "Equilateral triangle, h = 2",
    note: "Circumradius 1, O = (0, 0, 2): 4 rotation solutions, as h > √2 (examples/equilateral.jsonl).",
    source: () =>
      problem({
        id: "equilateral-pixels",
        object_points: [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]],
        image_points: [[720, 240], [120, -106.41016151377545], [120, 586.4101615137754]],
        intrinsics: DEFAULT_INTRINSICS,
      }),
  },
  {
    id: "theorem3-case1",
    label: "Theorem 3, case 1 (no right angle)",
    note: "O over the orthocentre at h = 2: four solutions, built by constructTheorem3.",
    source: (tools) => problem(tools.constructTheorem3([[0, 0, 0], [2, 0, 0], [0.6, 1.6, 0]], 2).problem),
  },
  {
    id: "theorem3-case2",
    label: "Theorem 3, case 2 (right triangle)",
    note:
      "Right angle at M3, O over the foot of its altitude at h = 3: ray OM3 is perpendicular to M1M2, so two " +
      "solutions are case (ii) and share y2. 4 distance, 4 rotation, 8 orthogonal.",
    source: (tools) => problem(tools.constructTheorem3([[2, 0, 0], [0, 1.5, 0], [0, 0, 0]], 3).problem),
  },
  {
    id: "case-iii",
    label: "P3P case (iii)",
    note: "Rays OM1 and OM2 both perpendicular to OM3, angle M2M1M3 not right (normalized input).",
    source: () => problem({ id: "case-iii", object_points: [[-2, 1, 2], [-3, -1.5, 3], [2, 0, 2]], image_points: CASE_RAYS }),
  },
  {
    id: "case-iv",
    label: "P3P case (iv)",
    note: "As case (iii), with a right angle at M1: one solution (normalized input).",
    source: () =>
      problem({ id: "case-iv", object_points: [[-1.75, 0.875, 1.75], [-2.25, -1.125, 2.25], [2, 0, 2]], image_points: CASE_RAYS }),
  },
  {
    id: "coplanar-5",
    label: "Coplanar, n = 5",
    note: "Five points in z = 0: solved linearly; unique under Def 2, with its mirror under Def 3 (Theorem 5).",
    source: () => ({ kind: "generate", spec: spec("coplanar", 5, { camera: camera([1.5, -2.5, 3.5]) }) }),
  },
  {
    id: "collinear-4",
    label: "Collinear, n = 4",
    note: "Four points on a line: the distances are unique, the optical centres fill a circle (Theorem 6).",
    source: () => ({ kind: "generate", spec: spec("collinear", 4, { spread: 1.5 }) }),
  },
  {
    id: "mirror-pair-p4p",
    label: "P4P mirror pair (Result 3)",
    note: "M4 on the line through O and its mirror O': both fit all four points (constructMirrorPair).",
    source: (tools) => {
      const { points, pixels } = generate(spec("general", 3, { seed: 7 }), DEFAULT_INTRINSICS, []);
      const p3p: Problem = { object_points: points, image_points: pixels as [number, number][], intrinsics: DEFAULT_INTRINSICS };
      return problem({ id: "mirror-pair", ...tools.constructMirrorPair(p3p, 0, [0.3]) });
    },
  },
  {
    id: "p4p-five",
    label: "P4P with five solutions",
    note: "O over the orthocentre, M4 placed so Defs 1 and 3 reach their P4P bound of 5 (examples/p4p_five.jsonl).",
    source: () =>
      problem({
        id: "p4p-five-solutions",
        object_points: [[0, 0, 0], [1, 0, 0], [-0.85827339207460651, 1.0059709046994358, 0], [-0.8582733920746084, -1.5854400958985846, -1.5879141993889077]],
        bearings: [
          [0.8582733920746084, -1.5854400958985846, 2.5873733649348907],
          [1.8582733920746084, -1.5854400958985846, 2.5873733649348907],
          [1.8873791418627661e-15, -2.5914110005980202, 2.5873733649348907],
          [0, 0, 4.1752875643237983],
        ],
      }),
  },
  {
    id: "p5p",
    label: "P5P, general position",
    note: "Five points in general position: one pose, found from P3P candidates and consensus.",
    source: () => ({ kind: "generate", spec: spec("general", 5, { seed: 3 }) }),
  },
  {
    id: "noisy-20",
    label: "Noisy, n = 20 (σ = 1 px)",
    note: "No exact solution fits noisy data; the least-squares poses carry the answer.",
    source: () => ({ kind: "generate", spec: spec("general", 20, { sigmaPx: 1, seed: 20 }) }),
  },
  {
    id: "ransac-100",
    label: "Noisy, n = 100, 30% outliers (RANSAC)",
    // 3 px = 3 sigma: at 2 px about 13% of the inliers of 1 px noise fall outside the threshold.
    note: "σ = 1 px and 30 outliers; RANSAC with a 3 px threshold (3σ) finds the inliers.",
    source: () => ({ kind: "generate", spec: spec("general", 100, { sigmaPx: 1, outlierFraction: 0.3, seed: 100 }), threshold: 3 }),
  },
];
