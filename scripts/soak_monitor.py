#!/usr/bin/env python3
"""The measuring side of scripts/soak (docs/robustness.md): watches a running soak pipeline for --minutes.

Every --sample s: VmRSS and VmHWM of the nodelet manager (/proc/PID/status; the PID asked from
the node over its XML-RPC API, getPid), the machine's 1-minute load average. All the time: every
ERROR and FATAL on /rosout_agg (any node), the probe's window reports (LatencyProbeNodelet with
~repeat: joint state -> joint command latency per window), the targets sca_experiment finished
(its log, --experiment-log). At the end: one table (a row per latency window), CSV files in
--out, and the last line

  soak_minutes: M rss_start_kib: A rss_end_kib: B rss_growth_kib_per_h: G errors: E
  latency_p99_us_first: X latency_p99_us_last: Y hwm_end_kib: H targets: T red_zone_entries: R
  load1_mean: L

Memory growth: after the warm-up (--warmup-minutes, default 20 % of the run, at most 5 min:
start-up, first allocations of every code path, allocator arenas), G = (B - RSS at the end of
the warm-up) / hours after the warm-up. Exit status 1 when that growth exceeds
max(--growth-floor-kib, --max-growth-kib-per-h x hours after the warm-up), when an ERROR or FATAL
was logged, when the manager or sca_experiment (--experiment-pid) stopped or when no latency window completed; else 0.
"""
import argparse
import csv
import os
import re
import sys
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
import yaml
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

RESULT_LINE = re.compile(r"^\[\s*\d+/\d+\]\s+\S+\s+\S+\s+target \([^)]*\)\s+(\S+)")


def node_pid(node, caller):
    """PID of a ROS node, or None while it is not registered."""
    try:
        uri = rosgraph.Master(caller).lookupNode(node)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(caller)
        return pid if code == 1 else None
    except Exception:  # not registered yet, or gone
        return None


