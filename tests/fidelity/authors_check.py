#!/usr/bin/env python3
"""The CoPO authors' released policies in our scenes against MetaDrive 0.2.5's evaluation of
them: success, crash and out of road within --tol (0.05) of MetaDrive's mean over its episodes.

  authors_check.py --copo-eval BIN --exports DIR --metadrive CSV [--episodes 20] [POLICY ...]

DIR holds the exports tests/fidelity/authors_policies.sh makes (copo_inter.bin, ...); CSV is
MetaDrive's per-episode evaluation (tests/data/metadrive/authors_policies_in_metadrive.csv).
Prints a table; exits 1 when any metric is outside.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--copo-eval", required=True)
    ap.add_argument("--exports", required=True)
    ap.add_argument("--metadrive", required=True)
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--tol", type=float, default=0.05)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a config field for the evaluation (repeatable): the exports' saved "
                         "scene settings predate some of MetaDrive's rules, e.g. "
                         "road_network_version=3 evaluates them in the latest networks")
    ap.add_argument("policies", nargs="*",
                    default=["copo_inter", "ippo_inter", "ccppo_inter", "copo_round", "ippo_round",
                             "ccppo_round"])
    a = ap.parse_args()
    md = {}
    for row in csv.DictReader(open(a.metadrive)):
        md.setdefault(row["policy"], []).append(row)
    failed = 0
    print("| policy | metric | MetaDrive | ours | difference |")
    print("|---|---|---|---|---|")
    for name in a.policies:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "eval.csv")
            subprocess.run([a.copo_eval, "--policy", os.path.join(a.exports, name + ".bin"),
                            "--episodes", str(a.episodes), "--csv", out]
                           + [x for kv in a.set for x in ("--set", kv)], check=True,
                           capture_output=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
            ours = next(csv.DictReader(open(out)))
        rows = md[name]
        for metric, ours_key, md_key in (("success", "success_mean", "success_rate"),
                                         ("crash", "crash_mean", "crash_rate"),
                                         ("out of road", "out_of_road_mean", "out_of_road_rate")):
            theirs = sum(float(r[md_key]) for r in rows) / len(rows)
            v = float(ours[ours_key])
            bad = abs(v - theirs) > a.tol
            failed += bad
            print("| %s | %s | %.3f | %.3f | %+.3f%s |" % (name, metric, theirs, v, v - theirs,
                                                        " (outside)" if bad else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
