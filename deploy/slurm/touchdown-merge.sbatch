#!/usr/bin/env bash
# Merges the shards of a touchdown job array (touchdown-array.sbatch) into OUT/merged:
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID deploy/slurm/touchdown-merge.sbatch OUT SHARDS
#
# deploy/slurm/submit.sh submits it so, chained after the array: it starts only when every task
# has succeeded (a failed task leaves it pending with reason DependencyNeverSatisfied, and
# --kill-on-invalid-dep cancels it), and refuses to merge unless all SHARDS shards are there. A
# merge that is run again over a finished OUT/merged refuses and changes nothing. Set TOUCHDOWN
# to the binary if it is not on the PATH.
#SBATCH --job-name=touchdown-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --mem=4G
#SBATCH --output=touchdown-merge-%j.log
set -euo pipefail

if [ $# -ne 2 ]; then
    echo "usage: sbatch $0 OUT SHARDS" >&2
    exit 2
fi
out=$1
shards=$2

dirs=()
for k in $(seq 1 "$shards"); do
    dirs+=("$out/shard-$k-of-$shards")
done
exec "${TOUCHDOWN:-touchdown}" merge "${dirs[@]}" --out "$out/merged"
