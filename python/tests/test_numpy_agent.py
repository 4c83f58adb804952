"""A user's own agent under the learning switch (examples/python/numpy_agent.py): a numpy linear
actor-critic, cloned from a small pretrained FACL LLP, plays the hallway's hard schedule (its
changes 40 episodes apart) under a learned switch trained here; it reports its own TD errors and
outcomes. After the first change, which breaks it, learning must go on within 20 episodes of the
first failure, and off again afterwards with the agent succeeding. Seed 2: the example was tuned
on seed 1 only."""
import importlib.util

import numpy as np

import tdswitch
from conftest import ROOT

spec = importlib.util.spec_from_file_location("numpy_agent", ROOT / "examples" / "python" / "numpy_agent.py")
numpy_agent = importlib.util.module_from_spec(spec)
spec.loader.exec_module(numpy_agent)

SEED, SEGMENT = 2, 40


def test_the_learned_switch_turns_a_numpy_agents_learning_on_after_a_breaking_change_and_off_again(tmp_path):
    config = tdswitch.make_config("hallway", seed=SEED)
    agent, hlp, calibration, greedy_success = numpy_agent.prepare(
        tmp_path, config, pretrain_episodes=10000, switch_episodes=10000, clone_episodes=20, critic_episodes=20,
        calibration_episodes=30)
    assert greedy_success > 0.9, "the cloned agent succeeds in the nominal environment"
    run = numpy_agent.deploy(agent, config, hlp, calibration, tmp_path / "deploy", episodes=2 * SEGMENT,
                             segment=SEGMENT)
    e = run.episodes
    e = e[e.agent == e.agent.iloc[0]]
    episode, on = np.asarray(e.episode), np.asarray(e.learning_on).astype(bool)
    success, mass = np.asarray(e.success).astype(bool), np.asarray(e.mass)
    change = SEGMENT + 1
    assert np.all(mass[episode < change] == 1.0) and np.all(mass[episode >= change] == 3.0), "the hard schedule's first change"
    print("learning", "".join("1" if x else "." for x in on))
    print("success ", "".join("1" if x else "." for x in success))
    failures = episode[(episode >= change) & ~success]
    assert len(failures), "the change breaks the agent"
    first_failure = failures.min()
    window = (episode > first_failure) & (episode <= first_failure + 20)
    assert on[window].any(), f"learning not on within 20 episodes of the first failure ({first_failure})"
    first_on = episode[(episode > first_failure) & on].min()
    later = episode > first_on
    off_and_succeeding = later & ~on & success
    assert off_and_succeeding.sum() >= 5, \
        f"learning (on from episode {first_on}) not off again, with the agent succeeding, in 5 episodes by {episode.max()}"
