#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The operator's real configuration under load, measured from outside the programs.

Phase 1, the RT alone: nacelle-rt (its defaults: SCHED_FIFO 80 on the last CPU) loops the
paper's move, cyclictest on the same period beside it. Then the console as a user starts it
(under Xvfb, it starts its own nacelle-rt), every plot live: phase 2, idle: the robot enabled
and at rest (holding, encoder noise in the plots); phase 3, moving: the paper's move looped,
E-STOP clicked with xdotool during moves. For each console phase: the console's CPU (the
whole process, and its GUI thread) and its nacelle-rt's, in fractions of one core, fps and the
GUI event loop's latency p99 (from the console's own --stats-json, written once a second: a
phase is the difference of two of its files), checked against the budget below. Also the
click-to-e-stop latency (from just before the click to the RT cycle that engaged it,
CLOCK_MONOTONIC on both sides; includes starting xdotool, so it is an upper bound), and the
RT's overruns and wake-up p99 in each phase, with cyclictest's p99. Prints one JSON object,
then one line per target ("PASS"/"FAIL"); exits 1 if a target fails.

  sudo tests/bench/console_load_bench.sh build/default 30
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

BUILD = sys.argv[1] if len(sys.argv) > 1 else "build/default"
SECONDS = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
CLICKS = 8
APP = os.path.join(BUILD, "app")
CTL = os.path.join(APP, "nacelle-ctl")
TICK = os.sysconf("SC_CLK_TCK")
LAST_CPU = os.cpu_count() - 1


def ctl(name, *args, json_out=False):
    cmd = [CTL, "--name", name] + (["--json"] if json_out else []) + list(args)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if json_out:
        return json.loads(r.stdout) if r.returncode == 0 and r.stdout.strip() else None
    return r.returncode


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK  # utime + stime


