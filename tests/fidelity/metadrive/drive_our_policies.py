#!/usr/bin/env python3
"""Drive this project's trained populations (docs/results/campaign/<run>/policy.bin) in MetaDrive
0.2.5 with MetaDrive's default multi-agent config of the scene, under our evaluation protocol,
and compare with the same policy evaluated in our scene.

    source /work/md/env.sh
    export PYTHONPATH=$PYTHONPATH:/work/main/build/python
    nice -n 10 /usr/bin/python3 drive_our_policies.py --runs roundabout_ipo_s0,roundabout_copo_s0 \
        --episodes 20 --out results/our_policies_in_metadrive.csv
    /usr/bin/python3 drive_our_policies.py --summary --out results/our_policies_in_metadrive.csv

Protocol, as our copo_eval runs it (actor/evaluation.cpp run_episode, actor/policy_driver.cpp,
learner/population_eval.cpp):
  * stochastic actions: each alive agent samples from the policy's Gaussian every step (the
    scene clips; here MetaDrive clips to [-1, 1]); only agents not yet done act;
  * CoPO: each agent draws its LCF u ~ N(mean, std) clipped to [-1, 1] once, when it appears
    (at reset or respawn), from the learned distribution (common/rl/lcf.h), and its observation
    carries (u + 1) / 2;
  * an episode runs until the simulator's episode end (MetaDrive's "__all__");
  * each agent that ends counts once, by the first of: success (arrive_dest), out of road,
    crash (vehicle, object or building), max step (ours: sim/scene.cpp
    compute_reward_and_termination; MetaDrive's flags can hold together, ours are exclusive);
    rates are per episode over the agents that ended in it, then mean over episodes;
  * speed: the mean of every acting agent's speed (km/h) over all its steps in the episode,
    pooled over agents (EpisodeOutcome::speed_kmh_mean), agents that just spawned excluded.
Seeds: episode e uses seed 1000 + e (as the reference pack's eval): spawn slots and jitter
RandomState(seed), respawn places RandomState(seed + 1) (md_common.SeededEnv), policy noise from
copo_sdp's act(seed = (seed + 1000003) * 100003 + env step), LCF draws RandomState(seed + 2000003).
"""
import argparse
import csv
import json
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import obs_adapter  # noqa: E402

CAMPAIGN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "docs", "results", "campaign")
FIELDS = ["scene", "run", "algo", "seed", "episode", "success", "crash", "out_of_road", "max_step",
          "mean_speed_kmh", "agents_ended", "env_steps", "episode_seed", "agents_appeared",
          "crash_any", "out_of_road_any", "n_success", "n_crash", "n_out_of_road", "n_max_step",
          "mode", "wall_s"]
EVENT_FIELDS = ["run", "episode", "env_step", "agent", "reason", "x", "y", "heading", "speed_kmh",
                "road", "lane", "on_lane", "on_white_continuous_line", "on_yellow_continuous_line",
                "crash_sidewalk", "crash_vehicle", "crash_object", "crash_building", "agent_age",
                "near_dist", "near_ahead", "near_side", "near_speed_kmh", "near_dying", "near_heading_diff",
                "near_ended_steps_ago"]


def parse_run(run):
    """"bottleneck_copo_network3_s0" -> ("bottleneck", "copo_network3", 0)."""
    rest, seed = run.rsplit("_", 1)
    scene = next((s for s in sorted(obs_adapter.OBS_DIM, key=len, reverse=True) if rest.startswith(s + "_")), None)
    if scene is None or not seed.startswith("s") or not seed[1:].isdigit():
        raise SystemExit(f"{run}: not a campaign run name (SCENE_ALGO_sSEED)")
    return scene, rest[len(scene) + 1:], int(seed[1:])


def classify(info):
    """Our priority: success, out of road, crash, max step."""
    if info.get("arrive_dest", False):
        return "success"
    if info.get("out_of_road", False):
        return "out_of_road"
    if info.get("crash", False) or info.get("crash_vehicle", False) or \
            info.get("crash_object", False) or info.get("crash_building", False):
        return "crash"
    return "max_step"


