#!/usr/bin/env python3
"""How the LCF moves: per run, the LCF mean's step per iteration (std, degrees), its drift (mean
step per iteration, and per 100 k env steps to compare batch sizes) with a t value (drift over
the steps' standard error, as if the steps were independent), the LCF mean at a
given env step and at the end. Reads our progress.csv files and the authors' RLlib progress.csv
(columns timesteps_total and info/learner/svo, in units of 90 degrees), up to --max-steps env
steps so that runs of different lengths compare over the same span. Prints a Markdown table;
--authors-csv also writes the authors' run as env_steps,lcf_mean_deg,lcf_std_deg,success_rate
for copo_plot.

Usage: deploy/campaign/lcf_moves.py [--max-steps 300000] [--authors-csv OUT.csv] LABEL=RUN[,RUN...] ...
  RUN: a run directory, our progress.csv, or the authors' progress.csv.
"""
import argparse
import csv
import math
import os
import statistics
import sys


def load(run, max_steps):
    path = run if run.endswith(".csv") else os.path.join(run, "progress.csv")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if rows and "info/learner/svo" in rows[0]:  # the authors' RLlib log
        out = []
        for r in rows:
            try:
                out.append({"env_steps": float(r["timesteps_total"]),
                            "lcf": 90.0 * float(r["info/learner/svo"]),
                            "lcf_std": 90.0 * float(r.get("info/learner/svo_std", "nan")),
                            "success": float(r["success"]) if r.get("success") not in (None, "", "nan") else float("nan")})
            except (KeyError, ValueError) as e:
                sys.exit("lcf_moves.py: %s: %s" % (path, e))
    else:
        out = [{"env_steps": float(r["env_steps"]), "lcf": float(r["lcf_mean_deg"]),
                "lcf_std": float(r["lcf_std_deg"]), "success": float(r["success_rate"])} for r in rows]
    return [r for r in out if r["env_steps"] <= max_steps]


def moves(rows):
    l = [r["lcf"] for r in rows]
    d = [l[i + 1] - l[i] for i in range(len(l) - 1)]
    if len(d) < 2:
        return float("nan"), float("nan"), float("nan")
    sd = statistics.stdev(d)
    drift = statistics.mean(d)
    return sd, drift, drift / (sd / math.sqrt(len(d))) if sd > 0 else float("nan")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--max-steps", type=float, default=300000)
    p.add_argument("--authors-csv")
    p.add_argument("groups", nargs="+")
    a = p.parse_args()
    print("| group | run | iterations | LCF step / iteration (std, °) | drift (° / iteration) | t | "
          "drift (° / 100 k env steps) | LCF at the end (°) |")
    print("|---|---|---|---|---|---|---|---|")
    for g in a.groups:
        if "=" not in g:
            sys.exit("lcf_moves.py: a group is LABEL=RUN[,RUN...], got '%s'" % g)
        label, runs = g.split("=", 1)
        for run in runs.split(","):
            rows = load(run, a.max_steps)
            sd, drift, t = moves(rows)
            per_iter = rows[-1]["env_steps"] / len(rows) if rows else float("nan")
            print("| %s | %s | %d | %.2f | %+.3f | %.1f | %+.1f | %.1f |" % (
                label, os.path.basename(os.path.normpath(run)), len(rows), sd, drift, t,
                drift * 1e5 / per_iter, rows[-1]["lcf"] if rows else float("nan")))
            if a.authors_csv and "info/learner/svo" in open(
                    run if run.endswith(".csv") else os.path.join(run, "progress.csv")).readline():
                with open(a.authors_csv, "w") as f:
                    f.write("env_steps,lcf_mean_deg,lcf_std_deg,success_rate\n")
                    for r in rows:
                        f.write("%d,%.6g,%.6g,%.6g\n" % (r["env_steps"], r["lcf"], r["lcf_std"],
                                                         r["success"] if not math.isnan(r["success"]) else 0))


if __name__ == "__main__":
    main()
