#!/usr/bin/env bash
# One element of tests/slurm/requeue_demo.sh's job array: a stand-in for a resumable run (as
# `tumbler run --resume --stop-after S`). It counts to TARGET in a state file, one unit a second,
# stops itself MARGIN seconds before the end of its allocation as Slurm reports it, and, until
# the count is reached, requeues its own array element, so that Slurm runs it again later with the
# same SLURM_ARRAY_TASK_ID and SLURM_RESTART_COUNT one higher.
#
# Environment (from sbatch --export): DEMO_WORK (a folder the task may write), DEMO_TARGET
# (units), DEMO_MARGIN (seconds to keep free before the limit). Slurm's own: SLURM_JOB_ID,
# SLURM_ARRAY_JOB_ID, SLURM_ARRAY_TASK_ID, SLURM_RESTART_COUNT (unset on the first run),
# SLURM_JOB_END_TIME (only from Slurm 23.02 on; otherwise the end time is asked of squeue).
set -euo pipefail
: "${DEMO_WORK:?} ${DEMO_TARGET:?} ${DEMO_MARGIN:?}"
id=$SLURM_ARRAY_TASK_ID
state=$DEMO_WORK/task-$id.count
log=$DEMO_WORK/task-$id.log
restart=${SLURM_RESTART_COUNT:-0}
# This element by its array name. Not SLURM_JOB_ID: the last element's job id is the array's own
# id (SLURM_ARRAY_JOB_ID), and squeue -j / scontrol requeue of that id mean the whole array.
me=${SLURM_ARRAY_JOB_ID}_$id

# The end of this allocation, in seconds since the epoch.
if [[ -n ${SLURM_JOB_END_TIME:-} ]]; then
  end=$SLURM_JOB_END_TIME
else
  end=$(date -d "$(squeue -h -j "$me" -o %e)" +%s)
fi
stop_at=$((end - DEMO_MARGIN))

count=0
[[ -s $state ]] && count=$(<"$state")
from=$count
t0=$(date +%s)
while ((count < DEMO_TARGET && $(date +%s) + 1 <= stop_at)); do
  sleep 1   # one unit of work
  count=$((count + 1))
  echo "$count" >"$state.tmp" && mv "$state.tmp" "$state"   # a whole count or the previous one
done
t1=$(date +%s)

line="task=$id job=$SLURM_JOB_ID array_job=$SLURM_ARRAY_JOB_ID restart=$restart"
line+=" from=$from to=$count start=$t0 stop=$t1 end=$end left=$((end - t1))"
if ((count >= DEMO_TARGET)); then
  echo "$line done" >>"$log"
  exit 0
fi
echo "$line requeue" >>"$log"
# Back to pending, same job id and array index. Plain `requeue`, not `requeuehold` (which would
# park it until `scontrol release`). Slurm then ends this allocation (SIGTERM to the script); the
# exit code of a requeued run is not what decides anything, so exit 0 right after.
scontrol requeue "$me" || { echo "$line requeue-failed" >>"$log"; exit 1; }
exit 0
