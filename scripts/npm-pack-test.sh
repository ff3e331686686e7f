#!/usr/bin/env bash
# The npm package as a user gets it: `npm pack` the wasm workspace, install the tarball offline in
# an empty project, then
#   1. the tarball's file list: the .wasm, the glue, the .d.ts, the README; no sources, tests or maps;
#   2. wasm/test-pack/smoke.mjs under Node: a P3P solve checked numerically, and PnpError;
#   3. wasm/test-pack/consumer.ts under tsc --strict (no skipLibCheck) with NodeNext resolution,
#      run, and again with Bundler resolution; then bundled for the browser by esbuild.
# Needs `npm run build -w wasm` first (scripts/test.sh runs it); packs without rebuilding.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
bin=$repo/node_modules/.bin

for f in index.js index.d.ts pnpkit_wasm.cjs pnpkit_wasm.wasm; do
  [[ -f wasm/dist/$f ]] || { echo "npm-pack-test: wasm/dist/$f is missing: run npm run build -w wasm" >&2; exit 1; }
done
[[ -x $bin/tsc && -x $bin/esbuild ]] || { echo "npm-pack-test: no tsc/esbuild in node_modules: run npm ci" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/pack" "$tmp/project"

echo "== npm pack (wasm workspace)"
# --ignore-scripts: test the dist that was built; prepack would rebuild it.
npm pack -w wasm --ignore-scripts --pack-destination "$tmp/pack" --json --silent > "$tmp/pack.json"
tarball=$(node -e '
  const [p] = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  const files = p.files.map((f) => f.path);
  console.error(`${p.filename}: ${p.entryCount} files, ${(p.size / 1024).toFixed(0)} KiB packed, ${(p.unpackedSize / 1024).toFixed(0)} KiB unpacked`);
  for (const f of files) console.error(`  ${f}`);
  const need = ["package.json", "README.md", "dist/index.js", "dist/index.d.ts", "dist/types.d.ts",
                "dist/pnpkit_wasm.cjs", "dist/pnpkit_wasm.wasm", "dist/generated/layout.js"];
  const missing = need.filter((f) => !files.includes(f));
  // Maps would point at src/, which is not shipped; tests and sources are not for users.
  const unwanted = files.filter((f) => f.endsWith(".map") || /(^|\/)(src|test|test-pack|build)\//.test(f) ||
                                       (f.endsWith(".ts") && !f.endsWith(".d.ts")));
  if (missing.length) throw new Error(`missing from the tarball: ${missing.join(", ")}`);
  if (unwanted.length) throw new Error(`not meant for the tarball: ${unwanted.join(", ")}`);
  // About 280 KiB, mostly the gzipped 650 KiB wasm: far more means something unintended was packed.
  if (p.size > 1 << 20) throw new Error(`tarball is ${p.size} bytes, over 1 MiB`);
  console.log(p.filename);
' "$tmp/pack.json")

echo "== install the tarball in an empty project (offline)"
cd "$tmp/project"
echo '{"name": "pnpkit-pack-test", "private": true, "type": "module"}' > package.json
npm install --offline --no-audit --no-fund --silent "$tmp/pack/$tarball"
cp "$repo/wasm/test-pack/smoke.mjs" "$repo/wasm/test-pack/consumer.ts" .

echo "== Node: smoke.mjs"
node smoke.mjs

echo "== tsc --strict, NodeNext: consumer.ts, then run"
# As a Node user (@types/node, no DOM), then as a browser user (DOM, no Node types).
"$bin/tsc" --strict --target es2022 --lib es2022 --module nodenext --moduleResolution nodenext \
  --typeRoots "$repo/node_modules/@types" --types node --outDir out consumer.ts
node out/consumer.js

echo "== tsc --strict, Bundler: consumer.ts"
"$bin/tsc" --strict --noEmit --target es2022 --lib es2022,dom --module esnext --moduleResolution bundler \
  consumer.ts

echo "== esbuild, browser: consumer.ts"
"$bin/esbuild" consumer.ts --bundle --platform=browser --format=esm --target=es2022 --log-level=warning \
  --outfile=out/bundle.js

echo "npm-pack-test: ok"
