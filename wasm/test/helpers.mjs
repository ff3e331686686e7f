// Shared by the tests and the bench: loading the module under Node, the native CLI, and the
// recursive comparison of results.
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

import { loadPnpkit } from "../dist/index.js";

export const WASM_DIR = resolve(dirname(fileURLToPath(import.meta.url)), "..");
export const REPO = resolve(WASM_DIR, "..");
export const CLI = process.env.PNPKIT_CLI ?? join(REPO, "build/cli/pnpkit");

/** The module, with its bytes passed in as a Node user would. */
export function load() {
  return loadPnpkit({ wasmBinary: readFileSync(join(WASM_DIR, "dist/pnpkit_wasm.wasm")) });
}

/** A scratch file with these lines. */
export function writeLines(name, lines) {
  const file = join(mkdtempSync(join(tmpdir(), "pnpkit-wasm-")), name);
  writeFileSync(file, lines.join("\n") + "\n");
  return file;
}

/** Runs the native CLI; returns its stdout lines. Exit status 1 (some line was an error) is fine. */
export function cli(...args) {
  const run = spawnSync(CLI, args, { encoding: "utf8", maxBuffer: 1 << 30 });
  if (run.error) throw new Error(`cannot run ${CLI} (set PNPKIT_CLI, or build it: cmake --build build): ${run.error.message}`);
  if (run.status !== 0 && run.status !== 1) throw new Error(`${CLI} ${args.join(" ")} exited ${run.status}: ${run.stderr}`);
  return run.stdout.split("\n").filter((line) => line.length > 0);
}

/** The relative tolerance of a number, with an absolute floor for numbers near 0. */
export const TOLERANCE = 1e-12;
/** The same inside `least_squares` and `ransac`, the poses Levenberg-Marquardt refines: the sin,
 * cos and atan2 it iterates on differ in the last bit between glibc and Emscripten's musl, and its
 * stopping tests (core/src/refine_pose.cpp) leave a poorly conditioned minimum determined only to
 * about 1e-6 along its flat directions. A wrong offset or field is still far outside. */
export const LEAST_SQUARES_TOLERANCE = 1e-6;
const REFINED = new Set(["least_squares", "ransac"]);

/** Asserts that actual equals expected key for key, in the same key order, numbers within tolerance. */
export function assertClose(actual, expected, path = "$", tolerance = TOLERANCE) {
  if (typeof expected === "number") {
    assert.equal(typeof actual, "number", `${path}: ${JSON.stringify(actual)} is not a number (expected ${expected})`);
    const error = Math.abs(actual - expected);
    assert.ok(actual === expected || error <= tolerance * Math.max(1, Math.abs(expected)),
              `${path}: ${actual} differs from ${expected} by ${error}`);
  } else if (Array.isArray(expected)) {
    assert.ok(Array.isArray(actual), `${path}: ${JSON.stringify(actual)} is not an array`);
    assert.equal(actual.length, expected.length, `${path}: length`);
    expected.forEach((e, i) => assertClose(actual[i], e, `${path}[${i}]`, tolerance));
  } else if (expected !== null && typeof expected === "object") {
    assert.ok(actual !== null && typeof actual === "object" && !Array.isArray(actual), `${path}: not an object`);
    assert.deepEqual(Object.keys(actual), Object.keys(expected), `${path}: keys`);
    for (const k of Object.keys(expected)) {
      assertClose(actual[k], expected[k], `${path}.${k}`, REFINED.has(k) ? LEAST_SQUARES_TOLERANCE : tolerance);
    }
  } else {
    assert.equal(actual, expected, path);
  }
}

/** A value as it would be printed in the JSON format (non-finite numbers become null). */
export const asJson = (value) => JSON.parse(JSON.stringify(value));
