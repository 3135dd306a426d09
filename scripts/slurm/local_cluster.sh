#!/usr/bin/env bash
# A single-node Slurm 22.05 cluster for tests: local_cluster.sh start DIR | stop DIR
#
# Everything lives under DIR (a temporary folder): its own MUNGE key, munged with
# its own socket, a slurm.conf, state, spool, logs and pid files. The daemons listen
# on 127.0.0.1 only (CommunicationParameters=NoCtldInAddrAny,NoInAddrAny), run as
# root without systemd or cgroups (proctrack/linuxproc, task/none), and keep no
# accounting.
# /etc/slurm, /etc/munge and the system's munged are never read or touched.
# After `start`, point the Slurm commands at the cluster with
#   export SLURM_CONF=DIR/slurm.conf
# Environment: LOCAL_SLURM_TIMEOUT (seconds to wait for the node, default 60),
# LOCAL_SLURM_SELECT (the select plugin, default select/cons_tres; select/linear is
# tried once if slurmctld does not start).
set -euo pipefail

usage() { echo "usage: $0 start DIR | stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
DIR=$2

# A pid file's process if it is still alive and is the named program.
alive_pid() {  # FILE NAME
  local pid
  [ -s "$1" ] || return 1
  pid=$(tr -dc '0-9' <"$1")
  [ -n "$pid" ] && [ -r "/proc/$pid/comm" ] && [ "$(cat "/proc/$pid/comm")" = "$2" ] || return 1
  echo "$pid"
}

# Sends SIGTERM to the daemons of the pid files (FILE NAME pairs) all at once, as each
# takes 1-2 s to exit, and waits for all of them (SIGKILL after 20 s).
stop_daemons() {
  local pids=() pid i
  while [ $# -ge 2 ]; do
    if pid=$(alive_pid "$1" "$2"); then kill -TERM "$pid" 2>/dev/null || true; pids+=("$pid:$2"); fi
    rm -f "$1"  # (slurmctld and munged remove their own, slurmd does not)
    shift 2
  done
  for ((i = 0; i < 200; i++)); do
    local left=()
    for pid in "${pids[@]}"; do [ -d "/proc/${pid%%:*}" ] && left+=("$pid"); done
    [ ${#left[@]} -eq 0 ] && return 0
    pids=("${left[@]}")
    sleep 0.1
  done
  for pid in "${pids[@]}"; do
    echo "local_cluster: ${pid#*:} (pid ${pid%%:*}) ignored SIGTERM for 20 s, killing it" >&2
    kill -KILL "${pid%%:*}" 2>/dev/null || true
    while [ -d "/proc/${pid%%:*}" ]; do sleep 0.1; done
  done
}

show_logs() {
  local f
  for f in "$DIR"/log/*.out "$DIR"/log/slurmctld.log "$DIR"/log/slurmd.log "$DIR"/munge/munged.log; do
    [ -f "$f" ] || continue
    echo "----- $f (last 40 lines) -----" >&2
    tail -n 40 "$f" >&2
  done
}

# The first port from BASE on that nothing on 127.0.0.1 accepts connections at.
free_port() {  # BASE [EXCEPT]
  local p
  for ((p = $1; p < $1 + 200; p++)); do
    [ "$p" = "${2:-}" ] && continue
    (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null || { echo "$p"; return 0; }
  done
  echo "local_cluster: no free port in $1..$(($1 + 199))" >&2
  return 1
}

stop_cluster() {
  if [ -f "$DIR/slurm.conf" ] && alive_pid "$DIR/run/slurmctld.pid" slurmctld >/dev/null; then
    # Jobs still running would leave their slurmstepd behind slurmd: cancel them first.
    local i left
    SLURM_CONF="$DIR/slurm.conf" timeout 5 scancel --quiet --user="$(id -un)" 2>/dev/null || true
    for ((i = 0; i < 100; i++)); do
      left=$(SLURM_CONF="$DIR/slurm.conf" timeout 5 squeue -h -t R,CG,CF,S -o %i 2>/dev/null) || break
      [ -z "$left" ] && break
      sleep 0.1
    done
  fi
  stop_daemons "$DIR/run/slurmd.pid" slurmd "$DIR/run/slurmctld.pid" slurmctld "$DIR/munge/munged.pid" munged
}

# Starts a Slurm daemon in the foreground (-D) of a session of its own, so that it
# outlives this script and holds none of its caller's pipes; prints its pid.
# What it prints before its log file is open goes to log/NAME.out.
launch() {  # NAME ARGS...
  local name=$1
  shift
  setsid "$name" -D "$@" </dev/null >"$DIR/log/$name.out" 2>&1 &
  echo $!
}
ctld_up() { scontrol ping 2>/dev/null | grep -q 'is UP'; }
node_idle() { state=$(sinfo -h -n localhost -o %t 2>/dev/null || true); [ "$state" = idle ]; }

# Waits until CHECK succeeds, for LOCAL_SLURM_TIMEOUT s from the start at most, and
# fails at once if one of the daemons (NAME:PID) exits.
wait_for() {  # WHAT CHECK_FUNCTION NAME:PID...
  local what=$1 check=$2 daemon
  shift 2
  while ! "$check"; do
    for daemon in "$@"; do
      [ -d "/proc/${daemon#*:}" ] || { echo "local_cluster: ${daemon%%:*} exited while waiting until $what" >&2; return 1; }
    done
    if ((SECONDS - start >= timeout)); then
      echo "local_cluster: not so after ${timeout} s: $what${state:+ (sinfo says: $state)}" >&2
      return 1
    fi
    sleep 0.2
  done
}

start_cluster() {
  local bin
  for bin in munged slurmctld slurmd sinfo; do
    command -v "$bin" >/dev/null || { echo "local_cluster: $bin not found (scripts/install_deps.sh installs Slurm and MUNGE)" >&2; exit 1; }
  done
  mkdir -p "$DIR"
  DIR=$(cd "$DIR" && pwd)
  if alive_pid "$DIR/run/slurmctld.pid" slurmctld >/dev/null; then
    echo "local_cluster: a cluster already runs in $DIR (stop it first)" >&2
    exit 1
  fi
  # munged wants its socket's folders searchable by everybody (mktemp -d gives 0700)
  # and no folder of its key, log or socket writable by others.
  chmod 0755 "$DIR"
  local up=$DIR
  while up=$(dirname "$up"); [ "$up" != / ]; do
    [ "$(( $(stat -c %#a "$up") & 1 ))" -eq 1 ] \
      || { echo "local_cluster: munged needs $up searchable by all (chmod o+x, or use another DIR)" >&2; exit 1; }
  done
  mkdir -p "$DIR"/{munge,state,spool,log,run}
  chmod 0755 "$DIR"/{munge,state,spool,log,run}
  rm -rf "${DIR:?}"/state/* "${DIR:?}"/spool/*  # a fresh cluster: no jobs or node states of a former start

  # MUNGE: a key of this cluster's own, and a munged on a socket of its own.
  if [ ! -s "$DIR/munge/munge.key" ]; then
    if command -v mungekey >/dev/null; then
      mungekey --create --keyfile="$DIR/munge/munge.key"
    else
      dd if=/dev/urandom of="$DIR/munge/munge.key" bs=1024 count=1 status=none
    fi
  fi
  chmod 0400 "$DIR/munge/munge.key"
  local sock="$DIR/munge/munge.socket"
  if ! alive_pid "$DIR/munge/munged.pid" munged >/dev/null; then
    munged --socket="$sock" --key-file="$DIR/munge/munge.key" --pid-file="$DIR/munge/munged.pid" \
      --log-file="$DIR/munge/munged.log" --seed-file="$DIR/munge/munged.seed" \
      || { show_logs; exit 1; }
  fi
  if ! munge -n -S "$sock" | unmunge -S "$sock" >/dev/null; then
    echo "local_cluster: munged on $sock does not decode its own credential" >&2
    show_logs; stop_cluster; exit 1
  fi

  # Ports: from a high range, offset by our pid so that two clusters rarely race.
  local base ctld_port slurmd_port
  base=$((26817 + ($$ % 400) * 2))
  ctld_port=$(free_port "$base")
  slurmd_port=$(free_port $((ctld_port + 1)) "$ctld_port")

  # Memory: a small, safe RealMemory (slurmd drains a node that has less than it is said to).
  local cpus mem_mb
  cpus=$(nproc)
  mem_mb=$(awk '/^MemTotal:/ { m = int($2 / 1024 / 2); print (m < 1024 ? m : 1024) }' /proc/meminfo)

  write_conf() {  # SELECT_PLUGIN
    cat >"$DIR/slurm.conf" <<EOF
# Written by scripts/slurm/local_cluster.sh: a single-node test cluster, loopback only.
ClusterName=omniwbctest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/run/slurmctld.pid
SlurmdPidFile=$DIR/run/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$DIR/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SelectType=$1
$([ "$1" = select/linear ] || echo SelectTypeParameters=CR_CPU)
MailProg=/bin/true
SlurmdParameters=config_overrides
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
  }
  : >"$DIR/plugstack.conf"  # no SPANK plugins (and not /etc/slurm's)

  export SLURM_CONF="$DIR/slurm.conf"
  local timeout=${LOCAL_SLURM_TIMEOUT:-60} start ctld_pid slurmd_pid state=""
  start=$SECONDS
  write_conf "${LOCAL_SLURM_SELECT:-select/cons_tres}"
  ctld_pid=$(launch slurmctld -f "$SLURM_CONF")
  if ! wait_for "slurmctld answers" ctld_up "slurmctld:$ctld_pid"; then
    # The select plugin is the likeliest to be missing or refused: try select/linear once.
    echo "local_cluster: slurmctld did not start with $(grep '^SelectType=' "$SLURM_CONF"), trying select/linear" >&2
    show_logs
    echo "$ctld_pid" >"$DIR/run/slurmctld.pid"
    stop_daemons "$DIR/run/slurmctld.pid" slurmctld
    write_conf select/linear
    ctld_pid=$(launch slurmctld -f "$SLURM_CONF")
    wait_for "slurmctld answers" ctld_up "slurmctld:$ctld_pid" || { show_logs; stop_cluster; exit 1; }
  fi
  slurmd_pid=$(launch slurmd -f "$SLURM_CONF" -N localhost)
  wait_for "the node is idle" node_idle "slurmd:$slurmd_pid" "slurmctld:$ctld_pid" || {
    sinfo -N -l >&2 2>&1 || true
    scontrol show node localhost >&2 2>&1 || true
    show_logs; stop_cluster; exit 1
  }
  echo "local_cluster: up in $((SECONDS - start)) s (controller 127.0.0.1:$ctld_port, slurmd :$slurmd_port, $cpus CPUs, ${mem_mb} MB)"
  echo "export SLURM_CONF=$DIR/slurm.conf"
  echo "# stop with: $0 stop $DIR"
}

case $action in
  start) start_cluster ;;
  stop)
    [ -d "$DIR" ] || exit 0
    DIR=$(cd "$DIR" && pwd)
    stop_cluster
    echo "local_cluster: stopped (unset SLURM_CONF)"
    ;;
  *) usage ;;
esac
