// Bundles the page into dist/: main.js and main.css by esbuild (three.js tree-shaken, minified),
// index.html, and the wasm binary from the pnpkit package. Nothing is fetched from a CDN.
// Usage: node build.mjs [--dev]   (--dev: no minification, inline source maps)
import { build } from "esbuild";
import { copyFile, mkdir, readdir, rm } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const dist = path.join(here, "dist");
const dev = process.argv.includes("--dev");
// The wasm sits next to the package's entry point (wasm/dist), whatever its workspace path.
const pnpkitDist = path.dirname(createRequire(import.meta.url).resolve("pnpkit"));

await rm(dist, { recursive: true, force: true });
await mkdir(dist, { recursive: true });
const result = await build({
  entryPoints: { main: path.join(here, "src/main.ts") },
  bundle: true,
  format: "esm",
  splitting: true, // main.js stays small; three.js comes in the scene's chunk
  chunkNames: "[name]-[hash]",
  platform: "browser",
  target: ["es2022"],
  outdir: dist,
  minify: !dev,
  sourcemap: dev ? "inline" : false,
  metafile: true,
  logLevel: "warning",
  legalComments: "none",
});
await copyFile(path.join(here, "index.html"), path.join(dist, "index.html"));
const wasm = (await readdir(pnpkitDist)).filter((f) => f.endsWith(".wasm"));
if (wasm.length === 0) throw new Error(`no .wasm in ${pnpkitDist}: build the wasm package first (npm run build -w wasm)`);
for (const f of wasm) await copyFile(path.join(pnpkitDist, f), path.join(dist, f));

for (const [file, { bytes }] of Object.entries(result.metafile.outputs))
  console.log(`${path.relative(here, file).padEnd(24)} ${(bytes / 1024).toFixed(1)} KiB`);
for (const f of wasm) console.log(`dist/${f} (copied)`);
