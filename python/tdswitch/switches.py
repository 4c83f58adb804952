"""Every switch mode as a Python object, and the protocol a user's own switch follows.

A switch has two methods: first_decisions() -> {agent: Decision} for episode 1, and
decide(result: EpisodeResult) -> {agent: Decision} for the next episode, from the episode's TD
statistics and outcome. A Decision's `reward` is the switch's reward (18) for the episode just
played (episodes.csv's hlp_reward); `output` what it decided from (hlp_output). A user's switch may
return plain bools instead of Decisions."""
from collections import namedtuple

from . import _core
from .config import resolve

Decision = namedtuple("Decision", "learning_on output reward", defaults=(0.0, 0.0))

EpisodeResult = namedtuple("EpisodeResult", "episode td learning success outcome steps period_ends")
EpisodeResult.__doc__ = """One played episode, as the driver gives it to the switches: td, learning
and success are dicts keyed by agent name (td: TdSummary); outcome the episode's outcome name;
period_ends whether the next episode starts a scheduled change."""


class Switch:
    """The switch of switch.mode (learned, off, on, threshold, oracle, success-threshold, cusum,
    page-hinkley, adwin, ...) built as `tdswitch run <game>-deploy` builds it: `hlp` is the learned
    switch's file, `calibration` tdswitch.calibrate(llp) where the mode needs one."""

    def __init__(self, mode=None, *, game="hallway", config=None, set=None, seed=None, hlp=None, calibration=None):
        if mode is not None:
            set = dict(set or {}, **{"switch.mode": mode})
        self.config = resolve(game, config, set, seed, None)
        self.mode = self.config["switch.mode"]
        if _core.needs_calibration(self.config) and calibration is None:
            raise ValueError(f"switch.mode={self.mode} needs the LLP's calibration: pass calibration=tdswitch.calibrate(llp)")
        self._set = _core.SwitchSet(self.config, self.config["seed"], None if hlp is None else str(hlp), calibration)
        self.agents = list(_core.GameCore(self.config, 1).agent_names)
        self.units = list(self._set.units)

    def first_decisions(self):
        return {a: Decision(*d) for a, d in zip(self.agents, self._set.first_decisions())}

    def decide(self, result):
        got = self._set.decide(result.episode, [result.td[a] for a in self.agents],
                               [bool(result.learning[a]) for a in self.agents],
                               [bool(result.success[a]) for a in self.agents], result.outcome, result.steps,
                               bool(result.period_ends))
        return {a: Decision(*d) for a, d in zip(self.agents, got)}


def as_decisions(got, agents, method):
    """A user switch's answer as one Decision per agent, in order (TypeError/KeyError naming it)."""
    if not isinstance(got, dict):
        raise TypeError(f"switch.{method}() must return a dict keyed by agent name, not {type(got).__name__}")
    out = []
    for a in agents:
        if a not in got:
            raise KeyError(f"switch.{method}() gave no decision for agent {a!r}")
        d = got[a]
        if isinstance(d, bool):
            d = Decision(d)
        elif not isinstance(d, tuple):
            raise TypeError(f"switch.{method}() for {a!r}: a Decision or a bool, not {type(d).__name__}")
        d = Decision(*d)
        out.append((bool(d.learning_on), float(d.output), float(d.reward)))
    return out


class PortAdapter:
    """The C++ run's view of a Python switch (first_decisions/decide over lists in agent order)."""

    def __init__(self, switch, agents):
        self.switch, self.agents = switch, list(agents)

    def first_decisions(self):
        return as_decisions(self.switch.first_decisions(), self.agents, "first_decisions")

    def decide(self, episode, td, learning, success, outcome, steps, period_ends):
        a = self.agents
        result = EpisodeResult(episode, dict(zip(a, td)), dict(zip(a, learning)), dict(zip(a, success)), outcome, steps,
                               period_ends)
        return as_decisions(self.switch.decide(result), a, "decide")
