#!/usr/bin/env bash
# The installed library, used as its users would use it. Usage: scripts/consumer-test.sh [BUILD_DIR].
# Builds BUILD_DIR (default build-consumer/: Release, no tests; configured only when it is not
# yet), installs it into a temporary prefix, checks what was installed, then
# builds and runs tests/consumer/ against that prefix only:
#   1. CMake: find_package(pnpkit CONFIG REQUIRED); C on pnpkit::pnpkit and on pnpkit::static, C++
#      on pnpkit::static; COMPONENTS shared must be found without Eigen, the default must not be;
#   2. pkg-config: C on the shared library (pnpkit: --cflags --libs), and statically (--static,
#      -static); C++ through pnpkit-cpp (the static library and Eigen).
# Each consumer solves a P3P problem and checks the pose and pnp_version(); then the README's C
# first solve is built through pkg-config and run. Exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."

fail() { echo "consumer-test: FAILED: $*" >&2; exit 1; }
step() { echo "== consumer-test: $*"; }

build=${1:-build-consumer}
step "build and install ($build)"
# A build tree given as the argument (scripts/test.sh passes build/) is installed as it is
# configured: a second build of the core would cost CI minutes.
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DPNPKIT_BUILD_TESTS=OFF -DPNPKIT_BUILD_CLI=ON -DPNPKIT_BUILD_BENCH=OFF -DPNPKIT_BUILD_FUZZ=OFF
fi
cmake --build "$build"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null

version=$(sed -n 's/^#define PNP_VERSION_\(MAJOR\|MINOR\|PATCH\) \([0-9]\+\).*/\2/p' core/include/pnpkit/version.h |
  paste -sd.)
major=${version%%.*}

