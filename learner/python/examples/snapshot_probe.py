"""What a run's policy does at each of its snapshots, to look into out-of-road bursts in training.

    PYTHONPATH=build/python /usr/bin/python3 learner/python/examples/snapshot_probe.py \
        runs/campaign/roundabout_copo_s2 [--after 300000] [--at 288000,320000 --episodes 4]

For every snapshot (RUN/snapshots/checkpoint_*.bin): the mean of the policy's mean action
(steering, acceleration) over one fixed set of observations, beside the out-of-road share of the
training batch that this snapshot's policy sampled (the next progress.csv row), and their
correlation over the snapshots after --after. The observations are one episode's, driven by the
snapshot a third of the way through, every 5th agent step, LCF input 0. With --at, test episodes
of those snapshots (stochastic actions, LCF drawn at spawn, as copo_eval runs them): the share of
lives that end out of road and how far from the map's centre (the middle of where lives end) they
end. Needs the run directory with its snapshots (the campaign commits only the final export).
"""
import argparse
import csv
import pathlib
import re
import sys

import numpy as np

import copo_sdp

BINS = [0, 20, 25, 30, 35, 40, 50, 70, np.inf]


def snapshots(run):
    out = []
    for f in sorted((run / "snapshots").glob("checkpoint_*.bin")):
        m = re.search(r"checkpoint_(\d+)\.bin$", f.name)
        if m:
            out.append((int(m.group(1)), f))
    return out


def probe_observations(policy, steps=600, every=5, seed=3):
    env = policy.env()
    driver = policy.driver(rng_seed=7)
    obs, _ = env.reset(seed=seed)
    rows = []
    for _ in range(steps):
        if not env.agents:
            break
        rows += [obs[a] for a in env.agents]
        obs, _, _, _, _ = env.step(driver.act(env))
    return np.array(rows[::every], dtype=np.float32)


def out_of_road_ends(policy, episodes):
    """(ended lives, [(x, y) of each out-of-road end], positions of every end)."""
    ended, out, every = 0, [], []
    for e in range(episodes):
        env = policy.env()
        driver = policy.driver(rng_seed=50 + e)
        env.reset(seed=20 + e)
        while env.agents:
            _, _, term, trunc, info = env.step(driver.act(env))
            for a in term:
                if term[a] or trunc[a]:
                    ended += 1
                    every.append(info[a]["position"])
                    if info[a]["termination"] == "out_of_road":
                        out.append(info[a]["position"])
    return ended, out, every


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=pathlib.Path)
    ap.add_argument("--after", type=int, default=300000, help="env steps after which the correlation is taken")
    ap.add_argument("--at", default="", help="snapshots (env steps, comma-separated) to run test episodes of")
    ap.add_argument("--episodes", type=int, default=4)
    a = ap.parse_args()
    snaps = snapshots(a.run)
    if not snaps:
        raise SystemExit(f"snapshot_probe.py: no snapshots in {a.run}/snapshots")
    try:
        with open(a.run / "progress.csv", newline="") as f:
            prog = {int(r["env_steps"]): float(r["out_of_road_rate"]) for r in csv.DictReader(f)}
    except (OSError, KeyError, ValueError) as e:
        raise SystemExit(f"snapshot_probe.py: {a.run}/progress.csv: unreadable ({e})")
    keys = sorted(prog)
    obs = probe_observations(copo_sdp.load_policy(str(snaps[len(snaps) // 3][1])))
    lcf = np.zeros(len(obs), dtype=np.float32)
    print(f"# {a.run.name}: {len(snaps)} snapshots, {len(obs)} probe observations\n")
    print("| snapshot (env steps) | mean steering | mean acceleration | next batch out of road |")
    print("|---|---|---|---|")
    rows = []
    for steps, path in snaps:
        nxt = [k for k in keys if k > steps]
        if not nxt:
            continue
        m = copo_sdp.load_policy(str(path)).act(obs, lcf=lcf, deterministic=True)
        rows.append((steps, float(m[:, 0].mean()), float(m[:, 1].mean()), prog[nxt[0]]))
        print("| %d | %+.3f | %+.3f | %.3f |" % rows[-1])
    late = np.array([r for r in rows if r[0] > a.after])
    if len(late) >= 3:
        c = np.corrcoef(late[:, 1], late[:, 3])[0, 1]
        print(f"\n- correlation of the mean steering with the next batch's out-of-road share over the "
              f"{len(late)} snapshots after {a.after}: {c:+.2f}")
    at = [int(s) for s in a.at.split(",") if s]
    by_steps = dict(snaps)
    missing = [s for s in at if s not in by_steps]
    if missing:
        raise SystemExit(f"snapshot_probe.py: no snapshot at {missing} (have {[s for s, _ in snaps]})")
    if at:
        ends = {s: out_of_road_ends(copo_sdp.load_policy(str(by_steps[s])), a.episodes) for s in at}
        every = np.array([p for _, _, e in ends.values() for p in e])
        centre = (every.min(0) + every.max(0)) / 2
        labels = [f"{BINS[k]:g}-{BINS[k + 1]:g} m" for k in range(len(BINS) - 1)]
        print(f"\n## Test episodes ({a.episodes} per snapshot): where lives end out of road, by distance "
              f"from ({centre[0]:.1f}, {centre[1]:.1f})\n")
        print("| snapshot | lives | out of road | " + " | ".join(labels) + " |")
        print("|---|---|---|" + "---|" * len(labels))
        for s, (n, out, _) in ends.items():
            r = [float(np.hypot(*(np.array(p) - centre))) for p in out]
            h = np.histogram(r, bins=BINS)[0]
            print(f"| {s} | {n} | {len(out) / max(n, 1):.3f} | " + " | ".join(str(int(v)) for v in h) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
