#!/usr/bin/env bash
# Install the dependencies, build only the CLI, and solve the example problems (P3P, then n >= 4).
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPNPKIT_BUILD_CLI=ON
cmake --build build --target pnpkit_cli

for example in examples/equilateral.jsonl examples/pnp.jsonl; do
  echo "\$ build/cli/pnpkit solve $example"
  build/cli/pnpkit solve "$example"
done
