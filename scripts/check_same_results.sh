#!/usr/bin/env bash
# Checks that a change of structure changed no result a user sees: runs the shipped sweeps (full,
# paper, maps) and every shipped scenario at --iterations 3000 with a reference build and with this
# tree's build, and compares episodes.csv row for row and steps.csv line for line, timing columns
# aside (planning_ms, planning_mean_ms, planning_p99_ms).
#
#   bash scripts/check_same_results.sh REF              REF: a commit (built in build/ref-tree)
#   bash scripts/check_same_results.sh --ref-out DIR    compare with outputs produced earlier
#   bash scripts/check_same_results.sh --produce BIN DIR   only produce outputs of binary BIN
#
# The maps sweep and scenarios read the INTERACTION maps from $CTP_DATA_DIR or ../shared/data; they
# are skipped, with a line saying so, where the data is absent. This tree's build is build/release
# (or $CTP_BUILD_DIR). Takes about 15 minutes on 2 cores
# (plus the reference build). Exit status 0 when every output is the same, 1 otherwise.
#
# CTP_THIS_ARGS (e.g. "--profile paper") is passed to this tree's sweeps and simulations only:
# then this tree's files may carry columns the reference's do not (listed, not compared), and the
# reference's columns are compared (a reference column this tree no longer writes is listed and
# left out). That checks that a profile reproduces an earlier planner.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
jobs="${CTP_JOBS:-$(nproc)}"

if [ -z "${CTP_DATA_DIR:-}" ] && [ -d "$root/../shared/data/interaction_trajgen" ]; then
  CTP_DATA_DIR="$(cd "$root/../shared/data" && pwd)"
fi
export CTP_DATA_DIR="${CTP_DATA_DIR:-}"

# produce BIN DATA_ROOT OUT: every output the check compares, written under OUT.
produce() {
  local bin=$1 data=$2 out=$3
  local -a extra=()
  [ -n "${4:-}" ] && read -r -a extra <<<"$4"
  mkdir -p "$out"
  for sweep in full paper maps; do
    if [ "$sweep" = maps ] && [ ! -d "$CTP_DATA_DIR/interaction_trajgen" ]; then
      echo "check: no INTERACTION data (set CTP_DATA_DIR): the maps sweep is not compared"
      continue
    fi
    rm -rf "$out/$sweep"
    "$bin" sweep "$data/data/sweeps/$sweep.yaml" --out "$out/$sweep" --jobs "$jobs" --no-figures --quiet "${extra[@]}" >/dev/null
  done
  local f name
  while IFS= read -r f; do
    name=${f#"$data/data/scenarios/"}
    name=${name%.yaml}
    case "$name" in maps/*) [ -d "$CTP_DATA_DIR/interaction_trajgen" ] || continue ;; esac
    rm -rf "$out/scenarios/$name"
    "$bin" simulate "$f" --out "$out/scenarios/$name" --iterations 3000 --no-figures "${extra[@]}" >/dev/null
  done < <(find "$data/data/scenarios" -name '*.yaml' | sort)
}

# compare A B: 0 when every compared file of B equals A's, timing columns aside.
compare() {
  /usr/bin/python3 "$root/scripts/compare_results.py" "$1" "$2" ${CTP_THIS_ARGS:+--reference-columns}
}

case "${1:-}" in
  --produce) produce "$(realpath "$2")" "$root" "$3" "${CTP_THIS_ARGS:-}"; exit 0 ;;
  --ref-out) ref_out=$(realpath "$2") ;;
  "" | -h | --help) sed -n '2,14p' "$0"; exit 2 ;;
  *)
    ref=$1
    git worktree remove --force build/ref-tree 2>/dev/null || true
    git worktree add --detach build/ref-tree "$ref" >/dev/null
    cmake -S build/ref-tree -B build/ref -DCMAKE_BUILD_TYPE=Release -DCTP_BUILD_TESTS=OFF \
      -DCTP_BUILD_BENCHMARKS=OFF >/dev/null
    cmake --build build/ref -j "$jobs" --target ctp >/dev/null
    ref_out=$root/build/same-results/ref
    produce "$root/build/ref/ctp" "$root/build/ref-tree" "$ref_out"
    ;;
esac

build="${CTP_BUILD_DIR:-build/release}"
cmake --build "$build" -j "$jobs" --target ctp >/dev/null
produce "$root/$build/ctp" "$root" "$root/build/same-results/new" "${CTP_THIS_ARGS:-}"
compare "$ref_out" "$root/build/same-results/new"
