// The validation audit of issue 6 for the TypeScript API: every method, every kind of bad input,
// table-driven. Each case asserts the PnpError's code and that its message names the input.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { before, test } from "node:test";

import { LIMITS, PnpError } from "../dist/index.js";
import { NORMALIZED, Rng, TRIANGLE, K, scene, withOutliers } from "./generators.mjs";
import { REPO, load } from "./helpers.mjs";

let pnpkit;
before(async () => {
  pnpkit = await load();
});

const P3P = { object_points: TRIANGLE, image_points: NORMALIZED };
const PIXELS = scene(new Rng(21), { n: 3, image: "pixels" });
const BEARINGS = scene(new Rng(22), { n: 3, image: "bearings" });
const RAYS = NORMALIZED.map(([u, v]) => [u, v, 1]);
const DENORMAL = 5e-324;

/** [label, call, code, message (RegExp)]: each call must throw a PnpError with that code and message. */
function expectAll(cases) {
  for (const [label, call, code, message] of cases) {
    let error;
    try {
      call();
    } catch (e) {
      error = e;
    }
    assert.ok(error instanceof PnpError, `${label}: ${error === undefined ? "no error" : error} is not a PnpError`);
    assert.equal(error.code, code, `${label}: code ${error.code} (${error.message})`);
    assert.match(error.message, message, `${label}: message "${error.message}"`);
  }
}

/** A copy of rows with one entry replaced. */
const withEntry = (rows, i, j, value) => rows.map((row, k) => (k === i ? row.map((x, l) => (l === j ? value : x)) : [...row]));
const repeat = (n, row) => Array.from({ length: n }, (_, i) => [...row.slice(0, -1), row[row.length - 1] + 1e-3 * i]);

/** n points in general position, normalized. */
function grid(n) {
  const object_points = Array.from({ length: n }, (_, i) => [0.01 * (i % 97) - 0.5, 0.01 * (Math.floor(i / 97) % 97) - 0.5, 5 + 0.0003 * (i % 7)]);
  return { object_points, image_points: object_points.map(([x, y, z]) => [x / z, y / z]) };
}

test("the limits are pnpkit.h's", () => {
  const h = readFileSync(join(REPO, "core/include/pnpkit/pnpkit.h"), "utf8");
  const define = (name) => Number(h.match(new RegExp(`#define ${name} (\\d+)`))[1]);
  assert.equal(LIMITS.maxPoints, define("PNP_MAX_POINTS"));
  assert.equal(LIMITS.maxSolvePoints, define("PNP_MAX_SOLVE_POINTS"));
  assert.equal(LIMITS.maxDistancePoints, define("PNP_MAX_DISTANCE_POINTS"));
});

test("n: 0, 1, 2, above the solve limit, above the limit of every call", () => {
  const huge = Array.from({ length: LIMITS.maxPoints + 1 }, () => [0, 0, 1]);  // one row, shared: cheap to build
  expectAll([
    ...[0, 1, 2].map((n) => [`n = ${n}`, () => pnpkit.solve({ object_points: TRIANGLE.slice(0, n), image_points: NORMALIZED.slice(0, n) }),
      "invalid_count", new RegExp(`got ${n}$`)]),
    ["classify n = 2", () => pnpkit.classify({ object_points: TRIANGLE.slice(0, 2), bearings: RAYS.slice(0, 2) }), "invalid_count", /got 2/],
    ["ransac n = 3", () => pnpkit.ransac({ ...P3P, ransac: { threshold: 0.01 } }), "invalid_count", /at least 4 points/],
    ["solve n = 4097", () => pnpkit.solve(grid(LIMITS.maxSolvePoints + 1)), "invalid_count", /object_points has 4097 points.*use ransac/],
    ["classify n = 4097", () => pnpkit.classify(grid(LIMITS.maxSolvePoints + 1)), "invalid_count", /object_points has 4097 points/],
    ["solve n > max", () => pnpkit.solve({ object_points: huge, image_points: huge }), "invalid_count",
      /^object_points has 1000001 rows, more than the 1000000 one call takes$/],
    ["ransac n > max", () => pnpkit.ransac({ object_points: huge, bearings: huge }), "invalid_count", /object_points has 1000001 rows/],
    ["rays n > max", () => pnpkit.rays({ object_points: huge, bearings: huge }), "invalid_count", /object_points has 1000001 rows/],
    ["distances > max", () => pnpkit.solve({ distances: huge.slice(0, 1001), ray_angles: [] }), "invalid_count", /distances has 1001 rows, more than the 1000/],
    ["conversion n > max", () => pnpkit.distancesFromDepths(huge, []), "invalid_count", /rays has 1000001 rows/],
    ["p3pBatch > max", () => pnpkit.p3pBatch({ length: 9 * (LIMITS.maxBatch + 1) }, { length: 9 * (LIMITS.maxBatch + 1) }),
      "invalid_count", /holds 1000001 problems/],
  ]);
  // The O(n) calls take more points than solve.
  assert.equal(pnpkit.rays(grid(5000)).length, 5000);
});

