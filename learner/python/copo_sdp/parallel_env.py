"""The scenes as a PettingZoo parallel environment (the Parallel API, dynamic agents).

When PettingZoo is importable, ParallelEnv is a subclass of ``pettingzoo.ParallelEnv``; without
it (Debian packages neither PettingZoo nor Gymnasium), of a base with the same attributes and
methods, so that code written against PettingZoo runs the same either way.
"""
import numpy as np

from . import _core
from .spaces import Box

try:
    from pettingzoo import ParallelEnv as _Base
except ImportError:

    class _Base:
        """What ``pettingzoo.ParallelEnv`` defines that ParallelEnv does not override."""

        def __str__(self):
            return self.metadata.get("name", type(self).__name__)

        @property
        def unwrapped(self):
            return self

TERMINATIONS = _core.termination_names()  # none, success, crash, out_of_road, max_step
_MAX_STEP = TERMINATIONS.index("max_step")


def settings_list(settings):
    """{"num_agents": 20, "reward.success_reward": 5} -> ["num_agents=20", ...] (the --set keys)."""
    out = []
    for key, value in settings.items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        out.append(f"{key}={value}")
    return out


def check_action(agent, action):
    """[steering, throttle] as float32, or ValueError naming the agent and what is wrong."""
    x = np.asarray(action)
    if x.dtype.kind not in "fiu":
        raise ValueError(f"action of {agent}: dtype {x.dtype}, expected floats")
    if x.shape != (2,):
        raise ValueError(f"action of {agent}: shape {x.shape}, expected (2,) = [steering, throttle]")
    x = x.astype(np.float32)
    if not np.all(np.isfinite(x)):
        raise ValueError(f"action of {agent}: {x.tolist()} is not finite")
    return x


class ParallelEnv(_Base):
    """One scene. Agents are named ``agent{id}`` by their never-reused per-episode ids; they
    appear when their vehicle spawns and leave ``agents`` the step after they end (success,
    crash, out of road: terminated; a step limit: truncated).

    ``settings`` are the scene fields of the experiment schema (common/proto/experiment.proto),
    as ``--set`` takes them: num_agents, horizon, lidar_range, respawn, idm_fraction,
    reward.success_reward, ...
    """

    # "human" is not offered: render() returns the picture as an array (rgb_array).
    metadata = {"render_modes": ["rgb_array"], "name": "copo_sdp_v0", "is_parallelizable": True,
                "render_fps": 10}

    def __init__(self, scene="intersection", render_mode=None, seed=0, neighbourhood_radius=10.0,
                 _core_scene=None, **settings):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.settings = dict(settings)
        self._scene = _core_scene or _core.Scene(scene, settings_list(self.settings))
        self.scene_name = self._scene.name
        self.neighbourhood_radius = neighbourhood_radius
        self.metadata = dict(self.metadata, name=f"copo_sdp_{scene}_v0")
        # Ids per episode are bounded: the initial agents plus at most one respawn per upstream
        # slot and step while the horizon lasts.
        bound = self._scene.num_agents + self._scene.horizon * self._scene.upstream_slots
        self.possible_agents = [f"agent{i}" for i in range(bound)]
        self.agents = []
        self._obs_space = Box(0.0, 1.0, (self._scene.obs_dim,), np.float32)
        self._act_space = Box(-1.0, 1.0, (2,), np.float32)
        self._rng = np.random.default_rng(seed)
        self._last = None

    # --- spaces -------------------------------------------------------------------------
    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._act_space

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def core(self):
        """The underlying copo_sdp._core.Scene (team rewards, neighbour queries, drivers)."""
        return self._scene

    # --- the API ------------------------------------------------------------------------
    def reset(self, seed=None, options=None):
        if seed is None:
            seed = int(self._rng.integers(0, 2**63 - 1))
        r = self._scene.reset(int(seed))
        self._last = r
        self.agents = [f"agent{i}" for i in r["ids"]]
        obs = {f"agent{i}": r["obs"][k] for k, i in enumerate(r["ids"])}
        infos = {a: {"spawned": True} for a in self.agents}
        return obs, infos

    def step(self, actions):
        if self._last is None:
            raise RuntimeError("step() before reset()")
        if self._last["episode_done"]:
            raise RuntimeError("step() after the episode ended (agents is empty): call reset()")
        alive = set(self.agents)
        for a in actions:
            if a not in alive:
                raise ValueError(f"action for {a!r}, which is not an alive agent (agents: "
                                 f"{len(self.agents)}; ended agents leave agents)")
        names = [a for a in self.agents if a in actions]
        ids = np.array([int(a[5:]) for a in names], dtype=np.int32)
        acts = np.zeros((len(names), 2), np.float32)
        for k, a in enumerate(names):
            acts[k] = check_action(a, actions[a])
        r = self._scene.step(ids, acts)
        self._last = r
        neighbourhood, global_ = self._scene.team_rewards(self.neighbourhood_radius)
        obs, rewards, terminations, truncations, infos = {}, {}, {}, {}, {}
        alive = []
        for k, i in enumerate(r["ids"]):
            a = f"agent{i}"
            obs[a] = r["obs"][k]
            rewards[a] = float(r["reward"][k])
            t = int(r["termination"][k])
            done = bool(r["done"][k])
            terminations[a] = done and t != _MAX_STEP
            truncations[a] = done and t == _MAX_STEP
            x, y, heading, speed, progress = r["pose"][k]
            infos[a] = {"termination": TERMINATIONS[t], "spawned": bool(r["spawned"][k]),
                        "neighbourhood_reward": float(neighbourhood[k]),
                        "global_reward": float(global_[k]), "position": (x, y),
                        "heading": heading, "speed_kmh": speed, "route_progress": progress,
                        "on_route": bool(r["on_route"][k]), "road": int(r["road"][k]),
                        "route_road": int(r["route_road"][k])}
            if not done:
                alive.append(a)
        self.agents = alive
        return obs, rewards, terminations, truncations, infos

    def render(self, width=0):
        """The top-down picture as an RGB array [height, width, 3] (uint8)."""
        return self._scene.render(width)

    def agents_within(self, agent, radius):
        return [f"agent{i}" for i in self._scene.agents_within(int(agent[5:]), radius)]

    def state(self):
        raise NotImplementedError(
            f"state() is not defined for {self.metadata['name']}: the agents' number changes, "
            "so there is no fixed-size global state; use the observations and infos")

    def close(self):
        pass


def parallel_env(scene="intersection", **settings):
    """``copo_sdp.parallel_env("roundabout", num_agents=40)``: a PettingZoo-style parallel env."""
    return ParallelEnv(scene, **settings)
