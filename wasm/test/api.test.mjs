// The TypeScript API itself: errors, memory, and the calls around solve().
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { before, test } from "node:test";

import { PnpError, loadPnpkit } from "../dist/index.js";
import { NORMALIZED, Rng, TRIANGLE, scene } from "./generators.mjs";
import { REPO, assertClose, load } from "./helpers.mjs";

let pnpkit;
before(async () => {
  pnpkit = await load();
});

const P3P = { object_points: TRIANGLE, image_points: NORMALIZED };
/** Lists of numbers equal to a relative tolerance. */
function near(a, b, tolerance = 1e-9) {
  assert.equal(a.length, b.length);
  a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) <= tolerance * Math.max(1, Math.abs(b[i])), `[${i}]: ${x} vs ${b[i]}`));
}

/** Asserts that f throws a PnpError with this code, status and message (a string or a RegExp). */
function throwsPnp(f, code, status, message) {
  assert.throws(f, (e) => {
    assert.ok(e instanceof PnpError && e instanceof Error, `${e} is not a PnpError`);
    assert.equal(e.name, "PnpError");
    assert.equal(e.code, code);
    assert.equal(e.status, status);
    if (message instanceof RegExp) assert.match(e.message, message);
    else assert.equal(e.message, message);
    return true;
  });
}

test("version and default options come from the C ABI", () => {
  const h = readFileSync(join(REPO, "core/include/pnpkit/version.h"), "utf8");
  const part = (p) => h.match(new RegExp(`#define PNP_VERSION_${p} (\\d+)`))[1];
  assert.equal(pnpkit.version(), `${part("MAJOR")}.${part("MINOR")}.${part("PATCH")}`);
  assert.deepEqual(pnpkit.defaultOptions(), { tolerance: 1e-9, definitions: ["distance", "rotation", "orthogonal"] });
  assert.equal(pnpkit.caseName(2), "ii");
  assert.equal(pnpkit.caseName(0), "");
  assert.match(pnpkit.caseMeaning(1), /not perpendicular/);
});

test("statusName and statusString name every code", () => {
  const names = ["ok", "null_pointer", "invalid_count", "not_finite", "invalid_intrinsics", "invalid_tolerance",
    "coincident_points", "coincident_rays", "buffer_too_small", "invalid_input", "parse_error",
    "degenerate_configuration", "internal_error"];
  names.forEach((name, status) => {
    assert.equal(pnpkit.statusName(status), name);
    assert.ok(pnpkit.statusString(status).length > 0);
  });
  assert.equal(pnpkit.statusName(99), "unknown");
  assert.equal(pnpkit.statusString(-1), "unknown status");
});

test("failures become PnpError with the C code and message", () => {
  const nan = { ...P3P, object_points: [[1, 0, 0], [-0.5, NaN, 0], TRIANGLE[2]] };
  throwsPnp(() => pnpkit.solve(nan), "not_finite", 3, "object_points[1][1] is NaN");
  throwsPnp(() => pnpkit.solve({ ...P3P, image_points: [[0.5, Infinity], ...NORMALIZED.slice(1)] }), "not_finite", 3,
            /image_points\[0\]\[1\]/);
  throwsPnp(() => pnpkit.solve({ object_points: TRIANGLE.slice(0, 2), image_points: NORMALIZED.slice(0, 2) }),
            "invalid_count", 2, "PnP needs at least 3 points; got 2");
  throwsPnp(() => pnpkit.solve({ ...P3P, intrinsics: { fx: 0, fy: 800, cx: 320, cy: 240 } }), "invalid_intrinsics", 4,
            "intrinsics.fx is 0; it must be positive");
  throwsPnp(() => pnpkit.solve({ ...P3P, tolerance: -1e-9 }), "invalid_tolerance", 5,
            "tolerance must be a positive finite number, got -1e-09");
  throwsPnp(() => pnpkit.solve({ ...P3P, object_points: [[1, 0, 0], [0, 1, 0], [0, 1]] }), "invalid_input", 9,
            "object_points[2] has 2 entries, expected 3");
  const coincident = { ...P3P, object_points: [TRIANGLE[0], TRIANGLE[0], TRIANGLE[2]] };
  throwsPnp(() => pnpkit.solve(coincident), "coincident_points", 6, "object_points[0] and object_points[1] coincide");
  assert.equal(pnpkit.classify(coincident).points, "coincident");  // a class, not an error, to classify
  throwsPnp(() => pnpkit.rays({ distances: [[0, 1], [1, 0]], ray_angles: [[0, 1], [1, 0]] }), "invalid_input", 9,
            /^pnp_rays: /);
  throwsPnp(() => pnpkit.poseFromDepths(TRIANGLE.slice(0, 2), TRIANGLE.slice(0, 2), [1, 1]), "invalid_count", 2,
            /^pnp_pose_from_depths: /);
  throwsPnp(() => pnpkit.depthsFromDistances([[0, 0, 1]], [1, 2]), "invalid_input", 9, "distances has 2 entries, expected 1");
  throwsPnp(() => pnpkit.constructTheorem3([[0, 0, 0], [1, 0, 0], [2, 0, 0]], 2), "invalid_input", 9,
            "the triangle's points are collinear (or coincide)");
});

