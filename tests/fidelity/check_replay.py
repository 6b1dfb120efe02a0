#!/usr/bin/env python3
"""Replays MetaDrive 0.2.5 traces with copo_replay and checks the fidelity thresholds.

  check_replay.py --copo-replay BIN --scene NAME --check dynamics|observations|endings|drive TRACE...

dynamics:      pos_err_m <= 0.1 at step 50 and <= 0.5 at step 200, heading within 1 degree and
               speed within 0.5 km/h over the first 50 steps (single-vehicle traces);
observations:  at step 0 the ego state within 1e-3, and the lidar and detectors within 0.01;
               with --navigation the navigation too (where the replay knows each agent's
               destination: the traces do not record it, and in the Intersection and the
               Parking Lot several destinations tie at step 0 with different second checkpoints);
endings:       done_agreement >= 0.9 (multi-agent traces).
drive:         a trained policy's drive (drive_our_policies.py --trace-out), over the whole trace:
               done_agreement >= 0.9 (its crashes into standing vehicles and its arrivals), and
               wherever an agent's pose agrees with MetaDrive's, at most 1 % of its ego-state
               values more than 0.01 apart (the lidar's share is left out: it follows the
               neighbours' poses, which drift apart).
Prints one line per trace and exits 1 when any is outside.
"""
import argparse
import json
import subprocess
import sys

LIMITS = {
    "dynamics": [("pos_err_m.50", 0.1), ("pos_err_m.200", 0.5), ("heading_err_deg_max", 1.0),
                 ("speed_err_kmh_max", 0.5)],
    "observations": [("obs_err_max_by_block.ego", 1e-3), ("obs_err_max_by_block.lidar", 0.01),
                     ("obs_err_max_by_block.side_detector", 0.01),
                     ("obs_err_max_by_block.lane_line_detector", 0.01)],
    "endings": [("done_agreement", -0.9)],  # negative: a lower bound
    "drive": [("done_agreement", -0.9), ("obs_err_later_by_block.ego.3", 0.01)],
}
# copo_replay's own arguments per check (the drive's endings over the whole trace).
ARGS = {"drive": ["--done-window", "100000"]}


def lookup(report, path):
    v = report
    for key in path.split("."):
        if isinstance(v, list) and key.isdigit() and int(key) < len(v):
            v = v[int(key)]  # obs_err_later_by_block: [max, column, mean, share over 0.01]
            continue
        if not isinstance(v, dict) or key not in v:
            return None
        v = v[key]
    return v


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--copo-replay", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--check", required=True, choices=sorted(LIMITS))
    ap.add_argument("--navigation", action="store_true",
                    help="observations: hold the navigation block to 0.01 as well")
    ap.add_argument("traces", nargs="+")
    a = ap.parse_args()
    limits = LIMITS[a.check] + ([("obs_err_max_by_block.navigation", 0.01)] if a.navigation else [])
    failed = 0
    for trace in a.traces:
        out = subprocess.run([a.copo_replay, "--scene", a.scene, "--trace", trace, "--json"] +
                             ARGS.get(a.check, []), capture_output=True, text=True)
        if out.returncode != 0:
            print("FAIL %s: copo_replay exited %d: %s" % (trace, out.returncode, out.stderr.strip()))
            failed += 1
            continue
        report = json.loads(out.stdout)
        problems, values = [], []
        for path, limit in limits:
            v = lookup(report, path)
            if v is None:
                continue  # a block this scene does not have
            values.append("%s %.4g" % (path, v))
            if (limit >= 0 and v > limit) or (limit < 0 and v < -limit):
                problems.append("%s = %.4g (limit %s %g)" % (path, v, ">=" if limit < 0 else "<=",
                                                            abs(limit)))
        if report.get("unplaced"):
            problems.append("%d agents on none of our lanes" % report["unplaced"])
        status = "FAIL" if problems else "ok"
        failed += bool(problems)
        print("%s %s: %s%s" % (status, trace.rsplit("/", 1)[-1], ", ".join(values),
                               ("; " + "; ".join(problems)) if problems else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
