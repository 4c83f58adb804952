#!/usr/bin/python3
"""A user's own agent under the learning switch (docs/python.md, "A user's own agent").

The agent is plain numpy: per hallway agent, a linear Gaussian policy and a linear TD(0) critic over
normalised Gaussian RBF features of the observation (plus a few gains over the observation itself),
with its own actor-critic update (NumpyAgent). It starts from the FACL LLP's greedy actions (a
least-squares fit), its critic from an LSTD fit on its own greedy episodes. Deployed on the `hard` schedule, it reports its per-step TD errors and each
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

    def __init__(self, low, high, per_input):
        low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
        self.centers = np.array([np.linspace(lo, hi, per_input) for lo, hi in zip(low, high)])
        self.widths = ((high - low) / (per_input - 1))[:, None]
        self.mid, self.half = (high + low) / 2, (high - low) / 2  # the observation scaled to [-1, 1]
        self.inputs, self.size = len(low), per_input ** len(low)

    def __call__(self, observations):
        """(agents, inputs) -> (agents, size)."""
        g = np.exp(-0.5 * ((observations[:, :, None] - self.centers) / self.widths) ** 2)
        g /= g.sum(axis=2, keepdims=True)
        out = g[:, 0]
        for d in range(1, self.inputs):
            out = (out[:, :, None] * g[:, d, None, :]).reshape(len(observations), -1)
        return out


class NumpyAgent:
    """Every agent's linear actor-critic, as one batch (weights (agents, features)).

    The policy is mu(s) = w . phi(s) + g . [x(s), 1]: an RBF part w (fit to the FACL LLP) and a few
    gains g over the observation x scaled to [-1, 1] and a bias, which the agent's own update moves.
    The critic is V(s) = v . phi(s), learned by TD(0).

    Per episode: start_episode(learning), then observe() at every step (the LLP's protocol: the
    observation reached, the reward of the step that reached it, and its status), then
    td_summary(). With learning off it plays mu(s) and only measures delta = r + gamma V(s') - V(s)
    (V(s') = 0 at a terminal state). With learning on:
        critic, every step  v += critic_rate * clip(delta) * phi(s) / |phi(s)|^2
        actor, per episode  it plays g + eps (eps ~ N(0, sigma^2), held for the episode), then
                            g += actor_rate * clip(A - b) * eps / sigma
    a parameter-exploring policy gradient: A, the sum of the episode's deltas, is how much better
    the episode went than the critic expected, step by step; b its running mean (the critic's bias). Exploring in the gains for a whole episode, not in each 10 ms action, keeps
    the noise of the update small enough for a policy that must be precise (both agents at the end
    within 25 cm)."""

    def __init__(self, features, agents, bound, gamma=0.995, actor_rate=0.003, critic_rate=0.2, sigma=0.1,
                 td_clip=1.0, advantage_clip=10.0, seed=1):
        self.features, self.bound, self.gamma = features, bound, gamma
        self.actor_rate, self.critic_rate, self.sigma = actor_rate, critic_rate, sigma
        self.td_clip, self.advantage_clip = td_clip, advantage_clip
        self.actor = np.zeros((agents, features.size))
        self.gains = np.zeros((agents, features.inputs + 1))
        self.baseline = np.zeros(agents)
        self.critic = np.zeros((agents, features.size))
        self.rng = np.random.default_rng(seed)
        self.learning = False

    def start_episode(self, learning):
        self.learning = bool(learning)
        self.tds = []
        self.epsilon = self.sigma * self.rng.standard_normal(self.gains.shape) if self.learning else 0.0 * self.gains

    def greedy(self, phi, x=None, gains=None):
        mu = (self.actor * phi).sum(axis=1)
        if x is not None:
            mu += (gains[:, :-1] * x).sum(axis=1) + gains[:, -1]
        return np.clip(mu, -self.bound, self.bound)

    def observe(self, observations, rewards, status):
        """The TD of the step that reached `observations` (learning from it when on); the next actions."""
        phi = self.features(observations)
        value = (self.critic * phi).sum(axis=1)
        if status != "first":
            delta = rewards + (0.0 if status == "terminal" else self.gamma * value) - self.value
            self.tds.append(delta)
            if self.learning:
                step = self.critic_rate * np.clip(delta, -self.td_clip, self.td_clip)
                self.critic += (step / (self.phi * self.phi).sum(axis=1))[:, None] * self.phi
                value = (self.critic * phi).sum(axis=1)
            if status != "running" and self.learning:
                advantage = np.clip(np.sum(self.tds, axis=0) - self.baseline, -self.advantage_clip, self.advantage_clip)
                self.baseline += 0.1 * advantage  # the critic's bias: its running mean
                self.gains += self.actor_rate * advantage[:, None] * self.epsilon / self.sigma
        self.phi, self.value = phi, value
        x = (observations - self.features.mid) / self.features.half
        return self.greedy(phi, x, self.gains + self.epsilon)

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


def prepare(out, config, llp=None, hlp=None, pretrain_episodes=10000, switch_episodes=10000, clone_episodes=30,
            critic_episodes=60, calibration_episodes=40):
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
    agent = NumpyAgent(RbfFeatures(space.low, space.high, 5), len(env.possible_agents),
                       env.action_space(env.possible_agents[0]).high, seed=seed)
    clone_llp(agent, llp, config, episodes=clone_episodes, seed=seed)
    fit_critic(agent, env, episodes=critic_episodes, seed=seed + 1)
    calibration, greedy_success = calibrate(agent, config, episodes=calibration_episodes)
    return agent, hlp, calibration, greedy_success


def print_changes(episodes, segment):
    """The switch's decisions (1: learning on) and the outcomes (1: success) from 10 episodes before
    each change to 59 after, and the learning episodes of each segment."""
    e = episodes[episodes.agent == episodes.agent.iloc[0]]
    changes = [1 + k * segment for k in (1, 2, 3)]
    for change in changes:
        rows = e[(e.episode >= change - 10) & (e.episode <= change + 59)]
        prefix = f"episodes {change - 10}-{change + 59}: "
        print(prefix + "learning", "".join("1" if on else "." for on in rows.learning_on))
        print(" " * len(prefix) + "success ", "".join("1" if s else "." for s in rows.success))
    for lo, hi in zip([1] + changes, changes + [e.episode.max() + 1]):
        rows = e[(e.episode >= lo) & (e.episode < hi)]
        print(f"episodes {lo}-{hi - 1}: {int(rows.learning_on.sum())} learning, success {rows.success.mean():.2f}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--llp", help="the FACL LLP the agent starts from (default: pretrained here)")
    p.add_argument("--hlp", help="the learned switch (default: trained here)")
    p.add_argument("--pretrain-episodes", type=int, default=10000, help="the LLP's pretraining, without --llp")
    p.add_argument("--switch-episodes", type=int, default=10000, help="the switch training, without --hlp")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--segment", type=int, default=500, help="episodes between the hard schedule's changes (500: as it is)")
    p.add_argument("--no-plot", action="store_true")
    a = p.parse_args(argv)
    config = tdswitch.make_config("hallway", seed=a.seed)
    agent, hlp, calibration, greedy_success = prepare(a.out, config, a.llp, a.hlp, a.pretrain_episodes, a.switch_episodes)
    print(f"the numpy agent: {agent.features.size} features, nominal greedy success {greedy_success:.2f}, "
          f"median TD std {calibration.median_td_std:.4f}")
    run = deploy(agent, config, hlp, calibration, f"{a.out}/deploy", episodes=4 * a.segment, segment=a.segment)
    print_changes(run.episodes, a.segment)
    if not a.no_plot:
        import matplotlib
        matplotlib.use("Agg")
        from tdswitch.plots import run as plot_run
        plot_run.main([f"{a.out}/deploy", "--out", f"{a.out}/deploy.png", "--title",
                       "hallway, hard schedule: a numpy linear actor-critic under the learned switch"])
    return run


if __name__ == "__main__":
    main()
