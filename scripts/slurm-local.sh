#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for trying and testing farm/slurm/:
# munged, slurmctld and slurmd run as children of this script in the foreground (no
# systemd), with their config, keys, state and logs in DIR. Runs COMMAND with SLURM_CONF
# pointing at the cluster, then stops everything (also on failure or Ctrl-C).
#   bash scripts/slurm-local.sh DIR COMMAND [ARGS...]
#   bash scripts/slurm-local.sh /tmp/cluster bash     # an interactive shell on the cluster
# Needs Debian's slurm-wlm and munge (scripts/install-deps.sh); runs as root or as a user
# (the daemons then run as that user, which Slurm allows for a single-user test cluster).
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 DIR COMMAND [ARGS...]" >&2
  exit 2
fi
dir=$(mkdir -p "$1" && cd "$1" && pwd)
shift
for tool in munged slurmctld slurmd sinfo; do
  command -v "$tool" >/dev/null || PATH=$PATH:/usr/sbin
  command -v "$tool" >/dev/null || { echo "slurm-local: $tool not found (install slurm-wlm and munge)" >&2; exit 1; }
done

user=$(id -un)
host=$(hostname -s)
mkdir -p "$dir"/{munge,state,spool,log}
chmod 711 "$dir/munge"  # clients need to reach the socket inside
# Random ports, so two clusters (or a system one) do not collide.
base=$((20000 + RANDOM % 20000))
cpus=$(nproc)
mem=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))

[ -f "$dir/munge/munge.key" ] || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$dir/munge/munge.key"
cat >"$dir/slurm.conf" <<CONF
ClusterName=gabortrace-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf

pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap stop EXIT
trap 'exit 130' INT TERM

# --force: munged refuses key and socket directories under a world-writable /tmp otherwise.
munged -F --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munge.seed" >"$dir/log/munged.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$dir/munge/munge.socket" ] && break; sleep 0.1; done
[ -S "$dir/munge/munge.socket" ] || { echo "slurm-local: munged did not start; $dir/log/munged.log:" >&2; cat "$dir/log/munged.log" >&2; exit 1; }

slurmctld -D -i -f "$SLURM_CONF" >"$dir/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$dir/log/slurmd.out" 2>&1 &
pids+=($!)
# Ready when the node is idle (slurmd registered with slurmctld).
for _ in $(seq 300); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -1 || true)
  [ "$state" = idle ] && break
  sleep 0.1
done
if [ "${state:-}" != idle ]; then
  echo "slurm-local: the node did not come up (state '${state:-none}'); logs in $dir/log:" >&2
  tail -n 20 "$dir"/log/*.log "$dir"/log/*.out >&2 || true
  exit 1
fi
echo "slurm-local: cluster up in $dir (SLURM_CONF=$SLURM_CONF, node $host, $cpus CPUs)" >&2
"$@"
