#!/usr/bin/python3
"""A user's own agent under the learning switch (docs/python.md, "A user's own agent").

The agent is plain numpy: per hallway agent, a linear Gaussian policy and a linear TD(0) critic over
normalised Gaussian RBF features of the observation, with its own actor-critic update. It starts
from the FACL LLP's greedy actions (a least-squares fit), its critic from an LSTD fit on its own
greedy episodes. Deployed on the `hard` schedule, it reports its per-step TD errors and each
episode's outcome to the learned switch (an HLP file), which decides after every episode whether
it updates in the next one.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/numpy_agent.py OUT [--llp LLP.tdp --hlp HLP.tdp]
"""
import argparse
import copy
import os

import numpy as np

import tdswitch


class RbfFeatures:
    """Normalised Gaussian RBFs on a grid over the observation's ranges, `per_input` centres on each
    input (the features sum to 1: each input's Gaussians are normalised, then multiplied out)."""

    def __init__(self, low, high, per_input, linear=True):
        low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
        self.centers = np.array([np.linspace(lo, hi, per_input) for lo, hi in zip(low, high)])
        self.widths = ((high - low) / (per_input - 1))[:, None]
        self.mid, self.half, self.linear = (high + low) / 2, (high - low) / 2, linear
        self.inputs = len(low)
        self.size = per_input ** len(low) + (len(low) if linear else 0)

    def __call__(self, observations):
        """(agents, inputs) -> (agents, size)."""
        g = np.exp(-0.5 * ((observations[:, :, None] - self.centers) / self.widths) ** 2)
        g /= g.sum(axis=2, keepdims=True)
        out = g[:, 0]
        for d in range(1, self.inputs):
            out = (out[:, :, None] * g[:, d, None, :]).reshape(len(observations), -1)
        if self.linear:  # and the observation itself, scaled to [-1, 1]: what generalises across states
            out = np.concatenate([out, (observations - self.mid) / self.half], axis=1)
        return out


class NumpyAgent:
    """Every agent's linear actor-critic, as one batch: weights (agents, features).

    Per episode: start_episode(learning), then observe() at every step (the LLP's protocol: the
    observation reached, the reward of the step that reached it, and its status), then
    td_summary(). With learning on it explores (Gaussian noise sigma) and updates
        critic  v += critic_rate * clip(delta) * phi(s)
        actor   w += actor_rate * clip(delta) * (a - mu(s)) * phi(s)
    with delta = r + gamma V(s') - V(s) (V(s') = 0 at a terminal state); with it off it plays mu(s)
    and only measures delta."""

    def __init__(self, features, agents, bound, gamma=0.995, actor_rate=0.5, critic_rate=0.2, sigma=0.4,
                 td_clip=1.0, noise_hold=10, trace=0.99, seed=1):
        self.features, self.bound, self.gamma = features, bound, gamma
        self.actor_rate, self.critic_rate, self.sigma, self.td_clip = actor_rate, critic_rate, sigma, td_clip
        self.actor = np.zeros((agents, features.size))
        self.critic = np.zeros((agents, features.size))
        self.noise_hold, self.noise, self.steps, self.trace = noise_hold, np.zeros(agents), 0, trace
        self.rng = np.random.default_rng(seed)
        self.learning = False

    def start_episode(self, learning):
        self.learning = bool(learning)
        self.tds = []
        self.eligibility = np.zeros_like(self.actor)

    def greedy(self, phi):
        return np.clip((self.actor * phi).sum(axis=1), -self.bound, self.bound)

    def observe(self, observations, rewards, status):
        """The TD of the step that reached `observations` (learning from it when on); the next actions."""
        phi = self.features(observations)
        value = (self.critic * phi).sum(axis=1)
        if status != "first":
            delta = rewards + (0.0 if status == "terminal" else self.gamma * value) - self.value
            self.tds.append(delta)
            if self.learning:
                # Normalised steps (by |phi|^2): the value at s moves by critic_rate * delta, whatever
                # the RBF widths.
                clipped = np.clip(delta, -self.td_clip, self.td_clip)[:, None]
                self.critic += self.critic_rate * clipped * self.phi / (self.phi * self.phi).sum(axis=1, keepdims=True)
                self.eligibility = self.gamma * self.trace * self.eligibility + (self.action - self.mu)[:, None] * self.phi
                self.actor += self.actor_rate * clipped * self.eligibility
                value = (self.critic * phi).sum(axis=1)
        self.phi, self.value, self.mu = phi, value, self.greedy(phi)
        self.action = self.mu
        if self.learning:
            if self.steps % self.noise_hold == 0:  # exploration held for noise_hold steps
                self.noise = self.sigma * self.rng.standard_normal(len(self.mu))
            self.steps += 1
            self.action = np.clip(self.mu + self.noise, -self.bound, self.bound)
        return self.action

    def td_summary(self):
        """Per agent, the episode's TD mean, std (n - 1) and count: what the switch decides from."""
        tds = np.array(self.tds)
        std = tds.std(axis=0, ddof=1) if len(tds) > 1 else np.zeros(tds.shape[1])
        return [tdswitch.TdSummary(float(m), float(s), len(tds)) for m, s in zip(tds.mean(axis=0), std)]


