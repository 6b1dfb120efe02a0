"""Evaluates a population with part of its observation changed, to see what its driving rests on.

    PYTHONPATH=build/python /usr/bin/python3 learner/python/examples/observation_ablation.py \
        POLICY.bin --episodes 4 --lidar blank --set delay_done=25

--lidar blank: every lidar ray reads 1 (nothing seen); --lidar mirror: ray i reads ray -i (left
and right swapped); --flip I,J: entries I, J become 1 - x. The agents act from the changed rows;
the scene and the other agents are unchanged. Prints one JSON line: the ending shares over all
ended agents and the mean speed.
"""
import argparse
import json
from collections import Counter

import numpy as np

import copo_sdp


def setting(text):
    key, _, value = text.partition("=")
    if value in ("true", "false"):
        return key, value == "true"
    try:
        return key, int(value)
    except ValueError:
        return key, float(value)


ap = argparse.ArgumentParser()
ap.add_argument("policy")
ap.add_argument("--episodes", type=int, default=4)
ap.add_argument("--lidar", choices=["keep", "blank", "mirror"], default="keep")
ap.add_argument("--flip", default="", help="comma-separated observation indices: x -> 1 - x")
ap.add_argument("--set", action="append", default=[], help="scene setting key=value")
ap.add_argument("--seed", type=int, default=1000)
args = ap.parse_args()

policy = copo_sdp.load_policy(args.policy)
if policy.scene not in ("intersection", "roundabout"):
    raise SystemExit(f"{policy.scene}: the lidar position is known for the Intersection and the "
                     "Roundabout layout only (9 ego, 10 navigation, then the rays)")
settings = dict(setting(s) for s in args.set)
flip = [int(i) for i in args.flip.split(",") if i]
rays = 72 if "lidar_rays" not in settings else int(settings["lidar_rays"])
first = 19
if first + rays > policy.obs_dim:
    raise SystemExit(f"observation of {policy.obs_dim} entries has no {rays} rays at {first}")
mirror = (-np.arange(rays)) % rays

ended, speeds = Counter(), []
for e in range(args.episodes):
    env = policy.env(**settings)
    obs, _ = env.reset(seed=args.seed + e)
    step = 0
    while env.agents:
        names = list(env.agents)
        rows = np.stack([obs[a] for a in names]).astype(np.float32)
        lidar = rows[:, first:first + rays]
        if args.lidar == "blank":
            lidar[:] = 1.0
        elif args.lidar == "mirror":
            lidar[:] = lidar[:, mirror]
        for i in flip:
            rows[:, i] = 1.0 - rows[:, i]
        actions = policy.act(rows, seed=e * 1_000_003 + step)
        new_obs, _, term, trunc, info = env.step({a: actions[k] for k, a in enumerate(names)})
        obs.update(new_obs)
        for a in new_obs:
            speeds.append(info[a]["speed_kmh"])
            if term[a] or trunc[a]:
                ended[info[a]["termination"]] += 1
        step += 1
n = sum(ended.values())
print(json.dumps({"policy": args.policy, "scene": policy.scene, "lidar": args.lidar, "flip": flip,
                  "episodes": args.episodes, "ended": n,
                  **{k: round(ended[k] / n, 3) for k in ("success", "crash", "out_of_road",
                                                         "max_step")},
                  "speed_kmh": round(float(np.mean(speeds)), 1)}))
