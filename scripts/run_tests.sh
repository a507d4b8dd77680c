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
