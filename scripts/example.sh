#!/usr/bin/env bash
# Install the dependencies, build only the CLI, and solve the example problems.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPNPKIT_BUILD_CLI=ON
cmake --build build --target pnpkit_cli

echo "\$ build/cli/pnpkit solve examples/equilateral.jsonl"
build/cli/pnpkit solve examples/equilateral.jsonl
