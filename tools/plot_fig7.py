#!/usr/bin/python3
"""Fig. 7 of the paper for the territory: one agent's (default: the defender's) TD standard deviation
and TD mean per episode with the learned switch against learning off on the same schedule and seeds,
and the switch state of the learned run. Environment changes are marked.

usage: tdswitch-plot-fig7 LEARNED_RUN OFF_RUN [--agent defender] [--out FILE.png] [--smooth N]
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def fail(message):
    print(f"plot_fig7: {message}", file=sys.stderr)
    sys.exit(2)


def load(run, agent):
    path = os.path.join(run, "episodes.csv")
    if not os.path.isfile(path):
        fail(f"no episodes.csv in {run}")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        cols = reader.fieldnames or []
        env = cols[cols.index("success_ratio") + 1:cols.index("hlp_output")] if "hlp_output" in cols else []
        rows = [r for r in reader if r["agent"] == agent]
    if not rows:
        fail(f"no rows for agent '{agent}' in {path}")
    return rows, env


def moving_average(values, n):
    out, total = [], 0.0
    for i, v in enumerate(values):
        total += v
        if i >= n:
            total -= values[i - n]
        out.append(total / min(i + 1, n))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("learned")
    p.add_argument("off")
    p.add_argument("--agent", default="defender")
    p.add_argument("--out")
    p.add_argument("--smooth", type=int, default=50, help="moving average over N episodes (the signal is faint)")
    a = p.parse_args()
    learned, env = load(a.learned, a.agent)
    off, _ = load(a.off, a.agent)
    n = min(len(learned), len(off))
    learned, off = learned[:n], off[:n]
    episodes = [int(r["episode"]) for r in learned]
    changes = [int(learned[i]["episode"]) for i in range(1, n) if any(learned[i][k] != learned[i - 1][k] for k in env)]

    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for ax, key, title in ((axes[0], "td_std", "(a) standard deviation of TD"), (axes[1], "td_mean", "(b) mean of TD")):
        for rows, label, colour in ((off, "learning off", "tab:gray"), (learned, "learned switch", "tab:blue")):
            values = [float(r[key]) for r in rows]
            ax.plot(episodes, moving_average(values, a.smooth), lw=0.9, color=colour, label=f"{label} ({a.smooth}-episode mean)")
        ax.set_title(f"{title}, {a.agent}", loc="left", fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
    axes[1].axhline(0, color="black", lw=0.5)
    # At tens of thousands of episodes single on/off points blur into two lines: show the fraction
    # of episodes with learning on instead, over the same window.
    switch = [float(r["learning_on"]) for r in learned]
    axes[2].plot(episodes, moving_average(switch, a.smooth), lw=0.9, color="red")
    axes[2].set_ylim(-0.05, 1.05)
    axes[2].set_title(f"(c) switch state of the learned run: fraction of episodes with learning on ({a.smooth}-episode mean)",
                      loc="left", fontsize=10)
    axes[2].set_xlabel("episode")
    for ax in axes:
        for c in changes:
            ax.axvline(c, color="gray", ls="--", lw=0.5)
    fig.suptitle(f"{os.path.basename(os.path.normpath(a.learned))} vs {os.path.basename(os.path.normpath(a.off))}")
    fig.tight_layout()
    out = a.out or os.path.join(a.learned, "fig7.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
