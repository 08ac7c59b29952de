#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine, for the cluster test and for trying the
# cluster route of docs/cluster.md on a workstation.
#
#   scripts/slurm-local.sh start STATE_DIR   # then: export SLURM_CONF=STATE_DIR/slurm.conf
#   scripts/slurm-local.sh stop STATE_DIR    # cancels its jobs, stops its daemons
#
# Everything lives in STATE_DIR: a munge daemon with its own key and socket, slurmctld and slurmd
# on two free TCP ports with a generated slurm.conf, their state, spool, pid and log files. Nothing
# under /etc, /run or /var is used or changed, so several clusters (one per STATE_DIR) and a
# system-wide Slurm can run side by side. The node is this machine as `slurmd -C` sees it (all
# its cores and memory) in one partition, `local`; memory is a consumable resource
# (select/cons_tres, CR_Core_Memory), so jobs that ask for memory per CPU run side by side.
#
# Needs root (slurmd starts each job as the user who submitted it) and Debian's slurm-wlm and munge
# packages (scripts/install-deps.sh). `start` exits with 77 and says why when it cannot run here
# (not root, a program missing), 1 when a daemon did not come up (its log is printed).
#
# SLURM_LOCAL_WATCH_PID=PID (start only): a detached watcher stops the cluster as soon as process
# PID has gone, so a test killed without warning (a ctest timeout) leaves no daemon behind.
set -euo pipefail

usage() {
  echo "usage: $0 start|stop STATE_DIR" >&2
  exit 2
}
case ${1:-} in
  -h | --help)
    sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
    exit 0
    ;;
esac
[ $# -eq 2 ] || usage
action=$1
if [ "$action" = stop ] && [ ! -d "$2" ]; then
  echo "slurm-local: no cluster in $2 (no such directory)" >&2
  exit 0
fi
mkdir -p "$2"
state=$(cd "$2" && pwd)
conf=$state/slurm.conf
socket=$state/munge/munge.socket
# Set in the environment of the daemons this cluster runs (munged, slurmctld, slurmd), so that
# `stop` finds them, and only them, by this mark.
mark="AEROSENS_SLURM_LOCAL=$state"

log() { echo "slurm-local: $*" >&2; }

cannot() {  # cannot REASON: this machine cannot run the cluster (exit 77)
  log "cannot start a local Slurm cluster: $*"
  exit 77
}

pid_alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null; }

read_pid() { [ -f "$1" ] && tr -dc 0-9 < "$1" || true; }

