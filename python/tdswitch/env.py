"""The games (hallway, territory) as multi-agent environments in the PettingZoo Parallel API
convention, over the C++ game the episode driver plays: the same game, environment schedule and
plant random stream as `tdswitch run <game>-deploy` with the same configuration and seed.

Dict form: reset(seed=...) -> (observations, infos); step(actions) -> (observations, rewards,
terminations, truncations, infos), keyed by agent name. Batched form: reset_batch / step_batch with
one array of all agents' actions per step and arrays back."""
import math

import numpy as np

from . import _core
from .config import resolve
from .spaces import Box


class ParallelEnv:
    metadata = {"render_modes": [], "is_parallelizable": True}

    def __init__(self, game="hallway", *, config=None, set=None, seed=None, episodes=None, schedule=None):
        """`config` (tdswitch.make_config) or the game's name with `set` (any key, as with --set),
        `seed` and `episodes` (the schedule's length, deploy.episodes). `schedule` names env.schedule."""
        if schedule is not None:
            set = dict(set or {}, **{"env.schedule": schedule})
        self.config = resolve(game, config, set, seed, episodes)
        self._core = _core.GameCore(self.config, episodes)
        self.metadata = dict(self.metadata, name=self.config.game)
        self.possible_agents = list(self._core.agent_names)
        self.agents = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        n = self._core.observation_size
        lows, highs = zip(*self._core.observation_ranges())
        self._observation_space = Box(np.array(lows[:n]), np.array(highs[:n]), (n,))
        self._action_space = Box(self._core.action_min, self._core.action_max, (1,))
        self.environment_ranges = {name: (lo, hi) for name, lo, hi in self._core.environment_ranges()}
        self.max_steps = self._core.max_steps

    # ---- spaces -------------------------------------------------------------------------------
    def observation_space(self, agent):
        self._check_agent(agent)
        return self._observation_space

    def action_space(self, agent):
        self._check_agent(agent)
        return self._action_space

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    # ---- the environment's dynamics ------------------------------------------------------------
    @property
    def environment(self):
        """The parameters of the episode in play (hallway: mass, friction; territory: speeds, L)."""
        return dict(self._core.environment())

    def set_environment(self, **values):
        """From the next reset() on, these parameters (within the game's ranges) instead of the schedule."""
        self._core.set_environment(values)

    @property
    def change_episodes(self):
        """The episodes at which the named schedule (env.schedule) changes the environment."""
        return list(self._core.change_episodes)

    @property
    def episode(self):
        return self._core.episode

    @property
    def period_ends(self):
        """Whether the schedule changes the environment at the next episode (a switch's input)."""
        return self._core.period_ends

    # ---- dict form -----------------------------------------------------------------------------
    def reset(self, seed=None, options=None):
        """The next episode; with `seed`, episode 1 of the run with that seed."""
        obs = self.reset_batch(seed)
        self.agents = list(self.possible_agents)
        info = {"episode": self._core.episode, "environment": self.environment, "changed": self._core.changed,
                "change_episodes": self.change_episodes}
        return ({a: obs[i] for i, a in enumerate(self.possible_agents)}, {a: dict(info) for a in self.possible_agents})

    def step(self, actions):
        if not isinstance(actions, dict):
            raise TypeError(f"step: actions must be a dict keyed by agent name, not {type(actions).__name__}")
        if not self.agents:
            raise ValueError("step: the episode is over; call reset()")
        for name in actions:
            self._check_agent(name)
        missing = [a for a in self.possible_agents if a not in actions]
        if missing:
            raise KeyError(f"step: no action for agent {', '.join(repr(a) for a in missing)}")
        flat = np.empty(len(self.possible_agents))
        for name, value in actions.items():
            flat[self._index[name]] = _scalar_action(name, value)
        obs, rewards, terminated, truncated = self.step_batch(flat)
        names = self.possible_agents
        outcome = self._outcome
        infos = {a: {"outcome": outcome} for a in names}
        if terminated or truncated:
            for i, a in enumerate(names):
                infos[a]["success"] = self._core.succeeded(i, outcome)
            self.agents = []
        return ({a: obs[i] for i, a in enumerate(names)}, {a: float(rewards[i]) for i, a in enumerate(names)},
                {a: terminated for a in names}, {a: truncated for a in names}, infos)

    # ---- batched form --------------------------------------------------------------------------
    def reset_batch(self, seed=None):
        """The next episode's observations as one (agents, observation size) float64 array."""
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise TypeError(f"reset: seed must be a non-negative int, not {seed!r}")
            self._core.seed(int(seed))
        self._outcome = "running"
        return self._core.reset().reshape(len(self.possible_agents), -1)

    def step_batch(self, actions):
        """One action per agent (an array in possible_agents' order) -> (observations (agents, size),
        rewards (agents,), terminated, truncated)."""
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape not in ((len(self.possible_agents),), (len(self.possible_agents), 1)):
            raise ValueError(f"step: actions of shape {actions.shape}; expected ({len(self.possible_agents)},), "
                             "one per agent in possible_agents' order")
        obs, rewards, outcome, terminal = self._core.step(actions.reshape(-1))
        self._outcome = outcome
        over = outcome != "running"
        return obs.reshape(len(self.possible_agents), -1), rewards, over and terminal, over and not terminal

    @property
    def outcome(self):
        """How the last step left the episode: running, success, timeout, ... (outcome in episodes.csv)."""
        return self._outcome

    def succeeded(self, agent):
        self._check_agent(agent)
        return self._core.succeeded(self._index[agent], self._outcome)

    def _check_agent(self, agent):
        if agent not in self._index:
            raise KeyError(f"no agent {agent!r} in the {self.config.game} (its agents: {', '.join(self.possible_agents)})")

    def close(self):
        pass


def _scalar_action(name, value):
    a = np.asarray(value, dtype=np.float64) if not isinstance(value, str) else None
    if a is None or a.shape not in ((), (1,)):
        shape = "a str" if a is None else f"shape {a.shape}"
        raise ValueError(f"step: the action of {name!r} has {shape}; expected one number (shape () or (1,))")
    x = float(a.reshape(()))
    if not math.isfinite(x):
        raise ValueError(f"step: the action of {name!r} is {x}, not finite")
    return x
