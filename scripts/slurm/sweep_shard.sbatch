#!/usr/bin/env bash
#SBATCH --job-name=ctp-sweep
#SBATCH --cpus-per-task=1
# One shard of a sweep per task of a job array: task I of N runs `ctp sweep SWEEP --shard I/N`
# into OUT/shard-I, with as many episodes in parallel as the task has CPUs. A rerun or requeued
# task resumes (the episodes already in its episodes.csv are skipped). submit_sweep.sh submits it
# with the merge after it; by hand:
#   sbatch --array=0-$((N-1)) --export=ALL,CTP_SHARDS=N scripts/slurm/sweep_shard.sbatch SWEEP.yaml OUT [ctp sweep options]
# Environment: CTP_BIN, the ctp executable (default: ctp on PATH); CTP_SHARDS, N (default: the
# array's task count; set it when resubmitting only some of the tasks).
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: sbatch --array=0-(N-1) sweep_shard.sbatch SWEEP.yaml OUT [ctp sweep options]" >&2; exit 2; fi
sweep=$1
out=$2
shift 2
i=${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-(N-1)}
n=${CTP_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?submit as a job array}}
mkdir -p "$out"
exec "${CTP_BIN:-ctp}" sweep "$sweep" --out "$out/shard-$i" --shard "$i/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet "$@"
