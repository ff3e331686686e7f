// The JSON Schemas of schema/ against what pnpkit reads and writes: every fixture problem validates
// against schema/problem.schema.json (and each bad one fails it or gets its error line), every line
// `pnpkit solve` and `pnpkit construct` print validates against schema/result.schema.json, and so
// does TypeScript solve()'s output. Mutated results must fail, so the schema is shown to bite.
import assert from "node:assert/strict";
import { mkdtempSync, readdirSync, readFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { before, test } from "node:test";
import { pathToFileURL } from "node:url";

import Ajv2020 from "ajv/dist/2020.js";
import { build } from "esbuild";

import { PnpError } from "../dist/index.js";
import { K, NORMALIZED, Rng, TRIANGLE, distanceProblem, lambdaTwistP3P, scene, withOutliers } from "./generators.mjs";
import { REPO, asJson, cli, load, writeLines } from "./helpers.mjs";

// strictTypes off: the conditional subschemas (if/then on a nested key) name no type by design.
const ajv = new Ajv2020({ allErrors: true, strictTypes: false });
for (const name of ["problem", "result"]) ajv.addSchema(JSON.parse(readFileSync(join(REPO, `schema/${name}.schema.json`), "utf8")));
const problemSchema = ajv.getSchema("urn:pnpkit:schema:problem");
const resultSchema = ajv.getSchema("urn:pnpkit:schema:result");
const constructSchema = ajv.getSchema("urn:pnpkit:schema:problem#/$defs/construct_output");

/** Asserts that value validates, naming what and the first errors when it does not. */
function assertValid(validate, value, what) {
  const ok = validate(value);
  assert.ok(ok, `${what}: ${ajv.errorsText(validate.errors?.slice(0, 5))}\n${JSON.stringify(value).slice(0, 400)}`);
}
function assertInvalid(validate, value, what) {
  assert.equal(validate(value), false, `${what} validates, but should not`);
}

let pnpkit;
before(async () => {
  pnpkit = await load();
});

const examples = () => readdirSync(join(REPO, "examples")).filter((f) => f.endsWith(".jsonl")).sort();
const lines = (text) => text.split("\n").filter((line) => line.trim().length > 0);
/** Runs `pnpkit solve` on problem lines (objects or text); returns the parsed result lines, one per line. */
function solveLines(problems) {
  const text = problems.map((p) => (typeof p === "string" ? p : JSON.stringify(p)));
  const results = cli("solve", writeLines("problems.jsonl", text)).map((l) => JSON.parse(l));
  assert.equal(results.length, text.length, "one result line per problem line");
  return results;
}

// examples/bad.jsonl, line by line: whether the problem schema accepts it (the CLI's value checks
// go beyond what a schema says: coincident points and rays) and the CLI's error code (null: solved).
const BAD_JSONL = {
  "good-normalized": [true, null],
  typo: [false, "invalid_input"],
  broken: [false, "parse_error"],  // not JSON at all
  short: [false, "invalid_input"],
  "both-sides": [false, "invalid_input"],
  "zero-tolerance": [false, "invalid_tolerance"],
  "coincident-points": [true, "coincident_points"],
  "coincident-rays": [true, "coincident_rays"],
  huge: [false, "not_finite"],  // 1e400: JSON.parse makes it Infinity, which is no JSON number
  "zero-focal": [false, "invalid_intrinsics"],
  "bad-definition": [false, "invalid_input"],
  "good-bearings": [true, null],
  "missing-fy": [false, "invalid_input"],
  "good-distances": [true, null],
};

test("every good example problem validates against the problem schema", () => {
  let count = 0;
  for (const file of examples().filter((f) => f !== "bad.jsonl")) {
    for (const [i, line] of lines(readFileSync(join(REPO, "examples", file), "utf8")).entries()) {
      assertValid(problemSchema, JSON.parse(line), `examples/${file} line ${i + 1}`);
      ++count;
    }
  }
  assert.ok(count >= 10, `only ${count} example problems`);
});

test("examples/bad.jsonl: each line fails the problem schema or gets its error line, as listed", () => {
  const text = lines(readFileSync(join(REPO, "examples/bad.jsonl"), "utf8"));
  const results = solveLines(text);
  const seen = [];
  for (const [i, line] of text.entries()) {
    const result = results[i];
    assertValid(resultSchema, result, `bad.jsonl result ${i + 1}`);
    let problem = null;
    try {
      problem = JSON.parse(line);
    } catch {
      // Malformed: the CLI cannot read its id either.
    }
    const id = problem?.id ?? "broken";
    assert.ok(id in BAD_JSONL, `bad.jsonl line ${i + 1} (${id}) has no expectation in BAD_JSONL`);
    const [schemaValid, code] = BAD_JSONL[id];
    assert.equal(problem !== null && problemSchema(problem), schemaValid, `${id}: problem schema verdict`);
    assert.equal(result.error?.code ?? null, code, `${id}: CLI outcome ${JSON.stringify(result).slice(0, 200)}`);
    seen.push(id);
  }
  assert.deepEqual(seen.sort(), Object.keys(BAD_JSONL).sort(), "every listed line is in the file");
});

/** `pnpkit construct` argument lists: acute, acute, right-angled (case 2), tilted, obtuse, and three that fail. */
const EQUILATERAL = [1, 0, 0, -0.5, 0.8660254037844386, 0, -0.5, -0.8660254037844386, 0];
const CONSTRUCTIONS = [
  [EQUILATERAL, 2],
  [[0, 0, 0, 3, 0, 0, 1, 2, 0], 3],
  [[0, 0, 0, 3, 0, 0, 0, 2, 0], 4],
  [[0, 0, 1, 2, 0.5, 1, 0.3, 1.7, 1.2], -5],
  [[0, 0, 0, 3, 0, 0, -1, 0.5, 0], 2],
  [EQUILATERAL, 1],  // four solutions need h > sqrt(2)
  [EQUILATERAL, 0],
  [[0, 0, 0, 1, 0, 0, 2, 0, 0], 2],  // collinear
];

test("`pnpkit construct` lines: problems with their construction, or error lines", () => {
  let problems = 0, errors = 0;
  for (const [i, [triangle, h]] of CONSTRUCTIONS.entries()) {
    const [line] = cli("construct", "--triangle", ...triangle.map(String), "--height", String(h), "--id", `theorem3-${i}`);
    const out = JSON.parse(line);
    if (out.error) {
      assertValid(resultSchema, out, `construct ${i}`);
      ++errors;
    } else {
      assertValid(constructSchema, out, `construct ${i}`);
      assertValid(problemSchema, out, `construct ${i}`);
      ++problems;
    }
  }
  assert.ok(problems === 5 && errors === 3, `${problems} problems, ${errors} errors`);
});

/** Seeded problems of every kind the solver routes differently, each with a known outcome. */
function generated() {
  const rng = new Rng(20240611);
  const out = [];
  for (let i = 0; i < 12; ++i) out.push(lambdaTwistP3P(rng, `p3p-${i}`));
  out.push({ id: "p3p-skew", object_points: TRIANGLE, image_points: NORMALIZED.map(([u, v]) => [K.fx * u + K.skew * v + K.cx, K.fy * v + K.cy]), intrinsics: { ...K } });
  for (const image of ["normalized", "pixels", "bearings"]) {
    for (const n of [3, 4, 5, 10]) out.push(scene(rng, { id: `exact-${image}-${n}`, n, image }));
    for (const n of [4, 5, 10]) out.push(scene(rng, { id: `noisy-${image}-${n}`, n, image, noise: 1 }));
  }
  for (const n of [4, 5, 8]) out.push(scene(rng, { id: `coplanar-${n}`, n, points: "coplanar", image: "pixels" }));
  out.push(scene(rng, { id: "coplanar-noisy-6", n: 6, points: "coplanar", noise: 0.5 }));
  for (const n of [3, 4, 6]) out.push(scene(rng, { id: `collinear-${n}`, n, points: "collinear" }));
  for (let i = 0; i < 6; ++i) out.push(distanceProblem(rng, `distances-${i}`));
  out.push({ ...distanceProblem(rng, "distances-defs"), definitions: ["distance"], tolerance: 1e-8 });
  out.push({ ...scene(rng, { id: "definitions-rotation", n: 3 }), definitions: ["rotation"] });
  out.push({ ...scene(rng, { id: "definitions-orthogonal-5", n: 5 }), definitions: ["orthogonal", "distance"], tolerance: 1e-7 });
  for (const [image, threshold] of [["pixels", { threshold_px: 2 }], ["normalized", { threshold: 0.003 }], ["bearings", { threshold: 0.003 }]]) {
    const problem = withOutliers(rng, scene(rng, { id: `ransac-${image}`, n: 30, image, noise: 0.5 }), 4);
    out.push({ ...problem, ransac: { ...threshold, seed: 7, confidence: 0.99, max_iterations: 1000 } });
  }
  out.push({ ...scene(rng, { id: "ransac-defaults", n: 12, image: "pixels" }), ransac: { threshold_px: 1 } });
  for (const k of [1, 2]) {
    out.push({ id: `mirror-pair-${k}`, ...pnpkit.constructMirrorPair(lambdaTwistP3P(new Rng(k), ""), 0, [0.3, 0.8].slice(0, k)) });
  }
  return out;
}

const good = { object_points: TRIANGLE, image_points: NORMALIZED };
// One bad problem per error code the CLI writes (internal_error is a bug, and has none). Each is
// also refused by the problem schema, except where the fault is in the values' geometry.
const BAD = [
  ["invalid_count", false, { id: "two-points", object_points: TRIANGLE.slice(0, 2), image_points: NORMALIZED.slice(0, 2) }],
  ["invalid_count", false, { ...good, id: "ransac-n3", ransac: { threshold: 0.01 } }],
  ["not_finite", false, `{"id":"overflow","object_points":[[1,0,0],[0,1e999,0],[0,0,1]],"image_points":[[0,0],[1,0],[0,1]]}`],
  ["invalid_intrinsics", false, { ...good, id: "negative-fx", intrinsics: { fx: -800, fy: 800, cx: 320, cy: 240 } }],
  ["invalid_tolerance", false, { ...good, id: "negative-tolerance", tolerance: -1e-9 }],
  ["coincident_points", true, { id: "coincident-points", object_points: [[0, 0, 0], [0, 0, 0], [1, 1, 0]], image_points: NORMALIZED }],
  ["coincident_rays", true, { id: "coincident-rays", object_points: TRIANGLE, image_points: [[0.5, 0], [0.5, 0], [0.1, 0.2]] }],
  ["invalid_input", false, { ...good, id: "unknown-key", tolerence: 1e-6 }],
  ["invalid_input", false, { ...good, id: "threshold-with-intrinsics", intrinsics: { fx: 800, fy: 800, cx: 0, cy: 0 }, ransac: { threshold: 1 } }],
  ["invalid_input", false, { id: "distances-and-points", object_points: TRIANGLE, distances: [[0, 1, 1], [1, 0, 1], [1, 1, 0]], ray_angles: [[0, 1, 1], [1, 0, 1], [1, 1, 0]] }],
  ["invalid_input", false, { id: "rows", object_points: [[0, 0, 0], [1, 0, 0], [0, 1]], image_points: NORMALIZED }],
  ["parse_error", false, `{"id": "unterminated", "object_points": [[1, 0, 0]`],
  ["degenerate_configuration", true, {
    id: "collinear-ransac", object_points: [[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0], [4, 0, 0]],
    image_points: [[0, 0], [0.1, 0], [0.2, 0], [0.3, 0], [0.4, 0]], ransac: { threshold: 0.01 },
  }],
];

test("every generated problem validates against the problem schema, and its CLI result against the result schema", () => {
  const problems = generated();
  for (const p of problems) assertValid(problemSchema, p, p.id);
  const results = solveLines(problems);
  const kinds = new Set();
  for (const [i, result] of results.entries()) {
    assertValid(resultSchema, result, problems[i].id);
    assert.equal(result.error, undefined, `${problems[i].id} gave ${JSON.stringify(result.error)}`);
    for (const key of ["family", "mirror_pair", "least_squares", "ransac"]) {
      if (key in result || (key === "family" && result.rotation?.family)) kinds.add(key);
    }
    if (result.least_squares?.solutions.some((s) => "rms_px" in s)) kinds.add("rms_px");
  }
  // The generated set reaches every optional part of the result.
  assert.deepEqual([...kinds].sort(), ["family", "least_squares", "mirror_pair", "ransac", "rms_px"]);
});

test("every example's and every construction's CLI result validates against the result schema", () => {
  let count = 0;
  for (const file of examples()) {
    for (const line of cli("solve", join(REPO, "examples", file))) {
      assertValid(resultSchema, JSON.parse(line), `${file}: ${line.slice(0, 80)}`);
      ++count;
    }
  }
  const constructed = CONSTRUCTIONS.map(([triangle, h]) => cli("construct", "--triangle", ...triangle.map(String), "--height", String(h))[0])
    .filter((line) => !JSON.parse(line).error);
  for (const result of solveLines(constructed)) {
    assertValid(resultSchema, result, `solved construction ${result.id}`);
    assert.equal(result.rotation.count, 4, "Theorem 3: four solutions");
    ++count;
  }
  assert.ok(count >= 28, `only ${count} result lines`);
});

test("an error line of every code validates against the result schema", () => {
  const problems = BAD.map(([, , p]) => p);
  const results = solveLines(problems);
  for (const [i, [code, schemaValid, problem]] of BAD.entries()) {
    const result = results[i];
    assertValid(resultSchema, result, `${code}: ${JSON.stringify(result)}`);
    assert.equal(result.error?.code, code, JSON.stringify(result));
    if (typeof problem !== "string") assert.equal(problemSchema(problem), schemaValid, `problem schema on ${problem.id}`);
  }
  const written = new Set(BAD.map(([code]) => code));
  const listed = ajv.getSchema("urn:pnpkit:schema:result#/$defs/error").schema.properties.error.properties.code.enum;
  assert.deepEqual([...written, "internal_error"].sort(), [...listed].sort(), "the schema's codes are the ones the CLI writes");
});

test("TypeScript solve() gives results that validate against the result schema", () => {
  let count = 0;
  for (const p of generated()) {
    assertValid(resultSchema, asJson(pnpkit.solve(p)), `solve(${p.id})`);
    ++count;
  }
  for (const [code, , p] of BAD.filter(([, , p]) => typeof p !== "string")) {
    assert.throws(() => pnpkit.solve(p), (e) => e instanceof PnpError && e.code === code, p.id);
  }
  for (const [triangle, h] of CONSTRUCTIONS.slice(0, 5)) {
    const c = pnpkit.constructTheorem3([triangle.slice(0, 3), triangle.slice(3, 6), triangle.slice(6, 9)], h);
    assertValid(problemSchema, c.problem, "constructTheorem3(...).problem");
  }
  assert.ok(count >= 50, `only ${count}`);
});

test("the web calculator's preset problems validate, and so do their CLI results", async () => {
  // presets.ts is TypeScript importing only types from pnpkit: bundled for Node, it runs as is.
  const file = join(mkdtempSync(join(tmpdir(), "pnpkit-presets-")), "presets.mjs");
  await build({ entryPoints: [join(REPO, "web/src/presets.ts")], bundle: true, platform: "node", format: "esm", outfile: file, logLevel: "error" });
  const { PRESETS } = await import(pathToFileURL(file).href);
  const problems = PRESETS.map((preset) => preset.source(pnpkit)).filter((s) => s.kind === "problem").map((s) => s.problem);
  assert.ok(problems.length >= 6, `only ${problems.length} preset problems`);
  for (const p of problems) assertValid(problemSchema, p, `preset ${p.id}`);
  for (const result of solveLines(problems)) {
    assertValid(resultSchema, result, `preset ${result.id}`);
    assert.equal(result.error, undefined, result.id);
  }
});

/** A deep copy of value with edit applied. */
const edited = (value, edit) => {
  const copy = structuredClone(value);
  edit(copy);
  return copy;
};

test("the result schema refuses results that break the format", () => {
  const [p3p, p5, collinear, ransacked] = solveLines([
    good,
    scene(new Rng(5), { id: "p5", n: 5, image: "pixels" }),
    scene(new Rng(6), { id: "collinear", n: 4, points: "collinear" }),
    { ...withOutliers(new Rng(7), scene(new Rng(7), { id: "ransac", n: 20, image: "pixels", noise: 0.5 }), 5), ransac: { threshold_px: 2 } },
  ]);
  const [error] = solveLines([{ ...good, tolerence: 1 }]);
  for (const [name, r] of Object.entries({ p3p, p5, collinear, ransacked, error })) assertValid(resultSchema, r, name);
  const broken = {
    "a misspelled field": edited(p3p, (r) => { r.rotation.solutions[0].centre = r.rotation.solutions[0].center; delete r.rotation.solutions[0].center; }),
    "an added field": edited(p3p, (r) => { r.orthogonal.solutions[0].weight = 1; }),
    "an added top-level key": edited(p3p, (r) => { r.solutions = []; }),
    "a 2x3 R": edited(p3p, (r) => { r.rotation.solutions[0].R.pop(); }),
    "a row of R with 4 entries": edited(p3p, (r) => { r.orthogonal.solutions[1].R[2].push(0); }),
    "a t of length 2": edited(p5, (r) => { r.least_squares.solutions[0].t.pop(); }),
    "a missing count": edited(p3p, (r) => { delete r.distance.count; }),
    "a missing configuration": edited(p3p, (r) => { delete r.configuration; }),
    "no solution set at all": edited(p3p, (r) => { delete r.distance; delete r.rotation; delete r.orthogonal; }),
    "det 0": edited(p3p, (r) => { r.orthogonal.solutions[0].det = 0; }),
    "a rotation carrying det": edited(p3p, (r) => { r.rotation.solutions[0].det = 1; }),
    "mirror_of missing": edited(p3p, (r) => { delete r.orthogonal.solutions[0].mirror_of; }),
    "case \"v\"": edited(p3p, (r) => { r.distance.solutions[0].case = "v"; }),
    "a negative depth": edited(p3p, (r) => { r.rotation.solutions[0].depths[0] = -1; }),
    "a point configuration not in the enum": edited(p3p, (r) => { r.configuration.points = "planar"; }),
    "a triple for n = 3": edited(p3p, (r) => { r.configuration.triple = [0, 1, 2]; }),
    "no triple for n = 5": edited(p5, (r) => { delete r.configuration.triple; }),
    "no least_squares for n = 5": edited(p5, (r) => { delete r.least_squares; }),
    "least_squares for n = 3": edited(p3p, (r) => { r.least_squares = { solutions: [] }; }),
    "upper_bound null for general points": edited(p5, (r) => { r.rotation.upper_bound = null; }),
    "upper_bound not a paper bound": edited(p5, (r) => { r.orthogonal.upper_bound = 3; }),
    "a number for collinear points' upper_bound": edited(collinear, (r) => { r.rotation.upper_bound = 4; }),
    "a family without upper_bound null": edited(p5, (r) => { r.rotation.family = collinear.rotation.family; }),
    "a family missing its radius": edited(collinear, (r) => { delete r.orthogonal.family.circle_radius; }),
    "ransac without inliers": edited(ransacked, (r) => { delete r.ransac.inliers; }),
    "ransac with a renamed field": edited(ransacked, (r) => { r.ransac.inlier_count = r.ransac.inliers.length; }),
    "an unknown error code": edited(error, (r) => { r.error.code = "bad_input"; }),
    "an error with solution sets": edited(error, (r) => { r.configuration = p3p.configuration; }),
    "an error without a message": edited(error, (r) => { delete r.error.message; }),
    "a number id": edited(p3p, (r) => { r.id = 7; }),
  };
  for (const [what, r] of Object.entries(broken)) assertInvalid(resultSchema, r, what);
});

test("the problem schema refuses what the reader refuses", () => {
  const pixels = scene(new Rng(3), { id: "px", n: 6, image: "pixels" });
  assertValid(problemSchema, pixels, "pixels");
  const broken = {
    "an unknown key": { ...good, tolerence: 1e-6 },
    "an unknown intrinsics key": { ...pixels, intrinsics: { ...K, focal: 1 } },
    "an unknown ransac key": { ...pixels, ransac: { threshold_px: 2, tries: 3 } },
    "no image side": { object_points: TRIANGLE },
    "two image sides": { ...good, bearings: [[1, 0, 2], [0, 1, 2], [0, 0, 1]] },
    "intrinsics with bearings": { object_points: TRIANGLE, bearings: [[1, 0, 2], [0, 1, 2], [0, 0, 1]], intrinsics: K },
    "threshold with intrinsics": { ...pixels, ransac: { threshold: 0.01 } },
    "threshold_px without intrinsics": { ...scene(new Rng(3), { n: 6 }), ransac: { threshold_px: 2 } },
    "both thresholds": { ...pixels, ransac: { threshold: 0.01, threshold_px: 2 } },
    "a negative seed": { ...pixels, ransac: { threshold_px: 2, seed: -1 } },
    "a fractional max_iterations": { ...pixels, ransac: { threshold_px: 2, max_iterations: 2.5 } },
    "ransac on a distance problem": { ...distanceProblem(new Rng(4), "d"), ransac: { threshold: 0.01 } },
    "rotation asked of a distance problem": { ...distanceProblem(new Rng(4), "d"), definitions: ["rotation"] },
    "ray_angles without distances": { ray_angles: [[0, 1, 1], [1, 0, 1], [1, 1, 0]] },
    "empty definitions": { ...good, definitions: [] },
    "a definition not in the enum": { ...good, definitions: ["projective"] },
    "a 2-vector object point": { ...good, object_points: [[0, 0, 0], [1, 0, 0], [0, 1]] },
    "a string coordinate": { ...good, image_points: [[0.5, "0"], [0, 0], [1, 1]] },
    "a number id": { ...good, id: 7 },
  };
  for (const [what, p] of Object.entries(broken)) {
    assertInvalid(problemSchema, p, what);
    const [result] = solveLines([p]);
    assert.ok(result.error, `the CLI solves ${what}, which the schema refuses: ${JSON.stringify(result).slice(0, 200)}`);
  }
});
