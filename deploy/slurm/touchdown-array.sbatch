#!/usr/bin/env bash
# A touchdown campaign as a Slurm job array: array task K of N runs shard K/N of the campaign
# (touchdown reads SLURM_ARRAY_TASK_ID, _MIN, _STEP and _COUNT) into OUT/shard-K-of-N/.
#
#   sbatch deploy/slurm/touchdown-array.sbatch CAMPAIGN.toml OUT [touchdown run options...]
#   touchdown merge OUT/shard-*-of-4 --out OUT/merged      # once every task has finished
#
# deploy/slurm/submit.sh submits this array and the merge job (touchdown-merge.sbatch) chained
# after it with --dependency=afterok. Options given to sbatch override the lines below
# (`sbatch --array=0-15 --cpus-per-task=16 --time=12:00:00`). The memory is that of the batches
# in flight, not of the campaign (10 million cases of the quick start took 810 MB on the CPU
# path; docs/performance.md); set the time from a trial run's cases/s.
# The array may start anywhere and step (0-3, 1-4, 0-6:2); its task count is the shard count.
# A task that is requeued, preempted or killed and run again resumes from the last batch it
# completed (its checkpoint in OUT/shard-K-of-N/.touchdown-work/). OUT must be on a file
# system that every node sees. Set TOUCHDOWN to the binary if it is not on the PATH.
#SBATCH --job-name=touchdown
#SBATCH --array=0-3
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --mem=4G
#SBATCH --requeue
#SBATCH --output=touchdown-%A_%a.log
## The GPU path: ask for one GPU per task (and pass --device gpu). Pass --device gpu or
## --device cpu rather than auto on a cluster where only some nodes have a GPU: merge refuses
## shards of both paths unless given --allow-mixed.
##SBATCH --gres=gpu:1
set -euo pipefail

if [ $# -lt 2 ]; then
    echo "usage: sbatch $0 CAMPAIGN.toml OUT [touchdown run options...]" >&2
    exit 2
fi
campaign=$1
out=$2
shift 2

# The CPU path uses every core it sees; keep it to the CPUs Slurm gave this task.
if [ -n "${SLURM_CPUS_PER_TASK:-}" ]; then
    export RAYON_NUM_THREADS="$SLURM_CPUS_PER_TASK"
fi
exec "${TOUCHDOWN:-touchdown}" run "$campaign" --out "$out" "$@"
