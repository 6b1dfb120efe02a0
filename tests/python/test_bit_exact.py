"""Observations and rewards through Python equal the C++ Scene's, bit for bit."""
import numpy as np
import pytest

import copo_sdp
from copo_sdp import _core


@pytest.mark.parametrize("scene", copo_sdp.scene_names())
def test_parallel_env_equals_the_cpp_scene(scene):
    settings = {"num_agents": 10}
    ref_obs, ref_rew = _core.reference_rollout(scene, ["num_agents=10"], 7, 200)
    env = copo_sdp.parallel_env(scene, **settings)
    obs, _ = env.reset(seed=7)
    rows, rewards = [obs[a] for a in obs], [0.0] * len(obs)
    for t in range(200):
        if not env.agents:
            break
        actions = {a: np.array(_core.reference_action(int(a[5:]), t), np.float32)
                   for a in env.agents}
        obs, rew, *_ = env.step(actions)
        # Rows in the scene's order: dict order is the step result's.
        rows += [obs[a] for a in obs]
        rewards += [rew[a] for a in obs]
    got = np.stack(rows)
    assert got.shape == ref_obs.shape
    assert got.tobytes() == ref_obs.tobytes()
    assert np.array_equal(np.array(rewards, np.float32), ref_rew)
