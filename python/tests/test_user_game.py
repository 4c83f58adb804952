"""A user's own game (examples/python/cart_game.py) under the C++ episode driver through
tdswitch.run: pretraining learns it (greedy success above 0.9 at a small budget), and deployed
under the success-threshold switch, the mass change turns learning on."""
import importlib.util

import numpy as np

import tdswitch
from conftest import ROOT

spec = importlib.util.spec_from_file_location("cart_game", ROOT / "examples" / "python" / "cart_game.py")
cart_game = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cart_game)


def column(episodes, name):
    return np.asarray(episodes[name])


def test_pretraining_learns_the_cart_and_the_switch_turns_learning_on_after_the_mass_change(tmp_path):
    pre, dep = cart_game.main(tmp_path)
    assert (tmp_path / "deploy.png").stat().st_size > 10000, "the example's plot"
    assert pre.summary["greedy_evaluation"]["success_ratio"] > 0.9
    episode, on = column(dep.episodes, "episode"), column(dep.episodes, "learning_on").astype(bool)
    success, mass = column(dep.episodes, "success").astype(bool), column(dep.episodes, "mass")
    change, changed = cart_game.CartGame().change_at, cart_game.CartGame().changed_mass
    assert np.all(mass[episode < change] == 1.0) and np.all(mass[episode >= change] == changed)
    assert success[episode < change].mean() > 0.9, "the pretrained cart stops in the nominal mass"
    assert not on[(episode > 50) & (episode < change)].any(), "no learning before the change"
    first_failure = episode[(episode >= change) & ~success].min()
    assert on[(episode > first_failure) & (episode <= first_failure + 20)].any(), \
        f"learning not on within 20 episodes of the first failure ({first_failure}) after the change"


def test_a_user_game_runs_switch_training_through_the_same_call(tmp_path):
    game = cart_game.CartGame()
    pre = tdswitch.run("pretrain", tmp_path / "pre", game=game, episodes=200, seed=2, quiet=True)
    llp = tmp_path / "pre" / "policies" / "llp.tdp"
    train = tdswitch.run("switch-train", tmp_path / "train", game=game, episodes=60, seed=2, quiet=True, llp=llp,
                         set={"switch_train.change_every": 20, "switch_train.validate_every": 0})
    assert len(train.episodes) == 60 and (tmp_path / "train" / "policies" / "hlp.tdp").is_file()
    dep = tdswitch.run("deploy", tmp_path / "dep", game=game, episodes=40, seed=2, quiet=True, llp=llp,
                       hlp=tmp_path / "train" / "policies" / "hlp.tdp")
    assert len(dep.episodes) == 40 and pre.summary["experiment"] == "hallway-pretrain"