# The processes of this cluster: the daemons, by the mark in their environment, and the job step
# daemons (slurmstepd, started by slurmd with an empty environment) by their working directory,
# which is slurmd's: STATE_DIR/log.
marked_pids() {
  local f pid
  for f in $(grep -lsxzF "$mark" /proc/[0-9]*/environ) $(grep -lsx slurmstepd /proc/[0-9]*/comm); do
    pid=${f#/proc/}
    pid=${pid%%/*}
    [ "$pid" = "$$" ] && continue
    case $f in
      */comm) [ "$(readlink "/proc/$pid/cwd" 2>/dev/null)" = "$state/log" ] || continue ;;
    esac
    echo "$pid"
  done
  return 0
}

free_port() {  # a TCP port nobody listens on now (the kernel's pick)
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

wait_until() {  # wait_until SECONDS COMMAND...: polls COMMAND every 0.2 s
  local deadline=$((SECONDS + $1))
  shift
  until "$@"; do
    [ $SECONDS -lt $deadline ] || return 1
    sleep 0.2
  done
}

gone() { ! kill -0 "$1" 2>/dev/null; }

stop_pid() {  # stop_pid PID: SIGTERM, then SIGKILL after 10 s
  local pid=$1
  pid_alive "$pid" || return 0
  kill -TERM "$pid" 2>/dev/null || true
  wait_until 10 gone "$pid" && return 0
  kill -KILL "$pid" 2>/dev/null || true
  wait_until 5 gone "$pid" || log "process $pid survived SIGKILL"
}

jobs_done() { [ -z "$(SLURM_CONF=$conf squeue -h -t R,CG,S -o %A 2>/dev/null)" ]; }

node_idle() {
  [ "$(SLURM_CONF=$conf sinfo -h -n "$node" -o %T 2>/dev/null)" = idle ]
}

stop() {
  local pid
  if [ -f "$conf" ] && pid_alive "$(read_pid "$state/slurmctld.pid")"; then
    # Jobs first, so that their processes end with them (slurmstepd outlives slurmd otherwise).
    local jobs
    jobs=$(SLURM_CONF=$conf squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')
    if [ -n "${jobs// /}" ]; then
      # shellcheck disable=SC2086
      SLURM_CONF=$conf scancel --full $jobs 2>/dev/null || true
      wait_until 20 jobs_done ||
        log "jobs still running after 20 s: killing them with the daemons"
    fi
  fi
  stop_pid "$(read_pid "$state/slurmd.pid")"
  stop_pid "$(read_pid "$state/slurmctld.pid")"
  local left
  for pid in $(marked_pids); do stop_pid "$pid"; done
  stop_pid "$(read_pid "$state/munge/munged.pid")"
  pid=$(read_pid "$state/watch.pid")  # the watcher, unless it is the one stopping the cluster
  [ -z "$pid" ] || [ "$pid" = "$PPID" ] || kill "$pid" 2>/dev/null || true
  rm -f "$state/slurmd.pid" "$state/slurmctld.pid" "$state/munge/munged.pid" "$state/watch.pid"
  left=$(marked_pids)
  [ -z "$left" ] || {
    log "processes of $state still running: $(tr '\n' ' ' <<< "$left")"
    return 1
  }
  log "stopped the cluster of $state"
}

start() {
  [ "$(id -u)" -eq 0 ] || cannot "slurmd must run as root (it starts every job as its user); run as root or with sudo"
  local p
  for p in munged mungekey slurmctld slurmd sbatch sinfo squeue scancel python3; do
    command -v "$p" >/dev/null 2>&1 ||
      cannot "$p not found (Debian packages slurm-wlm and munge: scripts/install-deps.sh)"
  done
  if [ -n "$(marked_pids)" ]; then
    log "a cluster is already running in $state (stop it first: $0 stop $state)"
    exit 1
  fi
  local host
  host=$(hostname -s 2>/dev/null || hostname)
  node=n$(printf '%s' "$state" | cksum | cut -d' ' -f1)  # one name per state directory
  mkdir -p "$state/munge" "$state/ctld" "$state/spool" "$state/log"
  # munged wants every directory above its socket searchable by all (the key stays 0600).
  chmod go+x "$state"
  chmod 0755 "$state/munge"

  # munge: its own key, socket, pid, seed and log files.
  [ -f "$state/munge/munge.key" ] || mungekey --create --keyfile="$state/munge/munge.key"
  chmod 0600 "$state/munge/munge.key"
  env "$mark" munged --socket="$socket" --key-file="$state/munge/munge.key" \
    --pid-file="$state/munge/munged.pid" --seed-file="$state/munge/munged.seed" \
    --log-file="$state/log/munged.log" ||
    {
      cat "$state/log/munged.log" >&2 2>/dev/null || true
      log "munged did not start"
      exit 1
    }
  wait_until 10 test -S "$socket" || {
    log "munged made no socket: $(cat "$state/log/munged.log" 2>/dev/null)"
    stop
    exit 1
  }

  # The node as slurmd sees it: CPUs, sockets, cores, threads, memory (MB).
  local hw
  hw=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]* //')
  local ctld_port slurmd_port
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port=$(free_port); done
  cat > "$conf" <<CONF
# Generated by scripts/slurm-local.sh: a private single-node cluster in $state.
ClusterName=aerosenslocal
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=$node NodeHostname=$host NodeAddr=127.0.0.1 $hw State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

  if ! env "$mark" slurmctld -f "$conf"; then
    cat "$state/log/slurmctld.log" >&2 2>/dev/null || true
    log "slurmctld did not start"
    stop
    exit 1
  fi
  if ! env "$mark" slurmd -f "$conf" -N "$node"; then
    cat "$state/log/slurmd.log" >&2 2>/dev/null || true
    log "slurmd did not start"
    stop
    exit 1
  fi
  if ! wait_until 30 node_idle; then
    log "node $node not idle after 30 s: $(SLURM_CONF=$conf sinfo -h -N -o '%N %T %E' 2>&1)"
    tail -n 20 "$state/log/slurmctld.log" "$state/log/slurmd.log" >&2 2>/dev/null || true
    stop
    exit 1
  fi
  if [ -n "${SLURM_LOCAL_WATCH_PID:-}" ]; then
    setsid bash -c 'while kill -0 "$1" 2>/dev/null; do sleep 1; done; "$2" stop "$3"' watch \
      "$SLURM_LOCAL_WATCH_PID" "$(cd "$(dirname "$0")" && pwd)/$(basename "$0")" "$state" \
      > "$state/log/watch.log" 2>&1 < /dev/null &
    echo $! > "$state/watch.pid"
  fi
  log "cluster up: node $node ($hw), slurmctld on port $ctld_port, slurmd on $slurmd_port"
  echo "export SLURM_CONF=$conf"
}

case $action in
  start) start ;;
  stop) stop ;;
  *) usage ;;
esac
