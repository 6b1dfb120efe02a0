"""Writes a MetaDrive 0.2.5 run as a trace in the shared reference format
(../shared/reference/metadrive/README.md): one CSV row per step and agent with its pose, the
action applied before that step, reward, done and MetaDrive's flags, the vehicle's sampled
engine and brake forces (DefaultVehicle draws them per spawn, and a replay needs them), and its
observation. Used by record_metadrive.py (scripted actions) and drive_our_policies.py (a trained
policy's actions), so `copo_replay --trace` reads both.
"""
import csv

import numpy as np

FLAGS = ["crash_vehicle", "crash_object", "crash_building", "out_of_road", "arrive_dest", "max_step"]


class TraceWriter:
    def __init__(self, f, env, obs_len, all_obs=True, digits=9):
        """f: an open text file; env: the MetaDrive env; all_obs: the observation in every row
        (else only in each agent's first row, for smaller files); digits: significant digits of
        the observation values (6 keeps them far inside the harness's 1e-3 and 0.01 limits)."""
        self._obs_format = "%%.%dg" % digits
        self._w = csv.writer(f)
        self._env = env
        self._all_obs = all_obs
        self._seen = set()
        self._w.writerow(["step", "episode", "env_step", "agent", "x", "y", "heading", "speed_kmh",
                          "speed_ms", "steering", "throttle_brake", "act_steering", "act_throttle",
                          "reward", "cost", "done"] + FLAGS + ["max_engine_force", "max_brake_force",
                                                               "obs_len"] +
                         ["obs_%d" % i for i in range(obs_len)])

    def rows(self, step, obs, acts=None, rewards=None, dones=None, infos=None, vehicles=None):
        """One row per agent in obs. vehicles: those alive before the step (an agent that ended in
        it has already left env.vehicles)."""
        vehicles = vehicles or {}
        for agent in sorted(obs, key=lambda k: (len(k), k)):
            first = agent not in self._seen
            self._seen.add(agent)
            v = self._env.vehicles.get(agent) or vehicles.get(agent)
            pos = v.position
            info = infos.get(agent, {}) if infos else {}
            act = acts.get(agent, ["", ""]) if acts else ["", ""]
            o = np.asarray(obs[agent], dtype=np.float64).ravel()
            values = [self._obs_format % x for x in o] if first or self._all_obs else [""] * len(o)
            self._w.writerow(
                [step, 0, self._env.episode_steps, agent, float(pos[0]), float(pos[1]),
                 float(v.heading_theta), float(v.speed), float(v.speed) / 3.6, float(v.steering),
                 float(getattr(v, "throttle_brake", 0.0)), act[0], act[1],
                 "" if rewards is None else float(rewards.get(agent, float("nan"))),
                 "" if infos is None else float(info.get("cost", float("nan"))),
                 "" if dones is None else int(bool(dones.get(agent, False)))] +
                ["" if infos is None else int(bool(info.get(k, False))) for k in FLAGS] +
                ["%.9g" % v.config["max_engine_force"], "%.9g" % v.config["max_brake_force"],
                 len(o) if values[0] else 0] + values)
