"""The configuration of a run, as `tdswitch run` assembles it: the embedded defaults of the
experiment's game, a YAML file, each `set` entry as `--set key=value`, then seed and episodes."""
from . import _core

Config = _core.Config


def make_config(experiment="hallway-deploy", set=None, seed=None, episodes=None, file=None):
    """A Config for `experiment` ("hallway-deploy", "territory-pretrain", ...; a game's name means
    its deploy experiment). An unknown key is a KeyError, a bad value a ValueError, naming it."""
    if experiment in ("hallway", "territory"):
        experiment += "-deploy"
    if set is not None and not isinstance(set, dict):
        raise TypeError(f"set must be a dict of config keys, not {type(set).__name__}")
    return _core.make_config(experiment, set or {}, seed, episodes, "" if file is None else str(file))


def config_keys():
    """Every config key (`tdswitch config` describes them)."""
    return list(_core.config_keys())


def resolve(game, config, set, seed, episodes):
    """The config of an object built from either `config` or (game, set, seed, episodes)."""
    if config is None:
        return make_config(game, set=set, seed=seed, episodes=episodes)
    if set or seed is not None or episodes is not None:
        config = config.copy()
        for key, value in (set or {}).items():
            config.set(key, value)
        if seed is not None:
            config.set("seed", seed)
        if episodes is not None:
            config.set("deploy.episodes", episodes)
    return config
