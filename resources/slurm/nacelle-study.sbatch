#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# One shard of a Nacelle study, as one task of a Slurm job array. submit-study.sh submits it;
# by hand:
#   sbatch --array=0-(N-1) --export=ALL,STUDY=FILE,OUT=DIR,NACELLE_SIM=nacelle-sim nacelle-study.sbatch
# Task I of N runs the study's groups with index % N == I into OUT/shard-I (resumable: a task
# run again, after a preemption say, skips the cells it already wrote).
#SBATCH --job-name=nacelle-study
#SBATCH --cpus-per-task=1
set -eu
: "${STUDY:?STUDY=the study file}"
: "${OUT:?OUT=the result folder}"
: "${SLURM_ARRAY_TASK_ID:?run it as a job array (sbatch --array=0-N)}"
sim=${NACELLE_SIM:-nacelle-sim}
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}
exec "$sim" study "$STUDY" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
  --shard "$SLURM_ARRAY_TASK_ID/$count" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
