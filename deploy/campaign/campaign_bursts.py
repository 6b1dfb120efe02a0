#!/usr/bin/env python3
"""The out-of-road bursts in the training curves of the collected campaign runs.

    python3 deploy/campaign/campaign_bursts.py docs/results/campaign [--after 300000] [--onset 0.35]

A burst is a stretch of iterations in which the share of lives that end out of road jumps from
its usual few per cent: an onset is an iteration after --after env steps (once the policies
drive) whose out_of_road_rate is at least --onset while the previous one's is below; an onset
within --merge iterations of the previous one, or before the burst is over, belongs to the same
burst. A burst lasts until out_of_road_rate is back below --back. The KL beside each onset is the
previous row's: that is the update whose policy sampled the onset's batch. The lead-up of a burst
is the out-of-road share over the run's usual one (its median after --after) in the iterations
before its first onset; a burst whose previous iteration is within 0.05 of the usual share is a
jump, the others climb. Where a run has ends_by_source.csv (runs trained after it was added), each burst's first
onset is also split by source, the scene or actor the lives were lived in: the out-of-road share
of each, and how many are above --back, which tells a burst in every scene at once (the policy)
from one in a single scene (that scene's state). Prints a per-run table (runs with bursts only)
and a summary, in markdown.
"""
import argparse
import csv
import pathlib
import statistics
import sys

LEAD = (-3, -2, -1, 0)  # the iterations around a burst's first onset whose excess share is shown
JUMP = 0.05  # a burst whose previous iteration's excess share is below this jumps in one update


