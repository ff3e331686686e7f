#!/usr/bin/env bash
# The Python environment of the binding's tests and bench: a venv in build-python/venv (made once,
# then reused) on Debian's python3, seeing Debian's numpy and pytest (--system-site-packages, from
# scripts/install-deps.sh), with bindings/python installed into it from the source. Nothing is
# fetched from PyPI: the build backend is Debian's setuptools too (--no-build-isolation).
# scripts/test-python.sh and scripts/bench.sh call it; it prints nothing but errors.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian's interpreter, not one earlier in PATH (pyenv's, say), which would not see Debian's numpy.
python="${PYTHON:-/usr/bin/python3}"
venv=build-python/venv
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import numpy, pytest' >/dev/null 2>&1; then
  rm -rf "$venv"
  if ! "$python" -m venv --system-site-packages "$venv"; then
    rm -rf "$venv"
    echo "python-venv: '$python -m venv' failed. On Debian: apt-get install python3-venv" >&2
    exit 1
  fi
  if ! "$venv/bin/python" -c 'import numpy, pytest' >/dev/null 2>&1; then
    echo "python-venv: $python has no numpy or pytest. On Debian: apt-get install python3-numpy python3-pytest" >&2
    exit 1
  fi
fi

# pip reinstalls a package from a directory every time, so the tests never see stale code.
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-index --no-build-isolation --no-deps \
  ./bindings/python
