#!/usr/bin/env bash
#SBATCH --job-name=ctp-merge
#SBATCH --cpus-per-task=1
# Joins the shards OUT/shard-* of a sweep into OUT/merged (`ctp merge`), after the array's tasks
# (submit_sweep.sh submits it with --dependency=afterok:ARRAY_JOB). By hand:
#   sbatch --dependency=afterok:JOB scripts/slurm/merge.sbatch OUT [ctp merge options]
# Environment: CTP_BIN, the ctp executable (default: ctp on PATH).
set -euo pipefail
if [ $# -lt 1 ]; then echo "usage: sbatch merge.sbatch OUT [ctp merge options]" >&2; exit 2; fi
out=$1
shift
exec "${CTP_BIN:-ctp}" merge "$out"/shard-* --out "$out/merged" "$@"
