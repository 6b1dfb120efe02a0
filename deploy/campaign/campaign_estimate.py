#!/usr/bin/env python3
"""How long a run of the campaign is expected to take, from the runs already collected: the
median wall-clock of the collected runs of its configuration (SCENE_ALGO), or with none, of its
algorithm on any scene, or with none, of every collected run; plus their collection time (the
evaluations of deploy/campaign/collect_run.sh), scaled by the share of env steps still to train.
Machines and their load differ from session to session, so the runs collected before the last
--recent-hours (default 6) are rescaled to this machine's pace: the median, over the recent
runs, of their time against the median of the earlier runs of their configuration (1 without
such pairs). deploy/campaign/campaign.sh --until uses it so that no lane starts a run that cannot end before the
session does: a run cut off with its machine is lost, as the run directory does not outlive it.

    python3 deploy/campaign/campaign_estimate.py --collect docs/results/campaign [--done N] [--steps N]
        [--recent-hours H] NAME

prints "SECONDS BASIS" (e.g. "2510 median of 4 intersection_copo_authors_code runs, the earlier
at 0.41 of their time"), or
"unknown no collected run" with nothing to go by. Standard library only.
"""
import argparse
import datetime
import pathlib
import re
import statistics
import sys

from campaign_table import read_csv, wall_seconds

# Runs collected before hardware.txt recorded the time: 13 evaluations of 20 episodes (three
# protocols, four rule-based fractions) took 124 and 125 s for two Intersection runs (AMD EPYC).
DEFAULT_COLLECT_S = 125.0


def hardware_field(hardware, name):
    if hardware.exists():
        for line in hardware.read_text().splitlines():
            if line.startswith(name + ":"):
                return line.split(":", 1)[1].strip()
    return None


def collect_seconds(hardware):
    try:
        return float(hardware_field(hardware, "collect_seconds"))
    except (TypeError, ValueError):
        return DEFAULT_COLLECT_S


def collected_at(hardware):
    """When the run was collected (seconds since the epoch), or None."""
    try:
        when = datetime.datetime.strptime(hardware_field(hardware, "collected"), "%Y-%m-%dT%H:%M:%SZ")
    except (TypeError, ValueError):
        return None
    return when.replace(tzinfo=datetime.timezone.utc).timestamp()


def collected(root):
    """(config, seconds, collected at) of every collected run under root."""
    out = []
    for d in sorted(pathlib.Path(root).glob("*_s[0-9]*")):
        m = re.match(r"(.+)_s\d+$", d.name)
        if not m or not (d / "protocols.csv").exists() or not (d / "progress.csv").exists():
            continue
        try:
            wall = wall_seconds(read_csv(d / "progress.csv"))
        except (KeyError, ValueError, OSError):
            continue
        if wall is not None:
            hw = d / "hardware.txt"
            out.append((m.group(1), wall + collect_seconds(hw), collected_at(hw)))
    return out


def pace(runs, recent):
    """This machine's time against the earlier runs': the median over the recent runs of their
    time over the median of the earlier runs of their configuration; 1 with no such pair."""
    ratios = []
    for run in filter(recent, runs):
        earlier = [e[1] for e in runs if e[0] == run[0] and not recent(e)]
        if earlier:
            ratios.append(run[1] / statistics.median(earlier))
    return (statistics.median(ratios), len(ratios)) if ratios else (1.0, 0)


def estimate(name, root, done, steps, recent_hours=6.0, now=None):
    m = re.match(r"(.+)_s\d+$", name)
    if not m:
        raise ValueError(f"run name '{name}' is not SCENE_ALGO_sSEED")
    config = m.group(1)
    runs = collected(root)
    now = datetime.datetime.now(datetime.timezone.utc).timestamp() if now is None else now
    recent = lambda r: r[2] is not None and now - r[2] <= recent_hours * 3600
    factor, pairs = pace(runs, recent)
    scenes = ("roundabout", "intersection", "tollgate", "bottleneck", "parking_lot")

    def algo_of(c):
        scene = next((s for s in scenes if c.startswith(s + "_")), None)
        return c[len(scene) + 1:] if scene else c

    def base(c):  # ipo_authors_code: ipo
        return algo_of(c).split("_")[0]

    for basis, pick in ((f"{config} runs", lambda c: c == config),
                        (f"{algo_of(config)} runs on any scene", lambda c: algo_of(c) == algo_of(config)),
                        (f"{base(config)} runs of any preset", lambda c: base(c) == base(config)),
                        ("all collected runs", lambda c: True)):
        pool = [r for r in runs if pick(r[0])]
        if pool:
            times = [r[1] if recent(r) else r[1] * factor for r in pool]
            left = max(0.0, 1.0 - done / steps) if steps > 0 else 1.0
            basis = f"median of {len(times)} {basis}"
            if pairs and any(not recent(r) for r in pool):
                basis += f", the earlier at {factor:.2f} of their time ({pairs} recent runs)"
            return statistics.median(times) * left, basis
    return None, "no collected run"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("name", help="the run, SCENE_ALGO_sSEED")
    p.add_argument("--collect", required=True, help="the campaign's collected runs")
    p.add_argument("--done", type=int, default=0, help="env steps the run has already")
    p.add_argument("--steps", type=int, default=1000000, help="the run's budget of env steps")
    p.add_argument("--recent-hours", type=float, default=6.0,
                   help="runs collected within this many hours set this machine's pace")
    a = p.parse_args()
    try:
        seconds, basis = estimate(a.name, a.collect, a.done, a.steps, a.recent_hours)
    except ValueError as e:
        print(f"campaign_estimate.py: {e}", file=sys.stderr)
        return 2
    print(f"{'unknown' if seconds is None else round(seconds)} {basis}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
