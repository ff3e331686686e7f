#!/usr/bin/env bash
# The Python bindings (bindings/python) against a native build: a venv in build-python/venv
# (made once, then reused), the package and its [test] extra installed into it from the source,
# then pytest with PNPKIT_LIBRARY and PNPKIT_CLI pointing at the build's libpnpkit.so and CLI.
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

python="${PYTHON:-python3}"
venv=build-python/venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -m pip --version >/dev/null 2>&1; then
  rm -rf "$venv"
  if ! "$python" -m venv "$venv"; then
    rm -rf "$venv"
    echo "test-python: '$python -m venv' failed. On Debian: apt-get install python3-venv" >&2
    exit 1
  fi
fi

# pip reinstalls a package from a directory every time, so the tests never see stale code; the
# dependencies (numpy, pytest) are fetched only when missing.
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "./bindings/python[test]"

PNPKIT_LIBRARY="$(realpath "$lib")" PNPKIT_CLI="$(realpath "$cli")" \
  "$venv/bin/python" -m pytest -q -p no:cacheprovider bindings/python/tests
