#!/bin/bash
# deploy/slurm/render-array.sbatch — renders a job list with `phong batch` as a Slurm job array (issue 20;
# docs/batch.md, "On a cluster"). Task I of the array renders shard I of N of the list's (job, view) pairs;
# the N shards together write exactly the files of one unsharded run into one output folder.
#
#   sbatch deploy/slurm/render-array.sbatch JOBS.jsonl OUT [more phong batch options]
#   sbatch --array=0-99%20 --cpus-per-task=8 deploy/slurm/render-array.sbatch /scratch/me/jobs.jsonl /scratch/me/out
#   PHONG=$HOME/.local/bin/phong sbatch deploy/slurm/render-array.sbatch jobs.jsonl out --progress json
#
# JOBS and OUT may also come from the environment (JOBS=… OUT=… sbatch render-array.sbatch); relative paths
# are relative to the folder you submit from. PHONG is the phong program (default: `phong` on your PATH,
# which sbatch passes on to the job). Options on the sbatch command line override the #SBATCH lines below.
#
# N, the number of shards, is the size of the array, which must be --array=0-(N-1): from 0, without a step
# (a throttle such as %20, at most 20 tasks at once, is fine). phong then reads its shard from
# SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT. To run only some shards again (say 3 and 7 of 100), say how
# many there are: SHARDS=100 sbatch --array=3,7 render-array.sbatch jobs.jsonl out — without SHARDS the script
# refuses, since SLURM_ARRAY_TASK_COUNT would then be 2. Shards of a few minutes each are a good size: small
# enough that a pre-empted task loses little, large enough that each mesh is loaded once per shard.
#
# Each task runs with --resume: a task that is requeued (pre-emption, a node failure) or submitted again skips
# the views already written and checked against the manifest, and does the rest. OUT must be on a file
# system that every node sees (not a node's /tmp); the logs go to the folder you submit from.
#
#SBATCH --job-name=phong-batch
#SBATCH --array=0-15
# CPUs per task: phong renders each view with this many threads. Fewer CPUs per task means more tasks per
# node; which is faster depends on the meshes (docs/batch.md has the measurements).
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
# Memory: add a line such as "#SBATCH --mem-per-cpu=2G" where your site asks for one (a mesh's size decides).
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=phong-batch-%A_%a.out
set -euo pipefail

jobs=${1:-${JOBS:-}}
out=${2:-${OUT:-}}
[ $# -ge 2 ] && shift 2 || shift $#
phong=${PHONG:-phong}
if [ -z "$jobs" ] || [ -z "$out" ]; then
  echo "usage: sbatch --array=0-(N-1) render-array.sbatch JOBS.jsonl OUT [phong batch options]   (or JOBS=… OUT=… in the environment)" >&2
  exit 2
fi
command -v "$phong" >/dev/null || { echo "render-array: no phong program '$phong' (set PHONG=/path/to/phong)" >&2; exit 2; }

# The shard. phong reads SLURM_ARRAY_TASK_ID/COUNT itself when the array is 0-(N-1); anything else needs SHARDS.
shard=()
if [ -n "${SHARDS:-}" ]; then
  shard=(--shard "${SLURM_ARRAY_TASK_ID:?not a job array task: submit with sbatch --array}/$SHARDS")
elif [ -n "${SLURM_ARRAY_TASK_ID:-}" ] &&
     { [ "${SLURM_ARRAY_TASK_MIN}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX}" != $((SLURM_ARRAY_TASK_COUNT - 1)) ]; }; then
  echo "render-array: the array is not 0-(N-1) (min $SLURM_ARRAY_TASK_MIN, max $SLURM_ARRAY_TASK_MAX," \
       "$SLURM_ARRAY_TASK_COUNT tasks): set SHARDS=N, the number of shards" >&2
  exit 2
fi
# As many threads as CPUs given: without it phong starts one per core of the whole node.
threads=()
[ -n "${SLURM_CPUS_PER_TASK:-}" ] && threads=(--threads "$SLURM_CPUS_PER_TASK")

echo "render-array: job ${SLURM_ARRAY_JOB_ID:-?} task ${SLURM_ARRAY_TASK_ID:-none} of ${SHARDS:-${SLURM_ARRAY_TASK_COUNT:-1}}" \
     "on $(hostname), ${SLURM_CPUS_PER_TASK:-all} CPUs, restart ${SLURM_RESTART_COUNT:-0}: $phong batch $jobs -o $out"
exec "$phong" batch "$jobs" -o "$out" --resume "${shard[@]}" "${threads[@]}" "$@"
