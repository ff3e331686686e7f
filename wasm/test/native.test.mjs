// The wasm build agrees with the native CLI: every problem line, good or bad, gives the same
// result (keys, key order, numbers to 1e-12) or the same error (code and message).
import assert from "node:assert/strict";
import { readdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { before, test } from "node:test";

import { PnpError } from "../dist/index.js";
import { NORMALIZED, Rng, TRIANGLE, distanceProblem, lambdaTwistP3P, scene, withOutliers } from "./generators.mjs";
import { REPO, asJson, assertClose, cli, load, writeLines } from "./helpers.mjs";

let pnpkit;
before(async () => {
  pnpkit = await load();
});

const good = { object_points: TRIANGLE, image_points: NORMALIZED };

// Lines the CLI refuses, one per check of its JSON layer and of the C++ validation behind it.
const BAD = [
  42, "text", null,
  { ...good, id: 7 },
  { ...good, tolerence: 1e-6, aaa: 1 },
  { ...good, object_points: [[0, 0, 0], [1, 0, 0], [0, 1]] },
  { ...good, object_points: [[0, 0, 0], [1, 0, 0], 5] },
  { ...good, object_points: [[0, 0, 0], [1, "0", 0], [0, 1, 0]] },
  { ...good, object_points: {} },
  { ...good, image_points: [[0.5, 0], [-0.25, -0.43]] },
  { ...good, definitions: [] },
  { ...good, definitions: "rotation" },
  { ...good, definitions: ["rotation", 3] },
  { ...good, tolerance: 0 }, { ...good, tolerance: -1e-9 }, { ...good, tolerance: -0.5 }, { ...good, tolerance: -2e20 },
  { ...good, tolerance: "small" },
  { object_points: TRIANGLE },
  { ...good, bearings: [[1, 0, 2], [0, 1, 2], [0, 0, 1]], distances: [] },
  { object_points: TRIANGLE, bearings: [[1, 0, 2], [0, 1, 2], [0, 0, 1]], intrinsics: { fx: 1, fy: 1, cx: 0, cy: 0 } },
  { ...good, intrinsics: { fx: 800, fy: 800, cx: 320 } },
  { ...good, intrinsics: { fx: 800, fy: 800, cx: 320, cy: 240, focal: 1 } },
  { ...good, intrinsics: { fx: 800, fy: 800, cx: 320, cy: 240, skew: "0" } },
  { ...good, intrinsics: [800, 800, 320, 240] },
  { ...good, intrinsics: { fx: -800, fy: 800, cx: 320, cy: 240 } },
  { ...good, intrinsics: { fx: 800, fy: 0, cx: 320, cy: 240 } },
  { distances: [[0, 1, 1], [1, 0, 1], [1, 1, 0]] },
  { ray_angles: [[0, 1, 1], [1, 0, 1], [1, 1, 0]] },
  { distances: [[0, 1], [1, 0, 1]], ray_angles: [[0, 1], [1, 0]] },
  { distances: [[0, 1], [1, 0]], ray_angles: [[0, 1, 1], [1, 0, 1], [1, 1, 0]] },
  { distances: [[0, 1, 1], [1, 0, 1], [1, 1, 0]], ray_angles: [[0, 1, 1], [1, 0, 1], [1, 1, 0]], object_points: TRIANGLE },
  { distances: [[0, 1, 1], [1, 0, 1], [1, 1, 0]], ray_angles: [[0, 1, 1], [1, 0, 1], [1, 1, 0]], definitions: ["distance", "orthogonal"] },
  { distances: [[0, 1], [1, 0]], ray_angles: [[0, 1], [1, 0]] },
  { object_points: TRIANGLE.slice(0, 2), image_points: NORMALIZED.slice(0, 2) },
  { object_points: [], image_points: [] },
  { object_points: [[0, 0, 0], [0, 0, 0], [1, 1, 0]], image_points: NORMALIZED },
  { object_points: TRIANGLE, image_points: [[0.5, 0], [0.5, 0], [0.1, 0.2]] },
  { object_points: TRIANGLE, bearings: [[1, 0, 2], [0, 0, 0], [0, 1, 2]] },
  { object_points: TRIANGLE, bearings: [[1, 0, 2], [-2, 0, -4], [0, 1, 2]] },
  { ...good, ransac: { threshold: 0.01 } },
  ...[{ threshold: 1, threshold_px: 1 }, {}, { threshold_px: 2 }, { threshold: "1" }, { threshold: 0.01, tries: 3 },
    { threshold: 0.01, max_iterations: 2.5 }, { threshold: 0.01, max_iterations: 2 ** 40 }, { threshold: 0.01, seed: -1 },
    { threshold: -1 }, { threshold: 0.01, confidence: 1 }, { threshold: 0.01, max_iterations: 0 }]
    .map((ransac) => ({ ...scene(new Rng(9), { n: 6 }), ransac })),
  { ...scene(new Rng(9), { n: 6, image: "pixels" }), ransac: { threshold: 2 } },
  { ...scene(new Rng(9), { n: 6 }), ransac: 2 },
].map((p, i) => (p !== null && typeof p === "object" && !("id" in p) ? { id: `bad-${i}`, ...p } : p));

/** Problems of every route, seeded. */
function generated() {
  const rng = new Rng(0x5eed);
  const out = [];
  for (let i = 0; i < 60; ++i) out.push(lambdaTwistP3P(rng, `lambda-twist-${i}`));
  for (const image of ["normalized", "pixels", "bearings"]) {
    for (let i = 0; i < 15; ++i) out.push(scene(rng, { id: `p3p-${image}-${i}`, n: 3, image }));
    for (const n of [4, 5, 6]) out.push(scene(rng, { id: `exact-${n}-${image}`, n, image }));
    out.push(scene(rng, { id: `coplanar-4-${image}`, n: 4, points: "coplanar", image }));
  }
  for (const [i, definitions] of [["distance"], ["rotation"], ["orthogonal"], ["orthogonal", "distance"]].entries()) {
    out.push({ ...scene(rng, { id: `definitions-${i}`, n: 3 }), definitions, tolerance: 1e-7 });
  }
  for (const n of [4, 6, 20]) {
    for (let i = 0; i < 4; ++i) out.push(scene(rng, { id: `noisy-${n}-${i}`, n, image: "pixels", noise: 1 }));
    out.push(scene(rng, { id: `noisy-${n}-normalized`, n, noise: 1 }));
  }
  for (const n of [5, 8]) out.push(scene(rng, { id: `coplanar-noisy-${n}`, n, points: "coplanar", image: "pixels", noise: 0.5 }));
  for (const n of [3, 4, 5]) out.push(scene(rng, { id: `collinear-${n}`, n, points: "collinear" }));
  for (let i = 0; i < 10; ++i) out.push(distanceProblem(rng, `distances-${i}`));
  for (const [image, threshold] of [["pixels", { threshold_px: 2 }], ["normalized", { threshold: 0.003 }], ["bearings", { threshold: 0.003 }]]) {
    for (const every of [3, 5]) {
      const problem = withOutliers(rng, scene(rng, { id: `ransac-${image}-${every}`, n: 25, image, noise: 0.5 }), every);
      out.push({ ...problem, ransac: { ...threshold, seed: every, confidence: 0.99, max_iterations: 500 } });
    }
  }
  return out;
}

/** `pnpkit construct` lines: acute, right-angled (case 2) and too-low triangles. */
const CONSTRUCTIONS = [
  [[1, 0, 0, -0.5, 0.8660254037844386, 0, -0.5, -0.8660254037844386, 0], 2],
  [[0, 0, 0, 3, 0, 0, 1, 2, 0], 3],
  [[0, 0, 0, 3, 0, 0, 0, 2, 0], 4],
  [[0, 0, 0, 3, 0, 0, -1, 0.5, 0], 2],
  [[0, 0, 1, 2, 0.5, 1, 0.3, 1.7, 1.2], -5],
];

function constructed() {
  return CONSTRUCTIONS.map(([tri, h], i) =>
    cli("construct", "--triangle", ...tri.map(String), "--height", String(h), "--id", `theorem3-${i}`)[0]);
}


/** Whether JSON.parse turned a literal such as 1e400 into an infinity (the CLI names the literal). */
const overflows = (v) => (typeof v === "number" ? !Number.isFinite(v)
  : v !== null && typeof v === "object" && Object.values(v).some(overflows));

/** What the TS API makes of a problem, in the CLI's terms. */
function solveLikeCli(problem) {
  try {
    return asJson(pnpkit.solve(problem));
  } catch (e) {
    if (!(e instanceof PnpError)) throw e;
    const id = problem !== null && typeof problem === "object" && typeof problem.id === "string" ? problem.id : null;
    return { id, error: { code: e.code, message: e.message } };
  }
}

test("every problem line gives the native CLI's result", async (t) => {
  const examples = readdirSync(join(REPO, "examples")).filter((f) => f.endsWith(".jsonl")).sort()
    .flatMap((f) => readFileSync(join(REPO, "examples", f), "utf8").split("\n"))
    .filter((line) => line.trim().length > 0);
  const mirrorPairs = [1, 2].map((k) => ({
    id: `mirror-pair-${k}`, ...pnpkit.constructMirrorPair(lambdaTwistP3P(new Rng(k), ""), 0, [0.3, 0.8].slice(0, k)),
  }));
  const lines = [...examples, ...constructed(), ...[...generated(), ...mirrorPairs, ...BAD].map((p) => JSON.stringify(p))];
  const results = cli("solve", writeLines("problems.jsonl", lines));
  assert.equal(results.length, lines.length, "one result line per problem line");
  let errors = 0;
  for (const [i, line] of lines.entries()) {
    const expected = JSON.parse(results[i]);
    await t.test(`line ${i + 1}: ${expected.id}`, () => {
      let problem;
      try {
        problem = JSON.parse(line);
      } catch {
        assert.equal(expected.error.code, "parse_error");  // the TS API takes objects, not text
        return;
      }
      const actual = solveLikeCli(problem);
      if (overflows(problem)) {
        assert.equal(actual.error.code, expected.error.code);
      } else {
        assertClose(actual, expected);
      }
      if (expected.error) ++errors;
    });
  }
  assert.ok(errors >= BAD.length, `the bad lines gave errors (${errors})`);
});

test("constructTheorem3 gives `pnpkit construct`'s problem and construction", () => {
  for (const [i, line] of constructed().entries()) {
    const expected = JSON.parse(line);
    const [tri, h] = CONSTRUCTIONS[i];
    const triangle = [tri.slice(0, 3), tri.slice(3, 6), tri.slice(6, 9)];
    let c;
    try {
      c = pnpkit.constructTheorem3(triangle, h);
    } catch (e) {
      assertClose({ code: e.code, message: e.message }, expected.error);
      continue;
    }
    const { case: number, right_angle_vertex, foot, center, distances, geometric_count } = c;
    assertClose({ id: expected.id, ...c.problem, construction: { case: number, right_angle_vertex, foot, center, distances, geometric_count } },
                expected);
  }
});
