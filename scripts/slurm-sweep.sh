#!/usr/bin/env bash
# A derail sweep as a Slurm job array (docs/sweeps.md#sharding): one shard
# per array task, each into its own directory, then one merge.
#
#   sbatch --array=1-8 scripts/slurm-sweep.sh scenarios/sweeps/speed-x-dcp1-offset.yaml runs/sweep
#   # when every task has finished (or: sbatch --dependency=afterok:JOBID ...):
#   ./build/app/derail sweep-merge runs/sweep runs/sweep.shard-*
#
# --shard is 1-based: give the array 1-based indices (--array=1-N). For a
# 0-based array (--array=0-7) set SHARD_BASE=0; the script adds 1.
# A task killed at its time limit (SIGTERM) keeps its finished cases:
# resubmitting the same array resumes each shard where it stopped.
#SBATCH --job-name=derail-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
sweep=${1:?usage: slurm-sweep.sh SWEEP.yaml OUT_PREFIX}
prefix=${2:?usage: slurm-sweep.sh SWEEP.yaml OUT_PREFIX}
derail=${DERAIL:-./build/app/derail}
count=${SLURM_ARRAY_TASK_COUNT:?not a Slurm array task (expected sbatch --array=1-N)}
index=$(( SLURM_ARRAY_TASK_ID - ${SHARD_BASE:-1} + 1 ))
exec "$derail" sweep "$sweep" --out "$prefix.shard-$index" --shard "$index/$count" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
