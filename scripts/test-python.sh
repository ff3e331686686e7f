#!/usr/bin/env bash
# The Python bindings (bindings/python) against a native build: the venv of scripts/python-venv.sh
# (build-python/venv, the package installed from the source), then pytest with PNPKIT_LIBRARY and
# PNPKIT_CLI pointing at the build's libpnpkit.so and CLI.
# Usage: scripts/test-python.sh [BUILD_DIR]   (default build/; build it first with cmake)
set -euo pipefail
cd "$(dirname "$0")/.."

build="${1:-build}"
lib="$build/core/libpnpkit.so"
cli="$build/cli/pnpkit"
for f in "$lib" "$cli"; do
  if [ ! -e "$f" ]; then
    echo "test-python: $f is missing: build first (cmake -S . -B $build && cmake --build $build)" >&2
    exit 1
  fi
done

bash scripts/python-venv.sh
venv=build-python/venv

PNPKIT_LIBRARY="$(realpath "$lib")" PNPKIT_CLI="$(realpath "$cli")" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider bindings/python/tests