test("NaN and infinity anywhere, named by index", () => {
  const cases = [];
  for (const bad of [NaN, Infinity, -Infinity]) {
    const word = Number.isNaN(bad) ? "NaN" : "infinite";
    for (let i = 0; i < 3; ++i) {
      for (let j = 0; j < 3; ++j) {
        const at = `[${i}][${j}]`;
        cases.push([`object_points${at} = ${bad}`, () => pnpkit.solve({ ...P3P, object_points: withEntry(TRIANGLE, i, j, bad) }),
          "not_finite", new RegExp(`^object_points\\[${i}\\]\\[${j}\\] is ${word}$`)]);
        cases.push([`bearings${at} = ${bad}`, () => pnpkit.classify({ ...BEARINGS, bearings: withEntry(BEARINGS.bearings, i, j, bad) }),
          "not_finite", new RegExp(`^bearings\\[${i}\\]\\[${j}\\] is ${word}$`)]);
        cases.push([`rays: object_points${at} = ${bad}`, () => pnpkit.rays({ ...BEARINGS, object_points: withEntry(BEARINGS.object_points, i, j, bad) }),
          "not_finite", new RegExp(`object_points\\[${i}\\]\\[${j}\\] is ${word}`)]);
        cases.push([`p3p bearings${at} = ${bad}`, () => pnpkit.p3p(TRIANGLE, withEntry(RAYS, i, j, bad)),
          "not_finite", new RegExp(`^bearings\\[${i}\\]\\[${j}\\] is ${word}$`)]);
        cases.push([`depthsFromPose R${at} = ${bad}`, () => pnpkit.depthsFromPose(TRIANGLE, RAYS, withEntry([[1, 0, 0], [0, 1, 0], [0, 0, 1]], i, j, bad), [0, 0, 2]),
          "not_finite", new RegExp(`^R\\[${i}\\]\\[${j}\\] is ${word}$`)]);
        if (j < 2) {
          cases.push([`image_points${at} = ${bad}`, () => pnpkit.solve({ ...PIXELS, image_points: withEntry(PIXELS.image_points, i, j, bad) }),
            "not_finite", new RegExp(`^image_points\\[${i}\\]\\[${j}\\] is ${word}$`)]);
        }
      }
      cases.push([`depths[${i}] = ${bad}`, () => pnpkit.distancesFromDepths(RAYS, [1, 1, 1].map((x, k) => (k === i ? bad : x))),
        "not_finite", new RegExp(`^depths\\[${i}\\] is ${word}$`)]);
      cases.push([`rays[${i}][2] = ${bad}`, () => pnpkit.depthsFromDistances(withEntry(RAYS, i, 2, bad), [1, 1, 1]),
        "not_finite", new RegExp(`^rays\\[${i}\\]\\[2\\] is ${word}$`)]);
      cases.push([`poseFromDepths depths[${i}] = ${bad}`, () => pnpkit.poseFromDepths(TRIANGLE, RAYS, [2, 2, 2].map((x, k) => (k === i ? bad : x))),
        "not_finite", new RegExp(`^depths\\[${i}\\] is ${word}$`)]);
      cases.push([`mirrorPose triangle[${i}][0] = ${bad}`, () => pnpkit.mirrorPose(withEntry(TRIANGLE, i, 0, bad), [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 2]),
        "not_finite", new RegExp(`^triangle\\[${i}\\]\\[0\\] is ${word}$`)]);
      cases.push([`commonDepthRatios [0][${i}] = ${bad}`, () => pnpkit.commonDepthRatios([[1, 0, 0, 0, 0].map((x, k) => (k === i ? bad : x))]),
        "not_finite", new RegExp(`^coefficients\\[0\\]\\[${i}\\] is ${word}$`)]);
      cases.push([`atlas origin[${i}] = ${bad}`, () => pnpkit.solutionCountAtlas({ triangle: TRIANGLE, origin: [0, 0, 2].map((x, k) => (k === i ? bad : x)),
        step_u: [1, 0, 0], step_v: [0, 1, 0], columns: 2, rows: 2 }), "not_finite", new RegExp(`^grid\\.origin\\[${i}\\] is ${word}$`)]);
    }
    for (const field of ["fx", "fy", "cx", "cy", "skew"]) {
      cases.push([`intrinsics.${field} = ${bad}`, () => pnpkit.solve({ ...PIXELS, intrinsics: { ...K, [field]: bad } }),
        "not_finite", new RegExp(`^intrinsics\\.${field} is not finite$`)]);
    }
    cases.push([`tolerance = ${bad}`, () => pnpkit.solve({ ...P3P, tolerance: bad }), "invalid_tolerance", /^tolerance must be a positive finite number/]);
    cases.push([`ransac threshold = ${bad}`, () => pnpkit.ransac({ ...grid(10), ransac: { threshold: bad } }), "invalid_input", /ransac threshold is (nan|inf|-inf)/]);
    cases.push([`ransac confidence = ${bad}`, () => pnpkit.ransac({ ...grid(10), ransac: { threshold: 0.01, confidence: bad } }), "invalid_input", /ransac confidence is/]);
    cases.push([`familyPose angle = ${bad}`, () => pnpkit.familyPose(P3P, { line_point: [0, 0, 0], line_direction: [1, 0, 0], circle_center: [0, 0, 0], circle_radius: 1 }, bad),
      "not_finite", /^angle is/]);
  }
  expectAll(cases);
});