step "what was installed ($version)"
# GNUInstallDirs decides the library directory (lib, lib64 or lib/<multiarch>): ask the tree.
pc=$(find "$prefix" -name pnpkit.pc)
[ "$(printf '%s\n' "$pc" | grep -c .)" -eq 1 ] || fail "expected one pnpkit.pc under $prefix, found: ${pc:-none}"
pcdir=$(dirname "$pc")
libdir=$(dirname "$pcdir")
lib=${libdir#"$prefix"/}
expected=$(printf '%s\n' bin/pnpkit include/pnpkit/pnpkit.h include/pnpkit/pnpkit.hpp include/pnpkit/version.h \
  "$lib/libpnpkit.a" "$lib/libpnpkit.so" "$lib/libpnpkit.so.$major" "$lib/libpnpkit.so.$version" \
  "$lib/pkgconfig/pnpkit.pc" "$lib/pkgconfig/pnpkit-cpp.pc" "$lib/cmake/pnpkit/pnpkitConfig.cmake" "$lib/cmake/pnpkit/pnpkitConfigVersion.cmake" \
  "$lib/cmake/pnpkit/pnpkitTargets.cmake" "$lib/cmake/pnpkit/pnpkitTargets-release.cmake" \
  "$lib/cmake/pnpkit/pnpkitStaticTargets.cmake" "$lib/cmake/pnpkit/pnpkitStaticTargets-release.cmake" \
  share/pnpkit/schema/problem.schema.json share/pnpkit/schema/result.schema.json | sort)
installed=$(cd "$prefix" && find . -type f -o -type l | sed 's|^\./||' | sort)
# Exactly these: no tests, fuzzers, benchmarks or JSON layer.
[ "$installed" = "$expected" ] || fail "installed files differ from the expected ones:
$(diff <(echo "$expected") <(echo "$installed") || true)"

so="$libdir/libpnpkit.so.$version"
soname=$(readelf -d "$so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
[ "$soname" = "libpnpkit.so.$major" ] || fail "SONAME of $so is '${soname}', want libpnpkit.so.$major"
# The shared library exports the C ABI: every PNP_API function (the pattern of wasm/CMakeLists.txt),
# and nothing of namespace pnpkit.
exported=$(nm -D --defined-only "$so" | awk '{print $3}')
for f in $(grep -oE 'PNP_API[^;(#]*[ *]pnp_[a-z0-9_]+\(' core/include/pnpkit/pnpkit.h | grep -oE 'pnp_[a-z0-9_]+\($' | tr -d '('); do
  grep -qx "$f" <<<"$exported" || fail "$so does not export $f"
done
if grep -q '6pnpkit' <<<"$exported"; then fail "$so exports C++ symbols of namespace pnpkit"; fi
[ "$("$prefix/bin/pnpkit" --version)" = "pnpkit $version" ] || fail "bin/pnpkit --version does not say pnpkit $version"

# The consumer must use the installed library, not some other libpnpkit.so.0.
uses_installed_so() { ldd "$1" | grep -q "libpnpkit.so.$major => $libdir/"; }

step "CMake: find_package(pnpkit CONFIG REQUIRED)"
cmake -S tests/consumer -B "$work/cmake" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/cmake"
uses_installed_so "$work/cmake/consumer_shared" || fail "consumer_shared does not load $libdir/libpnpkit.so.$major"
if ldd "$work/cmake/consumer_static" | grep -q libpnpkit; then fail "consumer_static loads libpnpkit.so"; fi
for exe in consumer_shared consumer_static consumer_cpp; do
  "$work/cmake/$exe" || fail "$exe (CMake) exited with $?"
done

step "CMake: COMPONENTS shared, without Eigen"
# --no-warn-unused-cli: that CMAKE_DISABLE_FIND_PACKAGE_Eigen3 goes unused is the point.
cmake -S tests/consumer -B "$work/cmake-c" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DPNPKIT_COMPONENTS=shared -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON --no-warn-unused-cli >/dev/null ||
  fail "find_package(pnpkit COMPONENTS shared) needs Eigen"
cmake --build "$work/cmake-c"
"$work/cmake-c/consumer_shared" || fail "consumer_shared (COMPONENTS shared) exited with $?"
# And the default (pnpkit::static too) needs it: the check above can fail.
if cmake -S tests/consumer -B "$work/cmake-noeigen" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON >/dev/null 2>&1; then
  fail "find_package(pnpkit) found pnpkit::static without Eigen"
fi

step "pkg-config"
export PKG_CONFIG_PATH=$pcdir
[ "$(pkg-config --modversion pnpkit)" = "$version" ] || fail "pkg-config --modversion pnpkit is not $version"
cflags=(-std=c99 -Wall -Wextra -Wpedantic -Werror)
# shellcheck disable=SC2046  # pkg-config's output is a list of words
cc "${cflags[@]}" tests/consumer/consumer.c $(pkg-config --cflags --libs pnpkit) -lm -o "$work/pc_shared"
LD_LIBRARY_PATH=$libdir uses_installed_so "$work/pc_shared" || fail "pc_shared does not load $libdir/libpnpkit.so.$major"
LD_LIBRARY_PATH=$libdir "$work/pc_shared" || fail "pc_shared (pkg-config) exited with $?"
# shellcheck disable=SC2046
cc "${cflags[@]}" -static tests/consumer/consumer.c $(pkg-config --static --cflags --libs pnpkit) -o "$work/pc_static"
"$work/pc_static" || fail "pc_static (pkg-config --static) exited with $?"
# The C ABI needs no Eigen; the C++ API does, and links the static library.
[ -z "$(pkg-config --print-requires --print-requires-private pnpkit)" ] || fail "pnpkit.pc requires another package"
[ "$(pkg-config --modversion pnpkit-cpp)" = "$version" ] || fail "pkg-config --modversion pnpkit-cpp is not $version"
# shellcheck disable=SC2046
c++ -std=c++17 -Wall -Wextra -Wpedantic -Werror tests/consumer/consumer.cpp $(pkg-config --cflags --libs pnpkit-cpp) \
  -o "$work/pc_cpp"
if ldd "$work/pc_cpp" | grep -q libpnpkit; then fail "pc_cpp (pnpkit-cpp.pc) loads libpnpkit.so"; fi
"$work/pc_cpp" || fail "pc_cpp (pkg-config pnpkit-cpp) exited with $?"

step "the README's first solve in C"
# The C block after "where `first.c` is" in README.md, built as the README says.
awk '/^where `first.c` is/ {f = 1; next} f && /^```c$/ {p = 1; next} p && /^```$/ {exit} p' README.md >"$work/first.c"
[ -s "$work/first.c" ] || fail "no C first solve found in README.md"
# shellcheck disable=SC2046
cc -std=c99 -Wall -Wextra -Wpedantic -Werror "$work/first.c" $(pkg-config --cflags --libs pnpkit) -o "$work/first"
first=$(LD_LIBRARY_PATH=$libdir "$work/first") || fail "README's first.c exited with $?"
[ "$(grep -c ', case i' <<<"$first")" -eq 4 ] || fail "README's first.c printed other than 4 solutions:
$first"

echo "consumer-test: ok (pnpkit $version installed to $lib, used from CMake and pkg-config)"
