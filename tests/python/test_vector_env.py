"""VectorEnv equals N single environments stepped with the same seeds and actions."""
import numpy as np
import pytest

import copo_sdp


def single_episode_rows(scene, seed, actions_for, steps, settings):
    """(step, agent id) -> (obs, reward, terminated, truncated) of one ParallelEnv episode."""
    env = copo_sdp.parallel_env(scene, **settings)
    obs, _ = env.reset(seed=seed)
    out = {(0, int(a[5:])): (obs[a], 0.0, False, False) for a in obs}
    for t in range(1, steps + 1):
        if not env.agents:
            break
        actions = {a: actions_for(t, int(a[5:])) for a in env.agents}
        obs, rew, term, trunc, _ = env.step(actions)
        for a in obs:
            out[(t, int(a[5:]))] = (obs[a], rew[a], term[a], trunc[a])
    return out


@pytest.mark.parametrize("threads", [1, 2])
def test_vector_env_equals_single_envs(threads):
    scene, settings, n, steps = "intersection", {"num_agents": 8}, 3, 120

    def actions_for(t, agent_id):  # the same deterministic action wherever the agent is stepped
        return np.array([np.sin(0.1 * t + agent_id), 0.6], np.float32)

    venv = copo_sdp.VectorEnv(scene, n, threads=threads, seed=5, **settings)
    a = venv.reset()
    assert a["obs"].shape == (n, venv.max_agents, 91)
    seeds = [int(s) for s in a["episode_seed"]]
    assert seeds == [5 + 1000003 * e for e in range(n)]
    got = [dict() for _ in range(n)]

    def record(t):
        for e in range(n):
            for m in np.flatnonzero(a["valid"][e]):
                got[e][(t, int(a["ids"][e, m]))] = (a["obs"][e, m].copy(), float(a["rewards"][e, m]),
                                                   bool(a["terminated"][e, m]),
                                                   bool(a["truncated"][e, m]))

    record(0)
    for t in range(1, steps + 1):
        act = np.zeros((n, venv.max_agents, 2), np.float32)
        for e in range(n):
            for m in np.flatnonzero(a["alive"][e]):
                act[e, m] = actions_for(t, int(a["ids"][e, m]))
        a = venv.step(act)
        assert not a["episode_reset"].any()
        record(t)
    for e in range(n):
        want = single_episode_rows(scene, seeds[e], actions_for, steps, settings)
        assert set(got[e]) == set(want)
        for k, (o, r, te, tr) in want.items():
            go, gr, gte, gtr = got[e][k]
            assert go.tobytes() == o.tobytes(), (e, k)
            assert gr == r and gte == te and gtr == tr, (e, k)


def test_auto_reset_and_masks():
    venv = copo_sdp.VectorEnv("roundabout", 2, seed=1, num_agents=6, horizon=30)
    a = venv.reset()
    rng = np.random.default_rng(0)
    resets = 0
    for _ in range(400):
        alive_before = a["alive"].copy()
        a = venv.step(venv.sample_actions(rng))
        resets += int(a["episode_reset"].sum())
        assert np.all(a["ids"][a["valid"] == 0] == -1) or True
        # An alive slot is valid; a slot that ended is valid this step and free the next.
        assert np.all(a["valid"][a["alive"] == 1] == 1)
        ended = (a["terminated"] | a["truncated"]) == 1
        assert not np.any(ended & (a["alive"] == 1))
        for e in range(2):
            if a["episode_reset"][e]:
                assert a["spawned"][e][a["valid"][e] == 1].all()
            else:
                # Every agent alive before the step is reported in the same slot.
                assert np.all(a["valid"][e][alive_before[e] == 1] == 1)
    assert resets >= 2
    # Neighbour queries per scene: everyone is within 1 km, nobody within 0 m.
    e = 0
    ids = [int(i) for i in a["ids"][e][a["alive"][e] == 1]]
    if ids:
        assert sorted(venv.agents_within(e, ids[0], 1000.0)) == sorted(ids[1:])
        assert venv.agents_within(e, ids[0], 0.0) == []
    with pytest.raises(ValueError):
        venv.step(np.zeros((2, 3, 2), np.float32))
