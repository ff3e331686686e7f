#!/usr/bin/env bash
# The README's test command: install the dependencies, then
#   1. the native build (build/: Release, Ninja, tests on) and its ctest suite;
#      then that build installed to a temporary prefix and used from C and C++ (find_package and
#      pkg-config), and the API reference built by doxygen without a warning;
#   2. the Python binding (bindings/python) against that build's library and CLI;
#   3. the wasm build and its TypeScript API, tested under Node against the native CLI (with the
#      JSON Schema checks of schema/), then the npm package packed, installed and type-checked;
#   4. the web calculator, built and tested in headless Chromium;
#   5. scripts/sanitize.sh: the suite under ASan + UBSan, valgrind on the C ABI, the fuzz targets.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

echo "== native build and tests"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPNPKIT_BUILD_TESTS=ON -DPNPKIT_BUILD_CLI=ON
cmake --build build
ctest --test-dir build --output-on-failure -j2

echo "== the installed library, from CMake and pkg-config"
bash scripts/consumer-test.sh build
echo "== API reference (doxygen; any warning fails)"
bash scripts/api-docs.sh

echo "== Python binding (ctypes) against the native build"
bash scripts/test-python.sh build

echo "== wasm build and TypeScript API tests (Node)"
npm run build -w wasm
PNPKIT_CLI="$PWD/build/cli/pnpkit" npm test -w wasm
bash scripts/npm-pack-test.sh

echo "== web calculator: build and browser tests (headless Chromium)"
npm run typecheck -w web
npm test -w web

bash scripts/sanitize.sh
