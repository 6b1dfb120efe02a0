"""Trained populations (a policy export or a full checkpoint) from Python."""
import numpy as np

from . import _core


class Lcf:
    """The learned local coordination factor distribution (degrees)."""

    def __init__(self, mean_deg, std_deg):
        self.mean_deg = mean_deg
        self.std_deg = std_deg

    def __repr__(self):
        return f"Lcf(mean={self.mean_deg:.2f} deg, std={self.std_deg:.2f} deg)"


class Policy:
    def __init__(self, path, **settings):
        from .parallel_env import settings_list
        self._core = _core.Policy(path, settings_list(settings))
        self.scene = self._core.scene
        self.algorithm = self._core.algorithm
        self.obs_dim = self._core.obs_dim
        self.num_agents = self._core.num_agents
        self.env_steps = self._core.env_steps
        self.config_text = self._core.config_text
        self.lcf = Lcf(self._core.lcf_mean_deg, self._core.lcf_std_deg) if self._core.uses_lcf \
            else None

    def act(self, observations, lcf=None, deterministic=False, seed=0):
        """Actions [n, 2] for observations [n, obs_dim], batched in C++. With an LCF algorithm
        each row's LCF u in [-1, 1] comes from ``lcf`` or is drawn from the learned distribution.
        Stochastic actions are drawn from ``seed``; deterministic ones are the means."""
        obs = np.ascontiguousarray(observations, dtype=np.float32).reshape(-1, self.obs_dim)
        return self._core.act(obs, lcf, deterministic, int(seed))

    def env(self, **settings):
        """A ParallelEnv of the scene this population was trained in (its whole scene section),
        with scene ``settings`` applied (e.g. idm_fraction=0.5)."""
        from .parallel_env import ParallelEnv, settings_list
        return ParallelEnv(_core_scene=_core.policy_scene(self._core, settings_list(settings)))

    def driver(self, rng_seed=0):
        """A driver of a whole population in one env, as copo_eval runs it: each agent draws its
        LCF when it spawns and samples stochastic actions, from one random stream."""
        return PopulationDriver(self, rng_seed)


class PopulationDriver:
    def __init__(self, policy, rng_seed):
        self._driver = _core.PopulationDriver(policy._core, int(rng_seed))

    def act(self, env):
        """Actions for the alive agents of a ParallelEnv (adopting its newcomers first)."""
        ids, actions = self._driver.act(env.core)
        return {f"agent{i}": actions[k] for k, i in enumerate(ids)}


def load_policy(path, **settings):
    """``copo_sdp.load_policy("docs/results/campaign/roundabout_copo_s1/policy.bin")``."""
    return Policy(path, **settings)
