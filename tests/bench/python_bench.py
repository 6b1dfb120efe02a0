#!/usr/bin/env python3
"""Agent-steps/s of random actions through copo_sdp.parallel_env and copo_sdp.VectorEnv (1, 2
and 8 scenes, one thread), beside copo_sim_bench in the same run; the last line is one JSON
object. Run with the interpreter the package was built for:

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_bench.py --json [--steps 3000]
"""
import argparse
import json
import os
import pathlib
import platform
import subprocess
import time

import numpy as np

import copo_sdp

ap = argparse.ArgumentParser()
ap.add_argument("--scene", default="roundabout")
ap.add_argument("--agents", type=int, default=40)
ap.add_argument("--steps", type=int, default=3000)
ap.add_argument("--json", action="store_true")
args = ap.parse_args()
build = pathlib.Path(os.environ.get("COPO_BUILD_DIR", "build"))
settings = {"num_agents": args.agents}


def cpu_model():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def parallel_env_rate():
    env = copo_sdp.parallel_env(args.scene, **settings)
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    agent_steps, t0 = 0, time.perf_counter()
    for _ in range(args.steps):
        if not env.agents:
            env.reset()
        actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
        agent_steps += len(actions)
        env.step(actions)
    return agent_steps / (time.perf_counter() - t0)


def vector_env_rate(n):
    venv = copo_sdp.VectorEnv(args.scene, n, threads=1, **settings)
    rng = np.random.default_rng(0)
    a = venv.reset()
    steps = max(1, args.steps // n)
    actions = [venv.sample_actions(rng) for _ in range(8)]
    agent_steps, t0 = 0, time.perf_counter()
    for t in range(steps):
        agent_steps += int(a["alive"].sum())
        a = venv.step(actions[t % 8])
    return agent_steps / (time.perf_counter() - t0)


def cpp_rate():
    # The same scene and agents with random-like actions in C++ (its sinusoid reference policy).
    out = subprocess.run([str(build / "tests" / "bench" / "copo_sim_bench"), "--scene", args.scene,
                          "--agents", str(args.agents), "--steps", str(args.steps), "--json"],
                         check=True, capture_output=True, text=True,
                         env=dict(os.environ, OMP_NUM_THREADS="1"))
    return json.loads(out.stdout.strip().splitlines()[-1])["agent_steps_per_s"]


cpp = cpp_rate()
par = parallel_env_rate()
vec = {n: vector_env_rate(n) for n in (1, 2, 8)}
cpp_after = cpp_rate()  # once before and once after: the machine's drift over the run
result = {
    "cpu": cpu_model(), "scene": args.scene, "agents": args.agents, "steps": args.steps,
    "cpp_agent_steps_per_s": round(0.5 * (cpp + cpp_after), 1),
    "cpp_before_after": [round(cpp, 1), round(cpp_after, 1)],
    "parallel_env_agent_steps_per_s": round(par, 1),
    "vector_env_agent_steps_per_s": round(vec[1], 1),
    "vector_env_by_scenes": {str(n): round(v, 1) for n, v in vec.items()},
}
base = result["cpp_agent_steps_per_s"]
result["parallel_over_cpp"] = round(par / base, 3)
result["vector_over_cpp"] = round(vec[1] / base, 3)
if not args.json:
    for k, v in result.items():
        print(f"{k}: {v}")
print(json.dumps(result))