test("intrinsics: zero, negative, denormal focal lengths; any finite skew", () => {
  expectAll([
    ["fx = 0", () => pnpkit.solve({ ...PIXELS, intrinsics: { ...K, fx: 0 } }), "invalid_intrinsics", /^intrinsics\.fx is 0; it must be positive$/],
    ["fx < 0", () => pnpkit.solve({ ...PIXELS, intrinsics: { ...K, fx: -800 } }), "invalid_intrinsics", /^intrinsics\.fx is -800/],
    ["fy = -0", () => pnpkit.classify({ ...PIXELS, intrinsics: { ...K, fy: -0 } }), "invalid_intrinsics", /^intrinsics\.fy is -0/],
    ["fx denormal", () => pnpkit.solve({ ...PIXELS, intrinsics: { ...K, fx: DENORMAL } }), "invalid_intrinsics", /^intrinsics\.fx is 4\.94.*too small to invert/],
    ["fy missing", () => pnpkit.solve({ ...PIXELS, intrinsics: { fx: 800, cx: 0, cy: 0 } }), "invalid_input", /^intrinsics\.fy is missing$/],
    ["fx a string", () => pnpkit.solve({ ...PIXELS, intrinsics: { ...K, fx: "800" } }), "invalid_input", /^intrinsics\.fx is not a number$/],
  ]);
  assert.equal(pnpkit.classify({ ...PIXELS, intrinsics: { ...K, skew: 1e6 } }).n, 3);  // det K = fx fy: never singular
  assert.equal(pnpkit.classify({ ...P3P, image_points: withEntry(NORMALIZED, 0, 1, DENORMAL) }).n, 3);
});

