#!/usr/bin/env bash
# Builds one libFuzzer target (fuzz/, clang-14, ASan + UBSan, RelWithDebInfo, in build-fuzz/) and
# runs it for SECONDS on a copy of its seed corpus, fuzz/corpus/TARGET: the inputs libFuzzer finds
# go to the copy (build-fuzz/runs/TARGET.*), never into the repository. A crash or a failed
# invariant is saved under build-fuzz/artifacts/TARGET/ and makes the script exit non-zero; copy a
# reproducer worth keeping to fuzz/findings/TARGET/ and describe it in fuzz/findings/README.md.
#
# Usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]
#   TARGET: fuzz_json fuzz_solve fuzz_p3p fuzz_ransac fuzz_conversions
#   scripts/fuzz.sh fuzz_solve 60                         # what scripts/sanitize.sh runs per target
#   scripts/fuzz.sh fuzz_solve 3600 -jobs=2 -workers=2    # a long run: two processes for an hour each
#   scripts/fuzz.sh fuzz_solve 0                          # build only
# Reproduce a saved input (runs it once, no fuzzing; prints the failed invariant):
#   build-fuzz/fuzz/fuzz_solve fuzz/findings/fuzz_solve/NAME
# PNPKIT_JOBS (default 2): build parallelism. PNPKIT_FUZZ_BUILD_DIR (default build-fuzz): the build.
# PNPKIT_FUZZ_KEEP_GOING=1: libFuzzer's fork mode with -ignore_crashes=1, so that one run collects
# many findings instead of stopping at the first (still exits non-zero when it saved any).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -lt 2 ]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]" >&2
  exit 2
fi
target=$1
seconds=$2
shift 2
case "$target" in
  fuzz_json|fuzz_solve|fuzz_p3p|fuzz_ransac|fuzz_conversions) ;;
  *) echo "fuzz.sh: unknown target '$target'" >&2; exit 2 ;;
esac
case "$seconds" in
  ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2 ;;
esac

build="$PWD/${PNPKIT_FUZZ_BUILD_DIR:-build-fuzz}"
mkdir -p "$build"
# One configure and build at a time: two fuzz.sh started together would race on the Ninja files.
(
  flock 9
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DPNPKIT_BUILD_FUZZ=ON -DPNPKIT_BUILD_TESTS=OFF -DPNPKIT_BUILD_CLI=OFF >/dev/null
  nice cmake --build "$build" --target "$target" -j "${PNPKIT_JOBS:-2}"
) 9>"$build/.fuzz-build.lock"
[ "$seconds" -eq 0 ] && exit 0  # libFuzzer's -max_total_time=0 would mean no limit

mkdir -p "$build/runs" "$build/artifacts/$target"
run=$(mktemp -d "$build/runs/$target.XXXXXX")
mkdir "$run/corpus"
cp fuzz/corpus/"$target"/* "$run/corpus/"
artifacts="$build/artifacts/$target"

echo "== $target for ${seconds}s (corpus copy: $run/corpus, crashes: $artifacts/)"
status=0
mode=()
if [ "${PNPKIT_FUZZ_KEEP_GOING:-0}" = 1 ]; then mode=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1); fi
touch "$run/started"
# libFuzzer writes its -jobs logs (fuzz-N.log) into the working directory: the run directory.
(cd "$run" && "$build/fuzz/$target" -max_total_time="$seconds" -timeout=60 -max_len=8192 \
   -print_final_stats=1 -artifact_prefix="$artifacts/" "${mode[@]}" "$@" corpus) >"$run/log" 2>&1 || status=$?
saved=$(find "$artifacts" -type f -newer "$run/started" | wc -l)

shopt -s nullglob
logs=("$run/log" "$run"/fuzz-*.log)
# The executions: one final-stats line per process (several with -jobs).
execs=$(awk -F: '/stat::number_of_executed_units/ {s += $NF} END {print s + 0}' "${logs[@]}")
if [ "$execs" -eq 0 ]; then  # fork mode: the parent's status lines "#N: cov: ..." count every child's
  execs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$run/log" | tail -1)
  execs=${execs:-0}
fi
failure='INVARIANT FAILED|ERROR: (AddressSanitizer|UndefinedBehaviorSanitizer|LeakSanitizer|libFuzzer)|runtime error:'
if [ "$status" -ne 0 ] || [ "$saved" -ne 0 ] || grep -qE "$failure" "${logs[@]}"; then
  grep -hE -A14 "$failure" "${logs[@]}" | head -80 >&2 || true
  echo "fuzz.sh: $target FAILED after $execs executions (exit $status, $saved input(s) saved in $artifacts/); log: $run/log" >&2
  exit 1
fi
echo "fuzz.sh: $target OK: $execs executions in ${seconds}s, corpus $(ls "$run/corpus" | wc -l) inputs"
