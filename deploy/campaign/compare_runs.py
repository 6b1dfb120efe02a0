#!/usr/bin/env python3
"""Groups of runs side by side from their progress.csv: training success and crash rate over
windows of env steps (mean over the iterations in the window, per run, then mean and std over a
group's runs), the LCF mean at the end and its step per iteration, seconds per update, and a
Welch t of the groups' window means against the first group. Prints a Markdown table.

Usage: deploy/campaign/compare_runs.py [--windows 50000-100000,100000-200000,180000-200000]
           LABEL=RUN_DIR[,RUN_DIR...] LABEL=...
"""
import argparse
import csv
import math
import os
import statistics
import sys


def load(run):
    path = run if run.endswith(".csv") else os.path.join(run, "progress.csv")
    with open(path) as f:
        return list(csv.DictReader(f))


def window_mean(rows, lo, hi, col):
    v = [float(r[col]) for r in rows if lo <= int(r["env_steps"]) <= hi]
    return sum(v) / len(v) if v else float("nan")


def mean_std(xs):
    xs = [x for x in xs if not math.isnan(x)]
    if not xs:
        return float("nan"), float("nan")
    return statistics.mean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def welch(a, b):
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    va, vb = statistics.variance(a) / len(a), statistics.variance(b) / len(b)
    return (statistics.mean(a) - statistics.mean(b)) / math.sqrt(va + vb) if va + vb > 0 else float("nan")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--windows", default="50000-100000,100000-200000,180000-200000")
    p.add_argument("groups", nargs="+")
    a = p.parse_args()
    windows = []
    for w in a.windows.split(","):
        lo, hi = w.split("-")
        windows.append((int(lo), int(hi)))
    groups = []
    for g in a.groups:
        if "=" not in g:
            sys.exit("compare_runs.py: a group is LABEL=RUN_DIR[,RUN_DIR...], got '%s'" % g)
        label, dirs = g.split("=", 1)
        groups.append((label, [load(d) for d in dirs.split(",")]))
    head = ["group", "runs"]
    for lo, hi in windows:
        head.append("success %d-%d k" % (lo // 1000, hi // 1000))
    head += ["crash (last window)", "LCF at the end (°)", "LCF step / iteration (std, °)", "update (s)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    first = None
    for label, runs in groups:
        cells = [label, str(len(runs))]
        per_window = []
        for lo, hi in windows:
            vals = [window_mean(r, lo, hi, "success_rate") for r in runs]
            per_window.append(vals)
            m, s = mean_std(vals)
            cells.append("%.3f ± %.3f (%s)" % (m, s, ", ".join("%.3f" % v for v in vals)))
        lo, hi = windows[-1]
        m, s = mean_std([window_mean(r, lo, hi, "crash_rate") for r in runs])
        cells.append("%.3f ± %.3f" % (m, s))
        ends = [float(r[-1]["lcf_mean_deg"]) for r in runs]
        cells.append(", ".join("%.1f" % e for e in ends))
        steps = []
        for r in runs:
            l = [float(x["lcf_mean_deg"]) for x in r]
            steps.append(statistics.pstdev([l[i + 1] - l[i] for i in range(len(l) - 1)]))
        cells.append(", ".join("%.2f" % x for x in steps))
        upd = [statistics.mean(float(x["update_s"]) for x in r) for r in runs]
        cells.append(", ".join("%.2f" % x for x in upd))
        print("| " + " | ".join(cells) + " |")
        if first is None:
            first = (label, per_window)
        else:
            ts = ["%.1f" % welch(per_window[k], first[1][k]) for k in range(len(windows))]
            print("| Welch t vs %s |  | %s |  |  |  |  |" % (first[0], " | ".join(ts)))


if __name__ == "__main__":
    main()
