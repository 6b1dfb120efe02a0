"""The PettingZoo Parallel API as PettingZoo's own parallel_api_test checks it, on every scene."""
import numpy as np
import pytest

import copo_sdp

SCENES = copo_sdp.scene_names()


def run_random(env, seed, steps, action_seed=0):
    rng = np.random.default_rng(action_seed)
    obs, infos = env.reset(seed=seed)
    trace = [(sorted(obs), [obs[a].copy() for a in sorted(obs)])]
    for _ in range(steps):
        if not env.agents:
            break
        actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
        obs, rew, term, trunc, info = env.step(actions)
        trace.append((sorted(obs), [obs[a].copy() for a in sorted(obs)],
                      [rew[a] for a in sorted(obs)]))
    return trace


@pytest.mark.parametrize("scene", SCENES)
def test_parallel_api(scene):
    env = copo_sdp.parallel_env(scene, num_agents=8, horizon=150)
    assert env.metadata["is_parallelizable"]
    assert env.max_num_agents == len(env.possible_agents)
    obs, infos = env.reset(seed=3)
    assert set(obs) == set(env.agents) == set(infos)
    assert len(env.agents) == 8
    assert set(env.agents) <= set(env.possible_agents)
    rng = np.random.default_rng(1)
    live, finished, ended_kinds = set(env.agents), set(), set()
    road_names = env.core.road_names
    assert len(road_names) > 0 and all(road_names)
    for _ in range(400):
        if not env.agents:
            break
        for a in env.agents:
            assert env.observation_space(a).contains(obs[a]), (a, obs[a].min(), obs[a].max())
            assert obs[a].dtype == np.float32
        # Random steering and forward throttle (uniform throttle mostly brakes: nobody ends).
        actions = {a: np.array([rng.uniform(-1, 1), rng.uniform(0.3, 1)], np.float32)
                   for a in env.agents}
        assert all(env.action_space(a).contains(actions[a]) for a in actions)
        assert env.action_space(env.agents[0]).contains(env.action_space(env.agents[0]).sample())
        obs, rew, term, trunc, info = env.step(actions)
        for a in env.agents:
            assert a not in finished, "agent cannot be revived once dead"
            live.add(a)
        assert set(env.agents) <= set(env.possible_agents)
        # Every returned dict covers the agents alive before the step plus the newcomers.
        for d in (obs, rew, term, trunc, info):
            assert set(d) == live
        for a in live:
            assert isinstance(rew[a], float) and np.isfinite(rew[a])
            assert isinstance(term[a], bool) and isinstance(trunc[a], bool)
            assert not (term[a] and trunc[a])
        for a, done in list(term.items()) + list(trunc.items()):
            if done:
                assert a not in env.agents, "a terminated agent stays in agents"
                finished.add(a)
                live.discard(a)
                ended_kinds.add(info[a]["termination"])
        assert set(env.agents) == live
        # Localisation: the road located on and the route's current road, by index into
        # road_names; on the route means on that road.
        for a in env.agents:
            i = info[a]
            assert 0 <= i["route_road"] < len(road_names)
            assert -1 <= i["road"] < len(road_names)
            assert not i["on_route"] or i["road"] == i["route_road"], i
    assert finished, "nobody ended in 400 random steps"
    assert ended_kinds <= {"success", "crash", "out_of_road", "max_step"}
    env.close()


@pytest.mark.parametrize("scene", ["roundabout", "tollgate"])
def test_seeding_gives_identical_episodes(scene):
    a = run_random(copo_sdp.parallel_env(scene, num_agents=10), seed=11, steps=120)
    b = run_random(copo_sdp.parallel_env(scene, num_agents=10), seed=11, steps=120)
    c = run_random(copo_sdp.parallel_env(scene, num_agents=10), seed=12, steps=120)
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x[0] == y[0]
        for o1, o2 in zip(x[1], y[1]):
            assert np.array_equal(o1, o2)
        if len(x) > 2:
            assert x[2] == y[2]
    assert any(not np.array_equal(x[1][0], y[1][0]) for x, y in zip(a, c) if x[1] and y[1])


def test_spaces_render_and_errors():
    env = copo_sdp.parallel_env("intersection", render_mode="rgb_array", num_agents=6)
    env.reset(seed=0)
    space = env.observation_space(env.agents[0])
    assert space.shape == (91,) and space.dtype == np.float32
    assert np.all(space.low == 0) and np.all(space.high == 1)
    act = env.action_space(env.agents[0])
    assert act.shape == (2,) and np.all(act.low == -1) and np.all(act.high == 1)
    assert not act.contains(np.array([2.0, 0.0], np.float32))
    img = env.render(width=400)
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[1] == 400 and img.shape[2] == 3
    assert img.min() < 100 < img.max()  # road, vehicles and background, not a blank picture
    near = env.agents_within(env.agents[0], 500.0)
    assert set(near) == set(env.agents) - {env.agents[0]}
    with pytest.raises(ValueError, match="scene.lidar_range"):
        copo_sdp.parallel_env("intersection", lidar_range=-3)
    with pytest.raises(ValueError, match="unknown setting"):
        copo_sdp.parallel_env("intersection", lidar_rang=3)
    with pytest.raises(ValueError, match="unknown scene name"):
        copo_sdp.parallel_env("motorway")
    with pytest.raises(RuntimeError, match="before reset"):
        copo_sdp.parallel_env("intersection").step({})


def test_team_rewards_match_their_definitions():
    env = copo_sdp.parallel_env("roundabout", num_agents=20, neighbourhood_radius=10.0)
    env.reset(seed=4)
    rng = np.random.default_rng(2)
    for _ in range(30):
        before = list(env.agents)
        positions = {}
        obs, rew, term, trunc, info = env.step(
            {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents})
        acted = [a for a in before]
        for a in acted:
            positions[a] = np.array(info[a]["position"])
        g = np.mean([rew[a] for a in acted])
        for a in acted:
            assert info[a]["global_reward"] == pytest.approx(g, rel=1e-6, abs=1e-6)
            near = [b for b in acted if b != a and np.sum((positions[b] - positions[a]) ** 2) <= 100.0]
            expect = np.mean([rew[b] for b in near]) if near else 0.0
            assert info[a]["neighbourhood_reward"] == pytest.approx(expect, rel=1e-5, abs=1e-6)


def test_bad_actions_raise_value_errors_naming_them():
    env = copo_sdp.parallel_env("intersection", num_agents=4)
    env.reset(seed=1)
    a = env.agents[0]
    for bad, words in [({a: np.zeros(3, np.float32)}, "shape (3,)"),
                       ({a: np.array(["x", "y"])}, "dtype"),
                       ({a: np.array([np.nan, 0.0], np.float32)}, "not finite"),
                       ({"agent999": np.zeros(2, np.float32)}, "agent999")]:
        with pytest.raises(ValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
            env.step(bad)
    env.step({a: np.zeros(2, np.float32)})  # the env is still usable
    venv = copo_sdp.VectorEnv("intersection", 2, num_agents=4)
    arr = venv.reset()
    acts = np.zeros((2, venv.max_agents, 2), np.float32)
    acts[0, np.flatnonzero(arr["alive"][0])[0]] = np.inf
    with pytest.raises(ValueError, match="not finite"):
        venv.step(acts)
    with pytest.raises(ValueError, match="dtype"):
        venv.step(np.full((2, venv.max_agents, 2), "a"))