def proc_status(pid):
    """(VmRSS, VmHWM) in KiB, or None when the process is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            fields = dict(line.split(":", 1) for line in f if ":" in line)
        return int(fields["VmRSS"].split()[0]), int(fields["VmHWM"].split()[0])
    except (OSError, KeyError, ValueError):
        return None


def load1():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def experiment_results(path):
    """(targets finished, red-zone entries, outcome -> count) from sca_experiment's log."""
    outcomes, red = {}, 0
    try:
        with open(path, errors="replace") as f:
            for line in f:
                m = RESULT_LINE.match(line)
                if m:
                    outcomes[m.group(1)] = outcomes.get(m.group(1), 0) + 1
                    red += "RED ZONE" in line
    except OSError:
        pass
    return sum(outcomes.values()), red, outcomes


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--minutes", type=float, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--manager", default="/sca_manager")
    ap.add_argument("--probe", default="/latency_probe")
    ap.add_argument("--experiment-log", default="")
    ap.add_argument("--experiment-pid", type=int, default=0, help="sca_experiment: must run to the end")
    ap.add_argument("--sample", type=float, default=10.0, help="s between two memory samples")
    ap.add_argument("--warmup-minutes", type=float, default=None)
    ap.add_argument("--max-growth-kib-per-h", type=float, default=1024.0)
    ap.add_argument("--growth-floor-kib", type=float, default=512.0)
    args = ap.parse_args(rospy.myargv()[1:])
    if not args.minutes > 0 or not args.sample > 0:
        ap.error("--minutes and --sample must be > 0")
    warmup_min = args.warmup_minutes if args.warmup_minutes is not None else min(5.0, 0.2 * args.minutes)
    if not 0 <= warmup_min < args.minutes:
        ap.error("--warmup-minutes must be >= 0 and < --minutes")

    rospy.init_node("soak_monitor", disable_signals=True)
    caller = rospy.get_name()
    pid = None
    deadline = time.time() + 60.0
    while pid is None and time.time() < deadline:
        pid = node_pid(args.manager, caller)
        time.sleep(0.5)
    if pid is None:
        print("[soak] FAILED: the manager %s did not come up in 60 s" % args.manager)
        return 1

    lock = threading.Lock()
    errors = []     # (t, level, node, message)
    windows = {}    # index -> (t, report)
    t0 = time.time()

    def on_log(m):
        if m.level >= Log.ERROR:
            with lock:
                errors.append((time.time() - t0, "FATAL" if m.level >= Log.FATAL else "ERROR", m.name, m.msg))

    def on_report(m):
        report = yaml.safe_load(m.data)
        with lock:
            windows.setdefault(report.get("window_index", len(windows)), (time.time() - t0, report))

    rospy.Subscriber("/rosout_agg", Log, on_log, queue_size=1000)
    rospy.Subscriber(args.probe + "/report", String, on_report, queue_size=10)

    os.makedirs(args.out, exist_ok=True)
    samples = []  # (t, rss, hwm, load1, errors, targets)
    died = experiment_stopped = False
    end = t0 + 60.0 * args.minutes
    print("[soak] manager %s PID %d; %.1f min, memory every %.0f s, warm-up %.1f min"
          % (args.manager, pid, args.minutes, args.sample, warmup_min), flush=True)
    next_sample = t0
    while True:
        now = time.time()
        if now >= next_sample:
            st = proc_status(pid)
            if st is None:
                died = True
                break
            targets = experiment_results(args.experiment_log)[0] if args.experiment_log else 0
            with lock:
                n_err = len(errors)
            samples.append((now - t0, st[0], st[1], load1(), n_err, targets))
            if args.experiment_pid and not os.path.exists("/proc/%d" % args.experiment_pid):
                experiment_stopped = True
                break
            next_sample += args.sample
            if now >= end:
                break
        time.sleep(min(0.5, max(0.0, next_sample - time.time())))

    with lock:
        errors_seen, windows_seen = list(errors), dict(windows)
    targets, red_zone, outcomes = experiment_results(args.experiment_log) if args.experiment_log else (0, 0, {})

    with open(os.path.join(args.out, "memory.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "vmrss_kib", "vmhwm_kib", "load1", "errors", "targets"])
        w.writerows(samples)
    rows = []
    for index in sorted(windows_seen):
        t, r = windows_seen[index]
        jc = r.get("joint_command", {})
        lat = jc.get("latency_us", {})
        rss = [s for s in samples if s[0] <= t]
        rows.append((index, t / 60.0, lat.get("p50"), lat.get("p99"), lat.get("max"), jc.get("deadline_miss_pct"),
                     r.get("cpu", {}).get("pct_of_one_core"), rss[-1][1] if rss else None,
                     rss[-1][2] if rss else None, rss[-1][4] if rss else None, rss[-1][3] if rss else None))
    with open(os.path.join(args.out, "windows.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["window", "t_min", "p50_us", "p99_us", "max_us", "deadline_miss_pct", "cpu_pct", "vmrss_kib",
                    "vmhwm_kib", "errors", "load1"])
        w.writerows(rows)
    with open(os.path.join(args.out, "errors.txt"), "w") as f:
        for t, level, node, msg in errors_seen:
            f.write("%.1f s %s [%s] %s\n" % (t, level, node, msg))

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    print("\n%6s %7s %9s %9s %9s %8s %7s %10s %10s %6s %6s" % (
        "window", "t_min", "p50_us", "p99_us", "max_us", "miss_%", "cpu_%", "rss_kib", "hwm_kib", "errors", "load1"))
    for row in rows:
        print("%6d %7s %9s %9s %9s %8s %7s %10s %10s %6s %6s" % (
            row[0], fmt(row[1], ".1f"), fmt(row[2], ".0f"), fmt(row[3], ".0f"), fmt(row[4], ".0f"),
            fmt(row[5], ".3f"), fmt(row[6], ".1f"), fmt(row[7], "d"), fmt(row[8], "d"), fmt(row[9], "d"),
            fmt(row[10], ".2f")))
    for t, level, node, msg in errors_seen[:10]:
        print("[soak] %s at %.1f s from %s: %s" % (level, t, node, msg))
    if len(errors_seen) > 10:
        print("[soak] ... %d more (all in %s)" % (len(errors_seen) - 10, os.path.join(args.out, "errors.txt")))
    print("[soak] targets by outcome: %s" % (", ".join("%s %d" % kv for kv in sorted(outcomes.items())) or "none"))

    if not samples:
        print("[soak] FAILED: the manager (PID %d) was gone before the first sample" % pid)
        return 1
    status = 0
    warm = [s for s in samples if s[0] >= 60.0 * warmup_min]
    rss_start, rss_end = samples[0][1], samples[-1][1]
    growth_per_h = float("nan")
    if died:
        print("[soak] FAILED: the manager (PID %d) died after %.1f s" % (pid, time.time() - t0))
        status = 1
    elif len(warm) >= 2 and warm[-1][0] > warm[0][0]:
        hours = (warm[-1][0] - warm[0][0]) / 3600.0
        growth = warm[-1][1] - warm[0][1]
        growth_per_h = growth / hours
        allowed = max(args.growth_floor_kib, args.max_growth_kib_per_h * hours)
        print("[soak] RSS after the warm-up: %d -> %d KiB over %.1f min (allowed growth %.0f KiB)"
              % (warm[0][1], warm[-1][1], 60.0 * hours, allowed))
        if growth > allowed:
            print("[soak] FAILED: the manager's memory grew by %d KiB after the warm-up" % growth)
            status = 1
    else:
        print("[soak] FAILED: too few memory samples after the warm-up")
        status = 1
    if experiment_stopped:
        print("[soak] FAILED: sca_experiment stopped after %.1f s (its log: %s)" % (samples[-1][0], args.experiment_log))
        status = 1
    if errors_seen:
        print("[soak] FAILED: %d ERROR/FATAL messages on /rosout" % len(errors_seen))
        status = 1
    if not rows:
        print("[soak] FAILED: no latency window completed")
        status = 1
    p99 = [r[3] for r in rows if r[3] is not None]
    print("soak_minutes: %g rss_start_kib: %d rss_end_kib: %d rss_growth_kib_per_h: %.0f errors: %d "
          "latency_p99_us_first: %s latency_p99_us_last: %s hwm_end_kib: %d targets: %d red_zone_entries: %d "
          "load1_mean: %.2f" % (
              args.minutes, rss_start, rss_end, growth_per_h, len(errors_seen), fmt(p99[0] if p99 else None, ".0f"),
              fmt(p99[-1] if p99 else None, ".0f"), samples[-1][2], targets, red_zone,
              sum(s[3] for s in samples) / len(samples)))
    return status


if __name__ == "__main__":
    sys.exit(main())
