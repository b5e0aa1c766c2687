#!/usr/bin/env bash
# Starts or stops a single-node Slurm cluster on this machine (munged, slurmctld, slurmd from
# Debian's munge and slurm-wlm), for tests and for trying the job scripts without a cluster.
#   scripts/slurm/local-cluster.sh start DIR   # config, state, logs under DIR; prints SLURM_CONF
#   scripts/slurm/local-cluster.sh stop DIR
# CRAWLBENCH_SLURM_PORT (default 16817) and the port after it are slurmctld's and slurmd's, so
# that two clusters (two test runs) can live side by side.
# Needs root (slurmd runs jobs as their submitter). Everything lives in DIR, munged included (its
# own socket, so that clusters side by side, or a real munged, do not meet); only the key
# /etc/munge/munge.key is shared (the munge package creates it).
set -euo pipefail

action=${1:?usage: local-cluster.sh start|stop DIR}
dir=$(realpath -m "${2:?usage: local-cluster.sh start|stop DIR}")
conf="$dir/slurm.conf"

if [[ $action == stop ]]; then
  # SIGTERM to the three daemons at once; what is still there after 1 s gets SIGKILL (the
  # cluster is thrown away, its state need not be saved). Waiting for munged too: it removes
  # its socket and lock files as it exits, which raced with removing DIR right after stop.
  pids=()
  for file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [[ -f $file ]] && pids+=("$(cat "$file")") && rm -f "$file"
  done
  ((${#pids[@]})) && kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 10); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
  exit 0
fi
[[ $action == start ]] || { echo "local-cluster.sh: unknown action '$action'" >&2; exit 2; }
for tool in munged slurmctld slurmd sinfo; do
  command -v "$tool" >/dev/null || { echo "local-cluster.sh: $tool not found (install munge slurm-wlm)" >&2; exit 3; }
done

mkdir -p "$dir/state" "$dir/spool" "$dir/log"
install -d -m 0755 "$dir/munge"
[[ -f /etc/munge/munge.key ]] || mungekey --create
# --force: munged as root (it prefers its own user, which would need DIR to be its own).
munged --force -S "$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"

host=$(hostname -s)
port=${CRAWLBENCH_SLURM_PORT:-16817}
cpus=$(nproc)
# Memory in MB that slurmd will accept (it refuses a node that reports less than configured).
memory_mb=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 256))
cat >"$conf" <<CONF
# A single-node cluster for tests: no cgroups (containers often lack them), no accounting.
ClusterName=crawlbench-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF

export SLURM_CONF=$conf
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 100); do
  if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    echo "$conf"
    exit 0
  fi
  sleep 0.2
done
echo "local-cluster.sh: the node did not come up within 20 s; logs in $dir/log" >&2
sinfo >&2 || true
exit 4
