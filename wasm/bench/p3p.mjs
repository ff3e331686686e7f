// P3P speed, wasm against native, on the same random problems in the same run: a report, not a test.
// Two solvers, each timed three ways:
//   native      in C (bench/solve_file_timing.cpp, pnpkit_bench_solve_file, reading the same problems)
//   wasm raw    the wasm exports on inputs preloaded into the heap: the solver's cost
//   wasm TS     the Pnpkit methods on the problem objects: what a user of the API feels (shape
//               checks, copies in and out, the result objects; for solve, the size query's second solve)
// pnp_solve is the full solve with the default options. The fast P3P is pnp_p3p one problem at a
// time and pnp_p3p_batch over all of them on one thread (a wasm build has no threads), on the rays
// (u, v, 1) of the normalized image points; its ratios are taken over the native call of the same
// kind. Each time is the best of several passes over all problems, after a warm-up pass, in each of
// three rounds that alternate native and wasm; the best round counts. Native and wasm must find the
// same number of solutions, or the bench fails (exit status 1).
//
// Usage: node bench/p3p.mjs [--problems N] [--seed S] [--json FILE]   (defaults 20000 and 1)
// --json FILE writes the table's numbers, the ratios and the machine's load as JSON (scripts/bench.sh
// puts it in bench/results/wasm_p3p.json).
// The native program: $PNPKIT_SOLVE_TIMING, or build-bench/bench/pnpkit_bench_solve_file (configure
// build-bench with -DPNPKIT_BUILD_BENCH=ON, then cmake --build build-bench --target pnpkit_bench_solve_file).
import { spawnSync } from "node:child_process";
import { existsSync, mkdirSync, writeFileSync } from "node:fs";
import { availableParallelism, cpus, loadavg } from "node:os";
import { dirname, join } from "node:path";
import { performance } from "node:perf_hooks";
import { parseArgs } from "node:util";

import { CONSTANTS as C, STRUCTS } from "../dist/generated/layout.js";
import { Heap } from "../dist/heap.js";
import { Reader, writeProblem } from "../dist/problem.js";
import { SETS } from "../dist/result.js";
import { Rng, lambdaTwistP3P } from "../test/generators.mjs";
import { REPO, load, writeLines } from "../test/helpers.mjs";

// Passes per round; a fast P3P pass takes a few ms, so it gets more of them.
const PASSES = { solve: { native: 5, raw: 5, ts: 3 }, p3p: { native: 10, raw: 10, ts: 5 } };
const ROUNDS = 3;
const TARGET = 1.5;  // wasm raw time over native time (issue 5)

const { values: args } = parseArgs({ options: { problems: { type: "string" }, seed: { type: "string" }, json: { type: "string" } } });
const count = Number(args.problems ?? 20000), seed = Number(args.seed ?? 1);
if (!Number.isInteger(count) || count <= 0 || !Number.isInteger(seed) || seed < 0)
  throw new Error("usage: node bench/p3p.mjs [--problems N (positive)] [--seed S (non-negative)] [--json FILE]");
const rng = new Rng(seed);
const problems = Array.from({ length: count }, (_, i) => lambdaTwistP3P(rng, `p3p-${i}`));
const file = writeLines("p3p.jsonl", problems.map((p) => JSON.stringify(p)));
// The fast P3P's input in pnp_p3p_batch's layout, and as the Triangle pairs Pnpkit.p3p takes.
const triangles = problems.map((p) => ({ M: p.object_points, b: p.image_points.map(([u, v]) => [u, v, 1]) }));
const flatM = Float64Array.from(triangles.flatMap(({ M }) => M.flat()));
const flatB = Float64Array.from(triangles.flatMap(({ b }) => b.flat()));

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

const nativeProgram = process.env.PNPKIT_SOLVE_TIMING ?? join(REPO, "build-bench/bench/pnpkit_bench_solve_file");

/** The native program's JSON report on the problems' file: `mode` is [] (pnp_solve) or ["--p3p"]. */
function native(mode, passes) {
  if (!existsSync(nativeProgram)) return undefined;
  const run = spawnSync(nativeProgram, [...mode, file, String(passes)], { encoding: "utf8" });
  if (run.status !== 0) throw new Error(`${nativeProgram} exited ${run.status}: ${run.stderr}`);
  return JSON.parse(run.stdout);
}

