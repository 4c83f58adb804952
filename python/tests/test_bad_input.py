"""Bad input from Python: each case is a ValueError, KeyError or TypeError whose message names
what was wrong, never a crash or a silent clip. Prints the table of cases and messages."""
import importlib.util
import math

import numpy as np
import pytest

import tdswitch
from conftest import ROOT

spec = importlib.util.spec_from_file_location("cart_game", ROOT / "examples" / "python" / "cart_game.py")
cart_game = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cart_game)

ROWS = []


def running_env():
    env = tdswitch.ParallelEnv("hallway", seed=1)
    env.reset(seed=1)
    return env


def ended_env():
    env = running_env()
    while env.agents:
        env.step({a: 0.0 for a in env.agents})
    return env


def bad_tdp(policies, tmp_path):
    """A .tdp of the other game: the territory's LLP given to the hallway."""
    return lambda: tdswitch.LLP("hallway", file=policies["territory"][0])


def wrong_rule_count(policies, tmp_path):
    """The hallway's LLP read by a hallway configured with another partition (other rule count)."""
    return lambda: tdswitch.LLP("hallway", set={"hallway.mfs": 5}, file=policies["hallway"][0])


CASES = [
    ("wrong agent name", KeyError, "'bob'", lambda: running_env().step({"bob": 0.0, "sharon": 0.0, "diana": 0.0})),
    ("missing agent", KeyError, "diana", lambda: running_env().step({"sharon": 0.0})),
    ("action of wrong shape", ValueError, "shape (2,)", lambda: running_env().step({"sharon": [0.1, 0.2], "diana": 0.0})),
    ("NaN action", ValueError, "nan", lambda: running_env().step({"sharon": math.nan, "diana": 0.0})),
    ("infinite action", ValueError, "inf", lambda: running_env().step({"sharon": math.inf, "diana": 0.0})),
    ("action outside the range", ValueError, "outside the action range", lambda: running_env().step({"sharon": 7.0, "diana": 0.0})),
    ("actions not a dict", TypeError, "dict", lambda: running_env().step([0.0, 0.0])),
    ("batched actions of wrong shape", ValueError, "shape (3,)", lambda: running_env().step_batch(np.zeros(3))),
    ("stepping after the episode ended", ValueError, "episode is over", lambda: ended_env().step({"sharon": 0.0, "diana": 0.0})),
    ("batched step after the end", ValueError, "episode is over", lambda: ended_env().step_batch(np.zeros(2))),
    ("unknown config key", KeyError, "llp.alhpa", lambda: tdswitch.make_config("hallway", set={"llp.alhpa": 0.1})),
    ("config value out of range", ValueError, "llp.alpha", lambda: tdswitch.make_config("hallway", set={"llp.alpha": -3})),
    ("config value of wrong type", TypeError, "llp.alpha", lambda: tdswitch.make_config("hallway", set={"llp.alpha": [1]})),
    ("unknown switch mode", ValueError, "switch.mode", lambda: tdswitch.Switch("sometimes")),
    ("environment parameter unknown", KeyError, "'speed'", lambda: running_env().set_environment(speed=1.0)),
    ("environment value out of range", ValueError, "mass", lambda: running_env().set_environment(mass=99.0)),
    ("observation of wrong size", ValueError, "observation of 'sharon'",
     lambda: tdswitch.LLP("hallway")["sharon"].observe(np.zeros(1))),
    ("unknown agent of the LLP", KeyError, "'bob'", lambda: tdswitch.LLP("hallway")["bob"]),
    ("learned switch without its file", ValueError, "hlp", lambda: tdswitch.Switch("learned")),
    ("detector without calibration", ValueError, "calibration", lambda: tdswitch.Switch("cusum")),
]
FILE_CASES = [
    ("a .tdp of the other game", ValueError, "llp/territory", bad_tdp),
    ("a .tdp with the wrong rule count", ValueError, "policy file", wrong_rule_count),
]


class NaNStep(cart_game.CartGame):
    """A user game whose step returns NaN once the cart moves."""
    def step(self, actions):
        obs, rewards, done = super().step(actions)
        return [math.nan, obs[1]], rewards, done


class WrongSize(cart_game.CartGame):
    """A user game whose step returns three observations where it declares two."""
    def step(self, actions):
        obs, rewards, done = super().step(actions)
        return obs + [0.0], rewards, done


def user_game_run(game, tmp_path):
    return lambda: tdswitch.run("pretrain", tmp_path / "run", game=game, episodes=3, quiet=True)


GAME_CASES = [
    ("a user game's step returns NaN", ValueError, "NaNStep.step", NaNStep()),
    ("a user game's step returns an observation of the wrong size", ValueError, "WrongSize.step returned an observation of shape (3,)",
     WrongSize()),
]


def check(name, kind, needle, call):
    with pytest.raises(kind) as caught:
        call()
    message = str(caught.value)
    ROWS.append((name, caught.type.__name__, message))
    assert needle in message, f"{name}: {message!r} does not name {needle!r}"


@pytest.mark.parametrize("name,kind,needle,call", CASES, ids=[c[0] for c in CASES])
def test_bad_input(name, kind, needle, call):
    check(name, kind, needle, call)


@pytest.mark.parametrize("name,kind,needle,make", FILE_CASES, ids=[c[0] for c in FILE_CASES])
def test_bad_policy_file(policies, tmp_path, name, kind, needle, make):
    check(name, kind, needle, make(policies, tmp_path))


@pytest.mark.parametrize("name,kind,needle,game", GAME_CASES, ids=[c[0] for c in GAME_CASES])
def test_bad_user_game(tmp_path, name, kind, needle, game):
    check(name, kind, needle, user_game_run(game, tmp_path))
    assert "failed" in (tmp_path / "run" / "run.json").read_text(), "the run says it failed"


def teardown_module(module):
    print("\n| bad input | exception | message |\n|---|---|---|")
    for name, kind, message in ROWS:
        print(f"| {name} | {kind} | {message.splitlines()[0][:150]} |")