test("tolerance, duplicates, coincident and antipodal rays, zero bearings", () => {
  const b = RAYS;
  expectAll([
    ...[0, -1, -1e-9].map((t) => [`tolerance ${t}`, () => pnpkit.solve({ ...P3P, tolerance: t }), "invalid_tolerance", /^tolerance must be a positive finite number, got/]),
    ["tolerance 1", () => pnpkit.solve({ ...P3P, tolerance: 1 }), "invalid_tolerance", /tolerance is 1; it must be a number in \(0, 1\)/],
    ["tolerance a string", () => pnpkit.solve({ ...P3P, tolerance: "1e-9" }), "invalid_input", /^tolerance is not a number$/],
    ["M3 = M1", () => pnpkit.solve({ ...P3P, object_points: [TRIANGLE[0], TRIANGLE[1], TRIANGLE[0]] }), "coincident_points", /object_points\[0\] and object_points\[2\] coincide/],
    ["m2 = m1", () => pnpkit.solve({ object_points: TRIANGLE, bearings: [b[0], b[0], b[2]] }), "coincident_rays", /bearings\[0\] and bearings\[1\] coincide/],
    ["m2 = 3 m1", () => pnpkit.solve({ object_points: TRIANGLE, bearings: [b[0], b[0].map((x) => 3 * x), b[2]] }), "coincident_rays", /coincide/],
    ["m3 = -m2", () => pnpkit.solve({ object_points: TRIANGLE, bearings: [b[0], b[1], b[1].map((x) => -x)] }), "coincident_rays", /bearings\[1\] and bearings\[2\] are antipodal/],
    ["image 2 = image 1", () => pnpkit.solve({ ...P3P, image_points: [NORMALIZED[0], NORMALIZED[0], NORMALIZED[2]] }), "coincident_rays", /coincide/],
    ["zero bearing", () => pnpkit.solve({ object_points: TRIANGLE, bearings: [b[0], [0, 0, 0], b[2]] }), "invalid_input", /^bearings\[1\] is the zero vector$/],
    ["p3p zero bearing", () => pnpkit.p3p(TRIANGLE, [b[0], [0, 0, 0], b[2]]), "invalid_input", /^bearings\[1\] is the zero vector$/],
    ["p3p M2 = M1", () => pnpkit.p3p([TRIANGLE[0], TRIANGLE[0], TRIANGLE[2]], b), "coincident_points", /object_points\[0\] and object_points\[1\] coincide/],
    ["p3p m3 = -m1", () => pnpkit.p3p(TRIANGLE, [b[0], b[1], b[0].map((x) => -x)]), "coincident_rays", /antipodal/],
    ["rays zero bearing", () => pnpkit.rays({ object_points: TRIANGLE, bearings: [b[0], b[1], [0, 0, 0]] }), "invalid_input", /^bearings\[2\] is the zero vector$/],
    ["depthsFromDistances zero ray", () => pnpkit.depthsFromDistances([b[0], [0, 0, 0]], [1, 1]), "invalid_input", /^pnp_depths_from_distances: /],
    ["mirrorPose collinear", () => pnpkit.mirrorPose([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 1]),
      "degenerate_configuration", /^pnp_mirror_pose: /],
  ]);
});

test("ransac options out of range, with CLI's messages", () => {
  const p = { ...grid(10) };
  const b = { object_points: TRIANGLE.concat([[0, 0, 1]]), bearings: RAYS.concat([[0.1, 0.1, 1]]) };
  expectAll([
    ["threshold 0", () => pnpkit.ransac({ ...p, ransac: { threshold: 0 } }), "invalid_input", /^ransac threshold is 0; it must be a positive finite number/],
    ["threshold < 0", () => pnpkit.ransac({ ...p, ransac: { threshold: -2 } }), "invalid_input", /^ransac threshold is -2/],
    ["bearings threshold >= pi", () => pnpkit.ransac({ ...b, ransac: { threshold: 4 } }), "invalid_input", /threshold is 4; it must be below pi/],
    ["confidence 0", () => pnpkit.ransac({ ...p, ransac: { threshold: 0.01, confidence: 0 } }), "invalid_input", /^ransac confidence is 0; it must be in \(0, 1\)$/],
    ["confidence 1", () => pnpkit.ransac({ ...p, ransac: { threshold: 0.01, confidence: 1 } }), "invalid_input", /^ransac confidence is 1/],
    ["max_iterations 0", () => pnpkit.ransac({ ...p, ransac: { threshold: 0.01, max_iterations: 0 } }), "invalid_input", /^ransac max_iterations is 0; it must be at least 1$/],
    ["max_iterations -1", () => pnpkit.ransac({ ...p, ransac: { threshold: 0.01, max_iterations: -1 } }), "invalid_input", /^ransac max_iterations is -1; it must be at least 1$/],
    ["max_iterations 1.5", () => pnpkit.ransac({ ...p, ransac: { threshold: 0.01, max_iterations: 1.5 } }), "invalid_input", /^ransac\.max_iterations is not an integer$/],
    ["seed -1", () => pnpkit.ransac({ ...p, ransac: { threshold: 0.01, seed: -1 } }), "invalid_input", /^ransac\.seed is not a non-negative integer$/],
    ["threshold missing", () => pnpkit.ransac({ ...p, ransac: {} }), "invalid_input", /^ransac\.threshold is missing/],
    ["threshold_px without intrinsics", () => pnpkit.ransac({ ...p, ransac: { threshold_px: 2 } }), "invalid_input", /threshold_px is given without intrinsics/],
    ["threshold a string", () => pnpkit.ransac({ ...p, ransac: { threshold: "2" } }), "invalid_input", /^ransac\.threshold is not a number$/],
    ["unknown field", () => pnpkit.ransac({ ...p, ransac: { threshold: 1, treshold: 1 } }), "invalid_input", /unknown field "ransac\.treshold"/],
    ["ransacOptionsForKind bad kind", () => pnpkit.ransacOptionsForKind("none"), "invalid_input", /^kind "none" is not one of/],
  ]);
});