/** pnp_solve: every problem written into the heap once, and one result with room for PNP_MAX_SOLUTIONS per set. */
function rawSolve(pnpkit) {
  const m = pnpkit.module, heap = new Heap(m);
  const reader = new Reader((status, message) => {
    throw new Error(message);
  });
  return heap.frame((frame) => {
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
    return time(PASSES.solve.raw, () => {
      let solutions = 0;
      for (const p of pointers) if (m._pnp_solve(p, 0, result) === C.PNP_OK) solutions += heap.u32(rotationCount);
      return solutions;
    });
  });
}

/** The fast P3P on the inputs in the heap: _pnp_p3p per problem, then _pnp_p3p_batch on one thread. */
function rawP3P(pnpkit) {
  const m = pnpkit.module, heap = new Heap(m);
  return heap.frame((frame) => {
    const M = frame.doubles(flatM), b = frame.doubles(flatB);
    const [R, t, poses] = [frame.alloc(8 * 36), frame.alloc(8 * 12), frame.alloc(4)];
    const single = time(PASSES.p3p.raw, () => {
      let solutions = 0;
      for (let i = 0; i < count; ++i) {
        m._pnp_p3p(M + 72 * i, b + 72 * i, R, t, poses);  // a failing problem sets its count to 0
        solutions += heap.u32(poses);
      }
      return solutions;
    });
    const [batchR, batchT, counts] = [frame.alloc(8 * 36 * count), frame.alloc(8 * 12 * count), frame.alloc(count)];
    const batch = time(PASSES.p3p.raw, () => {
      m._pnp_p3p_batch(count, M, b, batchR, batchT, counts, 1);
      const bytes = m.HEAPU8;
      let solutions = 0;
      for (let i = 0; i < count; ++i) solutions += bytes[counts + i];
      return solutions;
    });
    return { single, batch };
  });
}

const pnpkit = await load();
// A report's fields, or its "p3p" or "p3p_batch" object's, as a row (only the first has the build).
const fromNative = (report) => report && { ns: report.ns_per_solve, solutions: report.solutions, build: report.build };
// Each measure times one or more rows, by name.
const measures = [
  () => ({ "native pnp_solve": fromNative(native([], PASSES.solve.native)) }),
  () => {
    const report = native(["--p3p"], PASSES.p3p.native);
    return { "native pnp_p3p": fromNative(report?.p3p), "native pnp_p3p_batch": fromNative(report?.p3p_batch) };
  },
  () => ({ "wasm raw _pnp_solve": rawSolve(pnpkit) }),
  () => {
    const { single, batch } = rawP3P(pnpkit);
    return { "wasm raw _pnp_p3p": single, "wasm raw _pnp_p3p_batch": batch };
  },
  () => ({
    "wasm Pnpkit.solve": time(PASSES.solve.ts, () => {
      let solutions = 0;
      for (const p of problems) solutions += pnpkit.solve(p).rotation.count;
      return solutions;
    }),
  }),
  () => ({
    "wasm Pnpkit.p3p": time(PASSES.p3p.ts, () => {
      let solutions = 0;
      for (const { M, b } of triangles) solutions += pnpkit.p3p(M, b).length;
      return solutions;
    }),
    "wasm Pnpkit.p3pBatch": time(PASSES.p3p.ts, () => pnpkit.p3pBatch(flatM, flatB, 1).counts.reduce((s, c) => s + c, 0)),
  }),
];
// Alternating rounds, best of each row: a noisy spell on the shared machine then slows native and
// wasm alike instead of skewing their ratio.
const best = {};
for (let round = 0; round < ROUNDS; ++round) {
  for (const measure of measures) {
    for (const [name, r] of Object.entries(measure())) if (r && !(best[name]?.ns <= r.ns)) best[name] = r;
  }
}
// Each row: its solver, its name, and the native row its ratio is over.
const rows = [
  ["pnp_solve", "native pnp_solve", "native pnp_solve"],
  ["pnp_solve", "wasm raw _pnp_solve", "native pnp_solve"],
  ["pnp_solve", "wasm Pnpkit.solve", "native pnp_solve"],
  ["fast P3P", "native pnp_p3p", "native pnp_p3p"],
  ["fast P3P", "native pnp_p3p_batch", "native pnp_p3p_batch"],
  ["fast P3P", "wasm raw _pnp_p3p", "native pnp_p3p"],
  ["fast P3P", "wasm raw _pnp_p3p_batch", "native pnp_p3p_batch"],
  ["fast P3P", "wasm Pnpkit.p3p", "native pnp_p3p"],
  ["fast P3P", "wasm Pnpkit.p3pBatch", "native pnp_p3p_batch"],
].map(([solver, name, over]) => ({ solver, name, ns: best[name]?.ns ?? null, solutions: best[name]?.solutions ?? null, over }));
for (const row of rows) {
  const base = rows.find((r) => r.name === row.over).ns;
  row.x_native = row.ns === null || base === null ? null : row.ns / base;
}
const ratio = (name) => rows.find((r) => r.name === name).x_native;
const target = { max: TARGET, raw_p3p: ratio("wasm raw _pnp_p3p"), raw_p3p_batch: ratio("wasm raw _pnp_p3p_batch"),
                 raw_solve: ratio("wasm raw _pnp_solve") };
