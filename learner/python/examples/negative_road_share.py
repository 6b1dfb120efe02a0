"""How often MetaDrive 0.2.5's sign flip of the dense reward would apply to a trained population
in our Intersection.

MetaDrive's reward_function multiplies the dense reward (progress and speed) by -1 when the
vehicle is located on a lane that is not on its route's current road and that road is a
"negative" one (its end node carries "-"). In its Intersection those are the incoming arms of the
three exits built by the block (every arm but the first block's), the first block's outgoing arm,
and the junction roads that end on it. Ours keeps the sign. This counts, over the alive steps of
the population's test episodes, the steps located off the route's current road ("off route") and
those of them on a road MetaDrive would call negative ("flipped"), with the share of the dense
reward that they carry.

    PYTHONPATH=build/python /usr/bin/python3 learner/python/examples/negative_road_share.py \\
        docs/results/campaign/intersection_*_s0/policy.bin --episodes 5

(most of those exports are on the branch `results`: deploy/campaign/fetch_exports.sh puts them back first).
"""
import argparse
import os
from collections import Counter

import copo_sdp

# Our arms are west (the first block's: it starts at x = 0 heading east, as MetaDrive's first
# block does), south, east, north; the movement roads of arm k end on arm_out[k + 1] (right),
# [k + 2] (straight), [k + 3] (left) and [k] (U-turn).
NEGATIVE = {"south_in", "east_in", "north_in", "west_out",
            "north_right", "east_straight", "south_left", "west_uturn"}

ap = argparse.ArgumentParser()
ap.add_argument("policies", nargs="+")
ap.add_argument("--episodes", type=int, default=5)
args = ap.parse_args()

print("| policy | alive steps | off route | flipped | dense reward on flipped steps | "
      "most frequent off-route (route road -> road located on) |")
print("|---|---|---|---|---|---|")
for path in args.policies:
    policy = copo_sdp.load_policy(path)
    if policy.scene != "intersection":
        raise SystemExit(f"{path}: trained on {policy.scene}; the negative roads are the "
                         "Intersection's")
    alive = off = flipped = 0
    dense_all = dense_flipped = 0.0
    pairs = Counter()
    for e in range(args.episodes):
        env = policy.env()
        names = env.core.road_names
        assert NEGATIVE <= set(names), sorted(NEGATIVE - set(names))
        driver = policy.driver(rng_seed=100 + e)
        env.reset(seed=e)
        while env.agents:
            _, rew, term, trunc, info = env.step(driver.act(env))
            for a, i in info.items():
                if term[a] or trunc[a] or i["spawned"]:
                    continue  # terminal rewards replace the dense part; a spawn has none
                alive += 1
                dense_all += abs(rew[a])
                if i["on_route"]:
                    continue
                off += 1
                route = names[i["route_road"]]
                here = names[i["road"]] if i["road"] >= 0 else "(off lanes)"
                pairs[(route, here)] += 1
                if route in NEGATIVE:
                    flipped += 1
                    dense_flipped += abs(rew[a])
    top = ", ".join(f"{r} -> {h} {n}" for (r, h), n in pairs.most_common(3))
    # A run's export is <run>/policy.bin; name others by their file.
    base = os.path.basename(path)
    name = (os.path.basename(os.path.dirname(os.path.abspath(path))) if base == "policy.bin"
            else os.path.splitext(base)[0])
    print(f"| {name} | {alive} | {off / alive:.4f} | {flipped / alive:.4f} | "
          f"{dense_flipped / max(dense_all, 1e-12):.4f} | {top} |")
