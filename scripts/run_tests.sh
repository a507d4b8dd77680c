#!/usr/bin/env bash
# Sets everything up and runs all the tests: bash scripts/run_tests.sh [release|asan]
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-release}"
bash scripts/setup.sh "$config"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir "build/$config" --output-on-failure -j "${CTP_JOBS:-$(nproc)}"
# The libFuzzer targets, each for a bounded time (build/fuzz with clang; CTP_FUZZ_SECONDS each,
# default 15: about two minutes for the eight, after their first build; CTP_SKIP_FUZZ=1 skips it).
if [ "$config" = release ] && [ "${CTP_SKIP_FUZZ:-0}" != "1" ]; then
  bash scripts/run_fuzz.sh "${CTP_FUZZ_SECONDS:-15}"
fi
# A sharded sweep on a real single-node Slurm, merged, equal to a one-machine run (as root: slurmd
# starts the jobs; about a minute on 2 cores; CTP_SKIP_SLURM=1 skips it).
if [ "$config" = release ] && [ "${CTP_SKIP_SLURM:-0}" != "1" ]; then
  if [ "$(id -u)" -eq 0 ]; then
    bash scripts/slurm/check_local_cluster.sh build/release/ctp
  else
    echo "run_tests: the Slurm check skipped: it starts slurmctld and slurmd, which needs root"
  fi
fi
