#!/usr/bin/env bash
# A job array against the real single-node Slurm of tests/slurm/cluster.sh: four resumable tasks
# (tests/slurm/resumable_task.sh) that each need more than one allocation of a 1-minute limit,
# stop themselves before it and requeue themselves until done. Checks that the array drains, that
# every task reached its target, that each requeued task kept its SLURM_ARRAY_TASK_ID and job id
# while SLURM_RESTART_COUNT went 0, 1, 2, ..., and that at least one requeue happened. About
# 1.5 minutes on an idle cluster. Uses the cluster SLURM_CONF names, or else tests/slurm/cluster.sh's
# (starting it if it is not running, and then stopping it at the end).
#
# Settings (environment): DEMO_TARGET (units of 1 s each task counts to, default 35), DEMO_MARGIN
# (seconds a task leaves free before its limit, default 45: 15 s of work per 60-s allocation),
# DEMO_TIMEOUT (seconds to wait for the array, default 270).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
target=${DEMO_TARGET:-35}
margin=${DEMO_MARGIN:-45}
wait_s=${DEMO_TIMEOUT:-270}
tasks=4

started_cluster=0
ours=$("$here/cluster.sh" env | sed 's/^export SLURM_CONF=//')
if [[ -n ${SLURM_CONF:-} && $SLURM_CONF != "$ours" ]]; then
  # Another cluster (SLURM_CONF names it): use it as it is.
  sinfo -h >/dev/null || { echo "requeue-demo: the cluster of SLURM_CONF=$SLURM_CONF does not answer" >&2; exit 1; }
else
  export SLURM_CONF=$ours
  if ! "$here/cluster.sh" status >/dev/null 2>&1; then
    "$here/cluster.sh" start
    started_cluster=1
  fi
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/requeue-demo.XXXXXX")
array=""
cleanup() {
  if [[ -n $array ]]; then scancel "$array" 2>/dev/null || true; fi
  rm -rf "$work"
  if ((started_cluster)); then "$here/cluster.sh" stop; fi
}
trap cleanup EXIT

t_start=$SECONDS
# --time=1: Slurm's limits are whole minutes (seconds round up), so 00:00:20 would be 1 minute too.
# --requeue: explicit, although JobRequeue=1 makes it the default.
array=$(sbatch --parsable --array=0-$((tasks - 1)) --time=1 --requeue --ntasks=1 --cpus-per-task=1 \
  --job-name=requeue-demo --output="$work/slurm-%A_%a-%j.out" \
  --export=ALL,DEMO_WORK="$work",DEMO_TARGET="$target",DEMO_MARGIN="$margin" \
  "$here/resumable_task.sh")
echo "requeue-demo: array job $array, $tasks tasks to $target units, ${margin} s margin in 1-min allocations"

last=""
while :; do
  queue=$(squeue -h -j "$array" -o '%i %T %r' 2>/dev/null | sort || true)
  [[ -z $queue ]] && break
  if ((SECONDS - t_start > wait_s)); then
    echo "requeue-demo: FAIL: the array did not drain in ${wait_s} s; still queued:" >&2
    squeue -j "$array" -o '%.14i %.10T %.10M %.8l %R' >&2 || true
    tail -n +1 "$work"/task-*.log >&2 || true
    exit 1
  fi
  # A requeued job held instead of pending would never drain: report it at once.
  if grep -qiE 'held|SPECIAL_EXIT' <<<"$queue"; then
    echo "requeue-demo: FAIL: an element is held:" >&2; echo "$queue" >&2; exit 1
  fi
  summary=$(awk '{print $2}' <<<"$queue" | sort | uniq -c | tr -s ' \n' ' ')
  if [[ $summary != "$last" ]]; then
    echo "requeue-demo: +$((SECONDS - t_start)) s:$summary"
    last=$summary
  fi
  sleep 2
done
t_drain=$((SECONDS - t_start))

fail=0
requeues=0
for ((i = 0; i < tasks; i++)); do
  log=$work/task-$i.log
  count=$(cat "$work/task-$i.count" 2>/dev/null || echo missing)
  if [[ $count != "$target" ]]; then
    echo "requeue-demo: FAIL: task $i counted to $count, not $target" >&2; fail=1
  fi
  [[ -f $log ]] || { echo "requeue-demo: FAIL: task $i left no log" >&2; fail=1; continue; }
  sed "s/^/  /" "$log"
  runs=$(wc -l <"$log")
  requeues=$((requeues + runs - 1))
  # Every run: this array index, one job id throughout, restart counts 0..runs-1 in order, the
  # counts continuing where the previous run stopped, only the last run done.
  if ! awk -v i="$i" -v n="$runs" -v target="$target" '
      { for (f = 1; f <= NF; f++) { split($f, kv, "="); v[kv[1]] = kv[2] } }
      v["task"] != i { print "task id " v["task"]; bad = 1 }
      NR == 1 { job = v["job"] }
      v["job"] != job { print "job id changed to " v["job"]; bad = 1 }
      v["restart"] != NR - 1 { print "restart " v["restart"] " on run " NR; bad = 1 }
      NR > 1 && v["from"] != prev { print "resumed from " v["from"] ", previous run stopped at " prev; bad = 1 }
      { prev = v["to"] }
      NR < n && $NF != "requeue" { print "run " NR " ended with " $NF; bad = 1 }
      NR == n && ($NF != "done" || v["to"] != target) { print "last run ended with " $NF; bad = 1 }
      v["left"] < 0 { print "run " NR " ran past its end time"; bad = 1 }
      END { exit bad }' "$log" >"$work/check" 2>&1; then
    echo "requeue-demo: FAIL: task $i: $(tr '\n' ';' <"$work/check")" >&2; fail=1
  fi
done
if ((requeues < 1)); then
  echo "requeue-demo: FAIL: no task was requeued" >&2; fail=1
fi
if grep -l 'CANCELLED\|error' "$work"/slurm-*.out >/dev/null 2>&1; then
  echo "requeue-demo: note: Slurm wrote to a task's output:" >&2
  grep -H 'CANCELLED\|error' "$work"/slurm-*.out >&2 || true
fi
if ((fail)); then
  for f in "$work"/slurm-*.out; do
    [[ -s $f ]] && { echo "----- ${f##*/}" >&2; cat "$f" >&2; }
  done
  echo "requeue-demo: FAIL after ${t_drain} s" >&2
  exit 1
fi
echo "requeue-demo: OK: $tasks tasks done, $requeues requeues, array drained in ${t_drain} s"
