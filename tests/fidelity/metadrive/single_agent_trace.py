#!/usr/bin/env python3
"""Diagnostic: one agent of a trained population alone, deterministic, in MetaDrive (through
obs_adapter) and in our scene; prints both trajectories (our frame) and how each ends.

    source /work/md/env.sh; PYTHONPATH=$PYTHONPATH:/work/main/build/python \
      /usr/bin/python3 single_agent_trace.py --run bottleneck_ipo_s0
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import md_common  # noqa: E402
import obs_adapter  # noqa: E402
from check_conventions import FIRST_ROAD, our_env  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True)
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--every", type=int, default=10)
    ap.add_argument("--lane-lines", choices=["metadrive", "ours"], default="metadrive")
    args = ap.parse_args()
    scene = args.run.rsplit("_", 2)[0]
    if scene == "parking_lot":
        md_common.ensure_hash_seed()
    p = md_common.load_policy(os.path.join("/work/main/docs/results/campaign", args.run, "policy.bin"))
    u = np.array([p.lcf.mean_deg / 90.0]) if p.lcf else None
    e = our_env(scene, num_agents=1)
    names = e.core.road_names
    for seed in range(500):
        obs, _ = e.reset(seed=seed)
        if names[e._last["road"][0]] == FIRST_ROAD[scene] and abs(e._last["pose"][0][1] + 3.5) < 0.3:
            break
    a = list(obs)[0]
    ours = []
    for t in range(args.steps):
        act = p.act(obs[a][None], lcf=u, deterministic=True)[0]
        obs, r, te, tr, inf = e.step({a: act})
        i = inf[a]
        ours.append((t + 1, i["position"][0], i["position"][1], i["heading"], i["speed_kmh"], names[i["road"]] if i["road"] >= 0 else "-", i["termination"], act[0], act[1]))
        if te[a] or tr[a]:
            break
    env = md_common.SeededEnv(scene, num_agents=1)
    md = []
    try:
        o = env.reset(0)
        toll = obs_adapter.TollCounter()
        rays = obs_adapter.LaneLineRays(env.env) if args.lane_lines == "ours" and "lane_line" in obs_adapter.layout(scene) else None
        for t in range(args.steps):
            v = env.vehicles["agent0"]
            st = obs_adapter.vehicle_state(v)
            if rays is not None:
                st["lane_line"] = rays.scan(v)
            if scene == "tollgate":
                st["toll_inside"], st["toll_steps"] = toll.update("agent0", v)
            x = obs_adapter.adapt(scene, o["agent0"], st)
            act = p.act(x[None], lcf=u, deterministic=True)[0]
            o, r, d, info = env.step({"agent0": [float(act[0]), float(act[1])]})
            i = info["agent0"]
            pos = v.position
            end = [k for k in ("arrive_dest", "out_of_road", "crash_vehicle", "crash_object", "crash_building", "max_step") if i.get(k)]
            md.append((t + 1, pos[0], -pos[1] - 3.5, -v.heading_theta, v.speed, "%s|%s|%d" % v.lane_index, ",".join(end), act[0], act[1]))
            if d.get("agent0") or "agent0" not in o:
                break
    finally:
        env.close()
    for name, tr_ in (("ours", ours), ("MetaDrive", md)):
        print(f"== {name}: {len(tr_)} steps, end: {tr_[-1][6]}")
        for row in tr_[:: args.every] + [tr_[-1]]:
            print("  t %4d x %7.2f y %7.2f h %6.3f v %5.1f road %-22s %-12s act %+.2f %+.2f" % row)


if __name__ == "__main__":
    main()
