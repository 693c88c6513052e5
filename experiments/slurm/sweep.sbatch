#!/usr/bin/env bash
# An array job: each task runs one shard of a manifest with `uavc run`; `uavc merge` then joins
# the shard folders into the table a single run gives.
#
#   sbatch --array=0-3 experiments/slurm/sweep.sbatch MANIFEST.toml OUTDIR
#   # when all tasks are done:
#   uavc merge OUTDIR/shard-* --out OUTDIR/merged
#
# `uavc run` reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT (and SLURM_ARRAY_TASK_MIN) to
# pick its shard, so the array's size is the shard count.
#SBATCH --job-name=uavc-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=uavc-sweep-%A_%a.log
set -euo pipefail
manifest="${1:?usage: sbatch --array=0-(N-1) sweep.sbatch MANIFEST.toml OUTDIR}"
outdir="${2:?usage: sbatch --array=0-(N-1) sweep.sbatch MANIFEST.toml OUTDIR}"
uavc="${UAVC:-uavc}"
"$uavc" run "$manifest" --out "$outdir/shard-${SLURM_ARRAY_TASK_ID}" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
