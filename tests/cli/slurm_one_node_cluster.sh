#!/usr/bin/env bash
# A private one-node Slurm cluster for tests: munged, slurmctld and slurmd on 127.0.0.1, every file (key,
# sockets, state, logs, slurm.conf) inside DIR, ports chosen free. Needs root and Debian's slurmctld, slurmd,
# slurm-client and munge.
#
#   slurm_one_node_cluster.sh start DIR   starts the daemons, waits until the node is idle, prints
#                                         DIR/slurm.conf (use it as SLURM_CONF); exit code 3, with the
#                                         reason on stderr, if the daemons cannot start
#   slurm_one_node_cluster.sh stop DIR    stops the daemons that `start DIR` started (by their pid files)
set -euo pipefail
action=${1:-}
dir=${2:-}
[ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

cannot_start() {
  echo "one-node Slurm cluster cannot start: $*" >&2
  for log in "$dir"/log/*.log "$dir"/munge/munged.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
  done
  "$0" stop "$dir" || true
  exit 3
}

stop() {
  for pid_file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    [ -f "$pid_file" ] || continue
    pid=$(cat "$pid_file")
    if [ -n "$pid" ] && kill "$pid" 2>/dev/null; then
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    fi
    rm -f "$pid_file"
  done
}

free_port() {  # the first port from $1 on that nothing listens on
  local port=$1
  while (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; do port=$((port + 1)); done
  echo "$port"
}

start() {
  [ "$(id -u)" -eq 0 ] || cannot_start "needs root (the daemons run as root here)"
  for program in munged slurmctld slurmd sbatch sinfo; do
    command -v "$program" >/dev/null || [ -x "/usr/sbin/$program" ] ||
      cannot_start "'$program' is not installed (Debian packages slurmctld slurmd slurm-client munge)"
  done
  export PATH=$PATH:/usr/sbin
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 700 "$dir/munge"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" ||
    cannot_start "munged did not start"
  local base=$((20000 + ($$ % 20000)))
  local ctld_port slurmd_port
  ctld_port=$(free_port "$base")
  slurmd_port=$(free_port $((ctld_port + 1)))
  local cpus
  cpus=$(nproc)
  cat >"$dir/slurm.conf" <<CONF
ClusterName=idlearn-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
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
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
NodeName=idlearn-test-node NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=idlearn-test-node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF" || cannot_start "slurmctld did not start"
  slurmd -f "$SLURM_CONF" -N idlearn-test-node || cannot_start "slurmd did not start"
  for _ in $(seq 100); do
    if [ "$(sinfo -h -o %t 2>/dev/null)" = "idle" ]; then
      echo "$SLURM_CONF"
      return 0
    fi
    sleep 0.2
  done
  cannot_start "the node did not become idle within 20 s (sinfo: $(sinfo -h -o %t 2>&1 || true))"
}

case $action in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