def nearest_other(env, v):
    """The nearest other vehicle (alive or still standing as an obstacle): its distance, its
    offset ahead / to the right of the ego (MetaDrive's projection), speed, and whether it has
    already ended (MetaDrive keeps ended vehicles for delay_done steps)."""
    am = env.env.engine.agent_manager
    delay = env.env.config["delay_done"]
    dying = {id(x): delay - left for x, left in am._dying_objects.values()}
    best = None
    for o in am.get_vehicle_list():
        if o is v:
            continue
        d = (o.position[0] - v.position[0], o.position[1] - v.position[1])
        dist = math.hypot(*d)
        if best is None or dist < best[0]:
            best = (dist, o, d)
    if best is None:
        return {}
    dist, o, d = best
    ahead, side = v.projection(d)
    return dict(near_dist="%.2f" % dist, near_ahead="%.2f" % ahead, near_side="%.2f" % side,
                near_speed_kmh="%.2f" % o.speed, near_dying=int(id(o) in dying),
                near_ended_steps_ago=dying.get(id(o), ""),
                near_heading_diff="%.3f" % math.remainder(o.heading_theta - v.heading_theta, 2 * math.pi))


def run_episode(env, scene, policy, seed, deterministic=False, events=None, run="", lane_lines="metadrive",
                trace=None, trace_steps=0, trace_adapted=False, trace_digits=6):
    """trace: a file to record the first trace_steps steps in as a trace (every row's observation
    and the applied actions, for copo_replay --trace); trace_adapted: the observations as the
    policy reads them (obs_adapter.adapt) instead of MetaDrive's own."""
    rng_lcf = np.random.RandomState(seed + 2000003)
    lcf = policy.lcf
    mean_u = lcf.mean_deg / 90.0 if lcf is not None else None
    std_u = lcf.std_deg / 90.0 if lcf is not None else None
    toll = obs_adapter.TollCounter() if scene == "tollgate" else None
    conv = obs_adapter.conventions(policy.config_text)  # the policy's own observation conventions
    t0 = time.time()
    o = env.reset(seed)
    rays = None
    if lane_lines == "ours" and "lane_line" in obs_adapter.layout(scene):
        if getattr(env, "_lane_rays", None) is None:  # the map is built once per env
            env._lane_rays = obs_adapter.LaneLineRays(env.env)
        rays = env._lane_rays
    u = {}
    appeared = []

    def adopt(keys):
        for k in keys:
            if k not in u:
                appeared.append(k)
                u[k] = float(np.clip(rng_lcf.normal(mean_u, std_u), -1.0, 1.0)) if lcf else 0.0

    adopt(sorted(o, key=lambda s: int(s[5:])))
    writer = None

    def as_read(obs, vehicles):
        if not trace_adapted:
            return obs
        out = {}
        for k in obs:
            v = env.vehicles.get(k) or vehicles.get(k)
            st = obs_adapter.vehicle_state(v)
            if rays is not None:
                st["lane_line"] = rays.scan(v)
            if toll is not None:  # the Tollgate's flags as of the last count (not advanced here)
                st["toll_inside"], st["toll_steps"] = False, toll.steps.get(k, 0)
            out[k] = obs_adapter.adapt(scene, obs[k], st, conv)
        return out

    if trace is not None:
        from trace_writer import TraceWriter
        writer = TraceWriter(trace, env.env, len(next(iter(o.values()))), digits=trace_digits)
        writer.rows(0, as_read(o, {}))
    done = {}
    ended = {}
    raw_crash = raw_out = 0
    speed_sum, agent_steps, steps = 0.0, 0, 0
    while True:
        live = [k for k in o if not done.get(k, False) and k in env.vehicles]
        actions = {}
        if live:
            X = np.empty((len(live), obs_adapter.OBS_DIM[scene]), np.float32)
            for n, k in enumerate(live):
                v = env.vehicles[k]
                st = obs_adapter.vehicle_state(v)
                if rays is not None:
                    st["lane_line"] = rays.scan(v)
                if toll is not None:
                    st["toll_inside"], st["toll_steps"] = toll.update(k, v)
                X[n] = obs_adapter.adapt(scene, o[k], st, conv)
            A = policy.act(X, lcf=np.array([u[k] for k in live]) if lcf else None,
                           deterministic=deterministic, seed=(seed + 1000003) * 100003 + steps)
            for n, k in enumerate(live):
                actions[k] = [obs_adapter.STEER_SIGN * float(A[n, 0]), float(A[n, 1])]
        vrefs = {k: env.vehicles[k] for k in live}
        o, r, d, info = env.step(actions)
        steps += 1
        if writer is not None and steps <= trace_steps:
            writer.rows(steps, as_read(o, vrefs), actions, r, d, info, vrefs)
        for k in actions:
            if k in info:
                speed_sum += float(info[k].get("velocity", vrefs[k].speed))
                agent_steps += 1
        for k, dd in d.items():
            if k == "__all__" or not dd or k in ended:
                continue
            i = info.get(k, {})
            ended[k] = classify(i)
            raw_crash += bool(i.get("crash", False))
            raw_out += bool(i.get("out_of_road", False))
            if events is not None and k in vrefs:
                v = vrefs[k]
                p = v.position
                li = v.lane_index
                events.append(dict(
                    run=run, episode=seed, env_step=steps, agent=k, reason=ended[k],
                    x="%.3f" % p[0], y="%.3f" % (-p[1] - 3.5), heading="%.4f" % (-v.heading_theta),
                    speed_kmh="%.2f" % v.speed, road="%s|%s" % (li[0], li[1]), lane=li[2],
                    on_lane=int(bool(v.on_lane)),
                    on_white_continuous_line=int(bool(v.on_white_continuous_line)),
                    on_yellow_continuous_line=int(bool(v.on_yellow_continuous_line)),
                    crash_sidewalk=int(bool(v.crash_sidewalk)),
                    crash_vehicle=int(bool(i.get("crash_vehicle", False))),
                    crash_object=int(bool(i.get("crash_object", False))),
                    crash_building=int(bool(i.get("crash_building", False))),
                    agent_age=i.get("episode_length", ""), **nearest_other(env, v)))
        adopt([k for k in sorted(o, key=lambda s: int(s[5:])) if k not in u])
        done = d
        if d.get("__all__", False):
            break
    n = len(ended)
    cnt = {c: sum(1 for x in ended.values() if x == c) for c in ("success", "crash", "out_of_road", "max_step")}
    rate = {c: (cnt[c] / n if n else 0.0) for c in cnt}
    return dict(success=rate["success"], crash=rate["crash"], out_of_road=rate["out_of_road"],
                max_step=rate["max_step"], mean_speed_kmh=speed_sum / agent_steps if agent_steps else 0.0,
                agents_ended=n, env_steps=steps, agents_appeared=len(appeared),
                crash_any=raw_crash / n if n else 0.0, out_of_road_any=raw_out / n if n else 0.0,
                n_success=cnt["success"], n_crash=cnt["crash"], n_out_of_road=cnt["out_of_road"],
                n_max_step=cnt["max_step"], wall_s=time.time() - t0)


