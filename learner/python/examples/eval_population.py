"""Evaluates a trained population from its export in Python, as copo_eval does (stochastic
actions, LCF drawn at spawn), prints a success table, and writes an MP4 of the first episode.

    PYTHONPATH=build/python /usr/bin/python3 learner/python/examples/eval_population.py \
        docs/results/campaign/roundabout_copo_s1/policy.bin --episodes 3 --video /tmp/roundabout.mp4
"""
import argparse
import shutil
import subprocess
from collections import Counter

import numpy as np

import copo_sdp

ap = argparse.ArgumentParser()
ap.add_argument("policy")
ap.add_argument("--episodes", type=int, default=3)
ap.add_argument("--video", default="")
ap.add_argument("--idm-fraction", type=float, default=0.0)
args = ap.parse_args()

policy = copo_sdp.load_policy(args.policy)
print(f"{policy.algorithm} on {policy.scene} after {policy.env_steps} env steps; LCF {policy.lcf}")
rows = []
for e in range(args.episodes):
    env = policy.env(idm_fraction=args.idm_fraction)
    driver = policy.driver(rng_seed=100 + e)
    env.reset(seed=e)
    frames, ended = [], Counter()
    while env.agents:
        if e == 0 and args.video:
            frames.append(env.render(width=640))
        _, _, term, trunc, info = env.step(driver.act(env))
        for a in term:
            if term[a] or trunc[a]:
                ended[info[a]["termination"]] += 1
    n = sum(ended.values())
    rows.append({k: ended[k] / n for k in ("success", "crash", "out_of_road", "max_step")})
    if frames:
        if not shutil.which("ffmpeg"):
            print("no ffmpeg on PATH: no video")
        else:
            h, w, _ = frames[0].shape
            cmd = ["ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
                   "-s", f"{w}x{h}", "-r", "10", "-i", "-", "-pix_fmt", "yuv420p",
                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", args.video]
            subprocess.run(cmd, input=np.stack(frames).tobytes(), check=True)
            print(f"wrote {args.video} ({len(frames)} frames)")
print("| episode | success | crash | out of road | max step |")
print("|---|---|---|---|---|")
for e, r in enumerate(rows):
    print(f"| {e} | {r['success']:.3f} | {r['crash']:.3f} | {r['out_of_road']:.3f} | "
          f"{r['max_step']:.3f} |")
mean = {k: np.mean([r[k] for r in rows]) for k in rows[0]}
print(f"| mean | {mean['success']:.3f} | {mean['crash']:.3f} | {mean['out_of_road']:.3f} | "
      f"{mean['max_step']:.3f} |")