const load1 = loadavg();

console.log(`P3P: ${count} Lambda Twist problems (seed ${seed}), best pass of each; load ${load1.map((l) => l.toFixed(2)).join(" ")}`);
console.log(`${"".padEnd(28)}${"ns/solve".padStart(10)}${"x native".padStart(10)}${"sols/problem".padStart(14)}   over`);
const HEADINGS = { pnp_solve: "pnp_solve, default options", "fast P3P": "fast P3P (Def 2 poses only)" };
rows.forEach((r, k) => {
  if (k === 0 || rows[k - 1].solver !== r.solver) console.log(HEADINGS[r.solver]);
  if (r.ns === null) {
    console.log(`  ${r.name.padEnd(26)}${"-".padStart(10)}   (not built: ${nativeProgram})`);
    return;
  }
  const x = r.x_native === null ? "-" : r.x_native.toFixed(2);
  console.log(`  ${r.name.padEnd(26)}${r.ns.toFixed(0).padStart(10)}${x.padStart(10)}${(r.solutions / count).toFixed(4).padStart(14)}   ${r.over}`);
});
const verdict = (x) => (x === null ? "-" : `${x.toFixed(2)} (${x <= TARGET ? "met" : "NOT met"})`);
console.log(`target wasm raw / native <= ${TARGET}: _pnp_p3p ${verdict(target.raw_p3p)}, _pnp_p3p_batch ${verdict(target.raw_p3p_batch)}, ` +
            `_pnp_solve ${verdict(target.raw_solve)}`);
const nativeBuild = best["native pnp_solve"]?.build ?? null;
if (nativeBuild) console.log(`native: ${nativeBuild}`);
console.log(`wasm: node ${process.version}, emcc -O3; ${cpus()[0]?.model ?? "unknown"}, nproc ${availableParallelism()}`);

// Native and wasm run the same C on the same doubles: any difference in the counts is a bug.
const disagree = ["pnp_solve", "fast P3P"].filter((s) => new Set(rows.filter((r) => r.solver === s && r.solutions !== null).map((r) => r.solutions)).size > 1);
if (disagree.length > 0) {
  console.error(`FAILED: the solution counts differ between native and wasm for ${disagree.join(" and ")}:`);
  for (const r of rows) if (disagree.includes(r.solver)) console.error(`  ${r.name}: ${r.solutions}`);
  process.exit(1);
}
if (args.json) {
  const summary = {
    benchmark: "wasm_p3p", problems: count, seed, node: process.version, native_build: nativeBuild,
    machine: `${cpus()[0]?.model ?? "unknown"}, nproc ${availableParallelism()}`, loadavg: load1,
    rows: rows.map(({ solver: s, name, ns, solutions, x_native, over }) => ({
      solver: s, name, ns_per_solve: ns, solutions, solutions_per_problem: solutions === null ? null : solutions / count,
      x_native, over })),
    target,
  };
  mkdirSync(dirname(args.json), { recursive: true });
  writeFileSync(args.json, JSON.stringify(summary, null, 2) + "\n");
  console.log(`JSON summary written to ${args.json}`);
}
