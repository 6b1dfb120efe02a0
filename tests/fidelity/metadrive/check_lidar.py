#!/usr/bin/env python3
"""MetaDrive's 72-ray lidar against our lidar's definition (sim/lidar.cpp: ray i = heading turned
clockwise by i*5 degrees in our frame, distance to the first vehicle box / range), computed here
from the MetaDrive vehicles' poses mapped to our frame, at reset and after some steps of driving.

    source /work/md/env.sh; /usr/bin/python3 check_lidar.py --scene roundabout
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import md_common  # noqa: E402
import obs_adapter  # noqa: E402


def ray_box(ox, oy, dx, dy, cx, cy, h, hl, hw, far):
    c, s = math.cos(h), math.sin(h)
    # into the box frame
    px, py = (ox - cx) * c + (oy - cy) * s, -(ox - cx) * s + (oy - cy) * c
    rx, ry = dx * c + dy * s, -dx * s + dy * c
    t0, t1 = 0.0, far
    for p, r, half in ((px, rx, hl), (py, ry, hw)):
        if abs(r) < 1e-12:
            if p < -half or p > half:
                return None
            continue
        a, b = (-half - p) / r, (half - p) / r
        if a > b:
            a, b = b, a
        t0, t1 = max(t0, a), min(t1, b)
        if t0 > t1:
            return None
    return t0


def our_lidar(ego, others, rng=40.0, n=72):
    x, y, h = ego
    out = np.ones(n)
    for i in range(n):
        a = h - i * 2 * math.pi / n  # clockwise in our frame
        dx, dy = math.cos(a), math.sin(a)
        best = rng
        for (cx, cy, ch, L, W) in others:
            t = ray_box(x, y, dx, dy, cx, cy, ch, L / 2, W / 2, best)
            if t is not None and t < best:
                best = t
        out[i] = best / rng
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", default="roundabout")
    ap.add_argument("--steps", type=int, default=40)
    args = ap.parse_args()
    env = md_common.SeededEnv(args.scene)
    rng = {"tollgate": 20.0}.get(args.scene, 40.0)
    lid = obs_adapter.layout(args.scene)["lidar"]
    try:
        o = env.reset(1000)
        for t in range(args.steps + 1):
            if t in (0, args.steps // 2, args.steps):
                poses = {k: (v.position[0], -v.position[1] - 3.5, -v.heading_theta, v.LENGTH, v.WIDTH)
                         for k, v in env.vehicles.items()}
                errs, hits = [], 0
                for k in list(o)[:10]:
                    if k not in poses:
                        continue
                    others = [p for j, p in poses.items() if j != k]
                    mine = our_lidar(poses[k][:3], others, rng)
                    theirs = np.asarray(o[k][lid[0]:lid[1]])
                    errs.append(np.abs(mine - theirs))
                    hits += int((theirs < 1).sum())
                e = np.array(errs)
                print(f"step {t}: {len(errs)} agents, {hits} MetaDrive rays hit; |ours-def - MetaDrive| mean {e.mean():.4f}, "
                      f"max {e.max():.4f}; rays off by > 0.05: {(e > 0.05).sum()} of {e.size}")
            o, r, d, i = env.step({k: [0.0, 0.6] for k in env.vehicles})
    finally:
        env.close()


if __name__ == "__main__":
    main()
