#!/usr/bin/env bash
# Every benchmark in one command: install what they need (scripts/install-deps.sh, plus Debian's
# libopencv-dev, which only the benches' comparisons use), build build-bench (Release, benches on)
# and the wasm, then run the P3P speed bench, RANSAC and the n-point solve against OpenCV, the
# solution-count atlas, the numerical stress report, the wasm-vs-native P3P bench and the Python
# binding's cost per call. Each prints
# its table; the JSON summaries and every table's text go to bench/results/ (one NAME.json and
# NAME.txt per bench, overwritten).
# Usage: scripts/bench.sh [--quick]   (--quick: smaller problem counts, a smoke run of the same benches)
set -euo pipefail
cd "$(dirname "$0")/.."

quick=false
case "$*" in
  "") ;;
  --quick) quick=true ;;
  *) echo "usage: scripts/bench.sh [--quick]" >&2; exit 2 ;;
esac

bash scripts/install-deps.sh libopencv-dev

echo "== build-bench (Release, benches) and the wasm"
cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DPNPKIT_BUILD_BENCH=ON
# Only the benches run here: the test suite is scripts/test.sh's.
cmake --build build-bench --target pnpkit_bench_p3p_speed pnpkit_bench_ransac pnpkit_bench_pnp_speed \
  pnpkit_bench_atlas pnpkit_bench_solve_file pnpkit_bench_stress pnpkit_shared
npm run build -w wasm

results="$PWD/bench/results"
mkdir -p "$results"
# run NAME COMMAND...: prints the command and its table, and keeps the table in bench/results/NAME.txt.
run() {
  local name=$1
  shift
  echo
  echo "== $name: $*"
  "$@" | tee "$results/$name.txt"
}

if $quick; then
  p3p=(--problems 100000 --passes 3 --reference-problems 5000) ransac=5 pnp=20 atlas=(3 256) wasm=5000 stress=100 python=200
else
  # The README's figures: 10^6 P3P problems, 30 RANSAC scenes and 200 n-point problems per row.
  p3p=() ransac=30 pnp=200 atlas=(5 512) wasm=20000 stress=1000 python=2000
fi
echo "load: $(uptime)"
run p3p_speed build-bench/bench/pnpkit_bench_p3p_speed "${p3p[@]}" --json "$results/p3p_speed.json"
run ransac build-bench/bench/pnpkit_bench_ransac --problems "$ransac" --json "$results/ransac.json"
run pnp_speed build-bench/bench/pnpkit_bench_pnp_speed --problems "$pnp" --json "$results/pnp_speed.json"
run atlas build-bench/bench/pnpkit_bench_atlas "${atlas[@]}"  # no JSON summary: the table alone
run stress build-bench/bench/pnpkit_bench_stress --problems "$stress" --json "$results/stress.json"
run wasm_p3p npm run --silent bench -w wasm -- --problems "$wasm" --json "$results/wasm_p3p.json"
bash scripts/python-venv.sh
run python_binding env PNPKIT_LIBRARY="$PWD/build-bench/core/libpnpkit.so" build-python/venv/bin/python \
  bench/python_binding.py --problems "$python" --json "$results/python_binding.json"
echo
echo "load: $(uptime)"
echo "bench.sh: tables and JSON summaries in bench/results/"
