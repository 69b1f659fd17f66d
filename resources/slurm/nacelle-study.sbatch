#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# One shard of a Nacelle study, as one task of a Slurm job array. submit-study.sh submits it;
# by hand, or to run shard I again after it failed or was preempted (it resumes, skipping the
# cells it wrote):
#   sbatch --array=I --export=ALL,STUDY=FILE,OUT=DIR,SHARDS=N,NACELLE_SIM=nacelle-sim nacelle-study.sbatch
# Task I runs the study's groups with index % N == I into OUT/shard-I. N is SHARDS, the study's
# shard count, never the array's size: a resubmitted task is an array of one.
#SBATCH --job-name=nacelle-study
#SBATCH --cpus-per-task=1
set -eu
: "${STUDY:?STUDY=the study file}"
: "${OUT:?OUT=the result folder}"
: "${SHARDS:?SHARDS=N, the number of shards the study was split into (submit-study.sh sets it)}"
: "${SLURM_ARRAY_TASK_ID:?run it as a job array (sbatch --array=I)}"
case $SHARDS in
  ''|*[!0-9]*) echo "nacelle-study.sbatch: SHARDS must be a whole number, got '$SHARDS'" >&2; exit 2 ;;
esac
if [ "$SLURM_ARRAY_TASK_ID" -ge "$SHARDS" ]; then
  echo "nacelle-study.sbatch: task $SLURM_ARRAY_TASK_ID is not a shard of $SHARDS (0 to $((SHARDS - 1)))" >&2
  exit 2
fi
sim=${NACELLE_SIM:-nacelle-sim}
exec "$sim" study "$STUDY" --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
  --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
