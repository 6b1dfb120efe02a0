"""PettingZoo's own API tests on every scene, and, without PettingZoo, the same attributes.

PettingZoo and Gymnasium are not Debian packages, so they are not dependencies. Put their sources
on COPO_EXTRA_PYTHONPATH (colon-separated) or PYTHONPATH to run PettingZoo's parallel_api_test,
parallel_seed_test and the AEC api_test here; otherwise those skip, and test_same_attributes
checks what they rely on.
"""
import os
import sys

import numpy as np
import pytest

for _path in filter(None, os.environ.get("COPO_EXTRA_PYTHONPATH", "").split(":")):
    sys.path.insert(0, _path)

import copo_sdp  # noqa: E402

try:
    import gymnasium
    import pettingzoo
    from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test
    from pettingzoo.utils import parallel_to_aec
except ImportError as e:  # pragma: no cover - depends on the machine
    pettingzoo = None
    MISSING = f"PettingZoo and Gymnasium are not importable ({e}); set COPO_EXTRA_PYTHONPATH"

SCENES = copo_sdp.scene_names()
needs_pettingzoo = pytest.mark.skipif(pettingzoo is None, reason=MISSING if pettingzoo is None else "")


def small_env(scene, **kw):
    return copo_sdp.parallel_env(scene, num_agents=6, horizon=60, **kw)


@needs_pettingzoo
@pytest.mark.parametrize("scene", SCENES)
def test_pettingzoo_parallel_api(scene):
    env = small_env(scene)
    assert isinstance(env, pettingzoo.ParallelEnv)
    assert isinstance(env.observation_space("agent0"), gymnasium.spaces.Box)
    assert isinstance(env.action_space("agent0"), gymnasium.spaces.Box)
    parallel_api_test(env, num_cycles=200)


@needs_pettingzoo
@pytest.mark.parametrize("scene", SCENES)
def test_pettingzoo_parallel_seed(scene):
    parallel_seed_test(lambda: small_env(scene), num_cycles=100)


@needs_pettingzoo
@pytest.mark.parametrize("scene", SCENES)
def test_pettingzoo_aec_api(scene):
    api_test(parallel_to_aec(small_env(scene)), num_cycles=100)


def test_same_attributes():
    """What PettingZoo's ParallelEnv defines and its tests use, with or without PettingZoo."""
    env = small_env("intersection")
    assert env.unwrapped is env
    assert env.render_mode is None
    assert env.metadata["render_modes"] == ["rgb_array"]  # no "human" window
    assert env.metadata["is_parallelizable"] is True
    assert str(env) == env.metadata["name"] == "copo_sdp_intersection_v0"
    with pytest.raises(ValueError, match="render_mode"):
        copo_sdp.parallel_env("intersection", render_mode="human")
    with pytest.raises(NotImplementedError, match="state"):
        env.state()
    env.close()
    obs, infos = env.reset(seed=0, options={"unused": 1})
    assert env.num_agents == len(env.agents) == 6
    assert env.max_num_agents == len(env.possible_agents) >= env.num_agents
    assert set(env.agents) <= set(env.possible_agents)
    for a in env.agents:
        space = env.observation_space(a)
        assert space is env.observation_space(env.possible_agents[-1])  # the same for every name
        assert space.shape == obs[a].shape and space.dtype == np.float32
        assert space.contains(obs[a])
        act = env.action_space(a)
        assert act.shape == (2,) and np.all(act.low == -1) and np.all(act.high == 1)
        act.seed(1)
        assert act.contains(act.sample())
    frame = env.render()
    assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8


def test_spaces_are_gymnasium_when_importable():
    space = small_env("roundabout").observation_space("agent0")
    if pettingzoo is None:
        assert isinstance(space, copo_sdp.CompatBox)
    else:
        assert isinstance(space, gymnasium.spaces.Box)
        assert copo_sdp.Box is gymnasium.spaces.Box


def test_cleanrl_style_example_runs(root):
    """The CleanRL-shaped PPO example: its masks and auto-reset hold over a scene's reset."""
    import subprocess
    script = root / "learner" / "python" / "examples" / "cleanrl_style_ppo.py"
    out = subprocess.run([sys.executable, str(script), "--iterations", "2", "--num-steps", "40",
                          "--num-agents", "4"], check=True, capture_output=True, text=True,
                         env=dict(os.environ, OMP_NUM_THREADS="1"), timeout=300).stdout
    rows = [line for line in out.splitlines() if line.startswith("iteration")]
    assert len(rows) == 2 and all("samples" in r for r in rows)
