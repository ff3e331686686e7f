#!/usr/bin/env bash
# The API reference: doxygen on the public headers (docs/Doxyfile), HTML in build-docs/html.
# Installs doxygen when it is missing (through scripts/install-deps.sh), and fails on any warning:
# an undocumented function, type, member or macro, or a malformed comment.
set -euo pipefail
cd "$(dirname "$0")/.."

command -v doxygen >/dev/null 2>&1 || bash scripts/install-deps.sh  # which lists doxygen

# The version comes from version.h only, as in CMakeLists.txt.
version=$(sed -n 's/^#define PNP_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]\+\).*/\2/p' core/include/pnpkit/version.h |
  paste -sd.)
mkdir -p build-docs
# FAIL_ON_WARNINGS (docs/Doxyfile) makes doxygen exit non-zero after printing every warning.
PNPKIT_VERSION="$version" doxygen docs/Doxyfile
echo "api-docs: build-docs/html/index.html (pnpkit $version), no warnings"
