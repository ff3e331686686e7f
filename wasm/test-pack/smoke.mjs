// Run by scripts/npm-pack-test.sh in a scratch project where the packed tarball is installed: the
// package as a user gets it, loaded with no options (the .wasm found beside the module), must solve
// the README's P3P problem. Exits non-zero on any mismatch.
import assert from "node:assert/strict";
import { createRequire } from "node:module";
import { PnpError, loadPnpkit } from "pnpkit";

const s = Math.sqrt(3) / 2;
const problem = {
  object_points: [[1, 0, 0], [-0.5, s, 0], [-0.5, -s, 0]],
  image_points: [[0.5, 0], [-0.25, -s / 2], [-0.25, s / 2]],
};
const pnpkit = await loadPnpkit();
const result = pnpkit.solve(problem);

// Four Def 2 poses (h = 2 > sqrt 2) and their eight Def 3 reflections.
assert.equal(result.rotation.count, 4);
assert.equal(result.orthogonal.count, 8);
const near = (a, b, what) => assert.ok(Math.abs(a - b) < 1e-9, `${what}: ${a}, expected ${b}`);
for (const [k, { R, t }] of result.rotation.solutions.entries()) {
  problem.object_points.forEach((M, i) => {
    const X = R.map((row, r) => row[0] * M[0] + row[1] * M[1] + row[2] * M[2] + t[r]);
    near(X[0] / X[2], problem.image_points[i][0], `solution ${k}, point ${i}, u`);
    near(X[1] / X[2], problem.image_points[i][1], `solution ${k}, point ${i}, v`);
  });
}
// The true pose: the camera at (0, 0, 2) looking down, over the orthocentre, so case (ii).
const truth = result.rotation.solutions.find(({ center: [x, y, z] }) => Math.hypot(x, y, z - 2) < 1e-9);
assert.ok(truth, "no solution has the true centre (0, 0, 2)");
assert.equal(truth.case, "ii");
[[1, 0, 0], [0, -1, 0], [0, 0, -1]].forEach((row, r) => row.forEach((x, c) => near(truth.R[r][c], x, `R[${r}][${c}]`)));
[0, 0, 2].forEach((x, i) => near(truth.center[i], x, `center[${i}]`));

assert.throws(() => pnpkit.solve({ ...problem, object_points: [[1, 0, 0], [-0.5, NaN, 0], [-0.5, -s, 0]] }),
              (e) => e instanceof PnpError && e.code === "not_finite" && e.message === "object_points[1][1] is NaN");

// The .wasm is exported too, for bundlers and for callers that pass wasmBinary themselves.
createRequire(import.meta.url).resolve("pnpkit/pnpkit_wasm.wasm");
console.log(`pnpkit ${pnpkit.version()} from the tarball: 4 rotation solutions, the true pose, PnpError: ok`);
