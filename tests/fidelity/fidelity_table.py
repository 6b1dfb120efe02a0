#!/usr/bin/env python3
"""The fidelity table of docs/fidelity.md: every metric of the harness per scene, for our scenes
as they were ("before": the legacy settings that old checkpoints keep) and as they are now.

  fidelity_table.py --copo-replay build/sim/replay/copo_replay [--data tests/data/metadrive]
"""
import argparse
import json
import os
import subprocess
import sys

LEGACY = ["spawn_at_rest=true", "lidar_sees_every_height=true", "detectors_start_ahead=true",
          "spawn_slots_from_road_start=true", "uniform_vehicles=true", "line_contact_at_centre=true",
          "road_network_version=1"]
SCENES = [("intersection", "intersection"), ("roundabout", "roundabout"), ("tollgate", "tollgate"),
          ("bottleneck", "bottleneck"), ("parking_lot", "parkinglot")]


def replay(binary, scene, trace, legacy):
    args = [binary, "--scene", scene, "--trace", trace, "--json"]
    for kv in LEGACY if legacy else []:
        args += ["--set", kv]
    return json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)


def fmt(v, digits=3):
    return "n/a" if v is None else ("%.*f" % (digits, v))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--copo-replay", required=True)
    ap.add_argument("--data", default=os.path.join(os.path.dirname(__file__), "..", "data", "metadrive"))
    a = ap.parse_args()
    print("| scene | | pos err 50 / 200 (m) | heading (deg) | speed (km/h) | ego obs | lidar | "
          "side / lane-line detector | done agreement |")
    print("|---|---|---|---|---|---|---|---|---|")
    for ours, md in SCENES:
        for label, legacy in (("before", True), ("after", False)):
            dyn = []
            if ours in ("intersection", "roundabout"):
                d = os.path.join(a.data, "dynamics")
                dyn = [replay(a.copo_replay, ours, os.path.join(d, f), legacy)
                       for f in sorted(os.listdir(d)) if f.startswith(md + "_")]
            ma = [replay(a.copo_replay, ours, os.path.join(a.data, "multiagent",
                                                           "%s_seed%d.csv.gz" % (md, s)), legacy)
                  for s in (0, 1)]
            worst = lambda reps, key: max((r[key] for r in reps), default=None)
            pos50 = max((r["pos_err_m"]["50"] for r in dyn), default=None)
            pos200 = max((r["pos_err_m"]["200"] for r in dyn), default=None)
            blocks = lambda name: max((r["obs_err_max_by_block"].get(name, 0) for r in ma))
            has = lambda name: any(name in r["obs_err_max_by_block"] for r in ma)
            det = "%s / %s" % (fmt(blocks("side_detector")) if has("side_detector") else "-",
                               fmt(blocks("lane_line_detector")) if has("lane_line_detector") else "-")
            print("| %s | %s | %s / %s | %s | %s | %s | %s | %s | %s |" % (
                ours if label == "before" else "", label, fmt(pos50), fmt(pos200),
                fmt(worst(dyn, "heading_err_deg_max"), 2), fmt(worst(dyn, "speed_err_kmh_max"), 2),
                fmt(blocks("ego"), 4), fmt(blocks("lidar")), det,
                " / ".join(fmt(r["done_agreement"], 2) for r in ma)))
    print()
    print("Dynamics: the worst of the single-vehicle traces (the two scenes share the first road); "
          "observations: the worst block error at step 0 over both multi-agent seeds; done "
          "agreement: seed 0 / seed 1.")
    print()
    check = os.path.join(os.path.dirname(os.path.abspath(__file__)), "geometry_check.py")
    print("| scene | | MetaDrive lanes | matched | centre / width error (m) | unmatched: line types / "
          "no lane of ours | spawn slots matched |")
    print("|---|---|---|---|---|---|---|")
    for ours, md in SCENES:
        for label, legacy in (("before", True), ("after", False)):
            args = [sys.executable, check, "--copo-replay", a.copo_replay, "--scene", ours,
                    "--metadrive", os.path.join(a.data, "geometry", md + ".json.gz")]
            for kv in LEGACY if legacy else []:
                args += ["--set", kv]
            g = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
            no_lane = g["unmatched"] - g["line_type_mismatches"]
            slots = g["metadrive_spawn_slots"] - g["spawn_slots_unmatched"]
            print("| %s | %s | %d | %d | %.3f / %.3f | %d / %d | %d of %d |" % (
                ours if label == "before" else "", label, g["metadrive_lanes"], g["matched"],
                g["center_err_max_m"], g["width_err_max_m"], g["line_type_mismatches"], no_lane,
                slots, g["metadrive_spawn_slots"]))


if __name__ == "__main__":
    main()
