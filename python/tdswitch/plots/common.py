"""What tdswitch-plot-report and tdswitch-plot-fig7 share: reading one agent's rows of a run's
episodes.csv, the moving average, and the drawing of Fig. 7 (TD std and TD mean of several runs,
and the switch state of the learned one). Installed next to them in the build's bin directory."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ("episode", "td_std", "td_mean", "success_ratio", "learning_on")


def fail(tool, message):
    """One line on stderr, "<tool>: <message>", exit 2."""
    print(f"{tool}: {message}", file=sys.stderr)
    sys.exit(2)


def load(tool, run, agent):
    """The COLUMNS of one agent's rows of RUN/episodes.csv, as floats, and the episodes at which the
    environment (the columns between success_ratio and hlp_output) changed."""
    path = os.path.join(run, "episodes.csv")
    if not os.path.isfile(path):
        fail(tool, f"no episodes.csv in {run}")
    cols = {c: [] for c in COLUMNS}
    changes, last_env = [], None
    with open(path, newline="") as f:
        reader = csv.reader(f)
        head = next(reader, [])
        missing = [c for c in COLUMNS + ("agent", "hlp_output") if c not in head]
        if missing:
            fail(tool, f"{path}: no column {', '.join(missing)}")
        idx = {c: head.index(c) for c in COLUMNS}
        env_cols = range(head.index("success_ratio") + 1, head.index("hlp_output"))
        ia = head.index("agent")
        for n, row in enumerate(reader, start=2):
            if len(row) < len(head) or row[ia] != agent:
                continue
            try:
                for c, i in idx.items():
                    cols[c].append(float(row[i]))
            except ValueError as e:
                fail(tool, f"{path}:{n}: {e}")
            env = tuple(row[i] for i in env_cols)
            if last_env is not None and env != last_env:
                changes.append(int(row[idx["episode"]]))
            last_env = env
    if not cols["episode"]:
        fail(tool, f"no rows for agent '{agent}' in {path}")
    return cols, changes


def moving_average(values, n):
    out, total = [], 0.0
    for i, v in enumerate(values):
        total += v
        if i >= n:
            total -= values[i - n]
        out.append(total / min(i + 1, n))
    return out


def draw_fig7(out, runs, learned, changes, agent, smooth, title, dpi=110):
    """Fig. 7: `runs` is [(label, colour, cols)] drawn in (a) TD std and (b) TD mean; (c) is the
    share of episodes with learning on in `learned`. Every curve is a `smooth`-episode mean: at tens
    of thousands of episodes single points blur into bands."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for ax, key, name in ((axes[0], "td_std", "(a) standard deviation of TD"), (axes[1], "td_mean", "(b) mean of TD")):
        for label, colour, cols in runs:
            ax.plot(cols["episode"], moving_average(cols[key], smooth), lw=0.9, color=colour, label=label)
        ax.set_title(f"{name}, {agent} ({smooth}-episode mean)", loc="left", fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
    axes[1].axhline(0, color="black", lw=0.5)
    axes[2].plot(learned["episode"], moving_average(learned["learning_on"], smooth), lw=0.9, color="red")
    axes[2].set_ylim(-0.05, 1.05)
    axes[2].set_title(f"(c) switch state of the learned run: share of episodes with learning on ({smooth}-episode mean)",
                      loc="left", fontsize=10)
    axes[2].set_xlabel("episode")
    for ax in axes:
        for c in changes:
            ax.axvline(c, color="gray", ls="--", lw=0.5)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
