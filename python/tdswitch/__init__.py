"""tdswitch from Python: the games as PettingZoo-Parallel-style environments, the deployed LLP and
every switch mode as objects, runs of `tdswitch run` and `tdswitch evaluate`, and the plots
(tdswitch.plots). docs/python.md has the API and the conventions.

The compiled core (tdswitch._core) is loaded on first use, so that tdswitch.plots works without it.
"""
import importlib

__all__ = [
    "make_config", "config_keys", "Box", "ParallelEnv", "LLP", "Agent", "calibrate", "calibration_from", "Decision",
    "EpisodeResult", "Switch", "EpisodeLog", "run", "evaluate", "read_run", "TdSummary",
]

_WHERE = {
    "make_config": "config", "config_keys": "config", "Box": "spaces", "ParallelEnv": "env", "LLP": "agents",
    "Agent": "agents", "calibrate": "agents", "calibration_from": "agents", "TdSummary": "agents", "Decision": "switches",
    "EpisodeResult": "switches", "Switch": "switches", "EpisodeLog": "runs", "run": "runs", "evaluate": "runs",
    "read_run": "runs",
}


def __getattr__(name):
    if name not in _WHERE:
        raise AttributeError(f"module 'tdswitch' has no attribute '{name}'")
    value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(list(globals()) + __all__)
