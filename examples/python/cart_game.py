#!/usr/bin/python3
"""A user's own game under tdswitch's agents and switch (docs/python.md, "A user's own game").

A cart on a track must stop at the origin: it starts at rest somewhere in [-1, 1] m, pushes with a
force in [-1, 1] N, and succeeds once it is within 5 cm of the origin at under 5 cm/s. It fails by
leaving the track (|x| > 2 m); after 80 steps of 0.1 s it has run out of time. Its mass (kg) is
the environment parameter that changes. The C++ episode driver plays it with the FACL LLP: first
pretraining, then deployed under the success-threshold switch through a mass change, plotted
to OUT/deploy.png.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/cart_game.py OUT [PRETRAIN_EPISODES]
"""
import math
import random
import sys

import tdswitch


class CartGame:
    DT, TRACK, STOP_AT, STOP_SPEED = 0.1, 2.0, 0.05, 0.05

    def __init__(self, change_at=301, changed_mass=5.0):
        self.change_at, self.changed_mass = change_at, changed_mass
        self.x = self.v = 0.0
        self.mass = 1.0

    def agent_names(self): return ["cart"]
    def observation_ranges(self): return [(-self.TRACK, self.TRACK), (-1.5, 1.5)]  # position, velocity
    def action_bound(self): return 1.0
    def max_steps(self): return 80
    def environment(self): return {"mass": (1.0, 0.2, 5.0)}  # nominal, lowest, highest
    def changes(self): return [(self.change_at, {"mass": self.changed_mass})]  # the deploy schedule

    def reset(self, environment, seed):
        self.mass = environment["mass"]
        self.x, self.v = random.Random(seed).uniform(-1.0, 1.0), 0.0
        return [self.x, self.v]

    def step(self, actions):
        before = abs(self.x)
        self.v += actions[0] / self.mass * self.DT
        self.x += self.v * self.DT
        off = abs(self.x) > self.TRACK
        reward = 10.0 * (before - abs(self.x)) - (5.0 if off else 0.0) + (5.0 if self.success() else 0.0)
        return [self.x, self.v], [reward], off or self.success()

    def success(self, agent="cart"):
        return abs(self.x) < self.STOP_AT and abs(self.v) < self.STOP_SPEED


def main(out, pretrain_episodes=3000, plot=True):
    game = CartGame()
    pre = tdswitch.run("pretrain", f"{out}/pretrain", game=game, episodes=pretrain_episodes, seed=1, quiet=True,
                       set={"pretrain.checkpoint_every": 500})
    print("pretrain: greedy success", pre.summary["greedy_evaluation"]["success_ratio"])
    dep = tdswitch.run("deploy", f"{out}/deploy", game=game, episodes=600, seed=1, quiet=True,
                       llp=f"{out}/pretrain/policies/llp.tdp", set={"switch.mode": "success-threshold"})
    e = dep.episodes
    for lo, hi in ((game.change_at - 10, game.change_at + 40), (len(e) - 10, len(e))):
        rows = e[(e.episode >= lo) & (e.episode < hi)]
        print(f"episodes {lo}-{hi - 1}: learning", "".join("1" if on else "." for on in rows.learning_on),
              " success", "".join("1" if s else "." for s in rows.success))
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        from tdswitch.plots import run as plot_run
        plot_run.main([f"{out}/deploy", "--out", f"{out}/deploy.png", "--title",
                       f"cart: mass 1 -> {game.changed_mass:g} kg at episode {game.change_at}, success-threshold switch"])
    return pre, dep


if __name__ == "__main__":
    main(sys.argv[1], *(int(a) for a in sys.argv[2:3]))
