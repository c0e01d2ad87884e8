#!/usr/bin/env bash
# A real single-node SLURM for the tests: install, configure, start, stop.
#
#   tests/slurm/cluster.sh install      # Debian's slurm-wlm and munge (apt, about 20 s)
#   tests/slurm/cluster.sh start DIR    # munged, slurmctld, slurmd as background processes
#   tests/slurm/cluster.sh stop DIR     # stop them by their PIDs, remove DIR's config
#   tests/slurm/cluster.sh env DIR      # print the export that points SLURM commands at DIR
#
# No systemd, no accounting database: one node (this machine, 2 CPUs), proctrack/linuxproc,
# task/none. The configuration is written to DIR and linked from /etc/slurm/slurm.conf while
# the cluster runs (the plugin's job steps drop SLURM_CONF from their environment, so srun
# inside a job only finds the default path); stop removes the link, so nothing is left
# pointing at a stopped controller (which slows every later snakemake call by 10 s).
set -euo pipefail
cmd=${1:?usage: cluster.sh install|start|stop|env [DIR]}
dir=${2:-}

need_root() { [ "$(id -u)" = 0 ] || { echo "cluster.sh: $cmd needs root (daemons and apt)" >&2; exit 2; }; }

case "$cmd" in
install)
  need_root
  if command -v slurmctld >/dev/null && command -v munged >/dev/null; then exit 0; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq slurm-wlm munge >/dev/null
  ;;
start)
  need_root
  [ -n "$dir" ] || { echo "cluster.sh start: DIR missing" >&2; exit 2; }
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chown munge:munge "$dir/munge"
  [ -s /etc/munge/munge.key ] || { dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null;
                                    chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key; }
  mem=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.8}' /proc/meminfo)
  cpus=$(nproc)
  cat > "$dir/slurm.conf" <<CONF
ClusterName=fricjam
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket.2
CryptoType=crypto/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  munged --force --socket="$dir/munge/munge.socket.2" --pid-file="$dir/munge/munged.pid" \
         --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed"
  mkdir -p /etc/slurm
  ln -sfn "$dir/slurm.conf" /etc/slurm/slurm.conf
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -c -f "$SLURM_CONF"
  slurmd -N localhost -f "$SLURM_CONF"
  for _ in $(seq 60); do  # wait until the node takes jobs
    if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then exit 0; fi
    sleep 0.5
  done
  echo "cluster.sh: the node did not come up; see $dir/*.log" >&2
  exit 1
  ;;
stop)
  [ -n "$dir" ] || { echo "cluster.sh stop: DIR missing" >&2; exit 2; }
  for pidfile in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    if [ -s "$pidfile" ]; then
      pid=$(cat "$pidfile")
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  if [ "$(readlink /etc/slurm/slurm.conf 2>/dev/null)" = "$dir/slurm.conf" ]; then rm -f /etc/slurm/slurm.conf; fi
  rm -f "$dir/slurm.conf"
  ;;
env)
  echo "export SLURM_CONF=$dir/slurm.conf"
  ;;
*)
  echo "cluster.sh: unknown command $cmd" >&2; exit 2
  ;;
esac
