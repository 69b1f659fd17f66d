#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a Nacelle study on a Slurm cluster: a job array of N shards, then a job that merges
# them into OUT/merged once every shard succeeded (afterok), checked cell by cell.
#   submit-study.sh STUDY OUT N [sbatch options…]      e.g. submit-study.sh ws.yaml /scratch/ws 32 -p short
# Prints the array's and the merge's job ids. Watch with `squeue -u $USER`; the result is
# OUT/merged/cells.csv and summary.json. nacelle-sim is taken from PATH, or from $NACELLE_SIM.
set -eu
if [ $# -lt 3 ]; then
  echo "usage: submit-study.sh STUDY OUT N [sbatch options...]" >&2
  exit 2
fi
study=$(realpath "$1")
out=$2
shards=$3
shift 3
case $shards in
  ''|*[!0-9]*) echo "submit-study.sh: N must be a whole number of shards, got '$shards'" >&2; exit 2 ;;
esac
if [ "$shards" -lt 1 ]; then echo "submit-study.sh: N must be at least 1" >&2; exit 2; fi
[ -r "$study" ] || { echo "submit-study.sh: cannot read the study file '$1'" >&2; exit 2; }
sim=${NACELLE_SIM:-$(command -v nacelle-sim || true)}
[ -n "$sim" ] || { echo "submit-study.sh: nacelle-sim is not in PATH (set NACELLE_SIM)" >&2; exit 2; }
mkdir -p "$out"
out=$(realpath "$out")
here=$(dirname "$(realpath "$0")")
# Each attempt's log is kept: %A is the job id, so a resubmitted shard writes a log of its own.
array=$(sbatch --parsable --array=0-$((shards - 1)) --output="$out/shard-%a.%A.log" \
  --export=ALL,STUDY="$study",OUT="$out",SHARDS="$shards",NACELLE_SIM="$sim" "$@" \
  "$here/nacelle-study.sbatch")
array=${array%%;*}
# The merge's command line, every path quoted for the shell that --wrap runs (a space in OUT
# would split it): ' becomes '\''.
quote() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
wrap="$(quote "$sim") study merge $(quote "$out/merged")"
i=0
while [ $i -lt "$shards" ]; do wrap="$wrap $(quote "$out/shard-$i")"; i=$((i + 1)); done
# A shard that fails or is cancelled makes the dependency impossible: the merge is then
# cancelled rather than left pending for ever; resubmit the shard and merge again (README).
merge=$(sbatch --parsable --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
  --job-name=nacelle-study-merge --output="$out/merge.%j.log" "$@" --wrap "$wrap")
merge=${merge%%;*}
echo "array $array ($shards shards), merge $merge: results in $out/merged"
