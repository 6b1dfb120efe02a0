#!/usr/bin/env python3
"""Records a MetaDrive 0.2.5 trace in the shared reference format (one CSV row per step and
agent), with two more columns per row: the vehicle's sampled max_engine_force and
max_brake_force. MetaDrive's multi-agent scenes spawn DefaultVehicle, whose parameters are drawn
per spawn (engine U(750, 850) N, brake U(80, 180) N, from one uniform draw), so a replay needs
them. Run with MetaDrive importable (../shared/tools/metadrive/README.md):

  python3 record_metadrive.py --scene intersection --seed 0 --actions ACTIONS.csv --steps 300 \
      --out intersection_seed0.csv [--num-agents 1 --no-terminate]

Seeding follows the reference pack's: the spawn manager's RNG from get_np_random(seed), the
respawn choices from get_np_random(seed + 1), so the traces equal the pack's row for row.
"""
import argparse
import csv
import gzip
import importlib
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "metadrive"))
from trace_writer import TraceWriter  # noqa: E402

SCENES = {
    "intersection": ("metadrive.envs.marl_envs.marl_intersection", "MultiAgentIntersectionEnv"),
    "roundabout": ("metadrive.envs.marl_envs.marl_inout_roundabout", "MultiAgentRoundaboutEnv"),
    "tollgate": ("metadrive.envs.marl_envs.marl_tollgate", "MultiAgentTollgateEnv"),
    "bottleneck": ("metadrive.envs.marl_envs.marl_bottleneck", "MultiAgentBottleneckEnv"),
    "parkinglot": ("metadrive.envs.marl_envs.marl_parking_lot", "MultiAgentParkingLotEnv"),
}


def read_actions(path):
    """step -> {agent or '*': [steering, throttle]} (the pack's action files)."""
    if not path:
        return {}
    table = {}
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        for row in csv.DictReader(f):
            agent = (row.get("agent") or "*").strip() or "*"
            table.setdefault(int(row["step"]), {})[agent] = [float(row["steering"]),
                                                          float(row["throttle"])]
    return table


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", required=True, choices=sorted(SCENES))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--num-agents", type=int)
    ap.add_argument("--actions", help="CSV step,agent,steering,throttle ('*' for every agent)")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--no-terminate", action="store_true", help="crash_done/out_of_road_done off")
    ap.add_argument("--out", required=True)
    ap.add_argument("--obs", choices=["all", "first"], default="all",
                    help="first: the observation only in each agent's first row (smaller files)")
    a = ap.parse_args()

    module, cls = SCENES[a.scene]
    env_class = getattr(importlib.import_module(module), cls)
    cfg = dict(use_render=False, offscreen_render=False, start_seed=a.seed, environment_num=1)
    if a.num_agents is not None:
        cfg["num_agents"] = a.num_agents
    if a.no_terminate:
        cfg.update(crash_done=False, out_of_road_done=False)
    env = env_class(cfg)

    # MetaDrive 0.2.5 never seeds its spawn manager and draws respawn places from OS entropy:
    # both are replaced by seeded generators of the same distributions.
    from metadrive.utils import random_utils
    respawn_rng = random_utils.get_np_random(a.seed + 1)
    original = random_utils.get_np_random

    def seeded(seed=None, return_seed=False):
        return respawn_rng if seed is None and not return_seed else original(seed, return_seed)

    import metadrive.envs.marl_envs.multi_agent_metadrive as mam
    import metadrive.envs.marl_envs.marl_parking_lot as mpl
    mam.get_np_random = seeded
    mpl.get_np_random = seeded
    env.lazy_init()
    env.engine.spawn_manager.np_random = original(a.seed)

    actions = read_actions(a.actions)
    held = {}

    def action(step, agent):
        given = actions.get(step, {})
        if agent in given:
            held[agent] = given[agent]
        elif "*" in given:
            held[agent] = given["*"]
        return held.get(agent, [0.0, 1.0])

    os.makedirs(os.path.dirname(os.path.abspath(a.out)) or ".", exist_ok=True)
    with open(a.out, "w", newline="") as f:
        obs = env.reset(force_seed=a.seed)
        trace = TraceWriter(f, env, len(next(iter(obs.values()))), all_obs=a.obs == "all")
        trace.rows(0, obs)
        for step in range(1, a.steps + 1):
            acts = {agent: action(step, agent) for agent in env.vehicles}
            vehicles = dict(env.vehicles)  # those that finish leave env.vehicles in step()
            obs, rewards, dones, infos = env.step(acts)
            trace.rows(step, obs, acts, rewards, dones, infos, vehicles)
            if dones.get("__all__"):
                break
    env.close()


if __name__ == "__main__":
    main()
