"""Trained populations from Python: load_policy acts as copo_eval does for the same seed."""
import json
import subprocess

import numpy as np
import pytest

import copo_sdp

# Two of the exports main keeps (one per scene x algorithm; the others are on the branch
# `results`: deploy/campaign/fetch_exports.sh).
EXPORT = "docs/results/campaign/parking_lot_ipo_s0/policy.bin"
LCF_EXPORT = "docs/results/campaign/roundabout_copo_s1/policy.bin"


def export(root, path):
    """The export's path, or a skip that says how to get it back."""
    if not (root / path).is_file():
        pytest.skip(f"{path} is not in this working tree: deploy/campaign/fetch_exports.sh {path}")
    return root / path


def python_episode(policy, seed):
    """copo_eval's episode e = 0 for --seed seed: the same episode seed and random stream."""
    env = policy.env()
    driver = policy.driver(rng_seed=seed * 7919 + 0xE7A1)
    env.reset(seed=1000000007 + seed * 100003)
    ended = {}
    while env.agents:
        _, _, term, trunc, info = env.step(driver.act(env))
        for a in term:
            if term[a] or trunc[a]:
                ended[a] = info[a]["termination"]
    return ended


@pytest.mark.parametrize("path", [EXPORT, LCF_EXPORT])
def test_population_matches_copo_eval(root, build_dir, tmp_path, path):
    path = export(root, path)
    policy = copo_sdp.load_policy(str(path))
    out = tmp_path / "e.json"
    subprocess.run([str(build_dir / "learner" / "copo_eval"), "--checkpoint", str(path),
                    "--episodes", "1", "--seed", "3", "--json", str(out)], check=True,
                   capture_output=True, env={"OMP_NUM_THREADS": "1"})
    result = json.loads(out.read_text())
    row = result["results"][0] if "results" in result else result
    ended = python_episode(policy, 3)
    kinds = list(ended.values())
    success = kinds.count("success") / len(kinds)
    crash = kinds.count("crash") / len(kinds)
    assert success == pytest.approx(row["success"]["mean"], abs=1e-6)
    assert crash == pytest.approx(row["crash"]["mean"], abs=1e-6)


def test_policy_api(root):
    p = copo_sdp.load_policy(str(export(root, LCF_EXPORT)))
    assert p.scene == "roundabout" and p.algorithm.lower() == "copo"
    assert p.lcf is not None and -90 < p.lcf.mean_deg < 90 and p.lcf.std_deg > 0
    env = p.env(num_agents=10)
    obs, _ = env.reset(seed=0)
    x = np.stack([obs[a] for a in env.agents])
    a1, a2 = p.act(x, seed=4), p.act(x, seed=4)
    assert a1.shape == (10, 2) and np.array_equal(a1, a2)
    assert not np.array_equal(a1, p.act(x, seed=5))
    mean = p.act(x, lcf=np.zeros(10), deterministic=True)
    assert np.array_equal(mean, p.act(x, lcf=np.zeros(10), deterministic=True, seed=9))
    with pytest.raises(ValueError, match="observations must be"):
        p._core.act(np.zeros((3, 5), np.float32), None, False, 0)
    ipo = copo_sdp.load_policy(str(export(root, EXPORT)))
    assert ipo.lcf is None
    with pytest.raises(Exception, match="magic|not a|cannot"):
        copo_sdp.load_policy(str(root / "README.md"))
