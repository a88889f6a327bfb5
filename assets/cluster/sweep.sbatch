#!/usr/bin/env bash
#SBATCH --job-name=findpath-sweep
#SBATCH --cpus-per-task=1
# A findpath sweep on a Slurm cluster: a job array with one shard of the sweep per task, and a
# merge job that starts once every task succeeded (--dependency=afterok). Submit it with bash,
# not sbatch (it submits both jobs and prints their ids):
#
#   bash assets/cluster/sweep.sbatch TASKS OUT SCENARIO [findpath sweep options...]
#   bash assets/cluster/sweep.sbatch 4 /shared/study assets/scenarios/example1.json \
#        --vary alpha=2,4,6,8 --vary beta=3,6,9
#
# OUT (on a file system every node sees) gets shards/shard-I-of-TASKS/ and task logs, then the
# merged sweep: OUT/sweep.csv, report.json, plots/ and index.html, byte for byte what one
# `findpath sweep` writes. A task that fails leaves the merge pending (afterok); run this again
# with the same arguments: finished shards are kept, cut ones resume.
#   FINDPATH     the findpath to run (default: findpath on PATH)
#   SBATCH_ARGS  more sbatch options for both jobs (a partition, an account, --time, ...)
#   Give each task more cores with SBATCH_ARGS=--cpus-per-task=N: the task runs N runs at once.
set -euo pipefail
findpath=${FINDPATH:-findpath}

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # One task of the array: shard SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of the sweep.
  out=$2
  shift 2
  echo "findpath shard task $SLURM_ARRAY_TASK_ID on node ${SLURMD_NODENAME:-$(hostname)}"
  exec "$findpath" sweep "$@" --shard slurm --jobs "${SLURM_CPUS_PER_TASK:-1}" -q \
    --out "$out/shards"
fi

if [ $# -lt 3 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: bash $0 TASKS OUT SCENARIO [findpath sweep options...] (TASKS >= 1)" >&2
  exit 2
fi
tasks=$1
out=$(realpath -m "$2")
mkdir -p "$out/shards"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_ARGS:-} --array="0-$((tasks - 1))" \
  --output="$out/shards/task-%a.out" "$0" "$tasks" "$out" "${@:3}")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_ARGS:-} --job-name=findpath-merge \
  --dependency="afterok:$array" --output="$out/merge.out" \
  --wrap "exec '$findpath' merge '$out/shards' -q --out '$out'")
echo "submitted array job $array ($tasks shards) and merge job ${merge%%;*}, which runs once" \
  "every shard succeeded; results in $out"