def done_rows(path, mode):
    have = set()
    if os.path.exists(path):
        with open(path) as f:
            for row in csv.DictReader(f):
                if row.get("mode", "stochastic") == mode:
                    have.add((row["run"], int(row["episode"])))
    return have


def evaluate(args):
    import md_common
    runs = args.runs.split(",")
    if any(parse_run(r)[0] == "parking_lot" for r in runs):
        md_common.ensure_hash_seed()
    mode = "deterministic" if args.deterministic else "stochastic"
    md_config = json.loads(args.md_config) if args.md_config else {}
    if md_config:
        mode += " " + json.dumps(md_config, sort_keys=True).replace(",", ";")
    if args.lane_lines == "ours":
        mode += " lane_lines=ours"
    have = done_rows(args.out, mode)
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    new = not os.path.exists(args.out)
    f = open(args.out, "a", newline="")
    w = csv.DictWriter(f, FIELDS)
    if new:
        w.writeheader()
    ev_f = ev_w = None
    if args.events_out:
        if os.path.exists(args.events_out):
            with open(args.events_out) as ef:
                if ef.readline().strip().split(",") != EVENT_FIELDS:  # older columns: keep it aside
                    k = 1
                    while os.path.exists("%s.v%d" % (args.events_out, k)):
                        k += 1
                    os.replace(args.events_out, "%s.v%d" % (args.events_out, k))
        ev_new = not os.path.exists(args.events_out)
        ev_f = open(args.events_out, "a", newline="")
        ev_w = csv.DictWriter(ev_f, EVENT_FIELDS)
        if ev_new:
            ev_w.writeheader()
    env, env_scene = None, None
    try:
        for run in sorted(runs, key=lambda r: parse_run(r)[0]):
            scene, algo, seed = parse_run(run)
            todo = [e for e in range(args.first_episode, args.first_episode + args.episodes) if (run, e) not in have]
            if not todo:
                continue
            policy = md_common.load_policy(os.path.join(args.campaign, run, "policy.bin"))
            if policy.scene != scene or policy.obs_dim != obs_adapter.OBS_DIM[scene]:
                raise SystemExit(f"{run}: policy of {policy.scene} with {policy.obs_dim} inputs")
            if env_scene != scene:
                if env is not None:
                    env.close()
                env, env_scene = md_common.SeededEnv(scene, **md_config), scene
            for e in todo:
                ep_seed = args.seed_base + e
                events = [] if ev_w is not None else None
                trace = None
                if args.trace_out and e == todo[0]:
                    trace = open(args.trace_out.replace("{run}", run), "w", newline="")
                res = run_episode(env, scene, policy, ep_seed, args.deterministic, events, run, args.lane_lines,
                                  trace, args.trace_steps, args.trace_obs == "adapted", args.trace_digits)
                if trace is not None:
                    trace.close()
                row = dict(scene=scene, run=run, algo=algo, seed=seed, episode=e, episode_seed=ep_seed, mode=mode, **res)
                w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in row.items()})
                f.flush()
                if ev_w is not None:
                    for x in events:
                        x["episode"] = e
                        ev_w.writerow(x)
                    ev_f.flush()
                print("%s ep%d: steps %d ended %d success %.3f crash %.3f out %.3f max %.3f speed %.1f (%.0fs)" % (
                    run, e, res["env_steps"], res["agents_ended"], res["success"], res["crash"],
                    res["out_of_road"], res["max_step"], res["mean_speed_kmh"], res["wall_s"]), flush=True)
    finally:
        if env is not None:
            env.close()
        f.close()
        if ev_f:
            ev_f.close()


