#!/usr/bin/env python3
"""One vehicle, one action program, in our scene and in MetaDrive 0.2.5 from the same pose:
which steering sign reproduces our trajectory in MetaDrive, and how each observation entry of
MetaDrive (raw, and through obs_adapter) compares with ours along the way.

    source /work/md/env.sh; PYTHONPATH=$PYTHONPATH:/work/main/build/python \
      /usr/bin/python3 check_conventions.py --scene bottleneck [--steps 60]

Frames (measured on the spawn slots): our (x, y, heading) = MetaDrive's reported
(x, -y - 3.5, -heading); see obs_adapter.py. Our vehicle is put on the first road's lane that
is MetaDrive's lane 0 (our y = -3.5), and MetaDrive's agent0 (which MetaDrive spawns on that
lane's first slot when num_agents is 1) is moved to our exact pose before the first step.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import md_common  # noqa: E402
import obs_adapter  # noqa: E402

FIRST_ROAD = {"roundabout": "west_in", "intersection": "west_in", "tollgate": "east_entry",
              "bottleneck": "east_entry", "parking_lot": "west_in"}


PROGRAM = "sine"


def program(t):
    if PROGRAM == "straight":  # along the lane at moderate speed (to cross a whole scene)
        return np.array([0.0, 0.4 if t < 40 else 0.0], np.float32)
    return np.array([0.35 * math.sin(2 * math.pi * t / 30.0), 0.5], np.float32)


# The behaviour our campaign's policies were trained with, where a newer build of ours defaults
# to MetaDrive's (scene options added after the campaign; absent in older builds).
LEGACY = dict(detectors_start_ahead=True, spawn_at_rest=True, lidar_sees_every_height=True,
              spawn_slots_from_road_start=True, uniform_vehicles=True)


def our_env(scene, **kw):
    import copo_sdp
    try:
        return copo_sdp.parallel_env(scene, **kw, **LEGACY)
    except Exception:  # an older build: these options do not exist and are its behaviour
        return copo_sdp.parallel_env(scene, **kw)


def ours(scene, steps):
    e = our_env(scene, num_agents=1)
    names = e.core.road_names
    for seed in range(500):
        obs, _ = e.reset(seed=seed)
        r = e._last
        x, y, h = r["pose"][0][:3]
        if names[r["road"][0]] == FIRST_ROAD[scene] and abs(y + 3.5) < 0.3:
            break
    else:
        raise RuntimeError("no spawn on the first road's lane 0")
    a = list(obs)[0]
    poses, obss = [(x, y, h, 0.0)], [obs[a]]
    for t in range(steps):
        obs, rew, te, tr, inf = e.step({a: program(t)})
        i = inf[a]
        poses.append((i["position"][0], i["position"][1], i["heading"], i["speed_kmh"]))
        obss.append(obs[a])
        if te[a] or tr[a]:
            break
    return np.array(poses), np.array(obss), seed


def metadrive(scene, start, steps, sign):
    env = md_common.SeededEnv(scene, num_agents=1)
    try:
        o = env.reset(0)
        v = env.vehicles["agent0"]
        # MetaDrive drops a new vehicle from HEIGHT / 2 + 1 m; ours starts on its wheels. Let it
        # settle first, then move it (at its resting height, at rest) to our pose.
        for _ in range(15):
            env.step({"agent0": [0.0, 0.0]})
        from panda3d.core import Vec3
        x, y, h = start
        v.set_position((x, -y - 3.5), v.origin.getZ())
        v.set_heading_theta(-h)
        v.body.setLinearVelocity(Vec3(0, 0, 0))
        v.body.setAngularVelocity(Vec3(0, 0, 0))
        from collections import deque
        v.last_current_action = deque([(0.0, 0.0), (0.0, 0.0)], maxlen=2)
        v.last_position = v.position
        v.last_heading_dir = v.heading
        poses, obss, extra = [], [], []
        rays = obs_adapter.LaneLineRays(env.env) if "lane_line" in obs_adapter.layout(scene) else None
        for t in range(steps):
            a = program(t)
            o, r, d, info = env.step({"agent0": [sign * float(a[0]), float(a[1])]})
            if "agent0" not in o:
                break
            p = v.position
            poses.append((p[0], -p[1] - 3.5, -v.heading_theta, v.speed))
            obss.append(np.asarray(o["agent0"], np.float32))
            extra.append(obs_adapter.vehicle_state(v, sign))
            if rays is not None:
                extra[-1]["lane_line_ours"] = rays.scan(v)
            if d.get("agent0"):
                break
        return np.array(poses), obss, extra
    finally:
        env.close()


def block_match(ours_block, md_block):
    """Best index map ours[i] = md[f(i)] among rotations and reflections."""
    n = ours_block.shape[1]
    best = None
    for refl in (1, -1):
        for r in range(n):
            idx = [(refl * i + r) % n for i in range(n)]
            err = float(np.mean(np.abs(ours_block - md_block[:, idx])))
            if best is None or err < best[0]:
                best = (err, refl, r)
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True, choices=list(md_common.MD_ENVS))
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--program", choices=["sine", "straight"], default="sine")
    ap.add_argument("--x-window", default="", help="lo,hi: only compare steps with our x in [lo, hi]")
    args = ap.parse_args()
    global PROGRAM
    PROGRAM = args.program
    if args.scene == "parking_lot":
        md_common.ensure_hash_seed()
    P, O, seed = ours(args.scene, args.steps)
    print(f"ours: seed {seed}, start {np.round(P[0, :3], 3)}, {len(P) - 1} steps")
    results = {}
    for sign in (1, -1):
        mp, mo, ex = metadrive(args.scene, P[0, :3], len(P) - 1, sign)
        n = min(len(mp), len(P) - 1)
        d = np.hypot(mp[:n, 0] - P[1:n + 1, 0], mp[:n, 1] - P[1:n + 1, 1])
        print(f"MetaDrive steering sign {sign:+d}: {n} steps, position gap at steps 10/30/{n}: "
              f"{d[min(9, n - 1)]:.3f} / {d[min(29, n - 1)]:.3f} / {d[n - 1]:.3f} m; heading gap at end "
              f"{abs(math.remainder(mp[n - 1, 2] - P[n, 2], 2 * math.pi)):.3f} rad")
        results[sign] = (mp, mo, ex, n, d)
    common = min(results[s][3] for s in results)
    sign = min(results, key=lambda s: results[s][4][common - 1])
    mp, mo, ex, n = results[sign][:4]
    print(f"=> our steering s is MetaDrive's {sign:+d}*s")
    keep = np.arange(n)
    if args.x_window:
        lo, hi = map(float, args.x_window.split(","))
        keep = keep[(P[1:n + 1, 0] >= lo) & (P[1:n + 1, 0] <= hi)]
        print(f"comparing {len(keep)} steps with our x in [{lo}, {hi}]")
    ours_obs = O[1:n + 1][keep]
    md_raw = np.array(mo[:n])[keep]
    md_adapted = np.array([obs_adapter.adapt(args.scene, mo[k], ex[k]) for k in keep])
    ex = [ex[k] for k in keep]
    n = len(keep)
    lay = obs_adapter.layout(args.scene)
    print("layout:", lay)
    if "lane_line" in lay:
        a, b = lay["lane_line"]
        rec = np.array([ex[k]["lane_line_ours"] for k in range(n)])
        print(f"  lane_line recomputed from MetaDrive's lanes (LaneLineRays) vs ours: mean|d| "
              f"{np.mean(np.abs(rec - ours_obs[:, a:b])):.4f} max {np.max(np.abs(rec - ours_obs[:, a:b])):.4f}")
    for name, (a, b) in lay.items():
        if b - a > 1:
            if b - a >= 4 and name in ("side", "lane_line", "lidar"):
                err, refl, r = block_match(ours_obs[:, a:b], md_raw[:, a:b])
                print(f"  {name:10s} [{a}:{b}] raw best map ours[i]=md[{'+' if refl > 0 else '-'}i+{r}] "
                      f"err {err:.4f}; adapted mean|d| {np.mean(np.abs(ours_obs[:, a:b] - md_adapted[:, a:b])):.4f}")
                continue
        for i in range(a, b):
            raw = np.abs(ours_obs[:, i] - md_raw[:, i])
            ad = np.abs(ours_obs[:, i] - md_adapted[:, i])
            print(f"  {name:10s} [{i:3d}] ours {ours_obs[n // 2, i]:.3f} md {md_raw[n // 2, i]:.3f} "
                  f"adapted {md_adapted[n // 2, i]:.3f} | mean|d| raw {raw.mean():.4f} adapted {ad.mean():.4f} "
                  f"max adapted {ad.max():.4f}")


if __name__ == "__main__":
    main()
