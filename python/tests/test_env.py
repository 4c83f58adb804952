"""The games as PettingZoo-Parallel-style environments: the API's shapes and types, the dynamics
set between episodes or scheduled, the batched form against the dict form."""
import numpy as np
import pytest

import tdswitch


@pytest.mark.parametrize("game", ["hallway", "territory"])
def test_parallel_api(game):
    env = tdswitch.ParallelEnv(game, seed=3)
    assert env.agents == []
    obs, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents and len(env.possible_agents) == 2
    for a in env.possible_agents:
        space = env.observation_space(a)
        assert obs[a].dtype == np.float64 and obs[a].shape == space.shape
        assert env.action_space(a).shape == (1,) and env.action_space(a).low[0] < env.action_space(a).high[0]
        assert infos[a]["episode"] == 1 and set(infos[a]["environment"]) == set(env.environment_ranges)
    steps, done = 0, False
    while not done:
        obs, rew, term, trunc, infos = env.step({a: 0.0 for a in env.agents})
        steps += 1
        assert set(rew) == set(env.possible_agents) and all(isinstance(r, float) for r in rew.values())
        done = all(term.values()) or all(trunc.values())
    assert env.agents == [] and steps <= env.max_steps
    assert all(isinstance(infos[a]["success"], bool) for a in env.possible_agents)


def test_seeded_reset_repeats_and_batched_form_matches_dicts():
    def dict_episode(env, seed):
        obs, _ = env.reset(seed=seed)
        trace = [np.concatenate([obs[a] for a in env.possible_agents])]
        while env.agents:
            obs, rew, *_ = env.step({a: 0.3 for a in env.agents})
            trace.append(np.concatenate([obs[a] for a in env.possible_agents]))
        return np.array(trace)

    def batch_episode(env, seed):
        obs = env.reset_batch(seed=seed)
        trace, over = [obs.reshape(-1)], False
        while not over:
            obs, rew, terminated, truncated = env.step_batch(np.full(2, 0.3))
            trace.append(obs.reshape(-1))
            over = terminated or truncated
        return np.array(trace)

    env = tdswitch.ParallelEnv("hallway")
    a, b, c = dict_episode(env, 11), dict_episode(env, 11), batch_episode(env, 11)
    assert np.array_equal(a, b) and np.array_equal(a, c)
    assert not np.array_equal(a, dict_episode(env, 12))


def test_dynamics_between_episodes_and_schedule_changes_in_infos():
    env = tdswitch.ParallelEnv("hallway", set={"env.schedule": "random", "env.change_every": 3}, episodes=10)
    changes = []
    for e in range(1, 11):
        _, infos = env.reset(seed=1 if e == 1 else None)
        if infos["sharon"]["changed"]:
            changes.append(e)
    assert changes == [4, 7, 10] and infos["diana"]["change_episodes"] == [4, 7, 10] == env.change_episodes
    env.set_environment(mass=2.5)
    _, infos = env.reset()
    assert infos["sharon"]["environment"]["mass"] == 2.5 and infos["sharon"]["changed"]
    _, infos = env.reset()
    assert infos["sharon"]["environment"]["mass"] == 2.5 and not infos["sharon"]["changed"]
    assert tdswitch.ParallelEnv("hallway", schedule="hard").change_episodes == [501, 1001, 1501]
    t = tdswitch.ParallelEnv("territory", schedule="shifts")
    t.reset(seed=1)
    assert set(t.environment) == set(t.environment_ranges)
