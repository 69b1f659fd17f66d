#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The machine's timing in its two hosts, in the same minute: nacelle-rt's own loop and the
# nacelle component in a HAL thread (nacelle-hal with archi-sim.hal, LINUXCNC_FORCE_REALTIME=1),
# both running ARCHI at 2 kHz, holding, enabled, twice each, alternating. Per run: what
# scheduling the thread got, wake-up latency p50 / p99 / max, overruns per 10 000 cycles.
# usage (as root, LinuxCNC installed): tests/bench/hal_timing_bench.sh BUILD_DIR [SECONDS]
set -eu
build=$(cd "$1" && pwd)
seconds=${2:-20}
src=$(cd "$(dirname "$0")/../.." && pwd)
ctl="$build/app/nacelle-ctl"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

measure() {  # NAME: one status --json, after the run
  "$ctl" --name "$1" --json status >"$work/$1.json"
  python3 - "$work/$1.json" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
w, rt = s["wake_latency_us"], s["realtime"]
cycles = max(1, s["cycle"])
print(f'{sys.argv[2]:10s} sched_fifo={str(rt["sched_fifo"]).lower():5s} priority={rt.get("priority", 0):2d} '
      f'wake p50 {w["p50"]:7.1f} us  p99 {w["p99"]:8.1f} us  max {w["max"]:9.1f} us  '
      f'overruns {s["overruns"]:5d} in {cycles} cycles ({1e4 * s["overruns"] / cycles:.1f} per 10k)')
PY
}

standalone() {
  "$build/app/nacelle-rt" --name bench-rt 2>"$work/rt.log" &
  pid=$!
  sleep 1
  "$ctl" --name bench-rt enable >/dev/null
  sleep "$seconds"
  measure bench-rt nacelle-rt
  kill -TERM "$pid"; wait "$pid" || true
}

in_hal() {
  LINUXCNC_FORCE_REALTIME=1 "$build/app/hal/nacelle-hal" --name bench-hal \
    "$src/resources/hal/archi-sim.hal" 2>"$work/hal.log" &
  pid=$!
  for _ in $(seq 100); do grep -q "another shell" "$work/hal.log" 2>/dev/null && break; sleep 0.1; done
  "$ctl" --name bench-hal enable >/dev/null
  sleep "$seconds"
  measure bench-hal "HAL thread"
  grep -o "NOT REAL TIME[^;]*\|real time: [^;]*" "$work/hal.log" | head -1 | sed 's/^/           nacelle-hal: /'
  kill -TERM "$pid"; wait "$pid" || true
}

standalone; in_hal; standalone; in_hal
