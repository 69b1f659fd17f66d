#!/bin/sh
# SPDX-License-Identifier: GPL-3.0-or-later
# The console as an operator runs it, under load, beside nacelle-rt alone: see
# console_load_bench.py. Run as root (nacelle-rt's SCHED_FIFO and cyclictest need it):
#   sudo tests/bench/console_load_bench.sh build/default 30
set -eu
exec python3 "$(dirname "$0")/console_load_bench.py" "${1:-build/default}" "${2:-30}"