test("no heap leaks: allocations balance and memory stays flat over 10^4 solves", () => {
  const m = pnpkit.module;
  const [malloc, free] = [m._malloc, m._free];
  let live = 0;
  m._malloc = (bytes) => (++live, malloc(bytes));
  m._free = (p) => (--live, free(p));
  try {
    const problems = Array.from({ length: 50 }, (_, i) => scene(new Rng(i), { n: 3 + (i % 4), image: "pixels" }));
    problems.forEach((p) => pnpkit.solve(p));  // warm up: the heap reaches its working size
    const bytes = m.HEAPU8.length;
    for (let k = 0; k < 10000; ++k) pnpkit.solve(problems[k % problems.length]);
    for (let k = 0; k < 1000; ++k) {
      assert.throws(() => pnpkit.solve({ ...P3P, object_points: [[NaN, 0, 0], ...TRIANGLE.slice(1)] }));
      assert.throws(() => pnpkit.solve({ ...P3P, image_points: NORMALIZED.slice(1) }));
    }
    assert.equal(live, 0, "every malloc has its free");
    assert.equal(m.HEAPU8.length, bytes, "the heap did not grow");
  } finally {
    [m._malloc, m._free] = [malloc, free];
  }
});

test("conversions round trip through a solution", () => {
  const problem = scene(new Rng(7), { n: 3, image: "bearings" });
  const result = pnpkit.solve(problem);
  const rays = pnpkit.rays(problem);
  assertClose(rays, problem.bearings);  // bearings are their own rays
  for (const s of result.rotation.solutions) {
    near(pnpkit.distancesFromDepths(rays, s.depths), s.distances);
    near(pnpkit.depthsFromDistances(rays, s.distances), s.depths);
    near(pnpkit.depthsFromPose(problem.object_points, rays, s.R, s.t), s.depths);
    const pose = pnpkit.poseFromDepths(problem.object_points, rays, s.depths);
    near(pose.R.flat(), s.R.flat());
    near(pose.t, s.t);
    const twin = pnpkit.mirrorPose(problem.object_points, s.R, s.t);
    assert.ok(result.orthogonal.solutions.some((o) => o.det === -1 && Math.hypot(...o.t.map((x, k) => x - twin.t[k])) < 1e-9));
  }
});

test("Theorem 3's construction has four solutions", () => {
  const c = pnpkit.constructTheorem3([[0, 0, 0], [3, 0, 0], [1, 2, 0]], 3);
  assert.equal(c.case, 1);
  assert.equal(c.right_angle_vertex, null);
  assert.equal(c.distances.length, 4);
  const result = pnpkit.solve(c.problem);
  assert.equal(result.rotation.count, 4);
  assert.equal(result.distance.count, 4);
  for (const x of c.distances) {
    assert.ok(result.distance.solutions.some((s) => s.distances.every((d, i) => Math.abs(d - x[i]) < 1e-8)), `${x}`);
  }
  assert.equal(pnpkit.constructTheorem3([[0, 0, 0], [3, 0, 0], [0, 2, 0]], 4).case, 2);
});

test("a collinear problem's family poses fit every ray", () => {
  const problem = scene(new Rng(3), { n: 4, points: "collinear", image: "bearings" });
  const { family } = pnpkit.solve(problem).rotation;
  assert.ok(family);
  for (const angle of [0, 1, 2.5]) {
    const { R, t } = pnpkit.familyPose(problem, family, angle);
    const depths = pnpkit.depthsFromPose(problem.object_points, problem.bearings, R, t);
    problem.object_points.forEach((m, i) => {
      const camera = R.map((row, k) => row[0] * m[0] + row[1] * m[1] + row[2] * m[2] + t[k]);
      near(camera, problem.bearings[i].map((b) => depths[i] * b), 1e-7);
    });
  }
});

test("the depth-ratio quartics (CN1) share the true y2", () => {
  const problem = scene(new Rng(11), { n: 5, image: "bearings" });
  const { coefficients, equations } = pnpkit.depthRatioQuartics(problem);
  assert.equal(coefficients.length, 6);  // (n - 1)(n - 2) / 2
  assert.equal(equations.length, 6);
  assert.ok(coefficients.every((row) => row.length === 5));
  const [s] = pnpkit.solve(problem).rotation.solutions;
  const roots = pnpkit.commonDepthRatios(coefficients);
  assert.ok(roots.some((y) => Math.abs(y - s.depths[1] / s.depths[0]) < 1e-6), `${roots} lacks ${s.y2}`);
  assert.deepEqual(pnpkit.commonDepthRatios([]), []);
});

