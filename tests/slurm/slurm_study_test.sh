#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The Slurm path of a study against a real single-node Slurm: munged, slurmctld and slurmd on
# this machine (own ports, own state, own munge key, all under a temporary folder), started and
# stopped here. resources/slurm/submit-study.sh runs a study as a 3-shard job array plus its
# merge job; the merged result must be, byte for byte, the single run's.
# Usage: slurm_study_test.sh SOURCE BUILD. Exit 77 (skipped) where Slurm cannot run.
set -eu
source_dir=$1
build_dir=$2
sim="$build_dir/app/nacelle-sim"
for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null 2>&1 || { echo "skipped: $tool is not installed (slurmctld slurmd slurm-client munge)"; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "skipped: starting munged and slurmd needs root"; exit 77; }
id munge >/dev/null 2>&1 || { echo "skipped: no munge user"; exit 77; }

work=$(mktemp -d /tmp/nacelle-slurm-XXXXXX)
chmod 755 "$work"
stop() {
  for pid_file in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -f "$pid_file" ] && kill "$(cat "$pid_file")" 2>/dev/null || true
  done
  sleep 0.5
  rm -rf "$work"
}
trap stop EXIT
fail() { echo "FAIL: $*"; for f in "$work"/log/*.log "$work"/run/*.log; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; }; done; exit 1; }

# munge: a key and a socket of our own.
install -d -o munge -g munge -m 0711 "$work/munge"  # munged wants its socket reachable
dd if=/dev/urandom bs=1 count=1024 of="$work/munge/munge.key" 2>/dev/null
chown munge:munge "$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
su -s /bin/sh munge -c "munged --socket=$socket --key-file=$work/munge/munge.key \
  --pid-file=$work/munge/munged.pid --log-file=$work/munge/munged.log \
  --seed-file=$work/munge/munged.seed" || fail "munged did not start"

# Slurm: one node, this machine, on ports no other Slurm uses.
mkdir -p "$work/state" "$work/spool" "$work/log"
host=$(hostname -s)
port=$((46000 + $$ % 1000 * 2))
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=nacelle-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=nacelle Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
i=0
until sinfo -h -o %T 2>/dev/null | grep -q idle; do
  i=$((i + 1))
  [ $i -lt 100 ] || fail "the node never became idle: $(sinfo 2>&1)"
  sleep 0.1
done

# A small study: 3 × 2 goals at two θ, three strategies (12 groups, 36 cells).
cat >"$work/study.yaml" <<STUDY
format: nacelle-study
version: 1
robot: archi
seed: 5
moves:
  start: [1.1, -0.6, 0]
  grid:
    x: {from: 1.05, to: 1.15, count: 3}
    y: {from: -0.62, to: -0.58, count: 2}
    theta: [0, 0.2]
durations: [0.2]
STUDY
"$sim" study "$work/study.yaml" --out "$work/single" --quiet 2>/dev/null || fail "the single run failed"
# OUT with a space in it: every path of the merge's command line is quoted.
run="$work/the run"
NACELLE_SIM="$sim" "$source_dir/resources/slurm/submit-study.sh" "$work/study.yaml" "$run" 3 \
  || fail "submit-study.sh failed"
wait_idle() {
  i=0
  until [ -z "$(squeue -h 2>/dev/null)" ]; do
    i=$((i + 1))
    [ $i -lt 600 ] || fail "the jobs did not finish in 60 s: $(squeue 2>&1)"
    sleep 0.1
  done
}
wait_idle
[ -f "$run/merged/summary.json" ] || fail "no merge: $(cat "$run"/merge.*.log 2>&1)"
cmp "$work/single/cells.csv" "$run/merged/cells.csv" || fail "merged cells.csv differs from one run"
cmp "$work/single/summary.json" "$run/merged/summary.json" || fail "merged summary.json differs"
for shard in 0 1 2; do
  [ -s "$run/shard-$shard/cells.csv" ] || fail "shard $shard wrote nothing"
done
# A lost shard run again by hand, as the README says (an array of one task: its shard count
# comes from SHARDS, not the array's size), into its own log beside the first attempt's.
rm -rf "$run/shard-1"
sbatch --array=1 --output="$run/shard-%a.%A.log" \
  --export=ALL,STUDY="$work/study.yaml",OUT="$run",SHARDS=3,NACELLE_SIM="$sim" \
  "$source_dir/resources/slurm/nacelle-study.sbatch" >/dev/null || fail "the resubmit failed"
wait_idle
cmp "$work/single/cells.csv" "$run/shard-1/cells.csv" >/dev/null 2>&1 && fail "shard 1 ran the whole study"
"$sim" study merge "$work/merged-again" "$run/shard-0" "$run/shard-1" "$run/shard-2" 2>/dev/null \
  || fail "the merge after the resubmit failed"
cmp "$work/single/cells.csv" "$work/merged-again/cells.csv" || fail "the resubmitted shard differs"
[ "$(ls "$run"/shard-1.*.log | wc -l)" -eq 2 ] || fail "shard 1's first log was overwritten: $(ls "$run")"
# A task cancelled before it ran: the merge's dependency can then never be met, and Slurm
# cancels the merge (--kill-on-invalid-dep) instead of leaving it pending for ever; the shard
# resubmitted alone and merged by hand equals the single run. Submitted held, so that the task
# is cancelled before it starts whatever the node's speed.
run2="$work/a cancelled run"
ids=$(NACELLE_SIM="$sim" "$source_dir/resources/slurm/submit-study.sh" "$work/study.yaml" "$run2" 3 \
  --hold) || fail "the held submit failed"
array=$(printf '%s\n' "$ids" | sed -n 's/^array \([0-9]*\) .*/\1/p')
merge=$(printf '%s\n' "$ids" | sed -n 's/.* merge \([0-9]*\):.*/\1/p')
[ -n "$array" ] && [ -n "$merge" ] || fail "no job ids in: $ids"
scancel "${array}_1" || fail "scancel of task 1 failed"
scontrol release "$array" >/dev/null 2>&1 || fail "the array's release failed"
scontrol release "$merge" >/dev/null 2>&1 || true  # cancelled already, or released here
wait_idle  # fails if the merge stays pending (DependencyNeverSatisfied)
[ -e "$run2/merged/summary.json" ] && fail "the merge ran although shard 1 was cancelled"
[ -s "$run2/shard-0/cells.csv" ] && [ -s "$run2/shard-2/cells.csv" ] || fail "shards 0 and 2 did not run"
[ -e "$run2/shard-1/cells.csv" ] && fail "the cancelled shard 1 ran"
sbatch --array=1 --output="$run2/shard-%a.%A.log" \
  --export=ALL,STUDY="$work/study.yaml",OUT="$run2",SHARDS=3,NACELLE_SIM="$sim" \
  "$source_dir/resources/slurm/nacelle-study.sbatch" >/dev/null || fail "the cancelled shard's resubmit failed"
wait_idle
"$sim" study merge "$run2/merged" "$run2/shard-0" "$run2/shard-1" "$run2/shard-2" 2>/dev/null \
  || fail "the merge after the cancelled shard's resubmit failed"
cmp "$work/single/cells.csv" "$run2/merged/cells.csv" || fail "the merge after a cancel differs"
echo "3 Slurm shards merged = one run, byte for byte ($(($(wc -l <"$work/single/cells.csv") - 1)) cells); a shard resubmitted alone, and a cancelled one, too"