def read_progress(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
        # The header too: a progress.csv without the columns is bad even with no rows yet.
        missing = {"env_steps", "out_of_road_rate", "kl"} - set(reader.fieldnames or ())
        if missing:
            raise KeyError(", ".join(sorted(missing)))
        it = [int(r["iteration"]) if r.get("iteration") else i + 1 for i, r in enumerate(rows)]
        return [(int(r["env_steps"]), float(r["out_of_road_rate"]), float(r["kl"]), it[i]) for i, r in enumerate(rows)]
    except (OSError, KeyError, ValueError) as e:
        raise SystemExit(f"campaign_bursts.py: {path}: unreadable progress (missing or bad: {e})")


def read_ends(path):
    """{iteration: {source: (ended, out_of_road)}} from ends_by_source.csv; the last row of an
    (iteration, source) wins (a resumed run repeats the iterations after its checkpoint)."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
        missing = {"iteration", "source", "agents_ended", "out_of_road"} - set(reader.fieldnames or ())
        if missing:
            raise KeyError(", ".join(sorted(missing)))
        out = {}
        for r in rows:
            out.setdefault(int(r["iteration"]), {})[int(r["source"])] = (int(r["agents_ended"]), int(r["out_of_road"]))
        return out
    except (OSError, KeyError, ValueError) as e:
        raise SystemExit(f"campaign_bursts.py: {path}: unreadable ends by source (missing or bad: {e})")


def bursts_of(rows, after, onset, merge, back):
    """The run's bursts (each a dict) and the median out-of-road share after `after` env steps."""
    window = [i for i, r in enumerate(rows) if r[0] > after and i > 0]
    baseline = statistics.median(rows[i][1] for i in window) if window else float("nan")
    def end_of(b):
        return next((j for j in range(b["last_onset"] + 1, len(rows)) if rows[j][1] < back), None)

    out = []
    for i in window:
        if not (rows[i][1] >= onset > rows[i - 1][1]):
            continue
        # Close to the last onset, or before the burst is over (the share not yet back below
        # --back): the same burst.
        if out and (i - out[-1]["last_onset"] <= merge or end_of(out[-1]) is None or i < end_of(out[-1])):
            out[-1]["last_onset"] = i
            out[-1]["onsets"].append(i)
            continue
        out.append({"first": i, "last_onset": i, "onsets": [i]})
    for b in out:
        end = end_of(b)
        b["iterations"] = (end - b["first"]) if end is not None else None  # None: still on at the end
        b["peak"] = max(rows[j][1] for j in range(b["first"], end if end is not None else len(rows)))
        b["kl_before"] = [rows[j - 1][2] for j in b["onsets"]]
        b["in_last_2pct"] = end is None or rows[end][0] > 0.98 * rows[-1][0]  # on there
        b["lead"] = {k: rows[b["first"] + k][1] - baseline for k in LEAD if b["first"] + k >= 0}
        b["jump"] = b["lead"][-1] < JUMP
    return out, baseline


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("root", type=pathlib.Path, help="the collected runs (docs/results/campaign)")
    ap.add_argument("--after", type=int, default=300000, help="env steps before which nothing counts")
    ap.add_argument("--onset", type=float, default=0.35, help="out_of_road_rate that starts a burst")
    ap.add_argument("--merge", type=int, default=3, help="onsets this many iterations apart are one burst")
    ap.add_argument("--back", type=float, default=0.15, help="out_of_road_rate that ends a burst")
    a = ap.parse_args()
    if not (0 < a.back <= a.onset <= 1) or a.merge < 0 or a.after < 0:
        raise SystemExit("campaign_bursts.py: need 0 < --back <= --onset <= 1, --merge >= 0, --after >= 0")
    runs = sorted(p.parent for p in a.root.glob("*_s*/progress.csv") if (p.parent / "protocols.csv").exists())
    if not runs:
        raise SystemExit(f"campaign_bursts.py: no collected runs under {a.root}")
    table, baselines, all_bursts, all_kls, split = [], [], [], [], []
    for d in runs:
        rows = read_progress(d / "progress.csv")
        bursts, baseline = bursts_of(rows, a.after, a.onset, a.merge, a.back)
        if bursts and (d / "ends_by_source.csv").exists():
            ends = read_ends(d / "ends_by_source.csv")
            for b in bursts:
                by = ends.get(rows[b["first"]][3])
                if by:
                    split.append((d.name, rows[b["first"]][0], by))
        if baseline == baseline:  # nan: the run has no iteration after --after
            baselines.append(baseline)
        all_kls += [r[2] for r in rows if r[0] > a.after]
        all_bursts += bursts
        if bursts:
            table.append((d.name, bursts, baseline))
    print(f"# Out-of-road bursts in training ({len(runs)} collected runs)\n")
    print(f"After {a.after} env steps; onset: out_of_road_rate >= {a.onset} after an iteration below it; "
          f"onsets within {a.merge} iterations, or before it has ended, are one burst; it ends when the rate is below {a.back}.\n")
    print("| run | usual share (median) | bursts | onsets | peaks | iterations | KL before the onsets |")
    print("|---|---|---|---|---|---|---|")
    for name, bursts, baseline in table:
        label = name + (" (one in the last 2 %)" if any(b["in_last_2pct"] for b in bursts) else "")
        peaks = ", ".join(f"{b['peak']:.2f}" for b in bursts)
        lengths = ", ".join("on at the end" if b["iterations"] is None else str(b["iterations"]) for b in bursts)
        kl = ", ".join(f"{k:.4f}" for b in bursts for k in b["kl_before"])
        print(f"| {label} | {baseline:.3f} | {len(bursts)} | {sum(len(b['onsets']) for b in bursts)} | "
              f"{peaks} | {lengths} | {kl} |")
    kls = sorted(k for b in all_bursts for k in b["kl_before"])
    lengths = [b["iterations"] for b in all_bursts if b["iterations"] is not None]
    print()
    if baselines:
        print(f"- usual out-of-road share after {a.after} env steps: median over runs "
              f"{statistics.median(baselines):.3f}, range {min(baselines):.3f}-{max(baselines):.3f}")
    print(f"- {len(all_bursts)} bursts ({len(kls)} onsets) in {len(table)} of {len(runs)} runs")
    if all_bursts:
        peaks = [b["peak"] for b in all_bursts]
        ended = f"; lengths {min(lengths)}-{max(lengths)} iterations (median {statistics.median(lengths):g})"
        print(f"- peaks {min(peaks):.2f}-{max(peaks):.2f}{ended if lengths else ''}")
        print(f"- KL of the update before an onset: median {statistics.median(kls):.4f} "
              f"(every update after {a.after} env steps: {statistics.median(all_kls):.4f}), "
              f"<= 0.0125 in {sum(k <= 0.0125 for k in kls)} of {len(kls)}, "
              f"> 0.015 in {sum(k > 0.015 for k in kls)} ({', '.join(f'{k:.3f}' for k in kls if k > 0.015)})")
        lead = ", ".join(f"{k} {statistics.median(b['lead'][k] for b in all_bursts if k in b['lead']):+.3f}"
                         for k in LEAD)
        jumps = [b for b in all_bursts if b["jump"]]
        jump_kls = ", ".join(f"{b['kl_before'][0]:.4f}" for b in jumps) or "none"
        print(f"- lead-up, the out-of-road share over the run's usual one at the iterations before a burst's "
              f"first onset (median over bursts): {lead}; {len(jumps)} of {len(all_bursts)} bursts jump "
              f"(the iteration before within {JUMP} of the usual share), the others climb; KL before the "
              f"jumps: {jump_kls}")
    if split:
        print(f"\n## By source at each burst's first onset ({len(split)} bursts in runs with ends_by_source.csv)\n")
        print(f"| run | env steps | out-of-road share per source (out of road / ended) | sources above {a.back} |")
        print("|---|---|---|---|")
        every = 0
        for name, steps, by in split:
            shares = {k: (o / e if e else 0.0) for k, (e, o) in by.items()}
            above = sum(v >= a.back for v in shares.values())
            every += above == len(by)
            cells = ", ".join(f"{k}: {shares[k]:.2f} ({o}/{e})" for k, (e, o) in sorted(by.items()))
            print(f"| {name} | {steps} | {cells} | {above} of {len(by)} |")
        print(f"\n- every source above {a.back} at the onset in {every} of {len(split)} bursts")
    return 0


if __name__ == "__main__":
    sys.exit(main())