test("constructMirrorPair gives Result 3's pair", () => {
  const p3p = scene(new Rng(1), { n: 3, image: "pixels" });
  const problem = pnpkit.constructMirrorPair(p3p, 0, [0.25, 0.8]);
  assert.equal(problem.object_points.length, 5);
  assert.equal(problem.image_points.length, 5);
  assert.deepEqual(problem.intrinsics, p3p.intrinsics);
  const result = pnpkit.solve(problem);
  assert.ok(result.mirror_pair, "the result has the pair");
  assert.equal(result.mirror_pair.only_solutions, true);
});

test("the solution-count atlas counts what solve counts", () => {
  const triangle = [[0, 0, 0], [3, 0, 0], [1, 2, 0]];
  const grid = { triangle, origin: [-2, -2, 1.5], step_u: [1, 0, 0], step_v: [0, 1, 0], columns: 7, rows: 6 };
  const atlas = pnpkit.solutionCountAtlas(grid);
  assert.equal(atlas.counts.length, 42);
  assert.ok(atlas.counts instanceof Uint8Array);
  for (let j = 0; j < grid.rows; ++j) {
    for (let i = 0; i < grid.columns; ++i) {
      const center = grid.origin.map((o, k) => o + i * grid.step_u[k] + j * grid.step_v[k]);
      const count = pnpkit.solve({ object_points: triangle, bearings: triangle.map((m) => m.map((x, k) => x - center[k])) })
        .rotation.count;
      assert.equal(atlas.counts[j * grid.columns + i], count, `cell (${i}, ${j})`);
    }
  }
  const onPlane = pnpkit.solutionCountAtlas({ ...grid, origin: [0.5, 0.5, 0], columns: 1, rows: 1 });
  assert.equal(onPlane.counts[0], 255);
  throwsPnp(() => pnpkit.solutionCountAtlas({ ...grid, columns: 0 }), "invalid_count", 2, /^pnp_solution_count_atlas: /);
  throwsPnp(() => pnpkit.solutionCountAtlas({ ...grid, rows: -1 }), "invalid_input", 9, "grid.rows is not a non-negative integer");
});

test("loadPnpkit finds the .wasm beside itself under Node", async () => {
  assert.equal((await loadPnpkit()).version(), pnpkit.version());
});

test("RANSAC rejects the outliers", () => {
  const problem = scene(new Rng(5), { n: 30, image: "pixels", noise: 0.3 });
  for (const i of [2, 7, 19]) problem.image_points[i] = [problem.image_points[i][0] + 80, problem.image_points[i][1] - 60];
  const result = pnpkit.solve({ ...problem, ransac: { threshold_px: 2, seed: 1 } });
  assert.deepEqual(Object.keys(result.ransac), ["inliers", "iterations", "R", "t", "center", "rms_px", "residual"]);
  assert.ok(result.ransac.inliers.length >= 25 && ![2, 7, 19].some((i) => result.ransac.inliers.includes(i)));
  assertClose(pnpkit.ransac({ ...problem, ransac: { threshold_px: 2, seed: 1 } }), result.ransac);
});

test("p3p and p3pBatch: the fast P3P gives solve()'s rotation poses", () => {
  const rays = NORMALIZED.map(([u, v]) => [u, v, 1]);
  const poses = pnpkit.p3p(TRIANGLE, rays);
  const result = pnpkit.solve(P3P);
  assert.equal(poses.length, result.rotation.count);
  // The same set; the order may differ where distances tie (this problem is symmetric).
  const gap = (a, b) => Math.max(...a.map((x, i) => Math.abs(x - b[i])));
  for (const s of result.rotation.solutions)
    assert.ok(poses.some((p) => gap(p.R.flat(), s.R.flat()) < 1e-9 && gap(p.t, s.t) < 1e-9), `pose ${JSON.stringify(s.t)} missing`);
  const flat = (rows) => rows.flat();
  const batch = pnpkit.p3pBatch([...flat(TRIANGLE), ...flat(TRIANGLE)], new Float64Array([...flat(rays), NaN, ...flat(rays).slice(1)]), 2);
  assert.equal(batch.status, "not_finite");
  assert.deepEqual([...batch.counts], [poses.length, 0]);
  poses.forEach((p, k) => {
    assert.deepEqual([...batch.R.slice(9 * k, 9 * k + 9)], p.R.flat());
    assert.deepEqual([...batch.t.slice(3 * k, 3 * k + 3)], p.t);
  });
  throwsPnp(() => pnpkit.p3p(TRIANGLE, [[0, 0, 1], [0, 0, 2], [0.1, 0, 1]]), "coincident_rays", 7,
            "the rays of bearings[0] and bearings[1] coincide");  // pnp_solve's message on the same points
  throwsPnp(() => pnpkit.p3pBatch([1, 2, 3], [1, 2, 3]), "invalid_input", 9, "object_points has 3 numbers, not a multiple of 9");
});
