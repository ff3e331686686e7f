#!/usr/bin/env bash
# The README's main job: install what is missing, build the wasm and the web calculator, and serve
# web/dist on http://127.0.0.1:PORT (PORT from the first argument or $PORT; default 8080; 0 picks a
# free port). It prints the URL and serves until interrupted.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
npm run build -w wasm
npm run build -w web
exec node web/serve.mjs "${1:-${PORT:-8080}}"
