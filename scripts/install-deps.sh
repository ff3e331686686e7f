#!/usr/bin/env bash
# Installs what the build needs on a fresh Debian 12 machine. Quick when everything is present:
# apt-get runs only when a package is missing.
set -euo pipefail

packages=(cmake ninja-build g++ libeigen3-dev catch2 nlohmann-json3-dev)

missing=()
for pkg in "${packages[@]}"; do
  # dpkg -s also knows removed-but-not-purged packages, so look for "install ok installed".
  if ! dpkg -s "$pkg" 2>/dev/null | grep -q '^Status: install ok installed'; then
    missing+=("$pkg")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all present: ${packages[*]}"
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
