#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang-14 with ASan + UBSan, in build/fuzz) and runs each for
# SECONDS_EACH seconds on its seed corpus (the shipped data/ files and fuzz/corpus/), starting with
# the kept crash inputs (fuzz/regressions/). Any crash, sanitizer report, escaped exception, input
# slower than 10 s or above 1 GB fails the run; the input is left in build/fuzz/crashes/ (fix the
# bug, then keep the input in fuzz/regressions/<target>/ as a regression test).
#   bash scripts/run_fuzz.sh [SECONDS_EACH]      (default 15: two minutes for the eight targets)
# CTP_FUZZ_RUNS=N also stops each target after N executions (the hour-long measurement:
#   CTP_FUZZ_RUNS=1000000 bash scripts/run_fuzz.sh 3600); CTP_FUZZ_TARGETS="a b" runs only those.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-15}"
jobs="${CTP_JOBS:-$(nproc)}"
# The targets' names: the one list, CTP_FUZZ_TARGETS in fuzz/CMakeLists.txt.
read -r -a targets <<<"$(sed -n 's/^set(CTP_FUZZ_TARGETS \(.*\))$/\1/p' fuzz/CMakeLists.txt)"
[ "${#targets[@]}" -gt 0 ] || { echo "run_fuzz.sh: no set(CTP_FUZZ_TARGETS ...) line in fuzz/CMakeLists.txt" >&2; exit 2; }
[ -n "${CTP_FUZZ_TARGETS:-}" ] && read -r -a targets <<<"$CTP_FUZZ_TARGETS"
runs=()
[ -n "${CTP_FUZZ_RUNS:-}" ] && runs=(-runs="$CTP_FUZZ_RUNS")
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 -DCTP_FUZZ=ON \
  -DCTP_BUILD_TESTS=OFF -DCTP_BUILD_BENCHMARKS=OFF -DCTP_BUILD_PYTHON=OFF "${launcher[@]}" >/dev/null
cmake --build build/fuzz -j"$jobs" --target "${targets[@]/#/fuzz_}" >/dev/null
mkdir -p build/fuzz/crashes
status=0
for t in "${targets[@]}"; do
  seeds=()
  case "$t" in
    scenario_yaml) seeds=(data/scenarios) ;;
    intersection_yaml) seeds=(data/intersections) ;;
    sweep_yaml) seeds=(data/sweeps) ;;
  esac
  [ -d "fuzz/corpus/$t" ] && seeds+=("fuzz/corpus/$t")
  [ -d "fuzz/regressions/$t" ] && seeds+=("fuzz/regressions/$t")
  work="build/fuzz/corpus/$t"  # grows from run to run (not in the source tree)
  mkdir -p "$work"
  log="build/fuzz/$t.log"
  start=$(date +%s)
  if ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 "build/fuzz/fuzz/fuzz_$t" "$work" "${seeds[@]}" \
      -max_total_time="$seconds" "${runs[@]}" -timeout=10 -rss_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="build/fuzz/crashes/$t-" >"$log" 2>&1; then
    done_runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    rate=$(grep -o 'exec/s: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo "?")
    echo "fuzz $t: clean, $done_runs executions in $(( $(date +%s) - start )) s ($rate exec/s)"
  else
    echo "fuzz $t: FAILED (log: $log; input: build/fuzz/crashes/$t-*)"
    grep -m3 -E "ERROR|fuzz target|SUMMARY" "$log" || tail -5 "$log"
    status=1
  fi
done
exit "$status"
