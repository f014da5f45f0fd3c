#!/usr/bin/env bash
# Submits a touchdown campaign to Slurm as a job array of SHARDS tasks (touchdown-array.sbatch)
# and its merge (touchdown-merge.sbatch) chained after it with --dependency=afterok, and prints
# both job ids. OUT must be on a file system that every node sees.
#
#   deploy/slurm/submit.sh [--shards N] [--cpus-per-task N] [--wait] CAMPAIGN.toml OUT [touchdown run options...]
#
#   --shards N         array tasks, one shard each (default 4)
#   --cpus-per-task N  CPUs per array task (default the script's 4)
#   --wait             return when the merge has ended: exit 0 if it completed, 1 if it failed or
#                      was cancelled (a failed task cancels it)
#
# Other sbatch settings come from sbatch's own environment variables, which apply to both
# jobs: SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT, SBATCH_MEM_PER_NODE, SBATCH_GRES
# (gpu:1 with --device gpu), ... The merged result is OUT/merged.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
shards=4
wait=0
array_opts=()
merge_opts=()
while [ $# -gt 0 ]; do
    case $1 in
        --shards) shards=$2; shift 2 ;;
        --cpus-per-task) array_opts+=("--cpus-per-task=$2"); shift 2 ;;
        --wait) wait=1; merge_opts+=(--wait); shift ;;
        *) break ;;
    esac
done
if [ $# -lt 2 ] || ! [[ $shards =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: $0 [--shards N] [--cpus-per-task N] [--wait] CAMPAIGN.toml OUT [touchdown run options...]" >&2
    exit 2
fi
campaign=$1
out=$2
shift 2

# --parsable prints "jobid" or "jobid;cluster".
array=$(sbatch --parsable --array="0-$((shards - 1))" "${array_opts[@]}" "$here/touchdown-array.sbatch" "$campaign" "$out" "$@")
array=${array%%;*}
echo "array job $array: $shards tasks into $out/shard-K-of-$shards"
echo "merge job chained after it, into $out/merged:"
# afterok on an array waits for every task; a task that fails makes the dependency invalid,
# and --kill-on-invalid-dep cancels the merge instead of leaving it pending.
# With --wait, sbatch exits with the merge's status; the job's state says how it ended.
merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes "${merge_opts[@]}" \
    "$here/touchdown-merge.sbatch" "$out" "$shards") || status=$?
merge=${merge%%;*}
if [ -z "$merge" ]; then
    exit "${status:-1}"
fi
echo "$merge"
if [ "$wait" = 1 ]; then
    # sbatch --wait exits 0 for a job cancelled before it ran: ask Slurm how it ended.
    state=$(scontrol show job "$merge" | grep -o 'JobState=[A-Z_]*' | head -n 1)
    if [ "$state" != JobState=COMPLETED ]; then
        echo "merge job $merge did not complete ($state); see the tasks' logs" >&2
        exit 1
    fi
fi
