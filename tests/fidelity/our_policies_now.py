#!/usr/bin/env python3
"""Our campaign's policies in our scenes as they are now, against the same policies in MetaDrive.

The exports that tests/fidelity/metadrive/drive_our_policies.py drove in MetaDrive 0.2.5 were
trained on our scenes before they followed MetaDrive (their saved configs keep the legacy
options). MetaDrive's drive gave each policy its own observation conventions (obs_adapter.py: the
detectors' start, the ego-state entries) and MetaDrive's task. This evaluates each export in our
scene with the same: the observation conventions it trained with, and MetaDrive's task (its
vehicles, placement, spawn slots, line contact, lidar, road network, delay_done 25, and in the
Tollgate its rules). Where our scene is MetaDrive's task, the two columns agree.

  our_policies_now.py --copo-eval build/learner/copo_eval [--campaign docs/results/campaign]
      [--metadrive tests/fidelity/metadrive/results/our_policies_in_metadrive.csv] [--episodes 20]
"""
import argparse
import csv
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
# MetaDrive's task; the observation conventions (detectors_start_ahead, the ego state) stay the
# policy's own, as obs_adapter.py gives them in MetaDrive.
METADRIVE_TASK = ["spawn_at_rest=false", "lidar_sees_every_height=false",
                  "spawn_slots_from_road_start=false", "uniform_vehicles=false",
                  "line_contact_at_centre=false", "road_network_version=3", "delay_done=25",
                  "yaw_rate_from_body=false", "next_checkpoint_at_road_centre=false"]


def mean(rows, key):
    return sum(float(r[key]) for r in rows) / len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--copo-eval", required=True)
    ap.add_argument("--campaign", default=os.path.join(HERE, "..", "..", "docs", "results", "campaign"))
    ap.add_argument("--metadrive", default=os.path.join(HERE, "metadrive", "results",
                                                        "our_policies_in_metadrive.csv"))
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--tol", type=float, default=0.05)
    a = ap.parse_args()
    md = {}
    for row in csv.DictReader(open(a.metadrive)):
        if row.get("mode", "stochastic") == "stochastic":
            md.setdefault((row["scene"], row["run"]), []).append(row)
    print("| run | MetaDrive episodes | success: trained-on scene / now / MetaDrive | crash | "
          "out of road | within %.2f now |" % a.tol)
    print("|---|---|---|---|---|---|")
    for (scene, run), rows in md.items():
        policy = os.path.join(a.campaign, run, "policy.bin")
        if not os.path.exists(policy):
            raise SystemExit("%s is not in the working tree: deploy/campaign/fetch_exports.sh restores the "
                             "exports kept on the results branch" % policy)
        then = next(r for r in csv.DictReader(open(os.path.join(a.campaign, run, "protocols.csv")))
                    if r["protocol"] == "final")
        # The Tollgate's rules stay the policy's own: evaluated, MetaDrive's differ from ours only
        # in the wait flag of the observation (one counter shared by every agent), which
        # obs_adapter.py gives a policy as it trained with it (ours: its own steps).
        sets = METADRIVE_TASK
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "eval.csv")
            subprocess.run([a.copo_eval, "--policy", policy, "--episodes", str(a.episodes),
                            "--csv", out] + [x for kv in sets for x in ("--set", kv)],
                           check=True, capture_output=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
            now = next(csv.DictReader(open(out)))
        cells, ok = [], True
        for then_key, now_key, md_key in (("success", "success_mean", "success"),
                                          ("crash", "crash_mean", "crash"),
                                          ("out_of_road", "out_of_road_mean", "out_of_road")):
            theirs = mean(rows, md_key)
            ok &= abs(float(now[now_key]) - theirs) <= a.tol
            cells.append("%.3f / %.3f / %.3f" % (float(then[then_key]), float(now[now_key]), theirs))
        print("| %s | %d | %s | %s |" % (run, len(rows), " | ".join(cells), "yes" if ok else "no"),
              flush=True)


if __name__ == "__main__":
    main()