def play(env, agent, learning, seed=None):
    """One episode of `env` by `agent` -> (TdSummary per agent, success per agent, outcome, steps, returns)."""
    agent.start_episode(learning)
    observations = env.reset_batch(seed)
    n = len(env.possible_agents)
    actions = agent.observe(observations, np.zeros(n), "first")
    returns, steps = np.zeros(n), 0
    while True:
        observations, rewards, terminated, truncated = env.step_batch(actions)
        returns += rewards
        steps += 1
        status = "terminal" if terminated else "timeout" if truncated else "running"
        actions = agent.observe(observations, rewards, status)
        if status != "running":
            break
    success = [env.succeeded(a) for a in env.possible_agents]
    return agent.td_summary(), success, env.outcome, steps, returns


def clone_llp(agent, llp_file, config, episodes=60, noise=0.5, ridge=1e-3, every=4, seed=1):
    """The agent's policy fit (least squares) to the FACL LLP's greedy actions, on states of the
    LLP's own play with exploration noise (so that states beside its path are covered too)."""
    env = tdswitch.ParallelEnv(config=config, schedule="fixed")
    llp = tdswitch.LLP(config=config, file=llp_file)
    names, size = env.possible_agents, agent.features.size
    gram, target = np.zeros((len(names), size, size)), np.zeros((len(names), size))
    rng = np.random.default_rng(seed)
    for episode in range(episodes):
        llp.start_all(False)
        observations = env.reset_batch(seed if episode == 0 else None)
        status, rewards, phis, labels_seen, step = "first", np.zeros(len(names)), [], [], 0
        while True:
            labels = llp.observe_all(observations, rewards, status)
            if step % every == 0:
                phis.append(agent.features(observations))
                labels_seen.append(labels)
            step += 1
            actions = np.clip(labels + noise * rng.standard_normal(len(names)), -agent.bound, agent.bound)
            observations, rewards, terminated, truncated = env.step_batch(actions)
            if terminated or truncated:
                break
            status = "running"
        x, y = np.stack(phis, axis=1), np.stack(labels_seen, axis=1)  # (agents, steps, features)
        for a in range(len(names)):
            gram[a] += x[a].T @ x[a]
            target[a] += x[a].T @ y[a]
    for a in range(len(names)):
        agent.actor[a] = np.linalg.solve(gram[a] + ridge * np.eye(size), target[a])


def fit_critic(agent, env, episodes=60, ridge=1e-3, every=4, seed=2):
    """LSTD(0): the critic's fixed point of TD(0) on the agent's greedy episodes."""
    n, size = len(env.possible_agents), agent.features.size
    a_mat, b_vec = np.zeros((n, size, size)), np.zeros((n, size))
    for episode in range(episodes):
        observations = env.reset_batch(seed if episode == 0 else None)
        phis, rewards_seen = [agent.features(observations)], []
        while True:
            observations, rewards, terminated, truncated = env.step_batch(agent.greedy(phis[-1]))
            phis.append(agent.features(observations))
            rewards_seen.append(rewards)
            if terminated or truncated:
                break
        x = np.stack(phis, axis=1)  # (agents, steps + 1, features)
        ahead = agent.gamma * x[:, 1:]
        if terminated:
            ahead[:, -1] = 0.0
        rewards_seen = np.stack(rewards_seen, axis=1)
        for a in range(n):  # every `every`-th transition: neighbouring ones say almost the same
            now = x[a, :-1][::every]
            a_mat[a] += now.T @ (now - ahead[a][::every])
            b_vec[a] += now.T @ rewards_seen[a][::every]
    for a in range(n):
        agent.critic[a] = np.linalg.solve(a_mat[a] + ridge * np.eye(size), b_vec[a])


def calibrate(agent, config, episodes=100):
    """The switch's calibration from the agent's TD statistics in its nominal environment, greedy
    and learning (on a copy: calibrating does not move the deployed agent), and its greedy success."""
    env = tdswitch.ParallelEnv(config=config, schedule="fixed")
    trial = copy.deepcopy(agent)
    greedy, learning, successes = [], [], []
    for episode in range(episodes):
        td, success, *_ = play(env, trial, False, seed=7 if episode == 0 else None)
        greedy += td
        successes.append(all(success))
    for episode in range(episodes):
        learning += play(env, trial, True)[0]
    return tdswitch.calibration_from(greedy, learning, float(np.mean(successes))), float(np.mean(successes))


def hard_changes(config, segment):
    """The `hard` schedule's changes [(episode, environment)]: as they are (segment 500), or the
    same environments `segment` episodes apart (a shorter run with the same changes)."""
    full = tdswitch.ParallelEnv(config=config, schedule="hard")
    changes = []
    for k, episode in enumerate(full.change_episodes):
        while full.episode < episode:
            full.reset_batch()
        changes.append((1 + (k + 1) * segment, full.environment))
    return changes