def wait_rt(name, timeout=10.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        s = ctl(name, "status", json_out=True)
        if s is not None:
            return s
        time.sleep(0.05)
    raise SystemExit(f"console_load_bench: nacelle-rt '{name}' did not come up")


def cyclictest(seconds, workdir, tag):
    """cyclictest on the CPU nacelle-rt uses, at its period, beside it: the machine's own floor."""
    if shutil.which("cyclictest") is None:
        return None
    out = os.path.join(workdir, f"cyclictest-{tag}.txt")
    loops = int(seconds * 2000)
    p = subprocess.Popen(["cyclictest", "-q", "-i", "500", "-l", str(loops), "-p", "79", "-a",
                          str(LAST_CPU), "-m", "-h", "20000"], stdout=open(out, "w"),
                         stderr=subprocess.STDOUT)
    return p, out


def cyclictest_p99(out):
    counts = []
    for line in open(out):
        m = re.match(r"^(\d+)\s+(\d+)", line)
        if m:
            counts.append((int(m.group(1)), int(m.group(2))))
    total = sum(c for _, c in counts)
    seen = 0
    for us, c in counts:
        seen += c
        if total and seen >= 0.99 * total:
            return us
    return None


def loop_moves(name, stop, on_move=None):
    """Runs the paper's move there and back until `stop` is set; `on_move(name)` mid-move."""
    ctl(name, "enable")
    forward = True
    while not stop.is_set():
        preset = "archi-paper" if forward else "archi-paper-return"
        p = subprocess.Popen([CTL, "--name", name, "preset", preset], stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
        if on_move is not None:
            on_move(name)
        p.wait()
        forward = not forward


def rt_figures(status, before):
    return {
        "cycles": status["cycle"] - before["cycle"],
        "overruns": status["overruns"] - before["overruns"],
        "wake_latency_us_p99": status["wake_latency_us"]["p99"],
        "lag_ms": status["realtime"]["lag_ms"],
        "realtime": status["realtime"],
    }


def phase_rt_alone(workdir, name):
    rt = subprocess.Popen([os.path.join(APP, "nacelle-rt"), "--name", name],
                          stderr=open(os.path.join(workdir, "rt-alone.log"), "w"))
    before = wait_rt(name)
    cyc = cyclictest(SECONDS, workdir, "alone")
    stop = threading.Event()
    mover = threading.Thread(target=loop_moves, args=(name, stop))
    mover.start()
    time.sleep(SECONDS)
    stop.set()
    mover.join()
    after = ctl(name, "status", json_out=True)
    rt.terminate()
    rt.wait()
    figures = rt_figures(after, before)
    if cyc:
        cyc[0].wait()
        figures["cyclictest_us_p99"] = cyclictest_p99(cyc[1])
    return figures


def child_pids(pid):
    """The processes `pid` started (the console's nacelle-rt)."""
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(c) for c in f.read().split()]
    except OSError:
        return []


def gui_thread_cpu_seconds(pid):
    """The main thread's CPU time: the GUI thread, whose id is the process's."""
    with open(f"/proc/{pid}/task/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICK


def read_stats(stats):
    """The console's running totals (written once a second, renamed whole)."""
    for _ in range(100):
        try:
            with open(stats) as f:
                return json.load(f)
        except (OSError, ValueError):
            time.sleep(0.02)
    raise SystemExit(f"console_load_bench: no statistics in {stats}")


def fresh_stats(stats):
    """The next file the console writes, so a phase starts and ends on a fresh one."""
    seen = read_stats(stats)["seconds"]
    while True:
        time.sleep(0.05)
        s = read_stats(stats)
        if s["seconds"] > seen:
            return s


def percentile_of_histogram(counts, bin_ms, p):
    total = sum(counts)
    seen = 0
    for i, c in enumerate(counts):
        seen += c
        if total and seen >= p * total:
            return (i + 1) * bin_ms  # the bin's upper edge: never better than measured
    return None


class Sampler:
    """CPU of the console, its GUI thread and its nacelle-rt, and the console's own figures,
    between start() and stop()."""

    def __init__(self, console_pid, rt_pid, stats):
        self.console_pid, self.rt_pid, self.stats = console_pid, rt_pid, stats

    def start(self):
        self.s0 = fresh_stats(self.stats)
        self.t0 = time.monotonic()
        self.cpu0 = cpu_seconds(self.console_pid)
        self.gui0 = gui_thread_cpu_seconds(self.console_pid)
        self.rt0 = cpu_seconds(self.rt_pid) if self.rt_pid else None

    def stop(self):
        s1 = fresh_stats(self.stats)
        wall = time.monotonic() - self.t0
        s0 = self.s0
        seconds = s1["seconds"] - s0["seconds"]
        counts = [b - a for a, b in zip(s0["event_loop_latency_histogram"],
                                        s1["event_loop_latency_histogram"])]
        bin_ms = s1["event_loop_latency_bin_ms"]
        figures = {
            "seconds": round(wall, 1),
            "console_cpu_of_a_core": round((cpu_seconds(self.console_pid) - self.cpu0) / wall, 3),
            "gui_thread_cpu_of_a_core": round(
                (gui_thread_cpu_seconds(self.console_pid) - self.gui0) / wall, 3),
            "fps": round((s1["frames"] - s0["frames"]) / seconds, 1),
            "event_loop_latency_ms_p50": percentile_of_histogram(counts, bin_ms, 0.50),
            "event_loop_latency_ms_p99": percentile_of_histogram(counts, bin_ms, 0.99),
        }
        if self.rt_pid:
            figures["nacelle_rt_cpu_of_a_core"] = round((cpu_seconds(self.rt_pid) - self.rt0) / wall, 3)
        return figures


# The console's budget on the slowest machine of its kind (issue 22): fractions of one core.
TARGETS = [
    ("idle", "console_cpu_of_a_core", "<=", 0.05),
    ("idle", "fps", ">=", 30.0),
    ("idle", "event_loop_latency_ms_p99", "<=", 10.0),
    ("moving", "console_cpu_of_a_core", "<=", 0.25),
    ("moving", "fps", ">=", 30.0),
    ("moving", "event_loop_latency_ms_p99", "<=", 10.0),
]


def phase_console(workdir, display, name):
    env = dict(os.environ, DISPLAY=display, XDG_CONFIG_HOME=os.path.join(workdir, "config"))
    stats = os.path.join(workdir, "console.json")
    console = subprocess.Popen([os.path.join(APP, "nacelle"), "--name", name, "--stats-json",
                                stats], env=env,
                               stderr=open(os.path.join(workdir, "console.log"), "w"))
    before = wait_rt(name)
    time.sleep(2.0)  # the window up, the E-STOP's position written
    x, y = open(stats + ".estop").read().split()
    rt_pid = next(iter(child_pids(console.pid)), None)
    sampler = Sampler(console.pid, rt_pid, stats)

    # Idle: enabled and holding, every plot live, nothing moving.
    ctl(name, "enable")
    time.sleep(2.0)
    sampler.start()
    time.sleep(SECONDS)
    idle = sampler.stop()

    # Moving: the paper's move there and back, E-STOP clicks mid-move.
    cyc = cyclictest(SECONDS, workdir, "console")
    latencies = []
    clicks_left = [CLICKS]
    start = time.monotonic()

    def click_mid_move(n):
        # One click on the E-STOP every few moves, spread over the run, 0.2 s into the move.
        if clicks_left[0] == 0 or time.monotonic() - start < (CLICKS - clicks_left[0]) * SECONDS / (CLICKS + 1):
            return
        time.sleep(0.2)
        t0 = time.monotonic_ns()
        subprocess.run(["xdotool", "mousemove", x, y, "click", "1"], env=env)
        for _ in range(200):
            s = ctl(n, "status", json_out=True)
            if s and s["state"] == "e-stop" and s["estop_ns"] > 0:
                latencies.append((s["estop_ns"] - t0) / 1e6)
                break
            time.sleep(0.005)
        clicks_left[0] -= 1
        ctl(n, "reset")
        ctl(n, "enable")

    stop = threading.Event()
    mover = threading.Thread(target=loop_moves, args=(name, stop, click_mid_move))
    sampler.start()
    mover.start()
    time.sleep(SECONDS)
    moving = sampler.stop()
    stop.set()
    mover.join()
    after = ctl(name, "status", json_out=True)
    console.terminate()  # as Quit: its nacelle-rt stops and exits too
    console.wait()
    gui = json.load(open(stats))
    figures = {
        "idle": idle,
        "moving": moving,
        "whole_session": {
            "fps": round(gui["fps"], 1),
            "gui_thread_busy": round(gui["gui_thread_busy"], 3),
            "event_loop_latency_ms_p99": round(gui["event_loop_latency_ms_p99"], 2),
        },
        "click_to_estop_ms": sorted(round(v, 2) for v in latencies),
        "rt": rt_figures(after, before),
    }
    # What starting xdotool itself costs, inside every click figure above.
    starts = []
    for _ in range(5):
        t = time.monotonic_ns()
        subprocess.run(["xdotool", "getmouselocation"], env=env, capture_output=True)
        starts.append((time.monotonic_ns() - t) / 1e6)
    figures["xdotool_start_ms_median"] = round(sorted(starts)[2], 2)
    if latencies:
        ordered = sorted(latencies)
        figures["click_to_estop_ms_p50"] = round(ordered[len(ordered) // 2], 2)
        figures["click_to_estop_ms_max"] = round(ordered[-1], 2)
    if cyc:
        cyc[0].wait()
        figures["rt"]["cyclictest_us_p99"] = cyclictest_p99(cyc[1])
    return figures


def free_display():
    """An X display number nobody holds: benches and consoles of others run beside this one."""
    for n in range(87, 200):
        if not os.path.exists(f"/tmp/.X{n}-lock") and not os.path.exists(f"/tmp/.X11-unix/X{n}"):
            return f":{n}"
    raise SystemExit("console_load_bench: no free X display")


def main():
    for tool in ("xdotool", "Xvfb"):
        if shutil.which(tool) is None:
            raise SystemExit(f"console_load_bench: {tool} missing (run .ci/install-deps)")
    workdir = tempfile.mkdtemp(prefix="nacelle-bench-")
    display = free_display()
    tag = f"bench-{os.getpid()}"  # names of our own: another engineer's RTs stay untouched
    xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1920x1080x24"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    try:
        alone = phase_rt_alone(workdir, f"{tag}-alone")
        console = phase_console(workdir, display, f"{tag}-console")
    finally:
        xvfb.terminate()
    result = {"seconds": SECONDS, "cpus": os.cpu_count(), "rt_alone": alone, "console": console}
    if alone["overruns"] is not None and alone["cycles"]:
        result["overrun_ratio_console_vs_alone"] = (
            (console["rt"]["overruns"] / max(1, console["rt"]["cycles"])) /
            max(1e-9, alone["overruns"] / alone["cycles"]) if alone["overruns"] else None)
    print(json.dumps(result))
    failed = False
    for phase, key, op, limit in TARGETS:
        value = console[phase][key]
        ok = value is not None and (value <= limit if op == "<=" else value >= limit)
        failed |= not ok
        print(f"{'PASS' if ok else 'FAIL'} {phase:6} {key} {value} (target {op} {limit})")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