test("ransac without options uses the image kind's threshold: 2 px, or 0.0025 without intrinsics", () => {
  assert.deepEqual(pnpkit.ransacOptionsForKind("pixels"), { threshold: 2, confidence: 0.999, max_iterations: 10000, seed: 0 });
  assert.equal(pnpkit.ransacOptionsForKind("normalized").threshold, 0.0025);
  assert.equal(pnpkit.ransacOptionsForKind("bearings").threshold, 0.0025);
  assert.equal(pnpkit.defaultRansacOptions().threshold, 2);
  for (const image of ["normalized", "bearings", "pixels"]) {
    const problem = withOutliers(new Rng(31), scene(new Rng(30), { n: 40, image, noise: 0.3 }), 5);
    const outliers = problem.object_points.map((_, i) => i % 5 === 0);
    const robust = pnpkit.ransac(problem);  // no ransac object: pnp_ransac with NULL options
    assert.ok(robust.inliers.length >= 28, `${image}: ${robust.inliers.length} inliers`);
    assert.ok(robust.inliers.every((i) => !outliers[i]), `${image}: an outlier among ${robust.inliers}`);
    // 2 in normalized units takes the outliers in too: what the default used to be.
    if (image === "normalized") {
      const loose = pnpkit.ransac({ ...problem, ransac: { threshold: 2 } });
      assert.ok(loose.inliers.some((i) => outliers[i]), "threshold 2 takes outliers");
    }
  }
});

test("wrong shapes and types are invalid_input, named", () => {
  expectAll([
    ["not an object", () => pnpkit.solve([1, 2]), "invalid_input", /^a problem must be a JSON object$/],
    ["object_points a string", () => pnpkit.solve({ ...P3P, object_points: "x" }), "invalid_input", /^object_points is not an array$/],
    ["a row not an array", () => pnpkit.solve({ ...P3P, object_points: [TRIANGLE[0], 5, TRIANGLE[2]] }), "invalid_input", /^object_points\[1\] is not an array of 3 numbers$/],
    ["a number as a string", () => pnpkit.solve({ ...P3P, image_points: withEntry(NORMALIZED, 2, 1, "0.4") }), "invalid_input", /^image_points\[2\]\[1\] is not a number$/],
    ["rows mismatch", () => pnpkit.solve({ ...P3P, image_points: NORMALIZED.slice(0, 2) }), "invalid_input", /^image_points has 2 rows but object_points has 3$/],
    ["two image sides", () => pnpkit.solve({ ...P3P, bearings: RAYS }), "invalid_input", /image_points and bearings are both given/],
    ["no image side", () => pnpkit.solve({ object_points: TRIANGLE }), "invalid_input", /^no image side/],
    ["unknown field", () => pnpkit.solve({ ...P3P, tolerence: 1e-9 }), "invalid_input", /^unknown field "tolerence"$/],
    ["definitions empty", () => pnpkit.solve({ ...P3P, definitions: [] }), "invalid_input", /^definitions is empty/],
    ["distances not square", () => pnpkit.solve({ distances: [[0, 1], [1]], ray_angles: [[0, 1], [1, 0]] }), "invalid_input", /^distances\[1\] has 1 entries but distances has 2 rows$/],
    ["p3p two rows", () => pnpkit.p3p(TRIANGLE.slice(0, 2), RAYS), "invalid_input", /^object_points has 2 rows, expected 3$/],
    ["p3pBatch lengths", () => pnpkit.p3pBatch(new Float64Array(9), new Float64Array(18)), "invalid_input", /^bearings has 18 numbers, expected 9$/],
    ["atlas columns 0", () => pnpkit.solutionCountAtlas({ triangle: TRIANGLE, origin: [0, 0, 2], step_u: [1, 0, 0], step_v: [0, 1, 0], columns: 0, rows: 1 }),
      "invalid_count", /^pnp_solution_count_atlas: /],
  ]);
});
