// P3P speed, wasm against native, on the same random problems in the same run: a report, not a test.
//   native      pnp_solve in C (bench/solve_file_timing.cpp, pnpkit_bench_solve_file)
//   wasm raw    the wasm export _pnp_solve on problems preloaded into the heap: the solver's cost
//   wasm TS     Pnpkit.solve on the problem objects: what a user of the API feels (shape checks,
//               copies in and out, the size query's second solve, the result objects)
// Each is the best of several passes over all problems, after a warm-up pass.
//
// Usage: node bench/p3p.mjs [problems (20000)] [seed (1)]
// The native program: $PNPKIT_SOLVE_TIMING, or build-bench/bench/pnpkit_bench_solve_file (configure
// build-bench with -DPNPKIT_BUILD_BENCH=ON, then cmake --build build-bench --target pnpkit_bench_solve_file).
import { spawnSync } from "node:child_process";
import { existsSync } from "node:fs";
import { join } from "node:path";
import { performance } from "node:perf_hooks";

import { CONSTANTS as C, STRUCTS } from "../dist/generated/layout.js";
import { Frame, Heap } from "../dist/heap.js";
import { Reader, writeProblem } from "../dist/problem.js";
import { SETS } from "../dist/result.js";
import { Rng, lambdaTwistP3P } from "../test/generators.mjs";
import { REPO, load, writeLines } from "../test/helpers.mjs";

const PASSES = { native: 5, raw: 5, ts: 3 };
const count = Number(process.argv[2] ?? 20000);
const seed = Number(process.argv[3] ?? 1);
const rng = new Rng(seed);
const problems = Array.from({ length: count }, (_, i) => lambdaTwistP3P(rng, `p3p-${i}`));
const file = writeLines("p3p.jsonl", problems.map((p) => JSON.stringify(p)));

/** The best ns per solve over passes of f, which solves every problem once and returns the number of rotation solutions. */
function time(passes, f) {
  f();  // warm-up: the wasm tiers up, the heap reaches its size
  let best = Infinity, solutions = 0;
  for (let k = 0; k < passes; ++k) {
    const start = performance.now();
    solutions = f();
    best = Math.min(best, ((performance.now() - start) * 1e6) / count);
  }
  return { ns: best, solutions };
}

function native() {
  const program = process.env.PNPKIT_SOLVE_TIMING ?? join(REPO, "build-bench/bench/pnpkit_bench_solve_file");
  if (!existsSync(program)) return { missing: program };
  const run = spawnSync(program, [file, String(PASSES.native)], { encoding: "utf8" });
  if (run.status !== 0) throw new Error(`${program} exited ${run.status}: ${run.stderr}`);
  const report = JSON.parse(run.stdout);
  return { ns: report.ns_per_solve, solutions: report.solutions, build: report.build };
}

/** Every problem written into the heap once, and one result with room for PNP_MAX_SOLUTIONS per set. */
function raw(pnpkit) {
  const m = pnpkit.module, heap = new Heap(m), frame = new Frame(heap);
  const reader = new Reader((status, message) => {
    throw new Error(message);
  });
  try {
    const pointers = problems.map((p) => writeProblem(frame, reader.problem(p)));
    const result = frame.alloc(STRUCTS.result.size);
    const B = STRUCTS.solution_buffer;
    for (const set of SETS) {
      const b = result + STRUCTS.result[set];
      heap.setU32(b + B.solutions, frame.alloc(C.PNP_MAX_SOLUTIONS * STRUCTS.solution.size));
      heap.setU32(b + B.depths, frame.alloc(8 * 3 * C.PNP_MAX_SOLUTIONS));
      heap.setU32(b + B.distances, frame.alloc(8 * 3 * C.PNP_MAX_SOLUTIONS));
      heap.setU32(b + B.capacity, C.PNP_MAX_SOLUTIONS);
    }
    const rotationCount = result + STRUCTS.result.rotation + B.count;
    return time(PASSES.raw, () => {
      let solutions = 0;
      for (const p of pointers) if (m._pnp_solve(p, 0, result) === C.PNP_OK) solutions += heap.u32(rotationCount);
      return solutions;
    });
  } finally {
    frame.free();
  }
}

function ts(pnpkit) {
  return time(PASSES.ts, () => {
    let solutions = 0;
    for (const p of problems) solutions += pnpkit.solve(p).rotation.count;
    return solutions;
  });
}

const pnpkit = await load();
const rows = [["native (C ABI)", native()], ["wasm raw export", raw(pnpkit)], ["wasm Pnpkit.solve", ts(pnpkit)]];
const base = rows[0][1].ns;
console.log(`P3P: ${count} Lambda Twist problems (seed ${seed}), pnp_solve with the default options, best pass`);
console.log(`${"".padEnd(20)}${"ns/solve".padStart(10)}${"x native".padStart(10)}${"solutions".padStart(11)}`);
for (const [name, r] of rows) {
  if (r.missing) {
    console.log(`${name.padEnd(20)}${"-".padStart(10)}   (not built: ${r.missing})`);
    continue;
  }
  const ratio = base === undefined ? "-" : (r.ns / base).toFixed(2);
  console.log(`${name.padEnd(20)}${r.ns.toFixed(0).padStart(10)}${ratio.padStart(10)}${String(r.solutions).padStart(11)}`);
}
if (rows[0][1].build) console.log(`native: ${rows[0][1].build}`);
console.log(`wasm: node ${process.version}, emcc -O3`);
