#!/usr/bin/env bash
# The Python environment of the binding's tests and bench: a venv in build-python/venv (made once,
# then reused) with bindings/python and its [test] extra installed from the source.
# scripts/test-python.sh and scripts/bench.sh call it; it prints nothing but errors.
set -euo pipefail
cd "$(dirname "$0")/.."

python="${PYTHON:-python3}"
venv=build-python/venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -m pip --version >/dev/null 2>&1; then
  rm -rf "$venv"
  if ! "$python" -m venv "$venv"; then
    rm -rf "$venv"
    echo "python-venv: '$python -m venv' failed. On Debian: apt-get install python3-venv" >&2
    exit 1
  fi
fi

# pip reinstalls a package from a directory every time, so the tests never see stale code; the
# dependencies (numpy, pytest) are fetched only when missing.
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check "./bindings/python[test]"
