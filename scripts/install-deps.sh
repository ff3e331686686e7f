#!/usr/bin/env bash
# Installs what the build needs on a fresh Debian 12 machine: the native toolchain and libraries,
# Emscripten for the wasm build, Chromium for the browser tests, Python with numpy and pytest for
# the Python binding's tests (no PyPI: scripts/python-venv.sh), pkg-config and doxygen, and the
# npm packages of package-lock.json. Quick when everything is present: apt-get runs only when a
# package is missing, and `npm ci` only when node_modules does not match the lock file.
# Arguments are more Debian packages to install the same way (scripts/bench.sh adds libopencv-dev).
set -euo pipefail

packages=(cmake ninja-build g++ libeigen3-dev catch2 nlohmann-json3-dev emscripten chromium
  clang-14 libclang-rt-14-dev valgrind python3 python3-venv
  python3-numpy python3-pytest python3-setuptools python3-wheel pkg-config doxygen "$@")
# Node.js and npm come with these machines; a bare Debian gets its own.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for pkg in "${packages[@]}"; do
  # dpkg -s also knows removed-but-not-purged packages, so look for "install ok installed".
  if ! dpkg -s "$pkg" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$pkg")
  fi
done

install_npm_packages() {
  cd "$(dirname "$0")/.."
  # npm ci writes node_modules/.package-lock.json: equal to the lock means nothing to do.
  if [ -f node_modules/.package-lock.json ] && node -e '
      const fs = require("fs");
      const want = JSON.parse(fs.readFileSync("package-lock.json")).packages;
      const have = JSON.parse(fs.readFileSync("node_modules/.package-lock.json")).packages;
      // Skipped: the workspace folders themselves, and optional packages for other platforms.
      for (const [k, v] of Object.entries(want)) {
        if (!k.startsWith("node_modules/")) continue;
        if (have[k] ? have[k].version !== v.version : !v.optional) process.exit(1);
      }
    '; then
    echo "install-deps: node_modules matches package-lock.json"
  else
    npm ci --no-audit --no-fund
  fi
}

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all present: ${packages[*]}"
  install_npm_packages
  exit 0
fi

echo "install-deps: missing: ${missing[*]}"

if [ "$(id -u)" -eq 0 ]; then
  as_root() { "$@"; }
elif command -v sudo >/dev/null 2>&1; then
  as_root() { sudo "$@"; }
else
  echo "install-deps: not root and sudo is not available. As root, run:" >&2
  echo "  apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

as_root apt-get update
as_root env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}"

install_npm_packages
