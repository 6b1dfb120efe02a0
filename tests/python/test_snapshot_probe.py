"""learner/python/examples/snapshot_probe.py on a short real run: one row per snapshot that has
a next batch, that batch's out-of-road share from progress.csv, test episodes of a chosen
snapshot, and named errors for a snapshot that is not there or a run without snapshots."""
import csv
import subprocess
import sys

import pytest


@pytest.fixture(scope="module")
def short_run(root, build_dir, tmp_path_factory):
    run = tmp_path_factory.mktemp("probe") / "roundabout_copo_s0"
    subprocess.run([str(build_dir / "learner" / "copo_train"), "--config",
                    str(root / "deploy" / "configs" / "roundabout_copo.pbtxt"), "--set", "num_agents=8",
                    "--steps", "6400", "--snapshot-every", "1600", "--threads", "1",
                    "--run-dir", str(run)], check=True, capture_output=True)
    return run


def probe(root, build_dir, *args):
    return subprocess.run([sys.executable, str(root / "learner" / "python" / "examples" / "snapshot_probe.py"),
                           *map(str, args)], capture_output=True, text=True,
                          env={"PYTHONPATH": str(build_dir / "python"), "OMP_NUM_THREADS": "1"})


def test_rows_follow_progress_and_test_episodes_run(root, build_dir, short_run):
    with open(short_run / "progress.csv", newline="") as f:
        prog = {int(r["env_steps"]): float(r["out_of_road_rate"]) for r in csv.DictReader(f)}
    snaps = sorted(int(p.stem.split("_")[1]) for p in (short_run / "snapshots").glob("checkpoint_*.bin"))
    assert len(snaps) >= 4
    r = probe(root, build_dir, short_run, "--after", "0", "--at", snaps[0], "--episodes", "1")
    assert r.returncode == 0, r.stderr
    table = [l for l in r.stdout.splitlines() if l.startswith("| ") and l.count("|") == 5]
    rows = {int(l.split("|")[1]): l for l in table if l.split("|")[1].strip().isdigit()}
    keys = sorted(prog)
    for s in snaps:
        nxt = [k for k in keys if k > s]
        if not nxt:
            assert s not in rows  # the last snapshot sampled no batch
            continue
        cells = [c.strip() for c in rows[s].split("|")[1:-1]]
        assert float(cells[3]) == pytest.approx(prog[nxt[0]], abs=5e-4), rows[s]
        assert -1.5 <= float(cells[1]) <= 1.5 and -1.5 <= float(cells[2]) <= 1.5
    assert "correlation of the mean steering" in r.stdout
    episodes = [l for l in r.stdout.splitlines() if l.startswith(f"| {snaps[0]} | ") and l.count("|") > 8]
    assert len(episodes) == 1, r.stdout
    lives, share = int(episodes[0].split("|")[2]), float(episodes[0].split("|")[3])
    assert lives > 0 and 0 <= share <= 1


def test_named_errors(root, build_dir, short_run, tmp_path):
    r = probe(root, build_dir, short_run, "--at", "123")
    assert r.returncode != 0 and "no snapshot at [123]" in r.stderr
    r = probe(root, build_dir, tmp_path)
    assert r.returncode != 0 and "no snapshots in" in r.stderr
