"""N scenes stepped together in C++, exchanging fixed-shape numpy arrays."""
import numpy as np

from . import _core
from .parallel_env import settings_list


class VectorEnv:
    """``VectorEnv(scene, num_envs, threads=1, seed=0, **settings)``.

    Arrays are [num_envs, max_agents(, ...)], views of C++ buffers that every reset() and step()
    rewrite in place (copy what you keep). Slot m of scene e holds one agent from its first
    observation (``spawned``) to the step in which it ends; ``alive`` marks the slots that take
    actions in the next step, ``valid`` those reported by this step (alive, just ended, or new).
    max_agents is 2 x num_agents: the agents that acted in a step and those spawned in it report
    side by side. A scene whose episode ended is reset on the next step (its actions are ignored
    then; ``episode_reset`` marks it), with the next seed of its own sequence.
    """

    def __init__(self, scene="intersection", num_envs=1, threads=1, seed=0,
                 neighbourhood_radius=10.0, **settings):
        self.scene_name = scene
        self._env = _core.VectorEnv(scene, num_envs, settings_list(settings), threads,
                                    neighbourhood_radius)
        self.num_envs = num_envs
        self.max_agents = self._env.max_agents
        self.obs_dim = self._env.obs_dim
        self.seed = seed
        self._arrays = self._env.arrays()

    def reset(self, seeds=None):
        """Scene e starts from seeds[e] (default: seed + 1000003 e). Returns the arrays."""
        if seeds is None:
            seeds = [self.seed + 1000003 * e for e in range(self.num_envs)]
        self._env.reset([int(s) for s in seeds])
        return self._arrays

    def step(self, actions):
        """actions: [num_envs, max_agents, 2] float32 (only alive slots are read)."""
        x = np.asarray(actions)
        if x.dtype.kind not in "fiu":
            raise ValueError(f"actions: dtype {x.dtype}, expected floats")
        shape = (self.num_envs, self.max_agents, 2)
        if x.shape != shape:
            raise ValueError(f"actions: shape {x.shape}, expected {shape}")
        x = np.ascontiguousarray(x, dtype=np.float32)
        bad = ~np.isfinite(x).all(axis=2) & (self._arrays["alive"] == 1)
        if bad.any():
            e, m = np.argwhere(bad)[0]
            raise ValueError(f"actions[{e}, {m}] (agent {self._arrays['ids'][e, m]}) is not finite")
        self._env.step(x)
        return self._arrays

    @property
    def arrays(self):
        return self._arrays

    def agents_within(self, env, agent_id, radius):
        """Ids of the other agents of scene ``env`` within ``radius`` metres of ``agent_id``."""
        return self._env.agents_within(int(env), int(agent_id), float(radius))

    def sample_actions(self, rng):
        return rng.uniform(-1, 1, (self.num_envs, self.max_agents, 2)).astype(np.float32)