def deploy(agent, config, hlp, calibration, out, episodes=2000, segment=500, switch=None, report_td=True):
    """`agent` on the hard schedule under the learned switch (or `switch`), which decides after each
    episode whether it updates in the next one; writes OUT/episodes.csv. `report_td=False` is a
    deliberately broken agent that never reports its TDs (its test's check that it can fail)."""
    env = tdswitch.ParallelEnv(config=config, schedule="hard", episodes=episodes)
    changes = dict(hard_changes(config, segment)) if segment != 500 else {}
    if switch is None:
        switch = tdswitch.Switch("learned", config=config, hlp=hlp, calibration=calibration)
    os.makedirs(out, exist_ok=True)
    log = tdswitch.EpisodeLog(os.path.join(out, "episodes.csv"), env)
    names = env.possible_agents
    decisions = switch.first_decisions()
    for episode in range(1, episodes + 1):
        if episode in changes:
            env.set_environment(**changes[episode])
        learning = all(decisions[n].learning_on for n in names)  # one team switch: the same for both
        td, success, outcome, steps, returns = play(env, agent, learning, seed=config["seed"] if episode == 1 else None)
        if not report_td:
            td = [tdswitch.TdSummary(0.0, 0.0, steps) for _ in names]
        period_ends = (episode + 1 in changes) if changes else env.period_ends
        result = tdswitch.EpisodeResult(episode=episode, td=dict(zip(names, td)), learning=dict.fromkeys(names, learning),
                                        success=dict(zip(names, success)), outcome=outcome, steps=steps,
                                        period_ends=period_ends)
        following = switch.decide(result)
        log.write(result, dict(zip(names, returns)), env.environment, decisions, following)
        decisions = following
    return tdswitch.read_run(out)


def prepare(out, config, llp=None, hlp=None, pretrain_episodes=20000, switch_episodes=20000, clone_episodes=30,
            calibration_episodes=40):
    """The FACL LLP and the learned switch (trained through the package unless given), and the
    user's agent: its policy fit to the LLP's greedy actions, its critic by LSTD, its calibration."""
    seed = config["seed"]
    if llp is None:
        tdswitch.run("hallway-pretrain", f"{out}/pretrain", episodes=pretrain_episodes, seed=seed, quiet=True)
        llp = f"{out}/pretrain/policies/llp.tdp"
    if hlp is None:
        tdswitch.run("hallway-switch-train", f"{out}/switch-train", episodes=switch_episodes, seed=seed, llp=llp, quiet=True,
                     set={"switch_train.candidates": 1, "switch_train.validate_every": switch_episodes // 4,
                          "switch_train.validation_episodes": 1500})
        hlp = f"{out}/switch-train/policies/hlp.tdp"
    env = tdswitch.ParallelEnv(config=config, schedule="fixed")
    space = env.observation_space(env.possible_agents[0])
    agent = NumpyAgent(RbfFeatures(space.low, space.high, 5, linear=False), len(env.possible_agents),
                       env.action_space(env.possible_agents[0]).high, seed=seed)
    clone_llp(agent, llp, config, episodes=clone_episodes, seed=seed)
    fit_critic(agent, env, seed=seed + 1)
    calibration, greedy_success = calibrate(agent, config, episodes=calibration_episodes)
    return agent, hlp, calibration, greedy_success


def learning_strings(episodes, lo, hi):
    rows = episodes[(episodes.agent == episodes.agent.iloc[0]) & (episodes.episode >= lo) & (episodes.episode <= hi)]
    return ("".join("1" if on else "." for on in rows.learning_on), "".join("1" if s else "." for s in rows.success))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--llp", help="the FACL LLP the agent starts from (default: pretrained here)")
    p.add_argument("--hlp", help="the learned switch (default: trained here)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--segment", type=int, default=500, help="episodes between the hard schedule's changes (500: as it is)")
    p.add_argument("--no-plot", action="store_true")
    a = p.parse_args(argv)
    config = tdswitch.make_config("hallway", seed=a.seed)
    agent, hlp, calibration, greedy_success = prepare(a.out, config, a.llp, a.hlp)
    print(f"the numpy agent: {agent.features.size} features, nominal greedy success {greedy_success:.2f}, "
          f"median TD std {calibration.median_td_std:.4f}")
    run = deploy(agent, config, hlp, calibration, f"{a.out}/deploy", episodes=4 * a.segment, segment=a.segment)
    e = run.episodes
    for change in [1 + k * a.segment for k in (1, 2, 3)]:
        on, ok = learning_strings(e, change - 10, change + 59)
        print(f"episodes {change - 10}-{change + 59}: learning {on}\n{' ' * (len(str(change)) * 2 + 12)}  success {ok}")
    if not a.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        from tdswitch.plots import run as plot_run
        plot_run.main([f"{a.out}/deploy", "--out", f"{a.out}/deploy.png", "--title",
                       "hallway, hard schedule: a numpy linear actor-critic under the learned switch"])
        print(f"{a.out}/deploy.png")
    return run


if __name__ == "__main__":
    main()
