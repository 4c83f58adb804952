"""The deployed LLP (controllers/llp_agent as `tdswitch run <game>-deploy` builds it: FACL with the
span review and the deploy fallback), one Agent per agent name, and the calibration a deployed
switch needs (one call, as the C++ run makes it)."""
import os

import numpy as np

from . import _core
from .config import resolve

TdSummary = _core.TdSummary


class Agent:
    """One agent's LLP. Per episode: start_episode(learning), then observe() at every step, then
    td_summary(). observe() takes the observation reached and the reward of the step that reached
    it (status "first" for the episode's first observation, then "running", and "terminal" or
    "timeout" for its last), computes that step's TD, learns from it when learning is on, and
    returns the next action: greedy with learning off, exploring (the deployed sigma) with it on."""

    def __init__(self, team, name):
        self._team, self.name = team, name

    def start_episode(self, learning):
        self._team.start_episode(self.name, bool(learning))

    def observe(self, observation, reward=0.0, status="first"):
        return self._team.observe(self.name, np.asarray(observation, dtype=np.float64), float(reward), status)

    def td_summary(self):
        """The TD statistics (mean, std, count) of the episode so far: what a switch decides from."""
        return self._team.td_summary(self.name)

    @property
    def last_td(self):
        return self._team.last_td(self.name)

    @property
    def learning(self):
        return self._team.learning(self.name)


class LLP:
    """The agents of a game with their LLPs, seeded from the run seed ("llp/<name>") as the C++ run
    seeds them; `file` loads a .tdp policy file (ValueError naming what does not fit)."""

    def __init__(self, game="hallway", *, config=None, set=None, seed=None, file=None):
        self.config = resolve(game, config, set, seed, None)
        self._team = _core.LlpTeam(self.config, self.config["seed"])
        self.names = list(self._team.names)
        self._agents = {n: Agent(self._team, n) for n in self.names}
        if file is not None:
            self.load(file)

    def __getitem__(self, name):
        if name not in self._agents:
            raise KeyError(f"no agent {name!r} in the {self.config.game} (its agents: {', '.join(self.names)})")
        return self._agents[name]

    def __iter__(self):
        return iter(self.names)

    def observe_all(self, observations, rewards, status):
        """The batched form: every agent's observe() at once; observations (agents, size) in
        `names` order, rewards (agents,) -> actions (agents,)."""
        return self._team.observe_all(np.asarray(observations, dtype=np.float64),
                                      np.asarray(rewards, dtype=np.float64), status)

    def start_all(self, learning):
        """start_episode for every agent: `learning` a dict by name or one bool for all."""
        for n in self.names:
            self._team.start_episode(n, bool(learning[n] if isinstance(learning, dict) else learning))

    def load(self, path):
        if not os.path.isfile(path):
            raise FileNotFoundError(f"LLP file {path} does not exist")
        self._team.load(str(path))

    def save(self, path):
        self._team.save(str(path))


def calibrate(llp):
    """The LLP's TD statistics in its nominal environment (greedy and learning episodes on copies of
    the agents): what the success-threshold and detector switches are scaled by."""
    if not isinstance(llp, LLP):
        raise TypeError(f"calibrate: expected a tdswitch.LLP, not {type(llp).__name__}")
    return _core.calibrate(llp._team)


def calibration_from(greedy, learning, greedy_success):
    """A user's own agent calibrated as calibrate() calibrates the LLP: its TD statistics
    (TdSummary per agent and episode) in greedy and in learning episodes of the nominal
    environment, and its greedy success ratio."""
    return _core.calibration_from(list(greedy), list(learning), float(greedy_success))
