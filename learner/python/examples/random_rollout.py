"""Random actions in a scene through the PettingZoo-style API, with a tally of how agents end.

    PYTHONPATH=build/python /usr/bin/python3 learner/python/examples/random_rollout.py roundabout
"""
import sys
from collections import Counter

import numpy as np

import copo_sdp

scene = sys.argv[1] if len(sys.argv) > 1 else "intersection"
env = copo_sdp.parallel_env(scene, num_agents=20)
obs, infos = env.reset(seed=0)
rng = np.random.default_rng(0)
ended, steps, reward = Counter(), 0, 0.0
while env.agents:
    actions = {a: env.action_space(a).sample() for a in env.agents}
    obs, rewards, terminations, truncations, infos = env.step(actions)
    steps += 1
    reward += sum(rewards.values())
    for a in rewards:
        if terminations[a] or truncations[a]:
            ended[infos[a]["termination"]] += 1
print(f"{scene}: {steps} steps, {sum(ended.values())} agents ended: {dict(ended)}; "
      f"reward {reward:.1f}")
