#!/usr/bin/env python3
"""The table of scripts/bench: reads OUT/benchmarks.json (Google Benchmark), the probe reports
OUT/report_*.yaml (LatencyProbeNodelet, one per pipeline run) and OUT/timer_floor.yaml
(timer_floor: the machine's own missed deadlines), prints one Markdown table of every figure,
then the line
  latency_p99_us: X deadline_miss_pct: Y manager_cpu_pct: Z
usage: bench_table.py OUT   (scripts/bench runs it on build/release/bench)"""
import json
import math
import os
import subprocess
import sys

import yaml

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def machine(out):
    model = "unknown CPU"
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    end = " ".join(open("/proc/loadavg").read().split()[:3])
    start_file = os.path.join(out, "loadavg_start")
    start = open(start_file).read().strip() if os.path.exists(start_file) else "n/a"
    return "%s, %d cores; load average (1, 5, 15 min) at the start %s, at the end %s" % (
        model, os.cpu_count() or 0, start, end)


def fmt(x, digits=1):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return "%.*f" % (digits, x)


def main(out):
    rows = []  # (figure, value / one manager, one manager cycling on joint states, separate processes)
    bench = {}
    path = os.path.join(out, "benchmarks.json")
    if os.path.exists(path):
        for b in json.load(open(path))["benchmarks"]:
            if b.get("run_type", "iteration") == "iteration" and "error_occurred" not in b:
                bench[b["name"]] = b

    # CPU time of the benchmark thread per call: what the code costs. The wall time next to it
    # also counts the time the thread waited for a core (a loaded machine).
    def ns(name, key="cpu_time"):
        b = bench.get(name)
        return None if b is None else b[key] * UNIT_NS[b.get("time_unit", "ns")]

    def us_row(figure, name):
        t = ns(name)
        if t is not None:
            rows.append((figure, fmt(t / 1e3, 2) + " µs", fmt(ns(name, "real_time") / 1e3, 2) + " µs", ""))

    if bench:
        rows.append(("**Google Benchmark, per call**", "**CPU time**", "**wall time**", ""))

    for posture in ("rest", "near"):
        name = "BM_SelfDistance/" + posture
        if name in bench:
            b = bench[name]
            narrow = ns("BM_SelfDistanceNarrowPhase/" + posture)
            us_row("%s (FK + self distance cycle)" % name, name)
            rows.append(("  narrow-phase calls per cycle (coarse + fine)",
                         "%d (%d + %d)" % (b["narrow_phase_calls"], b["coarse_calls"], b["fine_calls"]), "", ""))
            if narrow:
                rows.append(("  cycle / sum of its narrow-phase calls", fmt(ns(name) / narrow, 2) + "x",
                             fmt(ns(name, "real_time") / ns("BM_SelfDistanceNarrowPhase/" + posture, "real_time"), 2) + "x",
                             ""))
    for figure, name in (("BM_FclCapsulePair (fcl::distance, one capsule pair)", "BM_FclCapsulePair"),
                         ("BM_ClosedFormCapsulePair (segment_distance.h)", "BM_ClosedFormCapsulePair")):
        t = ns(name)
        if t is not None:
            rows.append((figure, fmt(t, 0) + " ns", fmt(ns(name, "real_time"), 0) + " ns", ""))
    pushing = bench.get("BM_AvoidanceStep", {}).get("pushing_pairs")
    us_row("BM_AvoidanceStep (eqs. 5-10, %s in the yellow zone pushing)"
           % ("? pairs" if pushing is None else "%d pair%s" % (pushing, "" if pushing == 1 else "s")),
           "BM_AvoidanceStep")
    us_row("BM_ControlStep/0 (eqs. 1-4, both targets reachable)", "BM_ControlStep/0")
    us_row("BM_ControlStep/1 (walking)", "BM_ControlStep/1")
    us_row("BM_ForwardKinematics (every link)", "BM_ForwardKinematics")
    us_row("BM_Kinematics (FK + 2 effector + 2 closest-point Jacobians)", "BM_Kinematics")

    # The pipeline runs of scripts/bench, in its order: (report name, column heading).
    modes = (("default", "**bringup.launch as it ships**"),
             ("manager_queues", "**the same, the cycle on the manager's threads**"),
             ("normal_scheduling", "**run 1 at normal scheduling, pinned**"),
             ("unpinned", "**normal scheduling, not pinned**"),
             ("timer", "**normal scheduling, not pinned, on the timer**"),
             ("standalone", "**separate processes (TCPROS)**"),
             ("obstacles", "**run 1 with 10 external obstacles**"))
    reports = {}
    for mode, _ in modes:
        p = os.path.join(out, "report_%s.yaml" % mode)
        if os.path.exists(p):
            reports[mode] = yaml.safe_load(open(p))
    columns = [(mode, heading) for mode, heading in modes if mode in reports]

    def both(figure, get, digits=1, unit=""):
        def one(r):
            try:
                v = get(r)
            except (KeyError, TypeError):
                return "" if not r else "n/a"
            return (fmt(v, digits) if isinstance(v, float) else str(v)) + unit
        rows.append((figure,) + tuple(one(reports[mode]) for mode, _ in columns))

    if columns:
        rows.append(("**pipeline at the control rate**",) + tuple(heading for _, heading in columns))
        both("measurement window", lambda r: r["window_s"], 1, " s")
        for topic, what in (("joint_center", "avoidance output (joint_center)"), ("joint_command", "joint_command")):
            for key in ("p50", "p99", "max"):
                both("joint state -> %s, %s" % (what, key), lambda r, t=topic, k=key: float(r[t]["latency_us"][k]),
                     0, " µs")
        tolerance = reports[columns[0][0]].get("deadline_tolerance", 1.5)
        both("missed control deadlines (joint_command gap > %s periods)" % tolerance,
             lambda r: "%d of %.0f (%.3f %%)" % (r["joint_command"]["deadline_missed"],
                                                 r["joint_command"]["control_periods"],
                                                 r["joint_command"]["deadline_miss_pct"]))
        both("  largest joint_command gap", lambda r: float(r["joint_command"]["largest_gap_us"]), 0, " µs")
        stall = reports[columns[0][0]]["joint_command"].get("stall_tolerance", "n/a")
        both("  of them in stalls (gaps > %s periods)" % stall,
             lambda r: "%d in %d stalls" % (r["joint_command"]["deadline_missed_in_stalls"],
                                            r["joint_command"]["stalls"]))
        both("joint states no command was computed from", lambda r: r["joint_command"]["joint_states_without_command"])
        both("commands computed again from the previous joint state", lambda r: r["joint_command"]["repeated_stamps"])
        both("CPU, % of one core (manager / sum of the 4 processes)", lambda r: float(r["cpu"]["pct_of_one_core"]), 1, " %")
        both("zero-copy: received messages that are the published object",
             lambda r: ", ".join("%s %d/%d" % (t, r[t]["zero_copy"], r[t]["received"])
                                 for t in ("joint_center", "joint_command")))
    floor_file = os.path.join(out, "timer_floor.yaml")
    if os.path.exists(floor_file):
        floor = yaml.safe_load(open(floor_file))
        rows.append(("**timer floor: an empty %.0f Hz loop on the summary run's CPU and scheduling (timer_floor)**"
                     % floor["rate_hz"], "**value**"))
        rows.append(("missed deadlines (wake-up gap > %s periods)" % floor["deadline_tolerance"],
                     "%d of %d (%.3f %%)" % (floor["deadline_missed"], floor["cycles"], floor["deadline_miss_pct"])))
        rows.append(("  of them in stalls (gaps > %s periods)" % floor["stall_tolerance"],
                     "%d in %d stalls" % (floor["deadline_missed_in_stalls"], floor["stalls"])))
        rows.append(("  largest wake-up gap", fmt(float(floor["largest_gap_us"]), 0) + " µs"))
        lateness = floor["lateness_us"]
        rows.append(("wake-up lateness p50 / p99 / max", "%s / %s / %s µs" % tuple(
            fmt(float(lateness[k]), 0) for k in ("p50", "p99", "max"))))
    width = max([len(r) for r in rows] + [2])
    rows = [tuple(r) + ("",) * (width - len(r)) for r in rows]

    print()
    print("Machine: " + machine(out))
    print()
    print("| figure | value |" + " |" * (width - 2))
    print("|" + " --- |" * width)
    for row in rows:
        print("| %s |" % " | ".join(row))
    print()
    # The summary line: bringup.launch as a user runs it.
    summary = "default"
    try:
        r = reports[summary]
        jc = r["joint_command"]
        print("summary line from: %s" % dict(modes)[summary].strip("*"))
        print("latency_p99_us: %s deadline_miss_pct: %s manager_cpu_pct: %s"
              % (fmt(float(jc["latency_us"]["p99"]), 0), fmt(float(jc["deadline_miss_pct"]), 3),
                 fmt(float(r["cpu"]["pct_of_one_core"]), 1)))
    except (KeyError, TypeError):
        print("latency_p99_us: n/a deadline_miss_pct: n/a manager_cpu_pct: n/a")
        return 1
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if len(sys.argv) == 2 else 2)
    sys.exit(main(sys.argv[1]))
