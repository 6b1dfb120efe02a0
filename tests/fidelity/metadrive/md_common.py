"""Shared set-up for driving this project's policies inside MetaDrive 0.2.5 (see README.md here).

Needs, in one process: MetaDrive 0.2.5 importable (`source /work/md/env.sh`) and this project's
Python package (PYTHONPATH=/work/main/build/python). Run with /usr/bin/python3.
"""
import importlib
import os
import sys

import numpy as np

# Our scene name -> (MetaDrive module, env class).
MD_ENVS = {
    "roundabout": ("metadrive.envs.marl_envs.marl_inout_roundabout", "MultiAgentRoundaboutEnv"),
    "intersection": ("metadrive.envs.marl_envs.marl_intersection", "MultiAgentIntersectionEnv"),
    "tollgate": ("metadrive.envs.marl_envs.marl_tollgate", "MultiAgentTollgateEnv"),
    "bottleneck": ("metadrive.envs.marl_envs.marl_bottleneck", "MultiAgentBottleneckEnv"),
    "parking_lot": ("metadrive.envs.marl_envs.marl_parking_lot", "MultiAgentParkingLotEnv"),
}


def ensure_hash_seed():
    """The Parking Lot's destination choice iterates a Python set of roads (string hashes), so
    MetaDrive runs are only reproducible with a fixed PYTHONHASHSEED: re-exec with 0 if unset."""
    if os.environ.get("PYTHONHASHSEED") != "0":
        os.environ["PYTHONHASHSEED"] = "0"
        os.execv(sys.executable, [sys.executable] + sys.argv)


class SeededEnv:
    """A MetaDrive multi-agent env whose spawn and respawn randomness is seeded per episode:
    the initial slot choice and jitter from RandomState(seed) (SpawnManager.np_random) and the
    respawn-place choice from RandomState(seed + 1) (upstream draws it from OS entropy), the
    scheme of the reference pack's evaluation."""

    def __init__(self, scene, **config):
        mod, cls = MD_ENVS[scene]
        env_cls = getattr(importlib.import_module(mod), cls)
        cfg = dict(use_render=False, offscreen_render=False)
        cfg.update(config)
        self.env = env_cls(cfg)
        self._respawn_rng = np.random.RandomState(0)
        import metadrive.envs.marl_envs.multi_agent_metadrive as mam
        from metadrive.utils.random_utils import get_np_random as original
        holder = self

        def seeded(seed=None, return_seed=False):
            if seed is None and not return_seed:
                return holder._respawn_rng
            return original(seed, return_seed)

        mam.get_np_random = seeded
        # The Parking Lot has its own respawn (same draw, its module's get_np_random).
        if scene == "parking_lot":
            importlib.import_module(mod).get_np_random = seeded
        self.env.lazy_init()

    def reset(self, seed):
        self.env.engine.spawn_manager.np_random = np.random.RandomState(seed)
        self._respawn_rng = np.random.RandomState(seed + 1)
        return self.env.reset()

    def step(self, actions):
        return self.env.step(actions)

    @property
    def vehicles(self):
        return self.env.vehicles

    def close(self):
        self.env.close()


def load_policy(path):
    import copo_sdp
    return copo_sdp.load_policy(path)
