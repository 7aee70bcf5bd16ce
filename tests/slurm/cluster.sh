#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine, for testing the sweeps against a real
# scheduler (tests/slurm/README.md). Nothing in /etc is read or changed: munged runs on its own
# key and socket, and every daemon and client reads the slurm.conf written into the state folder
# (SLURM_CONF). Needs the packages of `scripts/setup.sh --slurm` and root (SlurmUser=root).
#
#   tests/slurm/cluster.sh start     # write the config, start munged, slurmctld, slurmd; wait for idle
#   tests/slurm/cluster.sh status    # daemons, sinfo, squeue; exit 0 only if the node is usable
#   tests/slurm/cluster.sh env       # prints `export SLURM_CONF=...` (eval it to use sbatch etc.)
#   tests/slurm/cluster.sh stop      # cancel the jobs, stop the daemons, remove the state folder
#
# Settings (environment): TUMBLER_SLURM_DIR (the state folder, default $TMPDIR/tumbler-slurm),
# TUMBLER_SLURM_CTLD_PORT and TUMBLER_SLURM_SLURMD_PORT (default 16817, 16818: not Slurm's own
# 6817/6818, so a system Slurm, if any, is not disturbed), TUMBLER_SLURM_CPUS (default 2),
# TUMBLER_SLURM_TIMEOUT (seconds to wait for the node, default 60), TUMBLER_SLURM_CRED_EXPIRE
# (seconds, default 10: also how long a requeued job waits before it may start again; Slurm's
# default is 120), TUMBLER_SLURM_PROCTRACK (default proctrack/linuxproc; proctrack/pgid also
# kills what a job's shell leaves behind, see tests/slurm/README.md).
set -euo pipefail

dir=${TUMBLER_SLURM_DIR:-${TMPDIR:-/tmp}/tumbler-slurm}
ctld_port=${TUMBLER_SLURM_CTLD_PORT:-16817}
slurmd_port=${TUMBLER_SLURM_SLURMD_PORT:-16818}
cpus=${TUMBLER_SLURM_CPUS:-2}
timeout=${TUMBLER_SLURM_TIMEOUT:-60}
cred_expire=${TUMBLER_SLURM_CRED_EXPIRE:-10}
proctrack=${TUMBLER_SLURM_PROCTRACK:-proctrack/linuxproc}
conf=$dir/slurm.conf
node=$(hostname -s)
partition=debug

die() { echo "slurm-cluster: $*" >&2; exit 1; }
say() { echo "slurm-cluster: $*"; }

