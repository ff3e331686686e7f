#!/usr/bin/env bash
# The wasm build: core/'s C ABI compiled by emcc (Debian's Emscripten, no emsdk) into
# wasm/dist/pnpkit_wasm.{cjs,wasm}, and the struct layout into wasm/src/generated/layout.ts.
# Incremental: CMake and Ninja in wasm/build/ rebuild only what changed. Then `npm run build -w wasm`
# (which calls this first) compiles the TypeScript API.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian's emcc runs on Debian's node modules (acorn, ...), whatever node is first on PATH.
export NODE_PATH=/usr/share/nodejs

if [[ ! -f wasm/build/build.ninja ]]; then
  # Eigen3_DIR: emcmake confines find_package to the Emscripten sysroot; Eigen is header-only, so
  # the host's copy serves. Only the core is built: the CLI and tests need host libraries.
  emcmake cmake -S . -B wasm/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DPNPKIT_BUILD_CLI=OFF -DPNPKIT_BUILD_TESTS=OFF -DPNPKIT_BUILD_BENCH=OFF \
    -DEigen3_DIR=/usr/share/eigen3/cmake
fi
cmake --build wasm/build
