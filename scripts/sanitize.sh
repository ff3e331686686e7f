#!/usr/bin/env bash
# The sanitizer and fuzzing checks (GitHub issue 6), run by scripts/test.sh after the rest:
#   1. the whole native test suite built with GCC, -fsanitize=address,undefined
#      -fno-sanitize-recover=undefined -O1 -g1 (PNPKIT_SANITIZE=ON, build-asan/), under ctest; -g1
#      (line tables only): with full -g GCC spent up to 10x longer compiling the Eigen-heavy files;
#   2. the C-ABI test (tests/test_c_api.c) from the normal build (build/) under valgrind memcheck,
#      leaks included;
#   3. every libFuzzer target (fuzz/, clang-14, build-fuzz/) for PNPKIT_FUZZ_SECONDS seconds each
#      (default 60) on a copy of its seed corpus, through scripts/fuzz.sh.
# Every step runs even when an earlier one fails; the script exits non-zero if any failed.
# GCC for step 1, not clang: some tests depend on GCC's order of evaluating arguments.
set -uo pipefail
cd "$(dirname "$0")/.."

seconds=${PNPKIT_FUZZ_SECONDS:-60}
jobs=${PNPKIT_JOBS:-2}
failed=()
step_start=$SECONDS
# Sets $took to the seconds since the last call (not in a $(...) subshell, which would lose it).
lap() { took="$((SECONDS - step_start))s"; step_start=$SECONDS; }

echo "== sanitize 1/3: test suite with ASan + UBSan (GCC, build-asan/)"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
     -DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++ \
     -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
     -DPNPKIT_SANITIZE=ON -DPNPKIT_BUILD_TESTS=ON -DPNPKIT_BUILD_CLI=ON >/dev/null &&
   nice cmake --build build-asan -j "$jobs" &&
   ctest --test-dir build-asan --output-on-failure -j "$jobs"; then
  lap; echo "sanitize: test suite under ASan + UBSan passed ($took)"
else
  lap; failed+=("ASan/UBSan test suite (build-asan/)")
  echo "sanitize: test suite under ASan + UBSan FAILED ($took)"
fi

echo "== sanitize 2/3: the C-ABI test under valgrind memcheck (build/)"
if cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPNPKIT_BUILD_TESTS=ON -DPNPKIT_BUILD_CLI=ON >/dev/null &&
   nice cmake --build build --target pnpkit_c_api_test -j "$jobs" &&
   valgrind --tool=memcheck --error-exitcode=1 --leak-check=full --quiet \
     build/tests/pnpkit_c_api_test; then
  lap; echo "sanitize: valgrind memcheck clean ($took)"
else
  lap; failed+=("valgrind memcheck of pnpkit_c_api_test")
  echo "sanitize: valgrind memcheck FAILED ($took)"
fi

echo "== sanitize 3/3: every fuzz target for ${seconds}s (build-fuzz/)"
# PNPKIT_FUZZ_SKIP=name,... (empty by default) steps over invariants with open findings; see
# fuzz/findings/README.md.
for target in fuzz_json fuzz_solve fuzz_p3p fuzz_ransac fuzz_conversions; do
  # A fixed seed, though not a fixed sequence: libFuzzer loads the corpus in directory order, and
  # how far it gets depends on the machine's speed.
  if bash scripts/fuzz.sh "$target" "$seconds" -seed=1; then :; else failed+=("$target"); fi
done
lap; echo "sanitize: fuzzing done ($took)"

if [ "${#failed[@]}" -ne 0 ]; then
  echo "sanitize: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "sanitize: all passed (${SECONDS}s)"
