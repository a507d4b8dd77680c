#!/usr/bin/env bash
# Submits a sweep to Slurm as a job array, one shard per task, and `ctp merge` as a job that runs
# when every task has succeeded. The merged sweep lands in OUT/merged (episodes.csv, summary.csv,
# summary.md), the shards in OUT/shard-I, the jobs' logs in OUT/logs.
#   bash scripts/slurm/submit_sweep.sh SWEEP.yaml OUT N [--wait] [--cpus-per-task C] [-- ctp sweep options]
# --wait returns when the merge has finished, with its exit status. Prints the two job ids. A
# --no-figures among the ctp sweep options applies to the merge too.
# Environment: CTP_BIN, the ctp executable (default: build/release/ctp of this tree, else ctp on
# PATH); sbatch's own variables (SLURM_CONF, SBATCH_PARTITION, SBATCH_ACCOUNT, ...) apply.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -lt 3 ]; then sed -n '2,9p' "$0"; exit 2; fi
sweep=$(realpath "$1")
out=$2
n=$3
shift 3
wait_flag=()
cpus=1
while [ $# -gt 0 ]; do
  case "$1" in
    --wait) wait_flag=(--wait); shift ;;
    --cpus-per-task) cpus=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "submit_sweep: unknown option '$1'" >&2; exit 2 ;;
  esac
done
case "$n" in '' | *[!0-9]* | 0) echo "submit_sweep: N '$n': expected a number of shards >= 1" >&2; exit 2 ;; esac
mkdir -p "$out/logs"
out=$(realpath "$out")
bin=${CTP_BIN:-}
if [ -z "$bin" ]; then
  if [ -x "$here/../../build/release/ctp" ]; then bin=$(realpath "$here/../../build/release/ctp"); else bin=$(command -v ctp); fi
fi
array=$(sbatch --parsable --array="0-$((n - 1))" --cpus-per-task="$cpus" --chdir="$out" \
  --export="ALL,CTP_BIN=$bin,CTP_SHARDS=$n" --output="$out/logs/shard-%a.log" \
  "$here/sweep_shard.sbatch" "$sweep" "$out" "$@")
array=${array%%;*}
echo "submitted the shards: job array $array ($n tasks)"
merge_options=(--sweep "$sweep")
for o in "$@"; do [ "$o" = --no-figures ] && merge_options+=(--no-figures); done
merge=$(sbatch --parsable "${wait_flag[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes --chdir="$out" \
  --export="ALL,CTP_BIN=$bin" --output="$out/logs/merge.log" "$here/merge.sbatch" "$out" "${merge_options[@]}")
echo "submitted the merge: job ${merge%%;*} (after $array)"