pid_of() {  # the live pid recorded in pid file $1, or nothing
  local pid
  [[ -s $1 ]] || return 1
  pid=$(<"$1")
  [[ $pid =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null && echo "$pid"
}

# Processes of this cluster: the three daemons by their pid files, and every process whose
# environment names this cluster's slurm.conf (slurmstepd and the job steps it started; they
# inherit SLURM_CONF from slurmd or from sbatch). Never a process of another cluster.
our_pids() {
  local f pid
  for f in "$dir"/run/slurmd.pid "$dir"/run/slurmctld.pid "$dir"/munge/munged.pid; do
    pid_of "$f" || true
  done
  for f in /proc/[0-9]*/environ; do
    pid=${f#/proc/}; pid=${pid%/environ}
    [[ $pid == "$$" || $pid == "$BASHPID" ]] && continue
    tr '\0' '\n' 2>/dev/null <"$f" | grep -qxF "SLURM_CONF=$conf" && echo "$pid"
  done
  return 0
}

show_logs() {
  local f
  for f in "$dir"/log/slurmctld.log "$dir"/log/slurmd.log "$dir"/log/munged.log "$dir"/log/*.out; do
    [[ -f $f ]] || continue
    echo "----- $f (last 40 lines)" >&2
    tail -n 40 "$f" >&2
  done
}

fail() {  # during start: say why, show the logs, tear the half-started cluster down
  echo "slurm-cluster: start failed: $*" >&2
  show_logs
  stop >&2
  exit 1
}

node_state() { SLURM_CONF=$conf sinfo -h -N -n "$node" -o %T 2>/dev/null | head -n1; }

stop() {
  if [[ ! -d $dir ]]; then
    say "not running (no $dir)"
    return 0
  fi
  if [[ -f $conf ]] && pid_of "$dir/run/slurmctld.pid" >/dev/null; then
    SLURM_CONF=$conf scancel --quiet --user="$(id -un)" 2>/dev/null || true
  fi
  local pids pid i
  pids=$(our_pids | sort -un | tr '\n' ' ')
  if [[ -n ${pids// /} ]]; then
    # shellcheck disable=SC2086
    kill -TERM $pids 2>/dev/null || true
    for ((i = 0; i < 100; i++)); do
      local alive=()
      for pid in $pids; do kill -0 "$pid" 2>/dev/null && alive+=("$pid"); done
      ((${#alive[@]} == 0)) && break
      sleep 0.1
    done
    for pid in $pids; do
      if kill -0 "$pid" 2>/dev/null; then
        echo "slurm-cluster: pid $pid did not stop on SIGTERM in 10 s, sending SIGKILL" >&2
        kill -KILL "$pid" 2>/dev/null || true
      fi
    done
  fi
  rm -rf "$dir"
  say "stopped, $dir removed"
}

write_conf() {
  local mem_mb real_mb
  mem_mb=$(awk '/^MemTotal:/ {print int($2 / 1024)}' /proc/meminfo)
  real_mb=$((mem_mb - (mem_mb / 10 > 512 ? mem_mb / 10 : 512)))   # leave 10 % (at least 512 MB)
  cat >"$conf" <<EOF
# Written by tests/slurm/cluster.sh: a private single-node cluster (state in $dir).
ClusterName=tumbler-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket,cred_expire=$cred_expire
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$dir/plugstack.conf
MailProg=/bin/true
ProctrackType=$proctrack
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2,bf_interval=2
JobRequeue=1
MinJobAge=10
KillWait=10
OverTimeLimit=0
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$real_mb State=UNKNOWN
PartitionName=$partition Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  : >"$dir/plugstack.conf"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "needs root (SlurmUser=root)"
  local exe
  for exe in munged munge unmunge slurmctld slurmd sinfo sbatch scontrol; do
    command -v "$exe" >/dev/null || die "$exe not found: run scripts/setup.sh --slurm"
  done
  if [[ -d $dir ]]; then
    if [[ -n $(our_pids) ]]; then
      die "already running from $dir (tests/slurm/cluster.sh stop first)"
    fi
    rm -rf "$dir"   # a stale folder of a cluster that died
  fi
  local port
  for port in "$ctld_port" "$slurmd_port"; do
    ss -Hltn "sport = :$port" | grep -q . && die "port $port is in use (TUMBLER_SLURM_*_PORT)"
  done

  mkdir -p "$dir"
  chmod 0711 "$dir"   # munged wants its socket's folders searchable by all; the key stays 0400
  mkdir -p "$dir"/{munge,state,spool,run,log}

  # munge: a key of its own, a socket of its own.
  mungekey --create --keyfile="$dir/munge/munge.key" --bits=1024 || fail "mungekey failed"
  chmod 0400 "$dir/munge/munge.key"
  munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
    --log-file="$dir/log/munged.log" --num-threads=2 || fail "munged did not start"
  munge -n -S "$dir/munge/munge.socket" | unmunge -S "$dir/munge/munge.socket" >/dev/null ||
    fail "munge credential round trip through $dir/munge/munge.socket failed"

  write_conf
  export SLURM_CONF=$conf
  slurmctld -f "$conf" >"$dir/log/slurmctld.out" 2>&1 || fail "slurmctld did not start"
  slurmd -f "$conf" -N "$node" >"$dir/log/slurmd.out" 2>&1 || fail "slurmd did not start"

  local t0=$SECONDS state=""
  while ((SECONDS - t0 < timeout)); do
    state=$(node_state || true)
    [[ $state == idle ]] && break
    pid_of "$dir/run/slurmctld.pid" >/dev/null || ((SECONDS - t0 < 5)) || fail "slurmctld is not running"
    pid_of "$dir/run/slurmd.pid" >/dev/null || ((SECONDS - t0 < 5)) || fail "slurmd is not running"
    sleep 1
  done
  [[ $state == idle ]] ||
    fail "node $node not idle after ${timeout} s (state: ${state:-no answer from slurmctld})"
  say "up in $((SECONDS - t0)) s: node $node idle, partition $partition, $cpus CPUs; state in $dir"
  say "use it with: export SLURM_CONF=$conf"
}

status() {
  [[ -f $conf ]] || { say "not running (no $conf)"; return 1; }
  local name f pid ok=0
  for name in munge/munged run/slurmctld run/slurmd; do
    f=$dir/$name.pid
    if pid=$(pid_of "$f"); then say "${name#*/} running, pid $pid"; else say "${name#*/} NOT running"; ok=1; fi
  done
  export SLURM_CONF=$conf
  sinfo -N -o '%N %P %T %C %m' || ok=1
  squeue -o '%.12i %.10P %.12j %.8T %.10M %.10l %R' || ok=1
  case $(node_state || true) in
    idle* | mixed* | allocated* | completing*) ;;
    *) ok=1 ;;
  esac
  return $ok
}

case ${1:-} in
  start) start ;;
  stop) stop ;;
  status) status ;;
  env) echo "export SLURM_CONF=$conf" ;;
  *) echo "usage: $0 start|stop|status|env" >&2; exit 2 ;;
esac
