#!/bin/bash
# An example Slurm job array for a `totalsim sweep`: each array task runs one shard of the sweep
# (shards are 1-based, so the array index is the shard index), all shards writing into one
# shared sweep directory on a shared file system. A second job, held until the array has
# finished, merges the runs into results.csv, summary.csv, timing.csv and plots/.
# See docs/sweeps.md.
#
#   sbatch --array=1-16 scripts/slurm_sweep.sh            # 16 shards
#   sbatch --dependency=afterok:JOBID scripts/slurm_sweep.sh merge
#   SHARDS=16 sbatch --array=7 scripts/slurm_sweep.sh     # resubmit shard 7 of 16: it resumes
#
# Environment (all optional): TOTALSIM (the binary), SCENARIO, SWEEP_DIR, SEEDS, and SHARDS (the
# number of shards; default: the size of the array, which is only right for the whole array).
#SBATCH --job-name=totalsim-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=512M
#SBATCH --time=01:00:00
#SBATCH --output=sweep-%A_%a.log
set -euo pipefail

TOTALSIM=${TOTALSIM:-build/release/apps/totalsim/totalsim}
SCENARIO=${SCENARIO:-scenarios/square_loop.yaml}
SWEEP_DIR=${SWEEP_DIR:-sweeps/encoder_vs_rotation}
SEEDS=${SEEDS:-10}

if [[ "${1:-}" == "merge" ]]; then
  exec "$TOTALSIM" merge "$SWEEP_DIR"
fi

: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=1-N $0}"
: "${SLURM_ARRAY_TASK_COUNT:?submit as a job array: sbatch --array=1-N $0}"
SHARDS=${SHARDS:-$SLURM_ARRAY_TASK_COUNT}

# A requeued or resubmitted task resumes: the runs it already finished are skipped.
exec "$TOTALSIM" sweep "$SCENARIO" \
  --param sensor.rotation_hz=5,10,20 \
  --param robot.encoder_ticks_per_rev=256,2048 \
  --seeds "$SEEDS" \
  --out "$SWEEP_DIR" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
  --quiet
