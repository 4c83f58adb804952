"""Runs from Python on the code path of `tdswitch run` / `tdswitch evaluate` (the GIL released, the
same progress on stderr), a run's outputs read back, and the episodes.csv writer for a Python loop."""
import csv
import json
import os

import numpy as np

from . import _core
from .config import make_config
from .switches import PortAdapter


class EpisodeLog:
    """OUT/episodes.csv as the runs write it (same columns, same number formats, the driver's
    success window), one write() per played episode."""

    def __init__(self, path, env):
        self.agents = list(env.possible_agents)
        self.env_names = list(env._core.environment_names)
        self._log = _core.EpisodeLog(str(path), self.agents, self.env_names)

    def write(self, result, returns, environment, behind, after):
        """`result` (EpisodeResult), each agent's return, the episode's environment, the decisions
        it was played under (hlp_output) and the switch's answer after it (hlp_reward)."""
        a = self.agents
        self._log.write(result.episode, [bool(result.learning[n]) for n in a], [result.td[n] for n in a],
                        [float(returns[n]) for n in a], int(result.steps), result.outcome,
                        [bool(result.success[n]) for n in a], environment, [float(behind[n].output) for n in a],
                        [float(after[n].reward) for n in a])


def _config(experiment, config, set, seed, episodes, file):
    if config is None:
        return make_config(experiment, set=set, seed=seed, episodes=episodes, file=file)
    config = config.copy()
    for k, v in (set or {}).items():
        config.set(k, v)
    if seed is not None:
        config.set("seed", seed)
    return config


_STAGES = ("pretrain", "switch-train", "deploy")


def run(experiment, out, *, seed=None, set=None, episodes=None, config=None, config_file=None, llp=None, hlp=None,
        switch=None, game=None, quiet=False, force=False, plot=False):
    """`tdswitch run EXPERIMENT --out OUT [--seed] [--set k=v ...] [--episodes] [--llp] [--hlp]` in
    this process; returns read_run(out). `switch` (a user's switch object, *-deploy with llp only)
    replaces switch.mode's switch; an exception it raises stops the run and is raised here, and
    what the run wrote stays (run.json says failed). `game` (a user's game object, docs/python.md)
    is played in place of the experiment's: EXPERIMENT is then a stage (pretrain, switch-train,
    deploy), run as the hallway's with the llp.*, switch.* and stage keys of the configuration."""
    if game is not None:
        stage = experiment.split("-", 1)[1] if experiment.startswith("hallway-") else experiment
        if stage not in _STAGES:
            raise ValueError(f"run: with a game, the experiment is one of {', '.join(_STAGES)}, not {experiment!r}")
        experiment = "hallway-" + stage
    cfg = _config(experiment, config, set, seed, episodes, config_file)
    if episodes is not None and config is not None:
        raise ValueError("run: give episodes in the config or as episodes=, not both")
    adapter = None
    if switch is not None:
        for method in ("first_decisions", "decide"):
            if not callable(getattr(switch, method, None)):
                raise TypeError(f"run: the switch has no method {method}()")
        if game is not None:
            agents = list(game.agent_names())
        else:
            from .env import ParallelEnv
            agents = ParallelEnv(config=cfg, episodes=1).possible_agents
        adapter = PortAdapter(switch, agents)
    _core.run(experiment, str(out), cfg, None if llp is None else str(llp), None if hlp is None else str(hlp),
              quiet, force, plot, adapter, game)
    return read_run(out)


def evaluate(out, llp, *, hlps=(), seeds=(1, 2, 3), modes=("learned", "off", "on", "threshold"), set=None,
             episodes=None, jobs=2, quiet=False):
    """`tdswitch evaluate` (hallway-deploy for several seeds and modes); returns OUT/evaluation.json."""
    cfg = make_config("hallway-deploy", set=set, episodes=episodes)
    _core.evaluate(str(out), cfg, str(llp), [str(h) for h in hlps], list(seeds), list(modes), jobs, quiet)
    with open(os.path.join(out, "evaluation.json")) as f:
        return json.load(f)


class Run:
    """A run's outputs: episodes (numpy arrays per column, or a pandas DataFrame), summary (dict)."""

    def __init__(self, path, episodes, summary):
        self.path, self.episodes, self.summary = path, episodes, summary

    def __repr__(self):
        return f"Run({self.path!r}, {self.summary.get('experiment', '?')}, {self.summary.get('episodes', '?')} episodes)"


_TEXT = {"agent", "outcome"}


def read_run(path, pandas=None):
    """OUT/episodes.csv and OUT/summary.json of a run. episodes: a pandas DataFrame when pandas is
    installed (pandas=None) or asked for (True), else a dict of numpy arrays, one per column."""
    csv_path = os.path.join(path, "episodes.csv")
    if not os.path.isfile(csv_path):
        raise FileNotFoundError(f"read_run: no episodes.csv in {path}")
    summary = {}
    if os.path.isfile(os.path.join(path, "summary.json")):
        with open(os.path.join(path, "summary.json")) as f:
            summary = json.load(f)
    if pandas is not False:
        try:
            import pandas as pd
            return Run(path, pd.read_csv(csv_path), summary)
        except ImportError:
            if pandas:
                raise
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(head):
        values = [r[i] for r in body]
        columns[name] = np.array(values) if name in _TEXT else np.array(values, dtype=np.float64)
    return Run(path, columns, summary)