def ms(x):
    x = np.asarray(x, float)
    return x.mean(), (x.std() if len(x) > 1 else 0.0)  # population std, as copo_eval prints


def summary(args):
    rows = {}
    with open(args.out) as f:
        for r in csv.DictReader(f):
            want = "deterministic" if args.deterministic else "stochastic"
            if args.md_config:
                want += " " + json.dumps(json.loads(args.md_config), sort_keys=True).replace(",", ";")
            if args.lane_lines == "ours":
                want += " lane_lines=ours"
            if r.get("mode", "stochastic") != want:
                continue
            rows.setdefault(r["run"], []).append(r)
    order = ["roundabout", "intersection", "tollgate", "bottleneck", "parking_lot"]
    print("| run | episodes (ours / MD) | success ours | success MD | diff | crash ours | crash MD | diff | "
          "out of road ours | out of road MD | diff | speed km/h ours | speed MD | agents/episode ours | MD (appeared) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for run in sorted(rows, key=lambda r: (order.index(parse_run(r)[0]), parse_run(r)[2], parse_run(r)[1])):
        rs = rows[run]
        ours = {}
        p = os.path.join(args.campaign, run, "protocols.csv")
        if os.path.exists(p):
            for r in csv.DictReader(open(p)):
                if r["protocol"] == "final":
                    ours = dict(success=float(r["success"]), crash=float(r["crash"]),
                                out=float(r["out_of_road"]), episodes=r["episodes"])
        p = os.path.join(args.campaign, run, "evaluation.csv")
        if os.path.exists(p):
            for r in csv.DictReader(open(p)):
                if float(r["idm_fraction"]) == 0.0:
                    ours.update(speed=float(r["speed_kmh_mean"]), agents=float(r["agents_mean"]))
        md = {k: ms([float(r[k]) for r in rs]) for k in ("success", "crash", "out_of_road", "mean_speed_kmh", "agents_appeared")}
        cells = [run, "%s / %d" % (ours.get("episodes", "-"), len(rs))]
        for ok, mk in (("success", "success"), ("crash", "crash"), ("out", "out_of_road")):
            m, s = md[mk]
            o = ours.get(ok)
            cells += ["%.3f" % o if o is not None else "-", "%.3f ± %.3f" % (m, s),
                      "%+.3f" % (m - o) if o is not None else "-"]
        cells += ["%.1f" % ours["speed"] if "speed" in ours else "-", "%.1f ± %.1f" % md["mean_speed_kmh"],
                  "%.0f" % ours["agents"] if "agents" in ours else "-", "%.0f" % md["agents_appeared"][0]]
        print("| " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", default="", help="comma-separated campaign run names, e.g. roundabout_ipo_s0")
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--first-episode", type=int, default=0)
    ap.add_argument("--seed-base", type=int, default=1000)
    ap.add_argument("--deterministic", action="store_true", help="act with the Gaussian mean (diagnostic)")
    ap.add_argument("--md-config", default="", help='diagnostic: JSON of MetaDrive config overrides, e.g. \'{"delay_done": 10}\' (recorded in the mode column)')
    ap.add_argument("--lane-lines", choices=["metadrive", "ours"], default="metadrive",
                    help="Bottleneck/Tollgate lane-line rays: MetaDrive's (broken lines as dashes, default) or "
                         "recomputed our way from MetaDrive's lanes (obs_adapter.LaneLineRays; diagnostic)")
    ap.add_argument("--campaign", default=CAMPAIGN)
    ap.add_argument("--out", default=os.path.join(HERE, "results", "our_policies_in_metadrive.csv"))
    ap.add_argument("--events-out", default=None, help="optional CSV, one row per agent termination")
    ap.add_argument("--trace-out", default=None,
                    help="record each run's first episode as a trace here ({run} is replaced), in the shared "
                         "format with every row's observation, for copo_replay --trace")
    ap.add_argument("--trace-steps", type=int, default=300, help="steps of the episode --trace-out records")
    ap.add_argument("--trace-digits", type=int, default=6,
                    help="significant digits of the trace's observation values (6: under 2 MB for 240 steps)")
    ap.add_argument("--trace-obs", choices=["metadrive", "adapted"], default="metadrive",
                    help="the trace's observations: MetaDrive's (compare with copo_replay, MetaDrive's "
                         "conventions) or as our policy read them (copo_replay --set metadrive_ego_obs=false "
                         "and the policy's own settings)")
    ap.add_argument("--summary", action="store_true", help="print the Markdown comparison table and exit")
    args = ap.parse_args()
    if args.summary:
        summary(args)
    else:
        if not args.runs:
            ap.error("--runs is required")
        evaluate(args)


if __name__ == "__main__":
    main()
