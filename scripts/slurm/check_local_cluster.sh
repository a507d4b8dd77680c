#!/usr/bin/env bash
# The Slurm check: on a real single-node Slurm started here (local_cluster.sh), submits the
# sharded `paper` sweep (data/sweeps/paper.yaml, 180 episodes) with submit_sweep.sh, waits for
# the merge, runs the same sweep on this machine alone, and checks that the merged rows equal the
# one-machine rows, row for row (timing columns aside: scripts/compare_results.py). Stops the
# daemons it started. Run as root; about a minute on 2 cores.
#   bash scripts/slurm/check_local_cluster.sh [CTP_BINARY] [WORK_DIR] [SHARDS]
# Defaults: build/release/ctp, build/release/slurm-check, 4 shards. Exit status 0 when identical.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=$(realpath "${1:-build/release/ctp}")
work=${2:-build/release/slurm-check}
shards=${3:-4}
if [ "$(id -u)" -ne 0 ]; then echo "check_local_cluster: run as root (slurmd starts the jobs)" >&2; exit 2; fi
for tool in munged slurmctld slurmd sbatch; do
  command -v "$tool" >/dev/null || { echo "check_local_cluster: $tool missing: scripts/setup.sh installs slurm-wlm and munge" >&2; exit 1; }
done
rm -rf "$work/slurm" "$work/one"
mkdir -p "$work"
work=$(realpath "$work")
trap 'bash scripts/slurm/local_cluster.sh stop "$work/state"' EXIT
bash scripts/slurm/local_cluster.sh start "$work/state" >/dev/null
export SLURM_CONF=$work/state/slurm.conf
start=$(date +%s)
# Bounded: a job that never starts fails the check instead of hanging it.
if ! CTP_BIN=$bin timeout "${CTP_SLURM_TIMEOUT_S:-600}" bash scripts/slurm/submit_sweep.sh data/sweeps/paper.yaml "$work/slurm" "$shards" \
  --wait -- --no-figures; then
  echo "check_local_cluster: the Slurm run failed or took over ${CTP_SLURM_TIMEOUT_S:-600} s; logs in $work/slurm/logs and $work/state" >&2
  exit 1
fi
echo "check_local_cluster: $shards shards and the merge done on Slurm in $(( $(date +%s) - start )) s"
grep -h "ran " "$work"/slurm/logs/shard-*.log | sed 's/^/  /'
start=$(date +%s)
"$bin" sweep data/sweeps/paper.yaml --out "$work/one" --jobs "$(nproc)" --no-figures --quiet | tail -n 1
echo "check_local_cluster: the one-machine run took $(( $(date +%s) - start )) s"
/usr/bin/python3 scripts/compare_results.py "$work/one" "$work/slurm/merged"
