#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for checking the batch scripts: munged,
# slurmctld and slurmd (Debian's munge and slurm-wlm) on localhost, with their own key,
# configuration, sockets, logs and state under STATE_DIR, so that nothing of the system's own
# configuration is used or changed. Run as root (slurmd starts the jobs).
#   bash scripts/slurm/local_cluster.sh start STATE_DIR    start the daemons; wait until the node is idle
#   bash scripts/slurm/local_cluster.sh stop STATE_DIR     stop the daemons started here (by their pids)
# After start, `export SLURM_CONF=STATE_DIR/slurm.conf` points sbatch, squeue and sinfo at it.
set -euo pipefail
cmd=${1:-}
state=${2:-}
if [ -z "$cmd" ] || [ -z "$state" ]; then sed -n '2,9p' "$0"; exit 2; fi
mkdir -p "$state"
state=$(realpath "$state")
export SLURM_CONF=$state/slurm.conf

stop() {
  for name in slurmd slurmctld munged; do
    local pidfile=$state/$name.pid
    [ -f "$pidfile" ] || continue
    local pid
    pid=$(cat "$pidfile")
    if kill -0 "$pid" 2>/dev/null; then
      kill "$pid"
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    fi
    rm -f "$pidfile"
  done
}

write_conf() {
  local node cpus mem
  node=$(hostname -s)
  cpus=$(nproc)
  mem=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  cat > "$state/slurm.conf" <<CONF
# Written by scripts/slurm/local_cluster.sh: one node, this machine.
ClusterName=ctp-local
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$state/munge.socket
CredType=cred/munge
SlurmctldPort=${CTP_SLURMCTLD_PORT:-6817}
SlurmdPort=${CTP_SLURMD_PORT:-6818}
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  stop
  mkdir -p "$state/ctld" "$state/spool"
  if [ ! -f "$state/munge.key" ]; then
    dd if=/dev/urandom of="$state/munge.key" bs=1024 count=1 status=none
    chmod 0400 "$state/munge.key"
  fi
  write_conf
  munged --force --socket="$state/munge.socket" --key-file="$state/munge.key" --pid-file="$state/munged.pid" \
    --log-file="$state/munged.log" --seed-file="$state/munged.seed"
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF"
  for _ in $(seq 100); do
    if sinfo -h -o %t 2>/dev/null | grep -qx idle; then
      echo "local_cluster: node $(hostname -s) idle; export SLURM_CONF=$SLURM_CONF"
      return 0
    fi
    sleep 0.2
  done
  echo "local_cluster: the node did not come up; logs in $state" >&2
  tail -n 5 "$state/slurmctld.log" "$state/slurmd.log" >&2 || true
  return 1
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *) echo "local_cluster: unknown command '$cmd' (expected start or stop)" >&2; exit 2 ;;
esac
