#!/usr/bin/env python3
"""Which vehicle class MetaDrive 0.2.5's multi-agent scenes spawn, and its engine/brake forces,
at reset and after respawns (the config says vehicle_model="static_default").

    source /work/md/env.sh; /usr/bin/python3 check_vehicles.py --scene intersection
"""
import argparse
import collections
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import md_common  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="intersection")
    ap.add_argument("--steps", type=int, default=150)
    args = ap.parse_args()
    env = md_common.SeededEnv(args.scene)
    try:
        env.reset(1000)
        seen = {}
        for t in range(args.steps):
            for k, v in env.vehicles.items():
                seen.setdefault(k, (type(v).__name__, round(v.config["max_engine_force"], 1),
                                    round(v.config["max_brake_force"], 1), t))
            env.step({k: [0.0, 0.6] for k in env.vehicles})
        kinds = collections.Counter(x[0] for x in seen.values())
        eng = [x[1] for x in seen.values()]
        brk = [x[2] for x in seen.values()]
        print(f"{args.scene}: {len(seen)} agents seen in {args.steps} steps; classes {dict(kinds)}; "
              f"max_engine_force {min(eng)}..{max(eng)}; max_brake_force {min(brk)}..{max(brk)}")
        print("vehicle_config vehicle_model:", env.env.config["vehicle_config"]["vehicle_model"])
    finally:
        env.close()


if __name__ == "__main__":
    main()
