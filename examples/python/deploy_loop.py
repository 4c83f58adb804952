#!/usr/bin/python3
"""`tdswitch run <game>-deploy` as a plain Python loop: the game as a PettingZoo-Parallel-style
environment, the deployed LLP agents and the switch of switch.mode, each called once per agent per
step and once per episode. With the same seed and files it writes the episodes.csv the C++ run
writes, byte for byte (python/tests/test_deploy_loop.py checks it in both games).

  PYTHONPATH=build/python /usr/bin/python3 examples/python/deploy_loop.py hallway LLP.tdp HLP.tdp OUT [EPISODES]
"""
import os
import sys

import tdswitch


def deploy(game, llp_file, hlp_file, out, episodes, seed=1, set=None, switch=None):
    """Plays `episodes` and writes OUT/episodes.csv; `switch` (a user's switch object) replaces the
    one of switch.mode."""
    config = tdswitch.make_config(game, set=set, seed=seed, episodes=episodes)
    env = tdswitch.ParallelEnv(config=config)
    llp = tdswitch.LLP(config=config, file=llp_file)
    if switch is None:
        calibration = tdswitch.calibrate(llp)  # what the deployed switch is scaled by, as the C++ run makes it
        switch = tdswitch.Switch(config=config, hlp=hlp_file, calibration=calibration)
    os.makedirs(out, exist_ok=True)
    log = tdswitch.EpisodeLog(os.path.join(out, "episodes.csv"), env)

    decisions = switch.first_decisions()
    for episode in range(1, episodes + 1):
        observations, infos = env.reset(seed=seed if episode == 1 else None)
        environment = env.environment
        for name in env.possible_agents:
            llp[name].start_episode(decisions[name].learning_on)
        actions = {name: llp[name].observe(observations[name], 0.0, "first") for name in env.possible_agents}
        returns = dict.fromkeys(env.possible_agents, 0.0)
        steps = 0
        while env.agents:
            observations, rewards, terminations, truncations, infos = env.step(actions)
            steps += 1
            actions = {}
            for name in env.possible_agents:
                returns[name] += rewards[name]
                status = "terminal" if terminations[name] else "timeout" if truncations[name] else "running"
                actions[name] = llp[name].observe(observations[name], rewards[name], status)
        outcome = infos[env.possible_agents[0]]["outcome"]
        result = tdswitch.EpisodeResult(
            episode=episode, td={n: llp[n].td_summary() for n in env.possible_agents},
            learning={n: decisions[n].learning_on for n in env.possible_agents},
            success={n: infos[n]["success"] for n in env.possible_agents}, outcome=outcome, steps=steps,
            period_ends=env.period_ends)
        following = switch.decide(result)
        log.write(result, returns, environment, decisions, following)
        decisions = following
    return os.path.join(out, "episodes.csv")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    game, llp_file, hlp_file, out = sys.argv[1:5]
    print(deploy(game, llp_file, hlp_file, out, int(sys.argv[5]) if len(sys.argv) == 6 else 100))
