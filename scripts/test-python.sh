#!/usr/bin/env bash
# The Python bindings (bindings/python) against a native build: the venv of scripts/python-venv.sh
# (build-python/venv, the package installed from the source), then pytest with PNPKIT_LIBRARY and
# PNPKIT_CLI pointing at the build's libpnpkit.so and CLI; then the build installed to a temporary
# prefix, and the package made to find that library by pkg-config alone.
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

# The package as a user meets it after `cmake --install`: no PNPKIT_LIBRARY, found by pkg-config.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
pcdir=$(dirname "$(find "$prefix" -name pnpkit.pc)")
found=$(env -u PNPKIT_LIBRARY -u LD_LIBRARY_PATH PKG_CONFIG_PATH="$pcdir" "$venv/bin/python" -c '
import os, pnpkit
M = [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]]
m = [[0.5, 0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]]
assert pnpkit.solve(M, m)["rotation"]["count"] == 4  # the README worked example
print(os.path.realpath(pnpkit.load_library()._name))')
case "$found" in
  "$(realpath "$prefix")"/*) echo "test-python: the installed library is found through pkg-config: $found" ;;
  *) echo "test-python: FAILED: with only PKG_CONFIG_PATH set, pnpkit loaded '$found', not the one in $prefix" >&2; exit 1 ;;
esac
