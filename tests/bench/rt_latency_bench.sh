#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# nacelle-rt's loop against cyclictest, side by side in one run: nacelle-rt (ARCHI at 2 kHz, or
# DexTAR at 1 kHz with ROBOT=dextar) pinned to one CPU, cyclictest at the same period and
# priority pinned to the other, and a telemetry reader polling at 60 Hz (nacelle-ctl watch)
# counting gaps. Prints one JSON object.
#
#   [ROBOT=archi|dextar] tests/bench/rt_latency_bench.sh [BUILD_DIR] [SECONDS] [PRIORITY]
#
# Run as root for SCHED_FIFO and mlockall; without, both run as normal threads (say so).
set -eu
build=${1:-build/default}
seconds=${2:-60}
priority=${3:-80}
name="bench-$$"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
command -v cyclictest >/dev/null || { echo "rt_latency_bench: cyclictest missing (Debian package rt-tests)" >&2; exit 2; }
cpus=$(nproc)
rt_cpu=${RT_CPU:-0}
cyclic_cpu=${CYCLIC_CPU:-$((cpus > 1 ? 1 : 0))}
robot=${ROBOT:-archi}
case "$robot" in
  archi) rate=2000 ;;
  dextar) rate=1000 ;;
  *) echo "rt_latency_bench: ROBOT must be archi or dextar" >&2; exit 2 ;;
esac

"$build/app/nacelle-rt" --robot "$robot" --name "$name" --priority "$priority" --cpu "$rt_cpu" \
  --stats-json "$work/rt.json" 2>"$work/rt.log" &
rt_pid=$!
for _ in $(seq 100); do "$build/app/nacelle-ctl" --name "$name" status >/dev/null 2>&1 && break; sleep 0.05; done

loops=$((seconds * rate))
cyclictest -q -i $((1000000 / rate)) -l "$loops" -p "$priority" -a "$cyclic_cpu" -m -h 2000 >"$work/cyclictest.txt" 2>&1 &
cyclic_pid=$!
"$build/app/nacelle-ctl" --name "$name" --json watch --duration "$((seconds - 2))" >"$work/watch.json" || true
wait "$cyclic_pid"
kill -INT "$rt_pid"
wait "$rt_pid"

# cyclictest's histogram: "latency_us count" rows; percentiles from the cumulative counts.
percentiles=$(awk '
  /^[0-9]/ { n[$1+0] = $2; total += $2 }
  /Max Latencies/ { max = $4 + 0 }
  END {
    seen = 0; p50 = -1; p99 = -1
    for (us = 0; us < 2000; us++) {
      seen += n[us]
      if (p50 < 0 && seen >= total * 0.50) p50 = us
      if (p99 < 0 && seen >= total * 0.99) p99 = us
    }
    printf "{\"p50\": %d, \"p99\": %d, \"max\": %d, \"samples\": %d}", p50, p99, max, total
  }' "$work/cyclictest.txt")
gaps=$(sed -n 's/.*"gaps":\([0-9]*\).*/\1/p' "$work/watch.json")
samples=$(sed -n 's/.*"samples":\([0-9]*\).*/\1/p' "$work/watch.json")
printf '{"robot": "%s", "seconds": %s, "priority": %s, "nacelle_rt": %s, "cyclictest_us": %s, "reader_60hz": {"samples": %s, "gaps": %s}}\n' \
  "$robot" "$seconds" "$priority" "$(tr -d '\n' <"$work/rt.json")" "$percentiles" "${samples:-0}" "${gaps:-null}"
grep -E "refused|warn" "$work/rt.log" >&2 || true
