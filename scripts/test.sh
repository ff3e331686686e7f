#!/usr/bin/env bash
# The README's test command: install the dependencies, configure build/ (Release, Ninja, tests on),
# build, and run the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPNPKIT_BUILD_TESTS=ON
cmake --build build
ctest --test-dir build --output-on-failure -j2
